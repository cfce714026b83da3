"""One run's figure from its record: the timeline of its activities, and the grasp point's path
seen from above (x-y) and from the side (x-z) in the scene it ran in.

The timeline is :mod:`mmrf_cli.experiments.timeline_plot`'s. The views are in metres with equal
aspect: blocks' start positions are hollow squares in the block's colour and their end
positions filled ones (the record keeps no yaw at the end: ends are drawn unrotated); regions
and obstacles are rectangles, rotated by their yaw from above, where they started; a moving
obstacle's path is a dashed line in its colour, an arrow where it ended; the grasp point's path
starts at a hollow circle and ends at a filled one. Below them, a key and the run's counts.

The views' parts (:func:`set_views`, :func:`draw_scene`, :func:`draw_path`,
:func:`draw_obstacle_paths`) also draw a comparison's figures
(:mod:`mmrf_cli.experiments.compare_figures`).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from mmrf_cli.experiments.timeline_plot import LABEL_SIZE, draw_timeline, shorten, subtask_legend
from mmrf_cli.loop.episode_record import EpisodeResult
from mmrf_cli.loop.trace import SceneBox, Trace

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

#: Pixels per inch of the figures.
DPI = 120
#: A run's figure, width x height [in]: 1440 x 960 px.
RUN_SIZE = (12.0, 8.0)
#: The grasp point's path in a run's figure.
PATH_COLOR = "#222222"
#: Margin around what the views show [m].
VIEW_MARGIN = 0.04
#: The key's share of the views' row, against the views' width ratios.
KEY_WIDTH = 0.75
#: A region seen from the side: a strip under the table top [m].
_REGION_DEPTH = 0.006


def run_figure(result: EpisodeResult) -> Figure:
    """The figure of one run, not yet written.

    Args:
        result: the run's record; its ``trace`` must hold a timeline.

    Returns:
        A figure on an Agg canvas (no display, no pyplot state), 12 x 8 in at 120 dpi: the
        title (scenario, framework, seed; outcome and completion time), the timeline, and
        below it the views from above and from the side and a key.

    Raises:
        ValueError: the record holds no trace (it was written before traces were).
    """
    trace = Trace.from_dict(result.trace)
    if not trace.spans:
        raise ValueError(f"{result.scenario} {result.framework} seed {result.seed}: no trace")
    fig = new_figure(RUN_SIZE)
    grid = fig.add_gridspec(
        2, 3, height_ratios=(2.5, 4.0), width_ratios=[*view_widths([trace]), KEY_WIDTH]
    )
    grid.update(left=0.085, right=0.985, top=0.885, bottom=0.07, hspace=0.32, wspace=0.22)
    timeline = fig.add_subplot(grid[0, :])
    top, side, key = (fig.add_subplot(grid[1, i]) for i in range(3))
    fig.suptitle(f"{result.scenario}  ·  {result.framework}  ·  seed {result.seed}", fontsize=11)
    fig.text(0.5, 0.935, outcome(result), ha="center", va="center", fontsize=9)
    draw_timeline(timeline, trace, t_max=max(s.end for s in trace.spans))
    subtask_legend(timeline)
    set_views(top, side, [trace])
    draw_scene(top, side, trace.scene)
    draw_path(top, side, trace.path, PATH_COLOR, "grasp point")
    moved = draw_obstacle_paths(top, side, trace)
    handles = [path_handle(PATH_COLOR, "grasp point's path"), *scene_handles(trace.scene)]
    if moved:
        handles.append(obstacle_path_handle())
    key.axis("off")
    key.legend(handles=handles, loc="upper left", fontsize=LABEL_SIZE + 1, frameon=False)
    key.text(
        0.03,
        0.5,
        _numbers(result),
        transform=key.transAxes,
        va="top",
        fontsize=LABEL_SIZE + 1,
        linespacing=1.5,
    )
    return fig


def draw_run(result: EpisodeResult, path: Path) -> Path:
    """Writes :func:`run_figure` of ``result`` as a PNG (1440 x 960 px).

    Args:
        result: the run's record, with its trace.
        path: the PNG to write (its folder is made).

    Returns:
        ``path``.

    Raises:
        ValueError: the record holds no trace.
    """
    fig = run_figure(result)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    return path


def new_figure(size: tuple[float, float]) -> Figure:
    """An empty figure of ``size`` [in] on its own Agg canvas.

    Drawing on the canvas, not through pyplot, needs no display and leaves no figure open in
    pyplot's registry; its renderer measures labels before they are kept.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, dpi=DPI)
    FigureCanvasAgg(fig)
    return fig


