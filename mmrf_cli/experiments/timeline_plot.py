"""A run's timeline in a plot: one lane per kind of activity, x in simulated seconds.

Lanes are :data:`~mmrf_cli.loop.trace.LANES`, top to bottom. Subtasks are bars in the colour of
their type, labelled with their name where it fits (on one line, on two, or only the blocks
they act on: the colour tells the type); planning pauses, TAMP replans and holds are bars (a
run of holds of one reason, a planning check between each, gets one label ``×n``); interference
and execution failures are markers with their label shortened, beside them where it overlaps
no other label or marker, or left out. Used by a run's figure and a comparison's.
"""

from __future__ import annotations

import re
from typing import TYPE_CHECKING, Any

from mmrf_cli.loop.trace import LANES, MOMENTS, Span, Trace

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.transforms import Bbox

#: Subtask bars by type; light, so that black labels read on them.
SUBTASK_COLORS = {
    "move_free": "#a6cee3",
    "pick": "#b2df8a",
    "move_hold": "#fdbf6f",
    "place": "#cab2d6",
    "push": "#fb9a99",
}
#: Bars of the other lanes.
LANE_COLORS = {"planning": "#6a3d9a", "replan": "#e31a1c", "hold": "#969696", "retreat": "#ff7f00",
               "look": "#1f78b4"}
#: Moments: (marker, colour).
MOMENT_STYLES = {
    "detour": (">", "#33a02c"), "interference": ("v", "#ff7f00"), "failure": ("X", "#d62728")
}
#: Text size of labels in the plots [pt].
LABEL_SIZE = 7.0
#: Spans of one lane and label with gaps under this share one label [s]: a wait comes in
#: pieces with a planning check of a few milliseconds between them.
LABEL_JOIN = 0.1
#: Moments of one label closer than this share one label, of the time axis's length.
MOMENT_JOIN = 0.06
#: Longest label of a moment [characters].
LABEL_CHARS = 46
#: A bar's height, of a lane's 1; subtask bars are taller, for their labels.
_BAR_HEIGHT, _SUBTASK_HEIGHT = 0.6, 0.84
#: A moment marker's size [pt].
_MARKER_SIZE = 7.0


def draw_timeline(ax: Axes, trace: Trace, *, t_max: float) -> None:
    """Draws the timeline into ``ax``.

    Each lane's bars form one container labelled with the lane (in ``ax.containers``), each
    lane's moments one line whose ``gid`` is the lane. Labels are measured on the figure's
    canvas, so the axes' place in the figure must be final.

    Args:
        ax: the axes, on a figure with a canvas that can render (Agg).
        trace: the run's trace.
        t_max: the end of the time axis [s]; what lies after it is cut off.
    """
    ax.set_xlim(0, t_max)
    ax.set_ylim(len(LANES) - 0.5, -0.5)  # first lane on top
    ax.set_yticks(range(len(LANES)), LANES, fontsize=LABEL_SIZE + 1)
    ax.tick_params(axis="x", labelsize=LABEL_SIZE + 1)
    ax.set_xlabel("simulated time [s]", fontsize=LABEL_SIZE + 1.5)
    ax.grid(axis="x", alpha=0.3)
    ax.set_axisbelow(True)
    for row in range(1, len(LANES)):
        ax.axhline(row - 0.5, color="0.85", lw=0.6)
    renderer = ax.figure.canvas.get_renderer()
    taken: list[Bbox] = []  # the extents of labels and markers kept so far [px]
    moments = []
    for row, lane in enumerate(LANES):
        spans = [s for s in trace.spans if s.lane == lane and s.start <= t_max]
        if not spans:
            continue
        if lane in MOMENTS:
            moments.append((row, lane, spans))
        else:
            _bars(ax, renderer, taken, row, lane, spans, t_max)
    # Markers first, so that no label covers one.
    for row, lane, spans in moments:
        marker, color = MOMENT_STYLES[lane]
        ts = [s.start for s in spans]
        ax.plot(
            ts,
            [row] * len(ts),
            ls="none",
            marker=marker,
            color=color,
            ms=_MARKER_SIZE,
            mec="white",
            mew=0.5,
            gid=lane,
            label=lane,
            clip_on=False,
        )
        half = _MARKER_SIZE / 72 * ax.figure.dpi / 2
        for x, y in ax.transData.transform([(t, row) for t in ts]):
            taken.append(_box(x - half, y - half, x + half, y + half))
    for row, _lane, spans in moments:
        for first, last, text in label_runs(spans, MOMENT_JOIN * t_max):
            _place_beside(ax, renderer, taken, first.start, last.start, row, text)


def subtask_legend(ax: Axes) -> None:
    """The subtask types' colours, in a row above the right end of ``ax``."""
    ax.legend(
        handles=subtask_handles(),
        loc="lower right",
        bbox_to_anchor=(1.0, 1.0),
        ncols=4,
        fontsize=LABEL_SIZE + 0.5,
        frameon=False,
        borderaxespad=0.2,
    )


def subtask_handles() -> list[Any]:
    """Legend entries for the subtask types' colours."""
    from matplotlib.patches import Patch

    return [Patch(facecolor=c, label=k) for k, c in SUBTASK_COLORS.items()]


