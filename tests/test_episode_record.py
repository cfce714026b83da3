"""Episode records: JSON round trip, and the executed path measured from the robot's state."""

from __future__ import annotations

import json
import math

import numpy as np
from conftest import SCENARIOS
from hypothesis import given
from hypothesis import strategies as st

from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.episode import Episode
from mmrf_cli.loop.episode_record import EpisodeResult, Event, PathMeter
from mmrf_cli.scenario import Clock
from mmrf_cli.scenario.loader import load_scenario

seconds = st.floats(0, 1e4, allow_nan=False).map(lambda x: round(x, 3))
records = st.builds(
    EpisodeResult,
    scenario=st.sampled_from(["stack_heavy", "rearrange_slight"]),
    framework=st.sampled_from(["mmrf", "rlds", "rc"]),
    seed=st.integers(0, 10**6),
    success=st.booleans(),
    completion_time=st.none() | seconds,
    failure_reason=st.none() | st.text(max_size=30),
    subtasks_executed=st.integers(0, 100),
    tamp_replans=st.integers(0, 10),
    planning_pause=seconds,
    path_length=st.floats(0, 100).map(lambda x: round(x, 4)),
    ee_path_length=st.floats(0, 100).map(lambda x: round(x, 4)),
    wall_time=seconds,
    initial_planning_time=seconds,
    clock=st.sampled_from(["measured", "model"]),
    executed=st.lists(st.sampled_from(["pick green", "place green red"]), max_size=5),
    events=st.lists(
        st.builds(Event, seconds, st.sampled_from(["tamp", "motion"]), st.text(max_size=20)),
        max_size=4,
    ),
)


@given(records)
def test_a_record_survives_json_and_back(record):
    text = json.dumps(record.to_dict())
    again = EpisodeResult.from_dict(json.loads(text))
    assert again == record
    assert again.to_dict() == record.to_dict()


def test_extra_keys_of_a_campaign_record_are_ignored():
    data = EpisodeResult("s", "mmrf", 3).to_dict() | {"trial": 3, "scenario_digest": "ab"}
    assert EpisodeResult.from_dict(data) == EpisodeResult("s", "mmrf", 3)


def test_the_path_meter_sums_the_distances_between_samples():
    meter = PathMeter()
    q = np.zeros(7)
    for k in range(4):
        meter.add(q + k * np.eye(7)[0] * 0.5, np.array([0.1 * k, 0.0, 0.0]))
    assert math.isclose(meter.joint, 1.5) and math.isclose(meter.grasp_point, 0.3)


def test_the_executed_path_is_at_least_the_way_the_blocks_travel():
    """The grasp point carries green to red and blue to green: it travels at least that far."""
    scenario = load_scenario(SCENARIOS / "stack_none.yaml")
    result = Episode(scenario, seed=0, clock=ThinkingClock(Clock.MODEL)).run()
    assert result.success
    xy = {b.name: np.array(b.position) for b in scenario.blocks}
    carried = np.linalg.norm(xy["green"] - xy["red"]) + np.linalg.norm(xy["blue"] - xy["red"])
    assert carried < result.ee_path_length < 5 * carried
    assert result.path_length > 1.0  # [rad] eight subtasks of real motion