def outcome(result: EpisodeResult) -> str:
    """The run's outcome in a line: its completion time, or why it failed."""
    if result.success and result.completion_time is not None:
        return f"success: completed in {result.completion_time:.1f} s (simulated)"
    return "failed: " + shorten(result.failure_reason or "no reason recorded", 100)


def view_widths(traces: Sequence[Trace]) -> list[float]:
    """Width ratios, at one height, of the views from above and from the side that show
    everything at equal aspect: their x extent over their y and z extents."""
    (x0, x1), (y0, y1), (z0, z1) = view_limits(traces)
    return [(x1 - x0) / (y1 - y0), (x1 - x0) / (z1 - z0)]


def view_limits(traces: Sequence[Trace]) -> tuple[tuple[float, float], ...]:
    """(x, y, z) limits [m] that hold every trace's path and scene, with a margin."""
    points: list[tuple[float, float, float]] = []
    for trace in traces:
        points += [(x, y, z) for _, x, y, z in trace.path]
        for box in trace.scene:
            hx, hy = _half_extent(box)
            hz = box.size[2] / 2
            for cx, cy, cz in (box.center, box.end or box.center):
                points += [(cx - hx, cy - hy, cz - hz), (cx + hx, cy + hy, cz + hz)]
    if not points:
        points = [(0.3, -0.3, 0.0), (0.7, 0.3, 0.4)]  # the table in front of the robot
    lows = [min(p[i] for p in points) - VIEW_MARGIN for i in range(3)]
    highs = [max(p[i] for p in points) + VIEW_MARGIN for i in range(3)]
    lows[2] = min(lows[2], -VIEW_MARGIN / 2)  # the table top in sight
    return tuple(zip(lows, highs, strict=True))


def set_views(top: Axes, side: Axes, traces: Sequence[Trace]) -> None:
    """Limits, equal aspect, titles, labels and the table top of the two views.

    The limits grow to the shape of each view's place in the figure (the views' places must
    be final): equal aspect then fills it, the extra room showing more of the table.
    """
    xs, ys, zs = view_limits(traces)
    for ax, vertical, title, name in (
        (top, ys, "from above", "y"),
        (side, zs, "from the side", "z"),
    ):
        _fill(ax, xs, vertical, keep_bottom=ax is side)  # no room under the table
        ax.set_aspect("equal", adjustable="box")
        ax.set_xlabel("x [m]", fontsize=LABEL_SIZE + 1.5)
        ax.set_ylabel(f"{name} [m]", fontsize=LABEL_SIZE + 1.5)
        ax.tick_params(labelsize=LABEL_SIZE + 1)
        ax.grid(alpha=0.25)
        ax.set_title(title, fontsize=LABEL_SIZE + 2)
    side.axhline(0.0, color="0.45", lw=0.9, zorder=0.5)


