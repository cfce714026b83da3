"""The live view of ``mmrf run``: the nominal plan against the actual plan, with the event log.

Builds rich renderables; nothing here prints (the CLI does). The view is cut to the console it
is given, so that the current subtask and the latest events stay on screen from 80x24 up.
"""

from __future__ import annotations

from collections import Counter
from typing import Any

from rich.console import Group
from rich.table import Table
from rich.text import Text

from mmrf_cli.loop.episode_record import EpisodeResult, Event, View

_STYLE = {"done": "green", "current": "bold yellow", "pending": "", "dropped": "dim strike"}
#: The state column's words; the current row carries a marker as well, to be found at a glance.
_STATE = {"current": "▶ current"}
#: The state column of a narrow console: one character a row.
_SHORT_STATE = {"done": "✓", "current": "▶", "pending": "·", "dropped": "✗"}
_ORDER = ("dropped", "done", "current", "pending")

#: Lines besides the plan rows and the events: the clock, the title, the table's top border,
#: header, header rule and bottom border, and the actual plan.
FIXED_LINES = 7
#: Events kept on screen when the plan competes for lines (fewer only when the log is shorter).
MIN_EVENTS = 3
#: Plan rows each side of the focus the table keeps before the events get more lines.
NEIGHBOURS = 2
#: Rows kept above the focus while some below it are left out: what is next matters more.
ROWS_ABOVE = 3
_NAME_HEADER = "nominal subtask"


def event_line(event: Event) -> str:
    """One plain log line: ``  12.34 s  tamp          replanned: ...``."""
    return f"{event.t:8.2f} s  {event.level:<12}  {event.detail}"


def live(view: View, title: str, size: tuple[int, int] = (80, 24), tail: int = 8) -> Group:
    """The live view, made to fit a console of ``size``.

    The clock and the real-time factor, the title, a window of the nominal plan around the
    current subtask (each row with its state and motion status; a one-line marker stands for
    the rows left out above and below), the actual order and the latest events. Every plan
    row and every event takes exactly one line (long text ends in an ellipsis), so the whole
    view takes no more lines than the console has (down to 12 lines by 30 columns, the focus
    row and the newest event always among them); a narrow console loses the motion column
    first, then the state column's words.

    Args:
        view: what the run shows now.
        title: the line above the table.
        size: the console's (width, height) in cells, e.g. ``Console.size``.
        tail: most events shown while the plan does not fit whole.

    Returns:
        The renderables, top to bottom.
    """
    width, height = size
    n = len(view.nominal)
    rows, events = _budget(n, len(view.events), height, tail)
    lo, hi = _window(n, _focus(view), rows)
    table = _table(view, lo, hi, width, markers=rows >= 3)
    rtf = view.t / view.wall if view.wall > 0 else 0.0
    clock = f"t = {view.t:7.2f} s simulated, {rtf:5.1f}x real time"
    actual = "actual plan: " + (", ".join(view.actual) or "-")
    shown = [event_line(e) for e in view.events[len(view.events) - events :]] if events else []
    return Group(
        _line(clock, "bold"),
        _line(title, "table.title"),
        table,
        _line(actual),
        *(_line(e) for e in shown),
    )


def _line(text: str, style: str = "") -> Text:
    # Newlines in a detail would break the one-line-per-entry count the budget relies on.
    return Text(text.replace("\n", " "), style=style, no_wrap=True, overflow="ellipsis")


def _budget(n_rows: int, n_events: int, height: int, tail: int) -> tuple[int, int]:
    """(table body lines, event lines) within ``height``: the plan whole when it fits beside
    ``tail`` events, else the focus and its neighbours first, then up to ``tail`` events (at
    least MIN_EVENTS), then the table the rest."""
    free = max(height - FIXED_LINES, 1)
    if n_rows + min(n_events, tail) <= free:
        return n_rows, min(n_events, free - n_rows)
    floor = min(n_rows, 1 + 2 * NEIGHBOURS + 2)  # the two markers included
    events = min(n_events, tail, max(min(n_events, MIN_EVENTS), free - floor))
    rows = max(free - events, min(n_rows, 1))
    return rows, max(0, min(events, free - rows))


def _focus(view: View) -> int:
    """The row the window is built around: the current one, else the first pending, else the
    last."""
    states = [view.status.get(i, "pending") for i in range(len(view.nominal))]
    for wanted in ("current", "pending"):
        if wanted in states:
            return states.index(wanted)
    return max(len(states) - 1, 0)


