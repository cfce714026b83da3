"""The skill registry: one skill per subtask type, and the rules each type declares."""

from __future__ import annotations

from dataclasses import replace

import pytest
from conftest import SCENARIOS

from mmrf_cli.components.robot_controller import RobotController
from mmrf_cli.components.scenario_plan import plan_scenario
from mmrf_cli.core.subtask import Motion, SubtaskType
from mmrf_cli.errors import MmrfError
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.sim.world import World
from mmrf_cli.skills.registry import SKILLS, skill_of

SCENARIO = load_scenario(SCENARIOS / "stack_none.yaml")


def test_every_subtask_type_has_exactly_its_own_skill():
    assert set(SKILLS) == set(SubtaskType)
    for kind, skill in SKILLS.items():
        assert skill.type is kind


@pytest.mark.parametrize(
    ("kind", "holding", "holds_after", "transit"),
    [
        (SubtaskType.MOVE_FREE, False, False, True),
        (SubtaskType.PICK, False, True, False),
        (SubtaskType.MOVE_HOLD, True, True, True),
        (SubtaskType.PLACE, True, False, False),
    ],
)
def test_each_type_declares_what_it_holds_and_how_it_moves(kind, holding, holds_after, transit):
    skill = SKILLS[kind]
    assert (skill.holding, skill.holds_after, skill.transit) == (holding, holds_after, transit)
    assert skill.grasps == (kind is SubtaskType.PICK)
    assert skill.releases == (kind is SubtaskType.PLACE)


def test_a_pick_or_place_whose_motion_is_not_down_and_up_is_refused_before_it_moves():
    made = plan_scenario(SCENARIO)
    assert made.result
    pick = next(st for st in made.result.plan if st.type is SubtaskType.PICK)
    assert skill_of(pick).check_executable(pick) == ""
    three = replace(pick, motion=Motion((*pick.motion.segments, pick.motion.segments[-1])))
    with World(SCENARIO) as world, RobotController(world) as controller:
        with pytest.raises(MmrfError, match="a descent and an ascent, got 3 segments"):
            controller.start(three)
        assert not controller.busy
