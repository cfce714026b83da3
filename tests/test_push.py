"""The push subtask (mmrf_cli.skills.push): planned by the real TAMP Solver on
pddl/push_blocks.pddl, executed in physics, the block sliding by friction under the gripper."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from conftest import PDDL_DIR, SCENARIOS

from mmrf_cli.components.robot_controller import RobotController
from mmrf_cli.components.scenario_plan import plan_scenario
from mmrf_cli.components.state_evaluator import StateEvaluator
from mmrf_cli.components.subtask_planner import SubtaskPlanner
from mmrf_cli.core.predicates import Fact
from mmrf_cli.core.subtask import SubtaskType
from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.episode import Episode
from mmrf_cli.pddl.parser import parse
from mmrf_cli.pddl.readiness import check_readiness
from mmrf_cli.scenario import Clock
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.sim.start import settled_start
from mmrf_cli.sim.world import World
from mmrf_cli.skills.push import PUSH_TOLERANCE, swept_blocks

SEEDS = range(5)


@pytest.fixture(scope="module")
def push_none():
    return load_scenario(SCENARIOS / "push_none.yaml")


def test_a_crate_too_large_to_grasp_is_pushed_not_picked(push_none) -> None:
    planned = plan_scenario(push_none)
    assert planned.result, planned.result.reason
    (push,) = planned.result.plan
    assert push.type is SubtaskType.PUSH and str(push) == "push crate left"
    assert push.pre == {Fact("hand-empty"), Fact("on-table", ("crate",))}
    assert push.eff == {Fact("in", ("crate", "left"))}
    kinds = [seg.kind for seg in push.motion.segments]
    assert kinds == ["transit", "approach", "push", "retreat"]


def test_a_push_leaves_the_block_at_its_predicted_end_over_seeds(push_none) -> None:
    """The measured end against chi_end, five seeds (layout jitter, samplers)."""
    errors = []
    for seed in SEEDS:
        planned = plan_scenario(push_none, seed=seed)
        assert planned.result, planned.result.reason
        (push,) = planned.result.plan
        with World(push_none, seed=planned.seed) as world:
            settled_start(world)
            with RobotController(world) as controller:
                result = controller.execute(push)
            predicted = np.asarray(push.end.poses["crate"][0])
            measured = np.asarray(world.block_pose("crate")[0])
            errors.append(float(np.linalg.norm(measured[:2] - predicted[:2])))
            logic = StateEvaluator().evaluate(world.numeric_state())
            if result:
                assert Fact("in", ("crate", "left")) in logic
                assert abs(measured[2] - 0.05) < 0.005  # flat on the table, not tipped
    within = sum(e <= PUSH_TOLERANCE for e in errors)
    assert within >= 4, errors  # a success rate, not one lucky seed
    assert sorted(errors)[len(errors) // 2] < 0.015  # the median within 1.5 cm


def test_a_block_in_the_way_of_the_push_makes_it_infeasible_at_the_motion_level() -> None:
    heavy = load_scenario(SCENARIOS / "push_heavy.yaml")
    planned = plan_scenario(heavy)
    (push,) = [st for st in planned.result.plan if st.type is SubtaskType.PUSH]
    start = push.start
    assert start is not None
    # green where the heavy interference puts it: on the crate's way into the region
    poses = {**start.poses, "green": ((0.45, 0.13, 0.025), (0.0, 0.0, 0.0, 1.0))}
    with PlanningWorld(heavy, seed=0) as pw, SubtaskPlanner(heavy, pw, seed=0) as planner:
        cycle = planner.cycle((push,), replace(start, poses=poses))
    assert not cycle and cycle.infeasible == 0
    assert "green in the way" in cycle.reason

    class Tools:  # the scene's geometry is all swept_blocks reads
        scenario = heavy

    goal = np.asarray(push.end.poses["crate"][0][:2])
    assert swept_blocks(Tools, "crate", replace(start, poses=poses), goal) == ("green",)
    assert swept_blocks(Tools, "crate", start, goal) == ()


@pytest.mark.parametrize("framework", ["mmrf", "rlds"])
@pytest.mark.parametrize("level", ["slight", "middle", "heavy"])
def test_the_push_scenarios_reach_the_goal_at_every_level(level: str, framework: str) -> None:
    scenario = load_scenario(SCENARIOS / f"push_{level}.yaml")
    result = Episode(
        scenario, seed=0, clock=ThinkingClock(Clock.MODEL, 1.0), framework=framework
    ).run()
    assert result.success, result.failure_reason
    pushes = [s for s in result.executed if s == "push crate left"]
    if level == "middle":  # the crate put back: pushed again, no TAMP replan
        assert len(pushes) == 2 and result.tamp_replans == 0
    elif level == "heavy":  # green in the way: moved first, after a TAMP replan
        assert result.tamp_replans == 1 and result.executed[:2] == ["move_free green", "pick green"]
    else:
        assert pushes == ["push crate left"] and result.tamp_replans == 0


def test_the_push_domain_maps_every_action_to_a_subtask_type() -> None:
    domain = parse((PDDL_DIR / "push_blocks.pddl").read_text()).domain
    ready = check_readiness(domain)
    assert ready.ready, ready.findings
    assert ready.actions["push"] == "push"
    assert ready.predicates["graspable"] == "solver"


def test_pushing_the_crate_out_of_the_small_region_clears_the_way_for_green() -> None:
    scenario = load_scenario(SCENARIOS / "push_and_place_none.yaml")
    result = Episode(scenario, seed=0, clock=ThinkingClock(Clock.MODEL, 1.0)).run()
    assert result.success, result.failure_reason
    # The first binding finds the crate in the way of green's place; the TAMP Solver plans
    # the push first (two searches, no replan during execution).
    assert "(2 searches" in result.events[0].detail
    assert result.executed == [
        "push crate left",
        "move_free green",
        "pick green",
        "move_hold green right",
        "place green right",
    ]
