"""Scale: towers of 8-12 and rearranging 8-16 blocks plan shortest and run to the goal."""

from __future__ import annotations

import pytest
from conftest import SCENARIOS

from mmrf_cli.components.scenario_plan import plan_scenario
from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.episode import Episode
from mmrf_cli.scenario import Clock
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.validation.validator import Validator

SCALE = SCENARIOS / "scale"
#: Scenario -> the shortest initial plan from its layout: one move (4 subtasks) for every block
#: off its goal (all but a tower's base), since each can go straight there.
SHORTEST = {
    "tower_8": 28,
    "tower_10": 36,
    "tower_12": 44,
    "rearrange_8": 32,
    "rearrange_12": 48,
    "rearrange_16": 64,
}


def test_the_scale_folder_holds_exactly_the_catalogue_and_every_file_is_valid():
    assert {p.stem for p in SCALE.glob("*.yaml")} == set(SHORTEST)
    report = Validator().validate([SCALE / f"{name}.yaml" for name in SHORTEST])
    assert report.valid, report.text_lines()


@pytest.mark.parametrize("name", sorted(SHORTEST))
def test_the_initial_plan_is_the_shortest_and_binds(name):
    planned = plan_scenario(load_scenario(SCALE / f"{name}.yaml"), seed=1)
    assert planned.result, planned.result.reason
    assert len(planned.result.plan) == SHORTEST[name]
    assert planned.result.searches == 1


@pytest.mark.slow
@pytest.mark.parametrize("name", ["tower_12", "rearrange_16"])
def test_mmrf_reaches_the_goal_through_the_interference(name):
    """tower_12 loses its top mid-way, rearrange_16 starts with b15 on b0: both still finish."""
    scenario = load_scenario(SCALE / f"{name}.yaml")
    result = Episode(scenario, seed=0, clock=ThinkingClock(Clock.MODEL)).run()
    assert result.success, result.failure_reason
    if name.startswith("tower"):
        # the top taken off goes back on (4 subtasks), and the gripper, which was above the
        # next block when it went, moves there again
        assert result.subtasks_executed == SHORTEST[name] + 5
    else:  # b15, put onto b0, is moved off it first
        assert result.executed.index("pick b15") < result.executed.index("pick b0")
