"""``mmrf compare``: frameworks over scenarios and trials, resumable, and the paper's Table I."""

from __future__ import annotations

import sys
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import click

from mmrf_cli.cli import stops
from mmrf_cli.cli.options import FRAMEWORK_NAMES, MAX_PROCESSES, clock_option, seed_option
from mmrf_cli.experiments.backends import BACKENDS, DEFAULT_BACKEND
from mmrf_cli.experiments.suites import DEFAULT_SUITE, SUITES
from mmrf_cli.scenario.loader import MAX_COMPUTE, MIN_COMPUTE

if TYPE_CHECKING:
    from rich.console import Console
    from rich.progress import Progress

    from mmrf_cli.experiments.campaign import Campaign, CampaignRun, OnRecord
    from mmrf_cli.experiments.jobs import Job


@click.command()
@click.argument("frameworks", nargs=-1, type=click.Choice(FRAMEWORK_NAMES))
@click.option(
    "--scenarios",
    "patterns",
    multiple=True,
    metavar="GLOB",
    help="Scenario files to run (a glob; repeatable; with --suite, added to its files) "
    f"[default: --suite {DEFAULT_SUITE}].",
)
@click.option(
    "--suite",
    type=click.Choice(list(SUITES)),
    default=None,
    help="Scenario files by name: "
    + "; ".join(f"{s.name}: {s.summary}" for s in SUITES.values())
    + f" [default: {DEFAULT_SUITE}, unless --scenarios is given]. Missing files are an error.",
)
@click.option(
    "--trials", type=click.IntRange(min=1), default=5, show_default=True, help="Trials per cell."
)
@click.option(
    "--jobs",
    type=click.IntRange(min=1, max=MAX_PROCESSES),
    default=None,
    help="Episodes run at once, in worker processes [default: the cores available].",
)
@click.option(
    "--out",
    type=click.Path(path_type=Path, file_okay=False, writable=True),
    callback=lambda _ctx, _param, value: _results_folder(value),
    default=Path("results/compare"),
    show_default=True,
    help="Results folder: episodes.jsonl (resumed if present), table.csv, table.md, "
    "summary.json, completion_times.png, and per scenario figure_<scenario>.png (one seed: "
    "every framework's timeline and grasp-point path).",
)
@clock_option("each scenario's")
@click.option(
    "--compute-scale",
    type=click.FloatRange(min=MIN_COMPUTE, max=MAX_COMPUTE),
    default=None,
    help="Factor on the price of thinking, to emulate a slower computer [default: each "
    "scenario's].",
)
@seed_option()
@click.option(
    "--backend",
    type=click.Choice(list(BACKENDS)),
    default=DEFAULT_BACKEND,
    show_default=True,
    help="Where the episodes run: local worker processes, or tasks on a Ray cluster "
    "(pip install -e '.[ray]'); either way this process writes OUT/episodes.jsonl.",
)
@click.option(
    "--address",
    default=None,
    metavar="ADDR",
    help="With --backend ray: the cluster's head, host:port (as `ray start --head` prints it) "
    "or auto [default: start a local Ray with --jobs CPUs].",
)
@click.option(
    "--rerun",
    "rerun_dir",
    type=click.Path(path_type=Path, file_okay=False),
    default=None,
    metavar="DIR",
    help="Write a Rerun recording of every episode run now to DIR/<scenario>_<framework>_"
    "seed<seed>.rrd (as mmrf run --rerun; local back-end). Needs the [replay] extra.",
)
@click.option(
    "--mcap",
    "mcap_dir",
    type=click.Path(path_type=Path, file_okay=False),
    default=None,
    metavar="DIR",
    help="Likewise an MCAP log of every episode run now, DIR/<...>.mcap.",
)
def compare(
    frameworks: tuple[str, ...],
    patterns: tuple[str, ...],
    suite: str | None,
    trials: int,
    jobs: int | None,
    out: Path,
    clock_mode: str | None,
    compute_scale: float | None,
    seed: int | None,
    backend: str,
    address: str | None,
    rerun_dir: Path | None,
    mcap_dir: Path | None,
) -> None:
    """Run frameworks over scenarios and trials and print the paper's Table I as measured here.

    FRAMEWORKS default to the paper's rc rlds mmrf. The scenarios are those of --suite and
    --scenarios together, in that order, each once; without either, the paper's six conditions
    (--suite paper; --suite obstacles runs the wall and crossing scenarios, --suite all both).
    Every finished episode is appended to
    OUT/episodes.jsonl; running the same command again runs only the episodes missing there, so
    an interrupted comparison (Ctrl-C) resumes. --backend ray runs the episodes on a Ray
    cluster (--address), each a task carrying its scenario's files. Exit status: 0 done, 1 an
    episode crashed, 2 bad input, 130 interrupted (Ctrl-C), 143 terminated (SIGTERM).
    """
    if address is not None and backend != "ray":
        raise click.BadParameter("--address is for --backend ray", param_hint="--address")
    recordings = _recordings({"rerun": rerun_dir, "mcap": mcap_dir}, backend)
    from rich.console import Console

    from mmrf_cli.experiments.campaign import PAPER_FRAMEWORKS, Campaign, run_campaign
    from mmrf_cli.experiments.suites import campaign_scenarios

    console = Console()
    paths = campaign_scenarios((suite,) if suite else (), patterns)
    campaign = Campaign(
        frameworks or PAPER_FRAMEWORKS, paths, trials, clock_mode, compute_scale, seed,
        recordings,
    )
    progress, started, finished = _progress(console, out)
    with progress:  # the scenarios are loaded first: a ScenarioError means nothing ran
        done = run_campaign(
            campaign,
            out,
            jobs=jobs,
            on_start=started,
            on_record=finished,
            backend=backend,
            address=address,
        )
    _stop_unless_complete(done, out)
    written = _write_tables(console, campaign, done, out)
    sys.exit(_report(done, written))


