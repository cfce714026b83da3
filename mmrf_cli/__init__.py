"""mmrf: the Modular Multi-Level Replanning TAMP Framework (Lin et al., RA-L 2024) in PyBullet.

The public API, by layer (each name is imported on first use, so ``import mmrf_cli`` stays
light; ``docs/architecture.md`` maps the paper to the modules)::

    from mmrf_cli import load_scenario, Episode
    result = Episode(load_scenario("scenarios/stack_heavy.yaml"), framework="mmrf").run()
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

#: Public name -> the module that defines it.
_EXPORTS: dict[str, str] = {
    # errors
    "MmrfError": "mmrf_cli.errors",
    "ScenarioError": "mmrf_cli.errors",
    "PddlError": "mmrf_cli.errors",
    "UnknownNameError": "mmrf_cli.errors",
    # core types
    "Fact": "mmrf_cli.core.predicates",
    "Subtask": "mmrf_cli.core.subtask",
    "SubtaskType": "mmrf_cli.core.subtask",
    "PlanState": "mmrf_cli.core.subtask",
    "Grasp": "mmrf_cli.core.subtask",
    "NumericState": "mmrf_cli.core.state",
    # scenarios
    "Scenario": "mmrf_cli.scenario.records",
    "load_scenario": "mmrf_cli.scenario.loader",
    "parse_scenario": "mmrf_cli.scenario.loader",
    "dump_scenario": "mmrf_cli.scenario.dump",
    # the simulation
    "World": "mmrf_cli.sim.world",
    "PlanningWorld": "mmrf_cli.sim.planning_world",
    "settled_start": "mmrf_cli.sim.start",
    # planning layers
    "MotionPlanner": "mmrf_cli.motion.motion_planner",
    "PLANNERS": "mmrf_cli.motion.planners",
    "SEARCHES": "mmrf_cli.logic.symbolic",
    "SKILLS": "mmrf_cli.skills.registry",
    "check_plan": "mmrf_cli.skills.plan_check",
    # the five components
    "TampSolver": "mmrf_cli.components.tamp_solver",
    "plan_scenario": "mmrf_cli.components.scenario_plan",
    "SubtaskScheduler": "mmrf_cli.components.subtask_scheduler",
    "SCHEDULERS": "mmrf_cli.components.subtask_scheduler",
    "SubtaskPlanner": "mmrf_cli.components.subtask_planner",
    "RobotController": "mmrf_cli.components.robot_controller",
    "StateEvaluator": "mmrf_cli.components.state_evaluator",
    # the loop and the experiments
    "Episode": "mmrf_cli.loop.episode",
    "EpisodeResult": "mmrf_cli.loop.episode_record",
    "FRAMEWORKS": "mmrf_cli.loop.frameworks",
    "ThinkingClock": "mmrf_cli.loop.clock",
    "Campaign": "mmrf_cli.experiments.campaign",
    "run_campaign": "mmrf_cli.experiments.campaign",
    "summarize": "mmrf_cli.experiments.results_table",
    # validation
    "Validator": "mmrf_cli.validation.validator",
}

__all__ = ["__version__", *sorted(_EXPORTS)]


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'mmrf_cli' has no attribute {name!r}")
    value = getattr(importlib.import_module(module), name)
    globals()[name] = value  # later look-ups skip this function
    return value


def __dir__() -> list[str]:
    return list(__all__)
