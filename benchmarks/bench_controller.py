"""Robot Controller throughput and tracking on a real plan, for both control modes.

Run: python benchmarks/bench_controller.py [--repeats N] [--seed S] [--scenario NAME]
Plans the scenario once (TAMP Solver), then executes the whole nominal plan subtask by subtask
in a fresh physics world per run, and prints medians over the runs: physics + control steps
per wall second, simulated seconds per wall second, and the max and mean joint tracking
errors. A physics-only line (the world stepped with the arm held by its motors) is the floor
the control loop is measured against.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from mmrf_cli.components.robot_controller import RobotController
from mmrf_cli.components.scenario_plan import plan_scenario
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.sim.kinematics import Kinematics
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.sim.start import settled_start
from mmrf_cli.sim.world import World

SCENARIOS = Path(__file__).resolve().parent.parent / "scenarios"


def physics_only(scenario, seed: int, steps: int) -> float:
    """Steps per wall second of the bare world."""
    with World(scenario, seed=seed) as world:
        settled_start(world)
        t0 = time.perf_counter()
        world.step(steps)
        return steps / (time.perf_counter() - t0)


def execute_plan(scenario, plan, seed: int, mode: str, kinematics: Kinematics) -> dict[str, float]:
    """One run: the whole plan in a fresh world; its figures."""
    with (
        World(scenario, seed=seed) as world,
        RobotController(world, mode=mode, kinematics=kinematics) as controller,
    ):
        settled_start(world)
        steps0, time0 = world.steps, world.time
        t0 = time.perf_counter()
        results = [controller.execute(st) for st in plan]
        wall = time.perf_counter() - t0
        failed = [r.reason for r in results if not r]
        if failed:
            raise SystemExit(f"{mode}: execution failed: {failed}")
        durations = np.array([r.duration for r in results])
        return {
            "steps_per_s": (world.steps - steps0) / wall,
            "realtime": (world.time - time0) / wall,
            "max_error": max(r.max_error for r in results),
            "mean_error": float(np.average([r.mean_error for r in results], weights=durations)),
            "sim_time": world.time - time0,
        }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5, help="runs per mode")
    parser.add_argument("--seed", type=int, default=0, help="world and sampler seed")
    parser.add_argument("--scenario", default="stack_none", help="a scenario in scenarios/")
    args = parser.parse_args()
    scenario = load_scenario(SCENARIOS / f"{args.scenario}.yaml")
    planned = plan_scenario(scenario, seed=args.seed)
    if not planned.result:
        raise SystemExit(f"no plan: {planned.result.reason}")
    plan = planned.result.plan
    print(
        f"Robot Controller on {args.scenario} ({len(plan)} subtasks, speed "
        f"{scenario.robot.speed}), median over {args.repeats} runs, seed {args.seed}"
    )
    floor = [physics_only(scenario, args.seed, 4000) for _ in range(args.repeats)]
    print(f"physics only: {np.median(floor):.0f} steps/s")
    # The episode's planning world lends its kinematics (re-aimed descents), as in a run.
    with PlanningWorld(scenario, seed=args.seed) as pw:
        kin = pw.kinematics
        results = {
            mode: [execute_plan(scenario, plan, args.seed, mode, kin) for _ in range(args.repeats)]
            for mode in ("impedance", "position")
        }
    for mode, runs in results.items():

        def med(key: str, runs: list[dict[str, float]] = runs) -> float:
            return float(np.median([r[key] for r in runs]))

        print(
            f"{mode}: {med('steps_per_s'):.0f} steps/s, {med('realtime'):.1f} simulated s per "
            f"wall s ({med('sim_time'):.2f} s simulated), tracking error max "
            f"{med('max_error'):.2e} rad, mean {med('mean_error'):.2e} rad"
        )


if __name__ == "__main__":
    main()