def _window(n: int, focus: int, lines: int) -> tuple[int, int]:
    """The rows [lo, hi) shown in ``lines`` table lines, markers included: up to ROWS_ABOVE
    rows above ``focus`` and the rest below, moved up when the plan ends before the lines do."""
    if n <= lines:
        return 0, n
    markers = lines >= 3  # else the focus takes what room there is

    def used(lo: int, hi: int) -> int:
        return hi - lo + (markers and lo > 0) + (markers and hi < n)

    lo = max(0, focus - max(0, min(ROWS_ABOVE, (lines - 3) // 2)))
    hi = lo
    while hi < n and used(lo, hi + 1) <= lines:
        hi += 1
    while lo > 0 and used(lo - 1, hi) <= lines:
        lo -= 1
    return lo, hi


def _marker(states: list[str], where: str) -> str:
    """``... 18 earlier (12 dropped, 6 done)``, ``... 9 more pending``: short, as it shares
    the subtask column's width."""
    counts = Counter(states)
    if where == "more" and set(counts) == {"pending"}:
        return f"... {len(states)} more pending"
    parts = ", ".join(f"{counts[s]} {s}" for s in _ORDER if counts[s])
    return f"... {len(states)} {where} ({parts})"


def _table(view: View, lo: int, hi: int, width: int, *, markers: bool) -> Table:
    """Rows [lo, hi) of the nominal plan, with (if ``markers``) a line for the rows left out
    above and one for those below, no wider than ``width``."""
    n = len(view.nominal)
    states = [view.status.get(i, "pending") for i in range(n)]
    names = [str(st) + ("  (new)" if str(st) in view.added else "") for st in view.nominal]
    motions = [view.motion.get(i, "planned") for i in range(n)]
    above = _marker(states[:lo], "earlier") if markers and lo > 0 else None
    below = _marker(states[hi:], "more") if markers and hi < n else None
    # Widths over the whole plan, not the window, and the markers' as long as they can get
    # (in two states), so that the table keeps its width as the window moves; the markers
    # only take room that is left.
    number_w = len(str(max(n, 1)))
    name_w = max([len(_NAME_HEADER), *map(len, names)])
    longest = ["dropped"] * (n // 2) + ["done"] * (n - n // 2)
    marker_w = len(_marker(longest, "earlier")) if above or below else 0
    motion_w = max([len("motion"), *map(len, motions)])
    with_motion, state_cells, fixed = _layout(width, number_w, name_w, motion_w)
    name_cells = max(1, min(max(name_w, marker_w), width - fixed))
    short = state_cells == 1

    table = Table(expand=False)
    table.add_column("#", justify="right", width=number_w, no_wrap=True)
    table.add_column(_NAME_HEADER, width=name_cells, no_wrap=True, overflow="ellipsis")
    table.add_column("" if short else "state", width=state_cells, no_wrap=True)
    if with_motion:
        table.add_column("motion", width=motion_w, no_wrap=True, overflow="ellipsis")
    extra = ("",) * (1 + with_motion)
    if above:
        table.add_row("", Text(above, style="dim italic"), *extra)
    for i in range(lo, hi):
        state = states[i]
        label = _SHORT_STATE.get(state, state[:1]) if short else _STATE.get(state, state)
        motion = (motions[i],) if with_motion else ()
        table.add_row(str(i + 1), Text(names[i], style=_STYLE.get(state, "")), label, *motion)
    if below:
        table.add_row("", Text(below, style="dim italic"), *extra)
    return table


def _layout(width: int, number_w: int, name_w: int, motion_w: int) -> tuple[bool, int, int]:
    """(with the motion column, state column width, cells besides the subtask column): the
    first of all columns, no motion column, a one-character state column in which subtask
    names of ``name_w`` fit ``width``, else the last (the names are cut)."""
    state_w = max(len("state"), *(len(_STATE.get(s, s)) for s in _ORDER))
    for with_motion, state_cells in ((True, state_w), (False, state_w), (False, 1)):
        frame = 3 * (3 + with_motion) + 1  # a border and two cells of padding per column
        fixed = frame + number_w + state_cells + (motion_w if with_motion else 0)
        if fixed + name_w <= width:
            break
    return with_motion, state_cells, fixed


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
