"""The live view of ``mmrf run``: the nominal plan against the actual plan, with the event log.

Builds rich renderables; nothing here prints (the CLI does).
"""

from __future__ import annotations

from typing import Any

from rich.console import Group
from rich.table import Table
from rich.text import Text

from mmrf_cli.loop.episode_record import EpisodeResult, Event, View

_STYLE = {"done": "green", "current": "bold yellow", "pending": "", "dropped": "dim strike"}


def event_line(event: Event) -> str:
    """One plain log line: ``  12.34 s  tamp          replanned: ...``."""
    return f"{event.t:8.2f} s  {event.level:<12}  {event.detail}"


def live(view: View, title: str, tail: int = 8) -> Group:
    """The nominal plan with each subtask's state and motion status, the actual order, the
    last events, the simulated clock and the real-time factor."""
    table = Table(title=title, title_justify="left", expand=False)
    table.add_column("#", justify="right")
    table.add_column("nominal subtask")
    table.add_column("state")
    table.add_column("motion")
    for i, st in enumerate(view.nominal):
        state = view.status.get(i, "pending")
        name = str(st) + ("  (new)" if str(st) in view.added else "")
        table.add_row(
            str(i + 1),
            Text(name, style=_STYLE.get(state, "")),
            state,
            view.motion.get(i, "planned"),
        )
    rtf = view.t / view.wall if view.wall > 0 else 0.0
    header = Text(f"t = {view.t:7.2f} s simulated, {rtf:5.1f}x real time", style="bold")
    actual = Text("actual plan: " + (", ".join(view.actual) or "-"))
    log = Text("\n".join(event_line(e) for e in view.events[-tail:]))
    return Group(header, table, actual, log)


def summary(result: EpisodeResult) -> list[str]:
    """The lines after a run."""
    outcome = "goal reached" if result.success else f"failed: {result.failure_reason}"
    lines = [f"{result.scenario} ({result.framework}, seed {result.seed}): {outcome}"]
    if result.completion_time is not None:
        lines.append(f"completion time {result.completion_time:.1f} s (simulated)")
    lines.append(
        f"subtasks executed {result.subtasks_executed}, TAMP replans {result.tamp_replans}, "
        f"planning pause {result.planning_pause:.2f} s, wall time {result.wall_time:.1f} s, "
        f"clock {result.clock}"
    )
    lines.append(
        f"executed path {result.path_length:.2f} rad in joint space, "
        f"{result.ee_path_length:.2f} m at the grasp point"
    )
    camera = result.sensing
    if camera.get("mode") == "camera":
        lines.append(camera_line(camera))
    return lines


def camera_line(sensing: dict[str, Any]) -> str:
    """What the camera saw and what its misreads caused, in one line."""
    error = sensing.get("position_error_median_mm")
    seen = f"pose error {error:.1f} mm median" if error is not None else "no block seen"
    return (
        f"camera: {sensing['frames']} frames, {seen}, {sensing['missed']} sightings missed; "
        f"{sensing.get('misread_decisions', 0)} of {sensing.get('decisions', 0)} decisions "
        f"misread, {sensing.get('replans_on_misread', 0)} replans and "
        f"{sensing.get('failures_on_misread', 0)} failures on a misread"
    )
