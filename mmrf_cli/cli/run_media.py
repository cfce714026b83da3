"""What ``mmrf run`` shows beyond its table: a video (``--record``), a figure (``--plot``), a
window paced at real time (``--gui``, and ``mmrf view``), and recordings to scrub through
(``--rerun``, ``--mcap``).

The camera names come from :data:`mmrf_cli.sim.camera.CAMERAS` (a light module: pybullet is
imported when a frame is rendered); imageio and matplotlib only when asked for.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeVar

import click

from mmrf_cli.core.closing import Closing
from mmrf_cli.errors import MmrfError
from mmrf_cli.sim.camera import CAMERAS, DEFAULT_CAMERA, SENSOR, looking, parse_camera

if TYPE_CHECKING:
    from mmrf_cli.loop.episode_record import EpisodeResult, View
    from mmrf_cli.loop.pacing import StepWatcher
    from mmrf_cli.loop.recorder import VideoRecorder
    from mmrf_cli.loop.replay_capture import ReplayCapture
    from mmrf_cli.scenario import Scenario
    from mmrf_cli.sim.world import World

F = TypeVar("F", bound=Callable[..., Any])


class FrameSize(click.ParamType):
    """``WIDTHxHEIGHT`` in pixels, both even."""

    name = "WxH"

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None):
        if isinstance(value, tuple):
            return value
        try:
            w, h = (int(v) for v in str(value).lower().split("x"))
        except ValueError:
            self.fail(f"{value!r} is not WIDTHxHEIGHT, for example 320x240", param, ctx)
        if w < 64 or h < 48 or w % 2 or h % 2 or w > 3840 or h > 2160:
            self.fail(f"{value!r}: use even numbers from 64x48 to 3840x2160", param, ctx)
        return (w, h)


def _camera(ctx: click.Context, param: click.Parameter, value: str) -> Any:
    try:
        return parse_camera(value)
    except MmrfError as e:
        raise click.BadParameter(str(e), ctx, param) from None


def pace_option(help_text: str) -> Callable[[F], F]:
    """``--pace``: simulated seconds per wall second of a window's run."""
    return click.option(
        "--pace",
        type=click.FloatRange(min=0.05, max=100.0),
        default=1.0,
        show_default=True,
        help=help_text,
    )


def media_options(fn: F) -> F:
    """The options of :mod:`mmrf_cli.cli.run_media` on ``mmrf run``."""
    options = [
        click.option(
            "--record",
            "record",
            type=click.Path(path_type=Path, dir_okay=False),
            metavar="FILE",
            help="Write a video of the run to FILE: .mp4 or .gif, each frame captioned with "
            "the simulated time, the framework, the subtask and the last event.",
        ),
        click.option(
            "--fps",
            type=click.FloatRange(min=1.0, max=60.0),
            default=10.0,
            show_default=True,
            help="Video frames per simulated second (the video plays at real time).",
        ),
        click.option(
            "--size",
            type=FrameSize(),
            default="320x240",
            show_default=True,
            help="Video frame size in pixels, WIDTHxHEIGHT.",
        ),
        click.option(
            "--camera",
            default=DEFAULT_CAMERA,
            show_default=True,
            callback=_camera,
            metavar="VIEW",
            help=f"Video view: {', '.join(CAMERAS)}, {SENSOR} (the scenario's sensing "
            "camera: what the State Evaluator sees), or distance,yaw,pitch[,x,y,z] "
            "([m], [deg], [deg], target [m]).",
        ),
        click.option(
            "--plot",
            type=click.Path(path_type=Path, dir_okay=False),
            metavar="FILE.png",
            help="Draw the run's timeline and the grasp point's path (top and side) to FILE.",
        ),
        click.option(
            "--gui",
            is_flag=True,
            help="Show the run in a pybullet window (needs a display), paced by --pace.",
        ),
        pace_option("With --gui: simulated seconds per wall second (1 is real time)."),
        click.option(
            "--rerun",
            "rerun",
            type=click.Path(path_type=Path, dir_okay=False),
            metavar="FILE.rrd",
            help="Write a Rerun recording of the run to FILE.rrd (open it with: rerun FILE.rrd): "
            "the robot, blocks and obstacles on the simulated-time timeline, the planned and "
            "executed grasp-point paths, the events and the planner's timeline. Needs the "
            "[replay] extra.",
        ),
        click.option(
            "--mcap",
            "mcap",
            type=click.Path(path_type=Path, dir_okay=False),
            metavar="FILE.mcap",
            help="Write the same as an MCAP log in Foxglove's schemas (open it in Foxglove). "
            "Needs the [replay] extra.",
        ),
    ]
    return functools.reduce(lambda f, opt: opt(f), reversed(options), fn)


