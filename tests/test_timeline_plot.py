"""The timeline plot (mmrf_cli.experiments.timeline_plot): shortened labels, runs that share one,
and labels that fit their bar and overlap nothing, however crowded the timeline."""

from __future__ import annotations

import itertools

from figure_text import overlapping
from matplotlib.text import Annotation

from mmrf_cli.experiments.run_figure import new_figure
from mmrf_cli.experiments.timeline_plot import (
    LABEL_CHARS,
    draw_timeline,
    label_runs,
    shorten,
)
from mmrf_cli.loop.trace import LANES, Span, Trace

BLOCKED = (
    "pick green: pick green: the arm is blocked on the way down (tracking error 0.052 rad): "
    "something is in the way"
)


def test_a_label_loses_its_repeat_its_details_and_what_is_too_long():
    assert shorten(BLOCKED) == "pick green: the arm is blocked on the way down"
    assert shorten("put yellow on red") == "put yellow on red"
    reach = "reach arm to (0.55, 0.00, 0.20) m at 0.4 m/s, 2 s there, and back (for 3.5 s)"
    short = shorten(reach)
    assert short.startswith("reach arm to (0.55, 0.00, 0.20) m")  # coordinates are kept
    assert short.endswith("…") and len(short) <= LABEL_CHARS
    assert shorten("one two three four", 12) == "one two…"


def test_runs_of_one_label_share_it_and_a_gap_or_another_label_ends_a_run():
    holds = [Span("hold", 2.0 * i, 2.0 * i + 1.996, "motion infeasible") for i in range(5)]
    holds.append(Span("hold", 30.0, 30.25, "guard stop"))
    runs = label_runs(holds, join=0.1)
    assert [(a.start, b.end, text) for a, b, text in runs] == [
        (0.0, 9.996, "motion infeasible ×5"),
        (30.0, 30.25, "guard stop"),
    ]
    assert len(label_runs(holds, join=0.0)) == 6  # subtasks: each its own
    failures = [Span("failure", t, t, BLOCKED) for t in (3.6, 4.6, 5.6)]
    ((first, last, text),) = label_runs(failures, join=2.0)
    assert (first.start, last.start) == (3.6, 5.6) and text.endswith("×3")


def crowded() -> Trace:
    """A timeline busier than any run's: short subtasks, and a moment every 0.3 s."""
    trace = Trace()
    t = 0.0
    for i in range(40):
        length = 0.4 + (i % 5) * 0.9
        trace.span("subtask", t, t + length, f"move_hold block{i} table")
        trace.span("planning", t + length, t + length + 0.004)
        t += length + 0.004
    for k in range(60):
        lane = "interference" if k % 2 else "failure"
        trace.moment(lane, 0.3 * k, f"event number {k} with a long description")
    trace.span("hold", 10.0, 12.0, "motion infeasible")
    trace.span("replan", 12.0, 12.3)
    return trace


def drawn(trace: Trace, t_max: float, width: float = 12.0):
    fig = new_figure((width, 3.0))
    ax = fig.add_axes((0.1, 0.2, 0.85, 0.7))
    draw_timeline(ax, trace, t_max=t_max)
    return fig, ax


def test_labels_in_a_crowded_timeline_overlap_nothing_and_fit_their_bars():
    trace = crowded()
    end = max(s.end for s in trace.spans)
    fig, ax = drawn(trace, end)
    assert overlapping(fig) == []
    renderer = fig.canvas.get_renderer()
    bars = {c.get_label(): c for c in ax.containers}
    assert len(bars["subtask"]) == 40
    row = LANES.index("subtask")
    inside = [t for t in ax.texts if not isinstance(t, Annotation)]
    assert inside  # the longer bars are labelled
    for label in inside:
        box = label.get_window_extent(renderer)
        x = label.get_position()[0]
        (bar,) = [b for b in bars[LANES[row]] if b.get_x() <= x <= b.get_x() + b.get_width()]
        frame = bar.get_window_extent(renderer)
        assert frame.x0 < box.x0 and box.x1 < frame.x1
    # Moments' labels: some had to be left out, none cover a marker.
    notes = [t for t in ax.texts if isinstance(t, Annotation)]
    assert 0 < len(notes) < 60
    markers = [line for line in ax.lines if line.get_gid() in ("interference", "failure")]
    points = [ax.transData.transform(xy) for m in markers for xy in m.get_xydata()]
    for note, (x, y) in itertools.product(notes, points):
        assert not note.get_window_extent(renderer).contains(x, y)


def test_the_axis_ends_at_t_max_and_what_starts_later_is_not_drawn():
    trace = crowded()
    fig, ax = drawn(trace, 20.0)
    assert ax.get_xlim() == (0.0, 20.0)
    assert [t.get_text() for t in ax.get_yticklabels()] == list(LANES)
    bars = {c.get_label(): c for c in ax.containers}
    assert all(b.get_x() <= 20.0 for b in bars["subtask"])
    (failures,) = [line for line in ax.lines if line.get_gid() == "failure"]
    assert max(failures.get_xdata()) <= 20.0
    assert overlapping(fig) == []


def test_a_narrow_plot_drops_labels_rather_than_overlap_them():
    counts = []
    for width in (4.0, 12.0):
        fig, ax = drawn(crowded(), 60.0, width)
        assert overlapping(fig) == []
        counts.append(len(ax.texts))
    assert 0 < counts[0] < counts[1]
