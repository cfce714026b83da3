"""``mmrf run``: one episode of a framework on a scenario, shown live or as event lines."""

from __future__ import annotations

import sys
from collections.abc import Callable, Mapping
from contextlib import AbstractContextManager
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING, Any

import click

from mmrf_cli.cli.options import (
    MAX_PROCESSES,
    clock_option,
    framework_option,
    json_option,
    seed_option,
    to_stdout,
    write_json,
)
from mmrf_cli.cli.run_media import RunMedia, media_options
from mmrf_cli.motion.control_modes import CONTROL_MODES, DEFAULT_CONTROL_MODE

if TYPE_CHECKING:
    from mmrf_cli.loop.episode import Episode, View
    from mmrf_cli.loop.episode_record import EpisodeResult


@click.command()
@click.argument("scenario", type=click.Path(path_type=Path, dir_okay=False))
@framework_option("Which framework runs the task: the paper's mmrf, rlds and rc, or an ablation.")
@seed_option()
@clock_option("the scenario's")
@click.option(
    "--workers",
    type=click.IntRange(min=0, max=MAX_PROCESSES),
    default=0,
    show_default=True,
    help="Subtask Planner worker processes.",
)
@click.option(
    "--control",
    type=click.Choice(sorted(CONTROL_MODES)),
    default=DEFAULT_CONTROL_MODE,
    show_default=True,
    help="Robot Controller tracking: joint impedance (computed torque) or position control.",
)
@click.option(
    "--budget",
    type=click.FloatRange(min=0.1, max=3600),
    default=None,
    help="Wall-clock limit of each TAMP solve [s] [default: the scenario's limits.planning].",
)
@json_option("the result, every event included, as JSON", "the event lines and the summary")
@media_options
def run(
    scenario: Path,
    framework: str,
    seed: int | None,
    clock_mode: str | None,
    workers: int,
    control: str,
    budget: float | None,
    json_file: str | None,
    record: Path | None,
    fps: float,
    size: tuple[int, int],
    camera: Any,
    plot: Path | None,
    gui: bool,
    pace: float,
    rerun: Path | None,
    mcap: Path | None,
) -> None:
    """Run a scenario with the full MMRF loop in headless PyBullet.

    Shows the nominal plan against the actual plan live (plain event lines when the output is
    not a terminal), then a summary; --record adds a video, --plot a figure of the run, --gui
    a window paced at real time, --rerun and --mcap recordings to scrub through. Exit
    status: 0 goal reached, 1 the run failed (the reason says why; the JSON is still
    written), 2 bad input.
    """
    from mmrf_cli.cli.run_view import summary
    from mmrf_cli.loop.clock import ThinkingClock
    from mmrf_cli.loop.episode import Episode
    from mmrf_cli.scenario.loader import load_scenario
    from mmrf_cli.validation.camera_view import camera_findings

    sc, lines = load_scenario(scenario, with_lines=True)
    for finding in camera_findings(scenario, sc, lines):  # said before the run, not after it
        click.echo(str(finding), err=True)
    if budget is not None:
        sc = replace(sc, limits=replace(sc.limits, planning=budget))
    clock = ThinkingClock.of(sc, clock_mode)
    to_stderr = to_stdout(json_file)  # the JSON alone on stdout
    screen, observer = _screen(f"{sc.name}: {framework}", to_stderr)
    run_seed = sc.seed if seed is None else seed
    media = RunMedia(
        sc,
        run_seed,
        framework,
        record=record,
        fps=fps,
        size=size,
        camera=camera,
        gui=gui,
        pace=pace,
        recordings={"rerun": rerun, "mcap": mcap},
    )
    with media:
        episode = Episode(
            sc,
            framework=framework,
            seed=run_seed,
            clock=clock,
            workers=workers,
            control=control,
            observer=observer,
            watcher=media.watcher,
        )
        with screen:
            result = _run_episode(episode, scenario, lines)
        for line in summary(result):
            click.echo(line, err=to_stderr)
        if json_file is not None:
            write_json(json_file, result.to_dict())
        media.finish(result, plot, err=to_stderr)
    sys.exit(0 if result.success else 1)


def _screen(
    title: str, to_stderr: bool
) -> tuple[AbstractContextManager[object], Callable[[View], None]]:
    """Where the run is shown, and the observer that shows it: a live view of the plans on a
    terminal, else each event's line as it comes (on standard error with ``to_stderr``).

    Args:
        title: the live view's title.
        to_stderr: the output goes to standard error (the JSON goes to standard output).

    Returns:
        The context to run the episode in, and the episode's observer.
    """
    from contextlib import nullcontext

    from rich.console import Console
    from rich.live import Live

    from mmrf_cli.cli.run_view import event_line, live

    console = Console(stderr=to_stderr)
    if console.is_terminal:
        screen = Live(console=console, refresh_per_second=8, transient=False)

        def update(view: View) -> None:
            # The size as of now, so that the view follows a resized terminal.
            screen.update(live(view, title, console.size))

        return screen, update
    printed = 0

    def print_new(view: View) -> None:
        nonlocal printed
        for event in view.events[printed:]:
            click.echo(event_line(event), err=to_stderr)
        printed = len(view.events)

    return nullcontext(), print_new


def _run_episode(episode: Episode, scenario: Path, lines: Mapping[str, int]) -> EpisodeResult:
    """Runs ``episode``; bad input found only once the world is measured (the sensing's)
    becomes a finding at its line of the ``scenario`` file (``lines``: key path -> line)."""
    from mmrf_cli.errors import Finding, ScenarioError, SensingError

    try:
        return episode.run()
    except SensingError as e:
        line = lines.get(e.key) or lines.get(e.key.split(".")[0], 0)
        finding = Finding(scenario, line, e.key, str(e), code="sensing")
        raise ScenarioError([finding]) from None
