"""The stack_none plan and its measured start, shared by the Subtask Planner's tests (a pytest
plugin: ``conftest.pytest_plugins``)."""

from __future__ import annotations

import pytest
from conftest import SCENARIOS

from mmrf_cli.components.scenario_plan import plan_scenario
from mmrf_cli.components.state_evaluator import StateEvaluator
from mmrf_cli.components.tamp_solver import start_state
from mmrf_cli.core.subtask import PlanState
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.sim.start import settled_start
from mmrf_cli.sim.world import World

STACK = load_scenario(SCENARIOS / "stack_none.yaml")


@pytest.fixture(scope="module")
def planned_stack():
    """(plan, chi_curr): stack_none's TAMP plan and the measured start it was made from."""
    made = plan_scenario(STACK)
    assert made.result
    with World(STACK) as world:
        numeric = settled_start(world).numeric
    return made.result.plan, start_state(numeric, StateEvaluator().evaluate(numeric))


def shifted(state: PlanState, block: str, dx: float) -> PlanState:
    """``state`` with ``block`` moved by ``dx`` [m] along x."""
    (x, y, z), orn = state.poses[block]
    return state.moved(block, ((x + dx, y, z), orn))
