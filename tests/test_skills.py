"""Skills: f_target and pi_n of each subtask type, in a real planning world."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import SCENARIOS

from mmrf_cli.components.scenario_plan import plan_scenario
from mmrf_cli.core.subtask import GripperCommand
from mmrf_cli.motion.motion_planner import MotionPlanner
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.skills.skill import APPROACH
from mmrf_cli.skills.skill_result import SkillStatus, Target
from mmrf_cli.skills.skill_set import Skills

SCENARIO = load_scenario(SCENARIOS / "stack_none.yaml")


@pytest.fixture(scope="module")
def nominal():
    made = plan_scenario(SCENARIO)
    assert made.result
    return made.result.plan


@pytest.fixture()
def skills():
    with PlanningWorld(SCENARIO) as world:
        yield Skills(SCENARIO, world, MotionPlanner(world))


def start_of(plan, i, first):
    return first if i == 0 else plan[i - 1].end


def test_replanning_the_nominal_chain_gives_the_same_end_states(nominal, skills):
    first = nominal[0].end  # state after move_free green: only q differs from the start
    for i, st in enumerate(nominal[1:], 1):
        start = start_of(nominal, i, first)
        target = skills.target(st, start)
        assert isinstance(target, Target)
        for name, (pos, _) in target.end.poses.items():
            assert np.allclose(pos, st.end.poses[name][0], atol=1e-4), (str(st), name)
        result = skills.motion(st, start, target)
        assert result, result.reason


def test_pick_goes_down_closes_and_returns_holding(nominal, skills):
    pick = nominal[1]
    result = skills.plan(pick, nominal[0].end)
    assert result
    down, up = result.motion.segments
    assert down.gripper is GripperCommand.CLOSE and down.held is None
    assert up.held is not None and up.held.block == "green"
    assert np.allclose(up.path[-1], nominal[0].end.q)  # back along its descent
    assert result.end.held.block == "green"
    # carried block rose with the gripper by the approach height
    z0 = SCENARIO.start_positions()["green"][2]
    assert result.end.poses["green"][0][2] == pytest.approx(z0 + APPROACH, abs=0.01)


def test_previous_motion_is_reused_while_valid_and_replanned_when_blocked(nominal, skills):
    move = nominal[4]  # move_free blue, from above green on red
    start = nominal[3].end
    again = skills.plan(move, start, previous=move.motion)
    assert again and again.reused
    # A block put across the old path: it is not reused.
    path = move.motion.segments[0].path
    mid = skills.world.kinematics.fk(path[len(path) // 2] * 0.5 + path[-1] * 0.5)[0]
    blocked = {
        **start.poses,
        "yellow": ((float(mid[0]), float(mid[1]), float(mid[2])), (0, 0, 0, 1)),
    }
    from mmrf_cli.core.subtask import PlanState

    changed = PlanState(blocked, start.q, start.held)
    result = skills.plan(move, changed, previous=move.motion)
    assert not result.reused


def test_a_block_on_the_target_is_named(nominal, skills):
    place = nominal[3]  # place green red
    start = nominal[2].end
    rx, ry, rz = start.poses["red"][0]
    crowded = {**start.poses, "yellow": ((rx, ry, rz + 0.05), (0, 0, 0, 1))}
    from mmrf_cli.core.subtask import PlanState

    result = skills.plan(place, PlanState(crowded, start.q, start.held))
    assert result.status is SkillStatus.OBSTRUCTED
    assert result.obstructing == ("yellow",)
    assert "place green red" in result.reason and "yellow" in result.reason


def test_a_subtask_that_does_not_fit_its_start_is_invalid(nominal, skills):
    place = nominal[3]
    result = skills.plan(place, nominal[0].end)  # nothing held yet
    assert result.status is SkillStatus.INVALID
    assert "holds nothing" in result.reason


def test_an_approach_keeps_the_elbow_its_prior_version_ended_at(nominal, skills):
    # The binder may have chosen another elbow for a move_free than IK's nearest one, so that
    # the pick's descent from there is clear; verified again alone (RLDS), the move_free must
    # end there too, not where IK from its start lands.
    from dataclasses import replace

    from mmrf_cli.core.panda import HOME_Q

    move_free = nominal[0]
    assert move_free.type.value == "move_free"
    start = replace(move_free.end, q=tuple(map(float, HOME_Q)))  # only q differs
    nearest = skills.target(replace(move_free, end=None), start)
    assert isinstance(nearest, Target)
    q = np.asarray(nearest.q)
    pose, grasp = start.poses[move_free.args[0]], move_free.params.grasp
    other = None
    for d1, d3 in ((0.0, 1.2), (0.0, -1.2), (0.6, -1.8), (-0.6, 1.8)):
        seed = tuple(q + np.array([d1, 0.0, d3, 0.0, 0.0, 0.0, 0.0]))
        found, _ = skills.ik_above(pose, grasp, APPROACH, seed)
        if found is not None and np.max(np.abs(found - q)) > 0.5:
            other = found
            break
    assert other is not None, "no second elbow above the block: pick another seed"
    prior = replace(move_free, end=replace(start, q=tuple(map(float, other))))
    kept = skills.target(prior, start)
    assert isinstance(kept, Target)
    assert np.max(np.abs(np.asarray(kept.q) - other)) < 1e-3

