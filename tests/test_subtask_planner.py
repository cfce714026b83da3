"""Subtask Planner (Algorithm 2): chained end states, kept paths, resampling, infeasibility."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import SCENARIOS

from mmrf_cli.components.scenario_plan import plan_scenario
from mmrf_cli.components.state_evaluator import StateEvaluator
from mmrf_cli.components.subtask_planner import CycleStatus, SubtaskPlanner
from mmrf_cli.components.tamp_solver import read_domain, start_state
from mmrf_cli.core.subtask import PlanState, SubtaskType
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.sim.start import settled_start
from mmrf_cli.sim.world import World
from mmrf_cli.skills.plan_check import check_plan

STACK = load_scenario(SCENARIOS / "stack_none.yaml")
REARRANGE = load_scenario(SCENARIOS / "rearrange_none.yaml")


def measured(scenario):
    with World(scenario) as world:
        numeric = settled_start(world).numeric
    logic = StateEvaluator().evaluate(numeric)
    return numeric, logic, start_state(numeric, logic)


@pytest.fixture(scope="module")
def stack():
    made = plan_scenario(STACK)
    assert made.result
    return made.result.plan, *measured(STACK)


def moved(state: PlanState, block: str, pose) -> PlanState:
    return PlanState({**state.poses, block: pose}, state.q, state.held)


def test_each_start_is_the_end_of_the_one_before_and_the_plan_checks(stack):
    plan, _, logic, current = stack
    with PlanningWorld(STACK) as pw, SubtaskPlanner(STACK, pw) as planner:
        result = planner.cycle(plan, current)
        assert result.status is CycleStatus.FEASIBLE
        assert [str(s) for s in result.plan] == [str(s) for s in plan]
        starts = [current.q, *(st.end.q for st in result.plan[:-1])]
        for st, q0 in zip(result.plan, starts, strict=True):
            assert np.allclose(st.motion.start, q0)
        domain = read_domain(STACK.domain)[1]
        verdict = check_plan(domain, result.plan, logic, STACK.goal, world=pw, start=current)
        assert verdict, verdict.problems


def test_kept_paths_are_reused_and_never_get_longer(stack):
    plan, _, _, current = stack
    with PlanningWorld(STACK) as pw, SubtaskPlanner(STACK, pw) as planner:
        first = planner.cycle(plan, current)
        second = planner.cycle(first.plan, current)
    transits = sum(st.type in (SubtaskType.MOVE_FREE, SubtaskType.MOVE_HOLD) for st in plan)
    assert second.reused_motions >= transits  # all, here: nothing moved between the cycles
    assert second.reused_params == 4  # two grasps, two placements: all kept
    for a, b in zip(first.plan, second.plan, strict=True):
        assert b.motion.length <= a.motion.length + 1e-9


def test_a_moved_block_moves_the_targets_with_it(stack):
    plan, _, _, current = stack
    (x, y, z), orn = current.poses["red"]
    shifted = moved(current, "red", ((x + 0.03, y + 0.02, z), orn))
    with PlanningWorld(STACK) as pw, SubtaskPlanner(STACK, pw) as planner:
        result = planner.cycle(plan, shifted)
    assert result
    place = next(st for st in result.plan if str(st) == "place green red")
    green = np.array(place.end.poses["green"][0])
    assert green[:2] == pytest.approx([x + 0.03, y + 0.02], abs=1e-3)  # object-centric


def test_a_colliding_placement_is_resampled():
    made = plan_scenario(REARRANGE)
    assert made.result
    plan = made.result.plan
    _, _, current = measured(REARRANGE)
    place = next(i for i, st in enumerate(plan) if st.type is SubtaskType.PLACE)
    st = plan[place]
    region, block = st.args[1], st.args[0]
    # Another block dropped exactly where this one was to go.
    target = plan[place].end.poses[block]
    other = next(
        b.name
        for b in REARRANGE.blocks
        if b.name not in (block,) and all(b.name not in s.args for s in plan)
    )  # the unrelated block
    crowded = moved(current, other, target)
    with PlanningWorld(REARRANGE) as pw, SubtaskPlanner(REARRANGE, pw) as planner:
        result = planner.cycle(plan, crowded)
    assert result, result.reason
    new = result.plan[place]
    assert new.params.placement != st.params.placement
    assert new.params.placement.surface == region
    (x, y, _), _ = new.end.poses[block]
    assert REARRANGE.region(region).contains(x, y)
    assert np.hypot(x - target[0][0], y - target[0][1]) >= 0.05


def test_a_block_on_the_target_makes_the_place_infeasible(stack):
    plan, _, _, current = stack
    (x, y, z), orn = current.poses["red"]
    heavy = moved(current, "yellow", ((x, y, z + 0.05), orn))  # yellow onto red
    with PlanningWorld(STACK) as pw, SubtaskPlanner(STACK, pw) as planner:
        result = planner.cycle(plan, heavy)
    assert result.status is CycleStatus.INFEASIBLE
    assert str(plan[result.infeasible]) == "place green red"
    assert result.obstructing == ("yellow",)
    assert "yellow" in result.reason


@pytest.mark.slow
def test_parallel_workers_give_the_same_verdicts(stack):
    plan, _, _, current = stack
    (x, y, z), orn = current.poses["red"]
    heavy = moved(current, "yellow", ((x, y, z + 0.05), orn))
    with PlanningWorld(STACK) as pw, SubtaskPlanner(STACK, pw, workers=2) as planner:
        ok = planner.cycle(plan, current)
        again = planner.cycle(ok.plan, current)
        bad = planner.cycle(plan, heavy)
    assert ok and again.reused_motions >= 4
    for a, b in zip(ok.plan, plan, strict=True):
        assert np.allclose(a.motion.end, b.motion.end, atol=1e-6)
    assert bad.status is CycleStatus.INFEASIBLE
    assert str(plan[bad.infeasible]) == "place green red"
