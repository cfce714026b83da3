"""A run's figure (mmrf_cli.experiments.run_figure), drawn from real episodes' records: the
timeline's lanes and bars, the path in both views, the scene, the title, the PNG."""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import SCENARIOS
from figure_text import drawn_texts, overlapping, patches
from matplotlib.text import Text
from PIL import Image

from mmrf_cli.experiments.run_figure import DPI, RUN_SIZE, draw_run, run_figure
from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.episode import Episode
from mmrf_cli.loop.episode_record import EpisodeResult
from mmrf_cli.loop.trace import LANES, SceneBox, Trace
from mmrf_cli.scenario import Clock
from mmrf_cli.scenario.loader import load_scenario


def episode(name: str, framework: str) -> EpisodeResult:
    scenario = load_scenario(SCENARIOS / f"{name}.yaml")
    clock = ThinkingClock(Clock.MODEL, 1.0)
    return Episode(scenario, seed=0, clock=clock, framework=framework).run()


@pytest.fixture(scope="module")
def rearrange() -> EpisodeResult:
    """RLDS on the heavy rearrange task: regions, a wait, a replan, an interference."""
    result = episode("rearrange_heavy", "rlds")
    assert result.success, result.failure_reason
    return result


@pytest.fixture(scope="module")
def failing() -> EpisodeResult:
    """RLDS on the execution-failure stack task: three failed picks, then a replan."""
    return episode("stack_execution_failure", "rlds")


def axes_of(fig):
    timeline, top, side, _key = fig.axes
    return timeline, top, side


def test_the_timeline_has_a_lane_per_kind_and_a_bar_per_subtask_executed(rearrange):
    fig = run_figure(rearrange)
    timeline, _, _ = axes_of(fig)
    assert [t.get_text() for t in timeline.get_yticklabels()] == list(LANES)
    bars = {c.get_label(): c for c in timeline.containers}
    assert {"subtask", "planning", "replan", "hold"} <= set(bars)
    assert len(bars["subtask"]) == rearrange.subtasks_executed
    trace = Trace.from_dict(rearrange.trace)
    subtasks = [s for s in trace.spans if s.lane == "subtask"]
    for bar, span in zip(bars["subtask"], subtasks, strict=True):
        assert bar.get_x() == pytest.approx(span.start)
        assert bar.get_width() == pytest.approx(span.end - span.start)
        assert bar.get_y() + bar.get_height() / 2 == pytest.approx(LANES.index("subtask"))
    assert timeline.get_xlim() == pytest.approx((0, rearrange.completion_time), abs=1e-3)
    assert timeline.get_xlabel() == "simulated time [s]"
    # Labels are subtask names (or their blocks) and lie on their bars (moments' labels are
    # annotations, placed in offset points).
    row = LANES.index("subtask")
    labels = [t for t in timeline.texts if type(t) is Text and t.get_position()[1] == row]
    assert labels
    for label in labels:
        assert label.get_text().replace("\n", " ") in str(rearrange.executed)


def test_the_path_in_both_views_is_the_traces_path(rearrange):
    fig = run_figure(rearrange)
    _, top, side = axes_of(fig)
    path = np.array(Trace.from_dict(rearrange.trace).path)
    (above,) = [line for line in top.lines if line.get_gid() == "path"]
    (beside,) = [line for line in side.lines if line.get_gid() == "path"]
    assert np.array_equal(above.get_xdata(), path[:, 1])
    assert np.array_equal(above.get_ydata(), path[:, 2])
    assert np.array_equal(beside.get_xdata(), path[:, 1])
    assert np.array_equal(beside.get_ydata(), path[:, 3])
    assert top.get_aspect() == side.get_aspect() == 1.0
    assert (top.get_xlabel(), top.get_ylabel(), side.get_ylabel()) == ("x [m]", "y [m]", "z [m]")


def test_a_moving_obstacles_path_is_drawn_where_it_went_and_a_still_scene_draws_none(rearrange):
    """The forearm sweeping across the table (MMRF's detour around it): its traced centres
    are a dashed line in both views; the heavy rearrange task has no obstacle to draw."""
    sweep = episode("moving/sweep", "mmrf")
    fig = run_figure(sweep)
    _, top, side = axes_of(fig)
    path = np.array(Trace.from_dict(sweep.trace).obstacles["arm"])
    assert len(path) > 5 and np.ptp(path[:, 2]) > 1.0  # across the table along y
    (above,) = [line for line in top.lines if line.get_gid() == "obstacle arm"]
    (beside,) = [line for line in side.lines if line.get_gid() == "obstacle arm"]
    assert np.array_equal(above.get_ydata(), path[:, 2])
    assert np.array_equal(beside.get_ydata(), path[:, 3]) and above.get_linestyle() == "--"
    _, top, _ = axes_of(run_figure(rearrange))
    assert not [line for line in top.lines if str(line.get_gid()).startswith("obstacle")]


