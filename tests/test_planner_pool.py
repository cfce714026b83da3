"""Worker processes of the Subtask Planner: the same verdicts as in-process planning, dealt the
same way every cycle, a dead worker named."""

from __future__ import annotations

import pytest
from stack_plan import STACK, shifted

from mmrf_cli.components.subtask_planner import SubtaskPlanner
from mmrf_cli.errors import MmrfError
from mmrf_cli.sim.planning_world import PlanningWorld


@pytest.mark.slow
def test_workers_reach_the_verdicts_planning_here_does(planned_stack):
    plan, current = planned_stack
    moved = shifted(current, "yellow", 0.04)  # every kept path checked again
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
def test_a_dead_worker_is_named(planned_stack):
    plan, current = planned_stack
    with PlanningWorld(STACK) as pw, SubtaskPlanner(STACK, pw, workers=1) as planner:
        assert planner._pool is not None
        planner._pool._procs[0].kill()
        planner._pool._procs[0].join()
        with pytest.raises(MmrfError, match="worker 0 stopped"):
            planner.cycle(plan, shifted(current, "yellow", 0.04))