class RunMedia(Closing):
    """What watches a run: the video recorder, the window's pacer, both or neither.

    Args:
        scenario, seed, framework: the run.
        record, fps, size, camera: ``--record`` and its options (``record`` None: no video).
        gui, pace: ``--gui`` and ``--pace``.
        recordings: format (a key of :data:`mmrf_cli.experiments.replay.FORMATS`) -> file.

    Raises:
        MmrfError: a bad video or recording file name, a recording's extra missing, or no
            display for the window.
    """

    def __init__(
        self,
        scenario: Scenario,
        seed: int,
        framework: str,
        *,
        record: Path | None,
        fps: float,
        size: tuple[int, int],
        camera: Any,
        gui: bool,
        pace: float,
        recordings: dict[str, Path] | None = None,
    ) -> None:
        self.recorder: VideoRecorder | None = None
        self._watchers: list[StepWatcher] = []
        self._window: World | None = None
        self._scenario = scenario
        self._recordings = {k: p for k, p in (recordings or {}).items() if p is not None}
        self._capture: ReplayCapture | None = None
        if self._recordings:
            from mmrf_cli.experiments.replay import capture_for, check_recording

            for kind, path in self._recordings.items():
                check_recording(kind, path)
            self._capture = capture_for(scenario)
            self._watchers.append(self._capture)
        try:
            if record is not None:
                from mmrf_cli.loop.recorder import VideoRecorder

                spec = scenario.sensing.camera
                aimed = (
                    looking(spec.eye, spec.target, spec.fov)
                    if camera.sensor
                    else camera.aimed(scenario.robot.base, scenario.table.center)
                )
                self.recorder = VideoRecorder(
                    record, scenario, seed, aimed, framework, fps=fps, size=size
                )
                self._watchers.append(self.recorder)
            if gui:
                from mmrf_cli.loop.pacer import RealTimePacer
                from mmrf_cli.sim.world import World

                self._window = World(scenario, seed=seed, gui=True)
                self._watchers.append(RealTimePacer(self._window, pace, framework))
        except BaseException:
            self.close()
            raise

    @property
    def watcher(self) -> StepWatcher | None:
        """The one watcher to give the episode, or None."""
        if not self._watchers:
            return None
        if len(self._watchers) == 1:
            return self._watchers[0]
        watchers = tuple(self._watchers)

        def each(world: World, view: View, t: float) -> None:
            for w in watchers:
                w(world, view, t)

        return each

    def finish(self, result: EpisodeResult, plot: Path | None, *, err: bool) -> None:
        """Encodes the video (a progress bar on a terminal) and draws the figure."""
        recorder = self.recorder
        if recorder is not None:
            from rich.console import Console
            from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn

            console = Console(stderr=True)
            if console.is_terminal:
                columns = (TextColumn("encoding video"), BarColumn(), MofNCompleteColumn())
                with Progress(*columns, console=console, transient=True) as bar:
                    task = bar.add_task("encode", total=recorder.frames)
                    path = recorder.finish(lambda done, total: bar.update(task, completed=done))
            else:
                path = recorder.finish()
            fps = f"{recorder.fps:g}"
            click.echo(f"video: {path} ({recorder.frames} frames at {fps} fps)", err=err)
        if plot is not None:
            from mmrf_cli.experiments.run_figure import draw_run

            click.echo(f"figure: {draw_run(result, plot)}", err=err)
        if self._capture is not None:
            from mmrf_cli.experiments.replay import write_recording

            log = self._capture.log()
            for kind, path in self._recordings.items():
                written = write_recording(kind, path, result.to_dict(), log, self._scenario)
                size = written.stat().st_size / 1e6
                click.echo(f"{kind}: {written} ({len(log.times)} samples, {size:.1f} MB)",
                           err=err)

    def close(self) -> None:
        """Stops the renderer and closes the window."""
        if self.recorder is not None:
            self.recorder.close()
        if self._window is not None:
            self._window.close()
