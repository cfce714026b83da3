"""Subtask Planner: re-verification of a stack plan's remaining subtasks, cycles per second.

Run: python benchmarks/bench_subtask_planner.py [--cycles N]
Target: >= 10 Hz with 2 worker processes.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from mmrf_cli.components.state_evaluator import StateEvaluator
from mmrf_cli.components.subtask_planner import SubtaskPlanner
from mmrf_cli.components.tamp_solver import plan_scenario, start_state
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.sim.start import settled_start
from mmrf_cli.sim.world import World

ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cycles", type=int, default=20)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    scenario = load_scenario(ROOT / "scenarios" / "stack_none.yaml")
    made = plan_scenario(scenario, seed=args.seed)
    plan = made.result.plan
    with World(scenario, seed=args.seed) as world:
        numeric = settled_start(world).numeric
    current = start_state(numeric, StateEvaluator().evaluate(numeric))
    print(f"stack_none, {len(plan)} subtasks, seed {args.seed}, median over {args.cycles} cycles")
    for moving in (False, True):
        print(
            "scene moving a little every cycle (every motion checked again):"
            if moving
            else "static scene (verdicts remembered between cycles):"
        )
        for workers in (0, 2):
            with (
                PlanningWorld(scenario, seed=args.seed) as pw,
                SubtaskPlanner(scenario, pw, seed=args.seed, workers=workers) as planner,
            ):
                chain = planner.cycle(plan, current).plan  # warm-up (and worker start-up)
                times = []
                for k in range(args.cycles):
                    state = current
                    if moving:  # yellow, which no subtask touches, shifts by 0.2 mm
                        (x, y, z), orn = current.poses["yellow"]
                        state = current.moved("yellow", ((x + 2e-4 * (k + 1), y, z), orn))
                    t0 = time.perf_counter()
                    result = planner.cycle(chain, state)
                    times.append(time.perf_counter() - t0)
                    chain = result.plan
            med = float(np.median(times))
            label = "sequential" if workers == 0 else f"{workers} workers"
            target = " (target >= 10 Hz)" if workers == 2 and moving else ""
            print(
                f"  {label:<11} {med * 1e3:6.1f} ms/cycle = {1 / med:6.1f} Hz{target}; "
                f"kept motions {result.reused_motions}, feasible {bool(result)}"
            )


if __name__ == "__main__":
    main()
