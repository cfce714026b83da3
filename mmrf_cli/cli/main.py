"""The ``mmrf`` command line. Only this module prints and chooses exit codes."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from mmrf_cli import __version__


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="mmrf")
def main() -> None:
    """mmrf: online TAMP replanning (MMRF, Lin et al. RA-L 2024) in headless PyBullet."""


@main.command()
@click.argument("files", nargs=-1, required=True, type=click.Path(path_type=Path))
@click.option(
    "--problem",
    type=click.Path(path_type=Path),
    help="A problem to check against the domain file (objects, init and goal consistent with it).",
)
@click.option(
    "--plan",
    type=click.Path(path_type=Path),
    help="A plan (sas_plan format) to replay from the problem's init; needs --problem.",
)
@click.option(
    "--mmrf",
    "strict_mmrf",
    is_flag=True,
    help="Strict MMRF readiness: actions without a subtask type and predicates without a State "
    "Evaluator rule are errors.",
)
@click.option("--json", "as_json", is_flag=True, help="Print the findings as one JSON object.")
def validate(
    files: tuple[Path, ...],
    problem: Path | None,
    plan: Path | None,
    strict_mmrf: bool,
    as_json: bool,
) -> None:
    """Check PDDL domains, problems, plans and scenario files (FILES: files or folders).

    A folder is searched recursively for *.pddl, *.yaml and *.yml; a problem is checked against
    the domain beside it. Exit status: 0 all valid, 1 any invalid, 2 usage error or a file
    that cannot be read.
    """
    import json

    from mmrf_cli.errors import MmrfError
    from mmrf_cli.validation.validator import Validator

    try:
        report = Validator(strict_mmrf).validate(list(files), problem, plan)
    except MmrfError as e:
        click.echo(f"error: {e}", err=True)
        sys.exit(2)
    if as_json:
        click.echo(json.dumps(report.to_dict(), indent=1))
    else:
        click.echo("\n".join(report.text_lines()))
    sys.exit(2 if report.unreadable else 0 if report.valid else 1)


def _load_scenario_or_exit(path: Path):
    """Loads a scenario; on bad input prints every finding and exits 2."""
    from mmrf_cli.errors import ScenarioError
    from mmrf_cli.scenario.loader import load_scenario

    try:
        return load_scenario(path)
    except ScenarioError as e:
        for finding in e.findings:
            click.echo(str(finding), err=True)
        sys.exit(2)


def _choices(module: str, registry: str) -> list[str]:
    """Registry keys for click.Choice, read without importing heavy back-ends."""
    import importlib

    return sorted(getattr(importlib.import_module(module), registry))


@main.command()
@click.argument("scenario", type=click.Path(path_type=Path, dir_okay=False))
@click.option(
    "--seed", type=int, default=None, help="World and sampler seed [default: the scenario's]."
)
@click.option(
    "--search",
    type=click.Choice(_choices("mmrf_cli.logic.symbolic", "SEARCHES")),
    default="optimal",
    show_default=True,
    help="Fast Downward search configuration.",
)
@click.option(
    "--planner",
    type=click.Choice(_choices("mmrf_cli.motion.planners", "PLANNERS")),
    default="rrtconnect",
    show_default=True,
    help="OMPL motion planner.",
)
@click.option(
    "--start-events",
    is_flag=True,
    help="Apply the scenario's `when: start` interference first (stack_heavy: yellow onto red).",
)
@click.option(
    "--budget",
    type=click.FloatRange(min=0.1),
    default=20.0,
    show_default=True,
    help="Planning time limit [s].",
)
@click.option(
    "--json",
    "json_file",
    type=click.Path(path_type=Path, dir_okay=False),
    help="Write the plan as JSON to this file.",
)
def plan(
    scenario: Path,
    seed: int | None,
    search: str,
    planner: str,
    start_events: bool,
    budget: float,
    json_file: Path | None,
) -> None:
    """Plan a scenario's nominal subtask plan (TAMP Solver only, no execution).

    Prints each subtask with its L_P, L_E, path length and planning time. Exit status: 0 planned,
    1 no plan (the reason says which subtask and level), 2 bad input.
    """
    import json

    from rich.console import Console

    from mmrf_cli.cli.plan_view import plan_json, plan_summary, plan_table
    from mmrf_cli.components.tamp_solver import plan_scenario
    from mmrf_cli.errors import MmrfError

    sc = _load_scenario_or_exit(scenario)
    try:
        made = plan_scenario(
            sc, seed=seed, search=search, planner=planner, start_events=start_events, budget=budget
        )
    except MmrfError as e:
        click.echo(f"error: {e}", err=True)
        sys.exit(2)
    console = Console()
    console.print(plan_table(made, f"{sc.name}: nominal plan"))
    for line in plan_summary(made):
        console.print(line, highlight=False)
    if json_file is not None:
        json_file.write_text(json.dumps(plan_json(made, sc.name), indent=1))
    sys.exit(0 if made.result.solved else 1)


def _clock_option(default: str):
    """``--clock``: how thinking is charged, defaulting to ``default`` (words for the help)."""
    return click.option(
        "--clock",
        "clock_mode",
        type=click.Choice(["measured", "model"]),
        default=None,
        help=f"How thinking is charged on the simulated clock [default: {default}].",
    )


@main.command()
@click.argument("scenario", type=click.Path(path_type=Path, dir_okay=False))
@click.option(
    "--framework",
    type=click.Choice(_choices("mmrf_cli.loop.frameworks", "FRAMEWORKS")),
    default="mmrf",
    show_default=True,
    help="Which framework runs the task: the paper's mmrf, rlds and rc, or an ablation.",
)
@click.option(
    "--seed", type=int, default=None, help="World and sampler seed [default: the scenario's]."
)
@_clock_option("the scenario's")
@click.option(
    "--workers",
    type=click.IntRange(min=0),
    default=0,
    show_default=True,
    help="Subtask Planner worker processes.",
)
@click.option(
    "--control",
    type=click.Choice(_choices("mmrf_cli.motion.control_modes", "CONTROL_MODES")),
    default="impedance",
    show_default=True,
    help="Robot Controller tracking: joint impedance (computed torque) or position control.",
)
@click.option(
    "--json",
    "json_file",
    type=click.Path(path_type=Path, dir_okay=False),
    help="Write the result, every event included, as JSON to this file.",
)
def run(
    scenario: Path,
    framework: str,
    seed: int | None,
    clock_mode: str | None,
    workers: int,
    control: str,
    json_file: Path | None,
) -> None:
    """Run a scenario with the full MMRF loop in headless PyBullet.

    Shows the nominal plan against the actual plan live (plain event lines when the output is
    not a terminal), then a summary. Exit status: 0 goal reached, 1 the run failed (the reason
    says why; the JSON is still written), 2 bad input.
    """
    import json

    from rich.console import Console
    from rich.live import Live

    from mmrf_cli.cli.run_view import event_line, live, summary
    from mmrf_cli.errors import MmrfError
    from mmrf_cli.loop.clock import ThinkingClock
    from mmrf_cli.loop.episode import Episode
    from mmrf_cli.scenario import Clock

    sc = _load_scenario_or_exit(scenario)
    clock = ThinkingClock(Clock(clock_mode) if clock_mode else sc.clock, sc.compute_scale)
    console = Console()
    title = f"{sc.name}: {framework}"
    try:
        if console.is_terminal:
            with Live(console=console, refresh_per_second=8, transient=False) as screen:
                episode = Episode(
                    sc,
                    framework=framework,
                    seed=seed,
                    clock=clock,
                    workers=workers,
                    control=control,
                    observer=lambda view: screen.update(live(view, title)),
                )
                result = episode.run()
        else:
            printed = 0

            def plain(view) -> None:
                nonlocal printed
                for event in view.events[printed:]:
                    click.echo(event_line(event))
                printed = len(view.events)

            result = Episode(
                sc,
                framework=framework,
                seed=seed,
                clock=clock,
                workers=workers,
                control=control,
                observer=plain,
            ).run()
    except MmrfError as e:
        click.echo(f"error: {e}", err=True)
        sys.exit(2)
    for line in summary(result):
        click.echo(line)
    if json_file is not None:
        json_file.write_text(json.dumps(result.to_dict(), indent=1))
    sys.exit(0 if result.success else 1)


@main.command()
@click.argument(
    "frameworks", nargs=-1, type=click.Choice(_choices("mmrf_cli.loop.frameworks", "FRAMEWORKS"))
)
@click.option(
    "--scenarios",
    "patterns",
    multiple=True,
    metavar="GLOB",
    help="Scenario files to run (a glob; repeatable) [default: the paper's six conditions, "
    "scenarios/{stack,rearrange}_{slight,middle,heavy}.yaml].",
)
@click.option(
    "--trials", type=click.IntRange(min=1), default=5, show_default=True, help="Trials per cell."
)
@click.option(
    "--jobs",
    type=click.IntRange(min=1),
    default=None,
    help="Episodes run at once, in worker processes [default: the cores available].",
)
@click.option(
    "--out",
    type=click.Path(path_type=Path, file_okay=False),
    default=Path("results/compare"),
    show_default=True,
    help="Results folder: episodes.jsonl (resumed if present), table.csv, table.md, "
    "summary.json, completion_times.png.",
)
@_clock_option("each scenario's")
@click.option(
    "--compute-scale",
    type=click.FloatRange(min=0, min_open=True),
    default=None,
    help="Factor on the price of thinking, to emulate a slower computer [default: each "
    "scenario's].",
)
@click.option(
    "--seed",
    type=int,
    default=None,
    help="Base seed: trial i uses seed + i [default: each scenario's].",
)
def compare(
    frameworks: tuple[str, ...],
    patterns: tuple[str, ...],
    trials: int,
    jobs: int | None,
    out: Path,
    clock_mode: str | None,
    compute_scale: float | None,
    seed: int | None,
) -> None:
    """Run frameworks over scenarios and trials and print the paper's Table I as measured here.

    FRAMEWORKS default to the paper's rc rlds mmrf. Every finished episode is appended to
    OUT/episodes.jsonl; running the same command again runs only the episodes missing there, so
    an interrupted comparison (Ctrl-C) resumes. Exit status: 0 done, 1 an episode crashed,
    2 bad input, 130 interrupted.
    """
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    from mmrf_cli.cli.compare_view import episode_line, ratio_lines, tables
    from mmrf_cli.errors import MmrfError, ScenarioError
    from mmrf_cli.experiments.campaign import (
        PAPER_FRAMEWORKS,
        Campaign,
        paper_scenarios,
        run_campaign,
        scenario_files,
    )
    from mmrf_cli.experiments.results_folder import settings, write_results
    from mmrf_cli.experiments.results_table import summarize

    console = Console()
    try:
        paths = scenario_files(patterns) if patterns else paper_scenarios()
        campaign = Campaign(
            frameworks or PAPER_FRAMEWORKS, paths, trials, clock_mode, compute_scale, seed
        )
    except MmrfError as e:
        click.echo(f"error: {e}", err=True)
        sys.exit(2)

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

    def finished(job, record) -> None:
        progress.advance(task)
        progress.update(task, description=f"{job.scenario} {job.framework} seed {job.seed}")
        if not console.is_terminal:
            click.echo(episode_line(job, record))

    try:
        with progress:
            done = run_campaign(campaign, out, jobs=jobs, on_start=started, on_record=finished)
    except ScenarioError as e:  # found before anything ran
        for finding in e.findings:
            click.echo(str(finding), err=True)
        sys.exit(2)
    except MmrfError as e:
        click.echo(f"error: {e}", err=True)
        sys.exit(2)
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
        click.echo(
            f"interrupted: {len(done.records)} of {done.total} episodes are in "
            f"{out / 'episodes.jsonl'}; run the same command again to resume",
            err=True,
        )
        sys.exit(130)
    summary = summarize(done.records, campaign.frameworks)
    # Into a file or a pipe: wide enough that no column is cut.
    wide = Console(width=max(console.width, 200)) if not console.is_terminal else console
    for table in tables(summary, settings(done.records)):
        wide.print(table)
    for line in ratio_lines(summary):
        click.echo(line)
    written = write_results(out, campaign, done, summary)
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
    sys.exit(1 if crashed else 0)


if __name__ == "__main__":
    main()
