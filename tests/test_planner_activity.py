"""The Subtask Planner's own timeline: verdicts known once their price has elapsed, idle on an
unchanged input, the paper's rule against the prefix ablation."""

from __future__ import annotations

import pytest
from conftest import SCENARIOS

from mmrf_cli.components.state_evaluator import StateEvaluator
from mmrf_cli.components.subtask_planner import SubtaskPlanner
from mmrf_cli.components.tamp_solver import plan_scenario, start_state
from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.planner_activity import PlannerActivity
from mmrf_cli.scenario import Clock
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.sim.start import settled_start
from mmrf_cli.sim.world import World

STACK = load_scenario(SCENARIOS / "stack_none.yaml")
#: A slow computer, so that every price is well above a physics step.
CLOCK = ThinkingClock(Clock.MODEL, 30.0)


@pytest.fixture(scope="module")
def stack():
    made = plan_scenario(STACK)
    assert made.result
    with World(STACK) as world:
        numeric = settled_start(world).numeric
    current = start_state(numeric, StateEvaluator().evaluate(numeric))
    return made.result.plan, current


@pytest.fixture
def activity():
    with PlanningWorld(STACK) as pw, SubtaskPlanner(STACK, pw) as planner:
        yield PlannerActivity(planner, CLOCK, optimize=False, recheck=2.0)


def shifted(state, block, dx):
    (x, y, z), orn = state.poses[block]
    return state.moved(block, ((x + dx, y, z), orn))


def test_a_verdict_is_known_only_once_its_price_has_elapsed(stack, activity):
    plan, current = stack
    moved = shifted(current, "yellow", 0.04)  # beyond the tolerance: every subtask checked
    activity.want(plan, moved, 0.0)
    assert activity.usable(plan, moved, 0.0, prefix=False) is None
    ready = activity.next_ready
    assert ready is not None and ready > 0.1
    assert activity.usable(plan, moved, ready - 0.01, prefix=False) is None
    verdict = activity.usable(plan, moved, ready, prefix=False)
    assert verdict and [st.ref for st in verdict.plan] == [st.ref for st in plan]
    assert activity.busy == pytest.approx(ready)


def test_an_unchanged_input_costs_nothing(stack, activity):
    plan, current = stack
    activity.want(plan, current, 0.0)
    activity.poll(100.0)
    cycles, busy = activity.cycles, activity.busy
    # The same state within the tolerances: no cycle at all, the verdict stands.
    again = shifted(current, "yellow", 0.001)
    activity.want(plan, again, 200.0)
    assert activity.usable(plan, again, 200.0, prefix=False)
    assert (activity.cycles, activity.busy) == (cycles, busy)


def test_the_initial_plan_is_verified_for_free_from_the_state_it_was_made_from(stack, activity):
    plan, current = stack
    activity.want(plan, current, 0.0)
    activity.poll(1.0)
    work = activity.work
    assert work.kept == len(plan) and work.geometric == 0


def test_the_prefix_rule_starts_once_the_first_motion_is_verified(stack, activity):
    plan, current = stack
    moved = shifted(current, "yellow", 0.04)
    activity.want(plan, moved, 0.0)
    run = activity.running
    assert run is not None and 0 < run.first_ready < run.ready
    assert activity.usable(plan, moved, run.first_ready, prefix=False) is None
    early = activity.usable(plan, moved, run.first_ready, prefix=True)
    assert early is not None and early.plan[0].ref == plan[0].ref


def test_a_new_nominal_plan_drops_what_the_planner_was_doing(stack, activity):
    plan, current = stack
    activity.want(plan, shifted(current, "yellow", 0.04), 0.0)
    activity.reset(plan, 0.5)
    assert activity.running is None and activity.latest is None
