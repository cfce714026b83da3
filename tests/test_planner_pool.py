"""Worker processes of the Subtask Planner: the same verdicts as in-process planning, dealt the
same way every cycle, a dead worker named."""

from __future__ import annotations

import pytest
from conftest import SCENARIOS

from mmrf_cli.components.state_evaluator import StateEvaluator
from mmrf_cli.components.subtask_planner import SubtaskPlanner
from mmrf_cli.components.tamp_solver import plan_scenario, start_state
from mmrf_cli.errors import MmrfError
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.sim.start import settled_start
from mmrf_cli.sim.world import World

STACK = load_scenario(SCENARIOS / "stack_none.yaml")


@pytest.fixture(scope="module")
def stack():
    made = plan_scenario(STACK)
    assert made.result
    with World(STACK) as world:
        numeric = settled_start(world).numeric
    return made.result.plan, start_state(numeric, StateEvaluator().evaluate(numeric))


def shifted(state, dx):
    (x, y, z), orn = state.poses["yellow"]
    return state.moved("yellow", ((x + dx, y, z), orn))


@pytest.mark.slow
def test_workers_reach_the_verdicts_planning_here_does(stack):
    plan, current = stack
    moved = shifted(current, 0.04)  # every kept path checked again
    verdicts = {}
    for workers in (0, 2):
        with (
            PlanningWorld(STACK) as pw,
            SubtaskPlanner(STACK, pw, workers=workers) as planner,
        ):
            result = planner.cycle(plan, moved)
            assert result, result.reason
            verdicts[workers] = result
    here, there = verdicts[0], verdicts[2]
    assert [st.ref for st in here.plan] == [st.ref for st in there.plan]
    for a, b in zip(here.plan, there.plan, strict=True):
        assert a.params == b.params
        assert a.motion.segments[0].path[0] == pytest.approx(b.motion.segments[0].path[0])
    # The workers did the checks, both of them; the targets were computed here.
    assert len(there.parallel) == 2 and all(w.geometric > 0 for w in there.parallel)
    assert there.work.target == here.work.target and there.work.recheck == 0


@pytest.mark.slow
def test_a_dead_worker_is_named(stack):
    plan, current = stack
    with PlanningWorld(STACK) as pw, SubtaskPlanner(STACK, pw, workers=1) as planner:
        assert planner._pool is not None
        planner._pool._procs[0].kill()
        planner._pool._procs[0].join()
        with pytest.raises(MmrfError, match="worker 0 stopped"):
            planner.cycle(plan, shifted(current, 0.04))