def test_blocks_start_hollow_and_end_filled_and_regions_are_rectangles(rearrange):
    fig = run_figure(rearrange)
    _, top, side = axes_of(fig)
    trace = Trace.from_dict(rearrange.trace)
    blocks = [b for b in trace.scene if b.kind == "block"]
    assert blocks
    for b in blocks:
        (start,) = patches(top, f"block start {b.name}")
        (end,) = patches(top, f"block end {b.name}")
        assert start.get_center() == pytest.approx(b.center[:2])
        assert start.get_facecolor()[3] == 0  # hollow
        assert start.get_edgecolor()[:3] == pytest.approx(b.color[:3])
        assert end.get_center() == pytest.approx(b.end[:2])
        assert end.get_facecolor()[:3] == pytest.approx(b.color[:3])
        (end_side,) = patches(side, f"block end {b.name}")
        assert end_side.get_center() == pytest.approx((b.end[0], b.end[2]))
    regions = [b for b in trace.scene if b.kind == "region"]
    assert regions
    for r in regions:
        (rect,) = patches(top, f"region {r.name}")
        assert (rect.get_width(), rect.get_height()) == pytest.approx(r.size[:2])
        assert rect.get_center() == pytest.approx(r.center[:2])
    # Everything drawn is in view.
    xs = [p for b in trace.scene for p in (b.center[0], (b.end or b.center)[0])]
    assert top.get_xlim()[0] < min(xs) and max(xs) < top.get_xlim()[1]


def test_an_obstacle_is_rotated_by_its_yaw_from_above_and_spans_its_extent_from_the_side():
    trace = Trace()
    trace.span("subtask", 0.0, 2.0, "move_free red")
    trace.sample(0.0, (0.3, 0.0, 0.4))
    trace.sample(1.0, (0.5, -0.2, 0.1))
    yaw = 0.5
    trace.scene = [SceneBox("bar", "obstacle", (0.6, 0.1, 0.1), (0.3, 0.04, 0.2), yaw, (0.5,) * 4)]
    result = EpisodeResult("made_up", "mmrf", 0, success=True, completion_time=2.0)
    result.trace = trace.to_dict()
    _, top, side = axes_of(run_figure(result))
    (above,) = patches(top, "obstacle bar")
    assert above.get_angle() == pytest.approx(math.degrees(yaw))
    assert above.get_center() == pytest.approx((0.6, 0.1))
    (beside,) = patches(side, "obstacle bar")
    extent = 0.3 * math.cos(yaw) + 0.04 * math.sin(yaw)
    assert beside.get_width() == pytest.approx(extent)
    assert (beside.get_y(), beside.get_height()) == pytest.approx((0.0, 0.2))


def test_failures_and_interference_are_markers_with_one_label_per_run(failing):
    fig = run_figure(failing)
    timeline, _, _ = axes_of(fig)
    trace = Trace.from_dict(failing.trace)
    for lane in ("interference", "failure"):
        (line,) = [line for line in timeline.lines if line.get_gid() == lane]
        assert list(line.get_xdata()) == [s.start for s in trace.spans if s.lane == lane]
        assert set(line.get_ydata()) == {LANES.index(lane)}
    texts = [t.get_text() for t in timeline.texts]
    assert "pick green: the arm is blocked on the way down ×3" in texts  # three failures
    assert "block green for 3 s" in texts


@pytest.mark.parametrize("name", ["rearrange", "failing"])
def test_no_text_overlaps_another(name, request):
    fig = run_figure(request.getfixturevalue(name))
    assert overlapping(fig) == []
    assert len(drawn_texts(fig)) > 40


def test_the_title_names_the_run_and_its_outcome(rearrange):
    fig = run_figure(rearrange)
    title = fig.get_suptitle()
    assert "rearrange_heavy" in title and "rlds" in title and "seed 0" in title
    line = f"success: completed in {rearrange.completion_time:.1f} s (simulated)"
    assert line in [t.get_text() for t in fig.texts]


def test_draw_run_writes_the_png(rearrange, tmp_path):
    out = draw_run(rearrange, tmp_path / "figs" / "run.png")
    assert out == tmp_path / "figs" / "run.png"
    with Image.open(out) as png:
        assert png.format == "PNG"
        assert png.size == (round(RUN_SIZE[0] * DPI), round(RUN_SIZE[1] * DPI))


def test_a_record_without_a_trace_is_refused():
    with pytest.raises(ValueError, match="stack_heavy rc seed 3: no trace"):
        run_figure(EpisodeResult("stack_heavy", "rc", 3))
    old = EpisodeResult("stack_heavy", "rc", 3)
    old.trace = {"spans": [], "path": [], "scene": []}
    with pytest.raises(ValueError):
        run_figure(old)