def _recordings(asked: dict[str, Path | None], backend: str) -> tuple[tuple[str, str], ...]:
    """(format, directory) of each recording asked for, checked before anything runs."""
    from mmrf_cli.experiments.replay import FORMATS, check_recording

    out = []
    for kind, folder in asked.items():
        if folder is None:
            continue
        option = FORMATS[kind].option
        if backend != "local":
            raise click.BadParameter(
                f"recordings are written where each episode runs: use --backend local, not "
                f"{backend}", param_hint=option,
            )
        check_recording(kind, folder, directory=True)
        folder.mkdir(parents=True, exist_ok=True)
        out.append((kind, str(folder.resolve())))
    return tuple(out)


def _progress(console: Console, out: Path) -> tuple[Progress, Callable[[int, int], None], OnRecord]:
    """The progress bar of the episodes (shown on a terminal only; elsewhere each finished
    episode's line is printed), and the campaign's ``on_start`` and ``on_record`` that move
    it; ``out`` is the results folder, named when a comparison resumes."""
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    from mmrf_cli.cli.compare_view import episode_line

    progress = Progress(
        "{task.description}",
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        TimeRemainingColumn(),
        console=console,
        disable=not console.is_terminal,
    )
    task = progress.add_task("episodes", total=None)

    def started(total: int, done: int) -> None:
        progress.update(task, total=total, completed=done)
        if done:
            click.echo(f"resuming: {done} of {total} episodes found in {out}", err=True)

    def finished(job: Job, record: dict[str, Any]) -> None:
        progress.advance(task)
        progress.update(task, description=f"{job.scenario} {job.framework} seed {job.seed}")
        if not console.is_terminal:
            click.echo(episode_line(job, record))

    return progress, started, finished


def _stop_unless_complete(done: CampaignRun, out: Path) -> None:
    """Warns of unreadable lines of the episodes file; exits when the campaign failed (1) or
    was stopped (130, 143), saying how to resume."""
    from mmrf_cli.experiments.episodes_file import EPISODES_FILE

    if done.unreadable:
        click.echo(
            f"warning: skipped {done.unreadable} unreadable line(s) of the episodes "
            "file; those episodes ran again",
            err=True,
        )
    if done.error:
        click.echo(f"error: {done.error}; run the same command again to resume", err=True)
        sys.exit(1)
    if done.interrupted:
        sys.exit(
            stops.tell(
                f"{stops.word()}: {len(done.records)} of {done.total} episodes are in "
                f"{out / EPISODES_FILE}; run the same command again to resume"
            )
        )


def _write_tables(console: Console, campaign: Campaign, done: CampaignRun, out: Path) -> list[Path]:
    """Prints Table I and the ratios and writes the results folder ``out``; the files written.
    Ctrl-C here exits (130) saying how to write them."""
    from rich.console import Console

    from mmrf_cli.cli.compare_view import ratio_lines, tables
    from mmrf_cli.experiments.episodes_file import EPISODES_FILE
    from mmrf_cli.experiments.results_folder import settings, write_results
    from mmrf_cli.experiments.results_table import summarize

    try:
        summary = summarize(done.records, campaign.frameworks)
        # Into a file or a pipe: wide enough that no column is cut.
        wide = Console(width=max(console.width, 200)) if not console.is_terminal else console
        for table in tables(summary, settings(done.records)):
            wide.print(table)
        for line in ratio_lines(summary):
            click.echo(line)
        return write_results(out, campaign, done, summary)
    except KeyboardInterrupt:
        sys.exit(
            stops.tell(
                f"{stops.word()}: all {done.total} episodes are in {out / EPISODES_FILE}; run "
                "the same command again to write the tables"
            )
        )


def _report(done: CampaignRun, written: list[Path]) -> int:
    """Says what ran and what was written, and which episodes crashed; the exit status: 1
    when one did, else 0."""
    click.echo(
        f"{len(done.records)} episodes ({done.ran} run now, {done.reused} resumed) in "
        f"{done.wall_time:.0f} s; wrote {', '.join(str(p) for p in written)}"
    )
    crashed = [r for r in done.records if r.get("crashed")]
    for r in crashed:
        click.echo(
            f"error: {r['scenario']} {r['framework']} seed {r['seed']}: {r['failure_reason']}",
            err=True,
        )
    return 1 if crashed else 0


def _results_folder(value: Path) -> Path:
    """``--out``, refused when empty (it would write into the working folder)."""
    if not str(value).strip() or str(value) == ".":
        raise click.BadParameter("give a folder for the results, e.g. --out results/compare")
    return value
