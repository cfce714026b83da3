"""A nominal plan for a scenario from its file (``mmrf plan``): the world built, its start
measured (the ``when: start`` interference applied if asked) and the TAMP Solver run on it."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from mmrf_cli.components.state_evaluator import StateEvaluator
from mmrf_cli.components.tamp_solver import TampResult, TampSolver, start_state
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.sim.start import settled_start
from mmrf_cli.sim.world import World

if TYPE_CHECKING:
    from mmrf_cli.core.predicates import Fact
    from mmrf_cli.scenario import Scenario


@dataclass(frozen=True, eq=False)
class ScenarioPlan:
    """A nominal plan made for a scenario from its measured start.

    Attributes:
        result: the solver's result.
        logic: the logic state it planned from.
        events: descriptions of the interference applied before planning.
        seed: the seed of the world (layout jitter, noise) and of the samplers.
    """

    result: TampResult
    logic: frozenset[Fact]
    events: tuple[str, ...]
    seed: int


def plan_scenario(
    scenario: Scenario,
    *,
    seed: int | None = None,
    search: str = "optimal",
    planner: str = "rrtconnect",
    start_events: bool = False,
    budget: float | None = None,
) -> ScenarioPlan:
    """Builds the scenario's world, measures its start state and plans from it.

    Args:
        scenario: the scenario.
        seed: world and sampler seed (default: the scenario's).
        search: Fast Downward configuration.
        planner: OMPL planner.
        start_events: apply the ``when: start`` interference before planning (so the plan
            sees, e.g., stack_heavy's yellow block on red).
        budget: the solve's wall-clock limit [s] (default: the scenario's ``limits.planning``).
    """
    seed = scenario.seed if seed is None else seed
    with World(scenario, seed=seed) as world:
        start = settled_start(world, start_events=start_events)
    numeric = start.numeric
    logic = StateEvaluator().evaluate(numeric)
    with PlanningWorld(scenario, seed=seed) as pw:
        pw.set_state(numeric)
        solver = TampSolver(scenario, pw, search=search, planner=planner, seed=seed)
        result = solver.solve(
            start_state(numeric, logic), logic,
            budget=scenario.limits.planning if budget is None else budget,
        )
    return ScenarioPlan(result, logic, start.events, seed)