def _fill(ax: Axes, xs: tuple[float, float], vs: tuple[float, float], *, keep_bottom: bool) -> None:
    """Sets limits holding ``xs`` and ``vs`` [m] with the aspect of the axes' place."""
    box = ax.get_position()
    width, height = ax.figure.get_size_inches()
    shape = (box.width * width) / (box.height * height)
    dx, dv = xs[1] - xs[0], vs[1] - vs[0]
    if dx / dv < shape:  # too narrow: widen about the middle
        grow = (dv * shape - dx) / 2
        xs = (xs[0] - grow, xs[1] + grow)
    else:
        grow = dx / shape - dv
        vs = (vs[0], vs[1] + grow) if keep_bottom else (vs[0] - grow / 2, vs[1] + grow / 2)
    ax.set_xlim(*xs)
    ax.set_ylim(*vs)


def draw_scene(
    top: Axes,
    side: Axes,
    scene: Iterable[SceneBox],
    *,
    starts: bool = True,
    ends: bool = True,
    end_edge: str = "#222222",
    tag: str = "",
) -> None:
    """Draws regions, obstacles and blocks into both views.

    Patches carry a ``gid``: ``region <name>``, ``obstacle <name>``, ``block start <name>``
    and ``block end <name>`` (then `` <tag>`` when a tag is given).

    Args:
        top, side: the views from above (x-y) and from the side (x-z).
        scene: the run's scene.
        starts: draw the regions, the obstacles and the blocks' start positions.
        ends: draw the blocks' end positions.
        end_edge: colour of the end squares' edges (a framework's colour in a comparison).
        tag: appended to the end squares' gid.
    """
    from matplotlib.patches import Rectangle

    boxes = list(scene)
    for box in boxes if starts else ():
        if box.kind == "block":
            continue
        hx, _ = _half_extent(box)
        region = box.kind == "region"
        style = {"facecolor": box.color, "edgecolor": "0.35", "lw": 0.7, "zorder": 1 + region}
        if not region:
            style["alpha"] = 0.7  # paths behind an obstacle stay in sight from the side
        gid = f"{box.kind} {box.name}"
        top.add_patch(_rotated(box.center, box.size, box.yaw, gid=gid, **style))
        cx, _, cz = box.center
        height = _REGION_DEPTH if region else box.size[2]
        bottom = -height if region else cz - height / 2
        side.add_patch(Rectangle((cx - hx, bottom), 2 * hx, height, gid=gid, **style))
    blocks = [b for b in boxes if b.kind == "block"]
    for box in blocks if starts else ():
        hx, _ = _half_extent(box)
        style = {"facecolor": "none", "edgecolor": box.color[:3], "lw": 1.6, "zorder": 3}
        gid = f"block start {box.name}"
        top.add_patch(_rotated(box.center, box.size, box.yaw, gid=gid, **style))
        corner = (box.center[0] - hx, box.center[2] - box.size[2] / 2)
        side.add_patch(Rectangle(corner, 2 * hx, box.size[2], gid=gid, **style))
    # From above the highest block is the one seen: the ends are drawn bottom up.
    for box in sorted((b for b in blocks if b.end), key=lambda b: b.end[2]) if ends else ():
        x, y, z = box.end  # type: ignore[misc]
        sx, sy, sz = box.size
        style = {"facecolor": box.color[:3], "edgecolor": end_edge, "lw": 0.9, "zorder": 4}
        gid = f"block end {box.name}" + (f" {tag}" if tag else "")
        top.add_patch(Rectangle((x - sx / 2, y - sy / 2), sx, sy, gid=gid, **style))
        side.add_patch(Rectangle((x - sx / 2, z - sz / 2), sx, sz, gid=gid, **style))


def draw_path(
    top: Axes,
    side: Axes,
    path: Sequence[tuple[float, float, float, float]],
    color: str,
    label: str,
    gid: str = "path",
) -> None:
    """Draws the grasp point's path, (t [s], x, y, z [m]) samples, into both views: a line
    (with ``gid``), a hollow circle where it starts and a filled one where it ends."""
    if not path:
        return
    xs, ys, zs = ([p[i] for p in path] for i in (1, 2, 3))
    for ax, vertical in ((top, ys), (side, zs)):
        ax.plot(xs, vertical, color=color, lw=1.1, label=label, gid=gid, zorder=5)
        ax.plot(xs[0], vertical[0], "o", mfc="white", mec=color, ms=5, zorder=6)
        ax.plot(xs[-1], vertical[-1], "o", color=color, ms=5, zorder=6)