def shorten(label: str, limit: int = LABEL_CHARS) -> str:
    """A label short enough for a plot.

    A failure's reason repeats its subtask (``pick green: pick green: the arm is blocked on
    the way down (tracking error 0.052 rad): something is in the way``): the repeat, what
    follows the second part and parenthesised words go; what is still longer than ``limit``
    characters is cut at a word, with an ellipsis.
    """
    parts = label.split(": ")
    parts = [p for i, p in enumerate(parts) if i == 0 or p != parts[i - 1]][:2]
    # Parentheses with words in them are detail; a point's coordinates are not.
    text = re.sub(r"\s*\((?=[^)]*[a-z])[^)]*\)", "", ": ".join(parts))
    if len(text) > limit:
        text = text[: limit - 1].rsplit(" ", 1)[0].rstrip(",;:") + "…"
    return text


def label_runs(spans: list[Span], join: float) -> list[tuple[Span, Span, str]]:
    """Spans of one lane in runs that share a label: consecutive, with one shortened label and
    gaps under ``join`` [s].

    Returns:
        Per run: its first span, its last and its label (``×n`` when it holds n > 1 spans).
    """
    runs: list[list[Span]] = []
    for span in spans:
        if runs:
            last = runs[-1][-1]
            if shorten(last.label) == shorten(span.label) and span.start - last.end < join:
                runs[-1].append(span)
                continue
        runs.append([span])
    return [
        (run[0], run[-1], shorten(run[0].label) + (f" ×{len(run)}" if len(run) > 1 else ""))
        for run in runs
    ]


def _bars(
    ax: Axes,
    renderer: Any,
    taken: list[Bbox],
    row: int,
    lane: str,
    spans: list[Span],
    t_max: float,
) -> None:
    """One lane's bars and their labels."""
    if lane == "subtask":
        colors = [SUBTASK_COLORS.get(s.label.split(" ")[0], "#d9d9d9") for s in spans]
        edge, width = "white", 0.6  # white seams between subtasks back to back
    else:
        colors = [LANE_COLORS[lane]] * len(spans)
        edge, width = colors, 0.8  # an edge of the bar's colour: a pause of 4 ms still shows
    ax.barh(
        row,
        [s.end - s.start for s in spans],
        left=[s.start for s in spans],
        height=_SUBTASK_HEIGHT if lane == "subtask" else _BAR_HEIGHT,
        color=colors,
        edgecolor=edge,
        linewidth=width,
        label=lane,
        gid=lane,
    )
    for first, last, text in label_runs(spans, 0.0 if lane == "subtask" else LABEL_JOIN):
        if not first.label:
            continue
        end = min(last.end, t_max)
        candidates = [text, text.replace(" ", "\n", 1)]
        if lane == "subtask" and " " in text:  # the blocks alone: the colour tells the type
            blocks = text.split(" ", 1)[1]
            candidates += [blocks, blocks.replace(" ", "\n")]
        _place_inside(ax, renderer, taken, first.start, end, row, candidates)


def _box(x0: float, y0: float, x1: float, y1: float) -> Bbox:
    from matplotlib.transforms import Bbox

    return Bbox([[x0, y0], [x1, y1]])


def _free(bbox: Bbox, taken: list[Bbox], frame: Bbox) -> bool:
    """Whether a label's extent lies within the axes' width and clear of everything kept, with
    a pixel or two to spare."""
    inside = bbox.x0 >= frame.x0 and bbox.x1 <= frame.x1
    padded = bbox.padded(1.5)
    return inside and not any(padded.overlaps(other) for other in taken)


def _place_inside(
    ax: Axes,
    renderer: Any,
    taken: list[Bbox],
    start: float,
    end: float,
    row: int,
    candidates: list[str],
) -> None:
    """Writes the first of ``candidates`` that fits centred on the bar from ``start`` to
    ``end`` [s] (and in its lane), or none."""
    (left, low), (right, high) = ax.transData.transform([(start, row + 0.5), (end, row - 0.5)])
    frame = ax.get_window_extent(renderer)
    for candidate in candidates:
        label = ax.text(
            (start + end) / 2,
            row,
            candidate,
            ha="center",
            va="center",
            fontsize=LABEL_SIZE,
            linespacing=1.0,
            clip_on=True,
        )
        bbox = label.get_window_extent(renderer)
        fits = bbox.width <= right - left - 4 and bbox.height <= high - low
        if fits and _free(bbox, taken, frame):
            taken.append(bbox)
            return
        label.remove()


def _place_beside(
    ax: Axes, renderer: Any, taken: list[Bbox], first: float, last: float, row: int, text: str
) -> None:
    """Writes a run of moments' label right of its last marker, else a little above or below
    it, else left of its first marker; leaves it out when every place is taken."""
    frame = ax.get_window_extent(renderer)
    for t, dx, ha in ((last, 7, "left"), (first, -7, "right")):
        for dy in (0, 7.5, -7.5):
            label = ax.annotate(
                text,
                (t, row),
                xytext=(dx, dy),
                textcoords="offset points",
                ha=ha,
                va="center",
                fontsize=LABEL_SIZE,
            )
            bbox = label.get_window_extent(renderer)
            if _free(bbox, taken, frame):
                taken.append(bbox)
                return
            label.remove()
