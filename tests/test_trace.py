"""The run's trace (mmrf_cli.loop.trace): its timeline lanes, path samples and scene, on its own
and as a real episode records it."""

from __future__ import annotations

import itertools
import json

import pytest
from conftest import SCENARIOS

from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.episode import Episode
from mmrf_cli.loop.trace import LANES, PATH_PERIOD, SceneBox, Span, Trace
from mmrf_cli.scenario import Clock
from mmrf_cli.scenario.loader import load_scenario


def test_contiguous_spans_of_one_lane_and_label_join_and_others_do_not() -> None:
    trace = Trace()
    trace.span("hold", 0.0, 0.25)
    trace.span("hold", 0.25, 0.5)  # the next 0.25 s piece of one wait
    trace.span("hold", 0.5, 0.75, "guard stop")  # another reason
    trace.span("subtask", 0.75, 2.0, "pick red")
    trace.span("hold", 2.0, 2.25, "guard stop")  # not contiguous with the last hold
    assert trace.spans == [
        Span("hold", 0.0, 0.5, ""),
        Span("hold", 0.5, 0.75, "guard stop"),
        Span("subtask", 0.75, 2.0, "pick red"),
        Span("hold", 2.0, 2.25, "guard stop"),
    ]
    with pytest.raises(ValueError, match="unknown lane 'nap'; lanes: subtask"):
        trace.span("nap", 0.0, 1.0)


def test_the_path_is_sampled_once_per_period() -> None:
    trace = Trace()
    for k in range(241):  # one second of physics at 240 Hz
        trace.sample(k / 240, (0.4, 0.0, 0.1 + k / 2400))
    times = [p[0] for p in trace.path]
    assert len(times) == round(1 / PATH_PERIOD) + 1
    assert all(b - a >= PATH_PERIOD - 1e-9 for a, b in itertools.pairwise(times))


def test_an_obstacle_path_gains_a_sample_only_where_it_moved() -> None:
    trace = Trace()
    for k in range(11):  # two seconds: still for one, then 0.3 m/s along x
        t = k * PATH_PERIOD
        assert trace.obstacles_due(t)
        x = 0.6 - 0.3 * max(0.0, t - 1.0)
        trace.sample_obstacles(t, {"hand": (x, 0.0, 0.2), "wall": (0.3, 0.3, 0.1)})
        assert not trace.obstacles_due(t + PATH_PERIOD / 2)
    assert len(trace.obstacles["wall"]) == 1
    assert [round(p[1], 3) for p in trace.obstacles["hand"]] == [
        0.6, 0.54, 0.48, 0.42, 0.36, 0.3
    ]
    back = Trace.from_dict(json.loads(json.dumps(trace.to_dict())))
    assert back.obstacles == {n: [tuple(round(v, 3) for v in p) for p in path]
                              for n, path in trace.obstacles.items()}
    assert "obstacles" not in Trace().to_dict()  # a scene without obstacles adds no key


def test_the_dict_form_round_trips_through_json() -> None:
    trace = Trace()
    trace.span("subtask", 0.0, 1.23456, "move_free red")
    trace.moment("interference", 3.0, "put yellow on red")
    trace.sample(0.0, (0.41234, -0.2, 0.3))
    trace.scene = [SceneBox("red", "block", (0.5, -0.2, 0.025), (0.05,) * 3, 0.0, (1, 0, 0, 1))]
    back = Trace.from_dict(json.loads(json.dumps(trace.to_dict())))
    assert back.spans == [
        Span("subtask", 0.0, 1.235, "move_free red"),
        Span("interference", 3.0, 3.0, "put yellow on red"),
    ]
    assert back.path == [(0.0, 0.412, -0.2, 0.3)]
    assert back.scene[0].name == "red" and back.scene[0].end is None
    assert Trace.from_dict({}).spans == []  # a record from before traces


def test_a_heavy_stack_run_traces_its_wait_replan_subtasks_and_scene() -> None:
    scenario = load_scenario(SCENARIOS / "stack_heavy.yaml")
    result = Episode(scenario, seed=0, clock=ThinkingClock(Clock.MODEL, 1.0)).run()
    assert result.success, result.failure_reason
    trace = Trace.from_dict(result.trace)
    lanes = {s.lane for s in trace.spans}
    assert lanes <= set(LANES) and {"subtask", "replan", "interference"} <= lanes
    assert trace.spans[0] == Span("interference", 0.0, 0.0, "put yellow on red")
    executed = [s.label for s in trace.spans if s.lane == "subtask"]
    assert executed == result.executed
    subtasks = [s for s in trace.spans if s.lane == "subtask"]
    assert subtasks[-1].end == pytest.approx(result.completion_time, abs=1e-3)
    # The heavy fault is found before execution: the robot waits, then the TAMP Solver replans.
    replan = next(s for s in trace.spans if s.lane == "replan")
    assert replan.end <= subtasks[0].start
    assert trace.path and all(0 <= t <= result.completion_time for t, *_ in trace.path)
    kinds = {b.name: b for b in trace.scene}
    assert {"red", "green", "blue", "yellow"} <= set(kinds)
    # Blue ends on green on red: the top of a tower of three 5 cm blocks.
    assert kinds["blue"].end[2] == pytest.approx(0.125, abs=0.01)
    assert len(json.dumps(result.trace)) < 20_000  # the stated budget for a paper scenario