def draw_obstacle_paths(top: Axes, side: Axes, trace: Trace) -> int:
    """Draws each obstacle's path that moved (its centre's samples) into both views: a dashed
    line in its colour and an arrow head where it ended. Returns how many were drawn."""
    colors = {b.name: b.color for b in trace.scene if b.kind == "obstacle"}
    drawn = 0
    for name, path in trace.obstacles.items():
        if len(path) < 2:
            continue
        drawn += 1
        color = colors.get(name, (0.8, 0.4, 0.5, 1.0))
        xs, ys, zs = ([p[i] for p in path] for i in (1, 2, 3))
        for ax, vertical in ((top, ys), (side, zs)):
            ax.plot(xs, vertical, ls="--", color=color, lw=1.4, gid=f"obstacle {name}", zorder=4)
            ax.annotate("", xy=(xs[-1], vertical[-1]), xytext=(xs[-2], vertical[-2]),
                        arrowprops={"arrowstyle": "-|>", "color": color, "lw": 1.4}, zorder=4)
    return drawn


def obstacle_path_handle() -> Any:
    """A legend entry for the paths :func:`draw_obstacle_paths` draws."""
    from matplotlib.lines import Line2D

    return Line2D([], [], ls="--", color=(0.8, 0.4, 0.5, 1.0), lw=1.4, label="obstacle's path")


def path_handle(color: str, label: str) -> Any:
    """A legend entry for a path :func:`draw_path` draws."""
    from matplotlib.lines import Line2D

    return Line2D([], [], color=color, lw=1.1, marker="o", ms=4, label=label)


def scene_handles(scene: Iterable[SceneBox], end: str = "block: end") -> list[Any]:
    """Legend entries for what :func:`draw_scene` draws: the start and end squares (``end``
    the latter's label), and the kinds of box the scene has."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    kinds = {b.kind: b for b in scene}
    handles: list[Any] = [
        Line2D([], [], ls="none", marker="s", mfc="none", mec="0.3", ms=8, label="block: start"),
        Line2D([], [], ls="none", marker="s", color="0.3", ms=8, label=end),
    ]
    for kind in ("region", "obstacle"):
        if kind in kinds:
            handles.append(Patch(facecolor=kinds[kind].color, edgecolor="0.35", label=kind))
    return handles


def _half_extent(box: SceneBox) -> tuple[float, float]:
    """Half the x and y extent [m] of a box rotated by its yaw."""
    c, s = abs(math.cos(box.yaw)), abs(math.sin(box.yaw))
    sx, sy = box.size[0], box.size[1]
    return (c * sx + s * sy) / 2, (s * sx + c * sy) / 2


def _rotated(center: Sequence[float], size: Sequence[float], yaw: float, **style: Any) -> Any:
    """A rectangle of ``size`` [m] about ``center``, rotated by ``yaw`` [rad], from above."""
    from matplotlib.patches import Rectangle

    corner = (center[0] - size[0] / 2, center[1] - size[1] / 2)
    angle = math.degrees(yaw)
    return Rectangle(corner, size[0], size[1], angle=angle, rotation_point="center", **style)


def _numbers(result: EpisodeResult) -> str:
    """The run's counts and lengths, one a line, with units."""
    return "\n".join(
        [
            f"subtasks executed: {result.subtasks_executed}",
            f"TAMP replans: {result.tamp_replans}",
            f"planning pause: {result.planning_pause:.2f} s",
            f"grasp-point path: {result.ee_path_length:.2f} m",
            f"joint-space path: {result.path_length:.2f} rad",
            f"obstacle contacts: {result.obstacle_contacts}",
        ]
    )
