"""A comparison's figures, one per condition (scenario): ``figure_<scenario>.png``.

Each shows one seed's runs of every framework that ran it: their timelines stacked on one time
axis, so that where RLDS held still and MMRF went on reads at a glance, and their grasp-point
paths overlaid from above (x-y) and from the side (x-z), RLDS's winding path against MMRF's
optimized one (the paper's Fig. 7). Each framework has the colour it has in
``completion_times.png``. The seed is the lowest one both RLDS and MMRF ran, else the lowest
that most frameworks ran. Records without a trace (written before traces were) and crashed
ones are left out; a condition with none left gets no figure.

The time axis ends with the longest run, except when a failed run went on far longer than
every successful one (RC waiting out its time limit): it then ends a little after the longest
successful run, and the failed run's title says where it ended.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from mmrf_cli.experiments.completion_plot import framework_colors
from mmrf_cli.experiments.run_figure import (
    KEY_WIDTH,
    draw_obstacle_paths,
    draw_path,
    draw_scene,
    new_figure,
    obstacle_path_handle,
    path_handle,
    scene_handles,
    set_views,
    view_widths,
)
from mmrf_cli.experiments.timeline_plot import (
    LABEL_SIZE,
    draw_timeline,
    shorten,
    subtask_handles,
)
from mmrf_cli.loop.episode_record import EpisodeResult
from mmrf_cli.loop.trace import Trace

if TYPE_CHECKING:
    from matplotlib.figure import Figure

#: A condition's figure is ``FIGURE_PREFIX + <scenario> + ".png"``.
FIGURE_PREFIX = "figure_"
#: The pair of the paper's Fig. 7, whose common seed is drawn first.
PAIR = ("rlds", "mmrf")
#: Figure width [in]; its height grows with the frameworks drawn.
WIDTH = 12.0
#: Height of one framework's timeline and of the views [in].
TIMELINE_HEIGHT, VIEWS_HEIGHT = 1.3, 3.7
#: Room above the first timeline (the title, the subtask legend), between two timelines (a
#: timeline's title), above the views (the time axis, the views' titles) and below them [in].
_TOP, _TITLE_GAP, _AXIS_GAP, _BOTTOM = 0.8, 0.4, 0.85, 0.5
#: The end squares' legend entry: their edges tell whose end it is.
_END_LABEL = "block: end, edged in\nthe framework's colour"
#: A failed run longer than this many times the longest successful one is cut.
CUT_AFTER = 1.5
#: Where the time axis then ends, past the longest successful run, of its length.
CUT_AT = 1.15


def figure_file(scenario: str) -> str:
    """The file name of a condition's figure: ``figure_<scenario>.png``, with any character
    that is not a letter, a digit, ``-``, ``_`` or ``.`` as ``_``."""
    return f"{FIGURE_PREFIX}{re.sub(r'[^A-Za-z0-9_.-]', '_', scenario)}.png"


def chosen_runs(
    records: Iterable[dict[str, Any]], frameworks: Sequence[str] = ()
) -> dict[str, list[EpisodeResult]]:
    """The runs each condition's figure draws.

    Args:
        records: episode records (as in ``episodes.jsonl``).
        frameworks: the comparison's frameworks, in its order; others found in the records
            follow, in order of appearance.

    Returns:
        By scenario, in order of first appearance: one seed's traced runs, a framework each,
        in framework order. Scenarios without a traced run are left out.
    """
    order = list(frameworks)
    by_scenario: dict[str, dict[int, dict[str, dict[str, Any]]]] = {}
    for r in records:
        if r.get("crashed") or not (r.get("trace") or {}).get("spans"):
            continue  # nothing to draw: written before traces, or no run at all
        if r["framework"] not in order:
            order.append(r["framework"])
        seeds = by_scenario.setdefault(r["scenario"], {})
        seeds.setdefault(r["seed"], {}).setdefault(r["framework"], r)  # the first one counts
    chosen = {}
    for scenario, seeds in by_scenario.items():
        # Both of the pair first, then as many frameworks as possible, then the lowest seed.
        seed = min(seeds, key=lambda s: (not set(PAIR) <= set(seeds[s]), -len(seeds[s]), s))
        ran = seeds[seed]
        chosen[scenario] = [EpisodeResult.from_dict(ran[f]) for f in order if f in ran]
    return chosen


def compare_figure(runs: Sequence[EpisodeResult], colors: dict[str, str]) -> Figure:
    """The figure of one condition: the runs' timelines stacked, their paths overlaid.

    Args:
        runs: one seed's runs of one scenario, a framework each, with traces.
        colors: each framework's colour (:func:`~mmrf_cli.experiments.completion_plot.
            framework_colors`).

    Returns:
        A figure on an Agg canvas at 120 dpi, 12 in wide and 7.15 + 1.7 (n - 1) in tall
        for n runs. The timelines' gids and containers are those of
        :func:`~mmrf_cli.experiments.timeline_plot.draw_timeline`; each path's line has the
        gid ``path <framework>``, each end square ``block end <block> <framework>``.

    Raises:
        ValueError: no runs, or one without a trace.
    """
    if not runs:
        raise ValueError("no runs to draw")
    traces = [Trace.from_dict(r.trace) for r in runs]
    for run, trace in zip(runs, traces, strict=True):
        if not trace.spans:
            raise ValueError(f"{run.scenario} {run.framework} seed {run.seed}: no trace")
    n = len(runs)
    # Rows in inches, spacers included: a title over each timeline, the time axis's labels
    # and the views' titles between the last timeline and the views.
    rows = [TIMELINE_HEIGHT, _TITLE_GAP] * (n - 1) + [TIMELINE_HEIGHT, _AXIS_GAP, VIEWS_HEIGHT]
    height = _TOP + sum(rows) + _BOTTOM
    fig = new_figure((WIDTH, height))
    grid = fig.add_gridspec(
        len(rows), 3, height_ratios=rows, width_ratios=[*view_widths(traces), KEY_WIDTH]
    )
    grid.update(left=0.085, right=0.985, top=1 - _TOP / height, bottom=_BOTTOM / height)
    grid.update(hspace=0.0, wspace=0.22)
    names = "  vs  ".join(r.framework for r in runs)
    fig.suptitle(f"{runs[0].scenario}  ·  seed {runs[0].seed}  ·  {names}", fontsize=11)
    ends = [max(s.end for s in t.spans) for t in traces]
    t_max = _time_axis(runs, ends)
    timelines = [fig.add_subplot(grid[2 * i, :]) for i in range(n)]
    for i, (ax, run, trace, end) in enumerate(zip(timelines, runs, traces, ends, strict=True)):
        draw_timeline(ax, trace, t_max=t_max)
        color = colors.get(run.framework, "0.2")
        ax.set_title(_run_title(run, end, t_max), loc="left", color=color, fontsize=9)
        for side in ("left", "right", "top", "bottom"):
            ax.spines[side].set_edgecolor(color)
        if i < n - 1:  # one time axis, labelled once, under the last timeline
            ax.set_xlabel("")
            ax.tick_params(labelbottom=False)
    top, side, key = (fig.add_subplot(grid[-1, i]) for i in range(3))
    set_views(top, side, traces)
    draw_scene(top, side, traces[0].scene, ends=False)  # one seed: the same start for all
    for run, trace in zip(runs, traces, strict=True):
        color = colors.get(run.framework, "0.2")
        draw_scene(top, side, trace.scene, starts=False, end_edge=color, tag=run.framework)
        draw_path(top, side, trace.path, color, run.framework, gid=f"path {run.framework}")
    # the person's script is the same in every run: one run's obstacle paths stand for all
    moved = draw_obstacle_paths(top, side, traces[0])
    handles = [
        path_handle(colors.get(r.framework, "0.2"), f"{r.framework}: {r.ee_path_length:.2f} m")
        for r in runs
    ]
    if moved:
        handles.append(obstacle_path_handle())
    key.axis("off")
    style = {"frameon": False, "fontsize": LABEL_SIZE + 1, "title_fontsize": LABEL_SIZE + 1}
    legends = [
        (handles, "upper left", "grasp point's path (length)"),
        (scene_handles(traces[0].scene, _END_LABEL), "center left", "scene"),
        (subtask_handles(), "lower left", "subtasks"),
    ]
    for i, (entries, where, title) in enumerate(legends):
        legend = key.legend(handles=entries, loc=where, title=title, alignment="left", **style)
        if i < len(legends) - 1:
            key.add_artist(legend)  # kept: the next legend would replace it
    return fig


def write_compare_figures(
    records: Iterable[dict[str, Any]], out: Path, frameworks: Sequence[str] = ()
) -> list[Path]:
    """Writes each condition's figure into ``out``.

    Args:
        records: the comparison's episode records.
        out: the results folder (made if missing).
        frameworks: the comparison's frameworks, in its order (their colours).

    Returns:
        The PNGs written, a condition each, in order of first appearance.
    """
    runs = chosen_runs(records, frameworks)
    drawn = (r.framework for chosen in runs.values() for r in chosen)
    colors = framework_colors(list(dict.fromkeys([*frameworks, *drawn])))
    written = []
    out.mkdir(parents=True, exist_ok=True)
    for scenario, chosen in runs.items():
        path = out / figure_file(scenario)
        compare_figure(chosen, colors).savefig(path)
        written.append(path)
    return written


def _time_axis(runs: Sequence[EpisodeResult], ends: Sequence[float]) -> float:
    """The end of the shared time axis [s]: the longest run, unless a failed run went on
    much longer than every successful one."""
    succeeded = [end for run, end in zip(runs, ends, strict=True) if run.success]
    longest = max(ends)
    if succeeded and longest > CUT_AFTER * max(succeeded):
        return CUT_AT * max(succeeded)
    return longest


def _run_title(run: EpisodeResult, end: float, t_max: float) -> str:
    """A timeline's title: the framework, its outcome and, when cut, where the run ended."""
    if run.success and run.completion_time is not None:
        text = f"{run.framework}: success in {run.completion_time:.1f} s"
    else:
        reason = shorten(run.failure_reason or "no reason recorded", 70)
        text = f"{run.framework}: failed after {end:.1f} s: {reason}"
    if end > t_max:
        text += f"  (shown to {t_max:.0f} s)"
    return text
