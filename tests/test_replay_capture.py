"""The capture behind a recording: it only observes (a captured run equals an uncaptured one
under the model clock) and keeps what the recording draws."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import SCENARIOS

from mmrf_cli.errors import MmrfError
from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.episode import Episode
from mmrf_cli.loop.replay_capture import ReplayCapture
from mmrf_cli.scenario import Clock
from mmrf_cli.scenario.loader import load_scenario


def _run(name: str, framework: str, capture: ReplayCapture | None):
    scenario = load_scenario(SCENARIOS / name)
    return Episode(
        scenario, framework=framework, clock=ThinkingClock(Clock.MODEL), watcher=capture
    ).run()


@pytest.mark.parametrize(("name", "framework"), [("cross_place.yaml", "mmrf"),
                                                  ("stack_slight.yaml", "rlds")])
def test_a_captured_run_equals_an_uncaptured_one_event_for_event(name, framework):
    capture = ReplayCapture()
    captured = _run(name, framework, capture)
    plain = _run(name, framework, None)
    assert captured.success and plain.success
    assert [(e.t, e.level, e.detail) for e in captured.events] == [
        (e.t, e.level, e.detail) for e in plain.events
    ]
    assert captured.completion_time == plain.completion_time
    assert len(capture.log().times) > 0


def test_the_capture_samples_the_run_and_keeps_every_plan_and_executed_motion():
    capture = ReplayCapture(rate=10.0)
    result = _run("cross_place.yaml", "mmrf", capture)
    log = capture.log()
    record = result.to_dict()
    # 10 samples per simulated second, over the whole run.
    assert np.all(np.diff(log.times[1:]) == pytest.approx(0.1, abs=1e-6))
    assert log.times[-1] == pytest.approx(result.completion_time, abs=0.11)
    assert log.joints.shape == (len(log.times), 9)
    # The Subtask Planner's work so far: it only grows, to the record's total.
    assert np.all(np.diff(log.busy) >= 0)
    assert 0 < log.busy[-1] <= result.planner_busy
    assert log.blocks == ("red", "green") and log.obstacles == ("hand",)
    # The hand came in and went back: its sampled path covers the scripted reach.
    xs = log.obstacle_poses[:, 0, 0]
    assert xs.min() == pytest.approx(0.64, abs=0.01) and xs[0] == pytest.approx(0.84, abs=1e-3)
    # Green ends on red, as the record says.
    end = {b["name"]: b["end"] for b in record["trace"]["scene"] if b["kind"] == "block"}
    assert np.allclose(log.block_poses[-1, 1, :3], end["green"], atol=2e-3)
    nominal = [m.subtask for m in log.motions if m.plan == "nominal"]
    actual = [m.subtask for m in log.motions if m.plan == "actual"]
    assert nominal == ["move_free green", "pick green", "move_hold green red", "place green red"]
    # One motion per execution: the place was started twice (the guard stopped the first).
    assert actual == [s[3] for s in record["trace"]["spans"] if s[0] == "subtask"]
    held = next(m for m in log.motions if m.subtask == "move_hold green red")
    assert set(held.held) == {"green"} and len(held.held) == len(held.path)


def test_a_rate_out_of_range_is_refused_and_an_empty_capture_says_so():
    with pytest.raises(MmrfError, match=r"1-240 samples per second, got 0\.5"):
        ReplayCapture(rate=0.5)
    with pytest.raises(MmrfError, match="nothing was captured"):
        ReplayCapture().log()
