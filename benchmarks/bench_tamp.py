"""TAMP Solver: initial plan time per problem, warm-start ratio, motion time per subtask.

Run: python benchmarks/bench_tamp.py [--seeds N]
Targets (median over the seeds, motions included): stack <= 0.3 s, stack with the obstruction
<= 0.6 s, rearrange <= 0.6 s, rearrange with the obstruction <= 1.0 s; warm-start replanning
after a slight displacement <= 0.5x the cold time.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from mmrf_cli.components.state_evaluator import StateEvaluator
from mmrf_cli.components.tamp_solver import TampSolver, start_state
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.sim.start import settled_start
from mmrf_cli.sim.world import World

ROOT = Path(__file__).resolve().parent.parent

PROBLEMS = (
    ("stack", "stack_none", False, 0.3),
    ("stack, obstructed", "stack_heavy", True, 0.6),
    ("rearrange", "rearrange_none", False, 0.6),
    ("rearrange, obstructed", "rearrange_heavy", True, 1.0),
)


def measure(scenario, seed, start_events, push=None):
    def shift(world):
        (x, y, z), orn = world.block_pose(push)
        world.set_block_pose(push, (x + 0.03, y - 0.02, z), orn)
        world.run(0.2)

    with World(scenario, seed=seed) as world:
        act = shift if push is not None else None
        numeric = settled_start(world, start_events=start_events, act=act).numeric
    return numeric, StateEvaluator().evaluate(numeric)


def solve(scenario, numeric, logic, seed, previous=()):
    with PlanningWorld(scenario, seed=seed) as pw:
        pw.set_state(numeric)
        solver = TampSolver(scenario, pw, seed=seed)
        return solver.solve(start_state(numeric, logic), logic, previous=previous)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    args = parser.parse_args()
    seeds = range(args.seeds)
    print(f"TAMP Solver, medians over seeds 0-{args.seeds - 1} (search 'optimal', rrtconnect)")
    print(f"{'problem':<24}{'median s':>9}{'max s':>8}{'search s':>9}{'target':>8}  solved")
    motion_ms: list[float] = []
    for label, name, events, target in PROBLEMS:
        scenario = load_scenario(ROOT / "scenarios" / f"{name}.yaml")
        times, searches, solved = [], [], 0
        for seed in seeds:
            numeric, logic = measure(scenario, seed, events)
            result = solve(scenario, numeric, logic, seed)
            solved += bool(result)
            times.append(result.time)
            searches.append(result.search_time)
            motion_ms += [st.motion.planning_time * 1e3 for st in result.plan if st.motion]
        med = float(np.median(times))
        verdict = "ok" if med <= target else "MISSED"
        print(
            f"{label:<24}{med:>9.3f}{max(times):>8.3f}{np.median(searches):>9.3f}"
            f"{target:>8.1f}  {solved}/{len(seeds)} {verdict}"
        )
    scenario = load_scenario(ROOT / "scenarios" / "stack_none.yaml")
    ratios, colds, warms = [], [], []
    for seed in seeds:
        numeric, logic = measure(scenario, seed, False)
        cold = solve(scenario, numeric, logic, seed)
        numeric2, logic2 = measure(scenario, seed, False, push="blue")
        warm = solve(scenario, numeric2, logic2, seed, previous=cold.plan)
        if cold and warm:
            colds.append(cold.time)
            warms.append(warm.time)
            ratios.append(warm.time / cold.time)
    print(
        f"warm start after pushing blue 3.6 cm (stack): cold {np.median(colds):.3f} s, "
        f"warm {np.median(warms):.3f} s, ratio median {np.median(ratios):.2f} "
        f"(target <= 0.5): {'ok' if np.median(ratios) <= 0.5 else 'MISSED'}"
    )
    print(
        f"subtask planning (target, motion, end state) over all plans: median "
        f"{np.median(motion_ms):.1f} ms, p95 {np.percentile(motion_ms, 95):.1f} ms, "
        f"n = {len(motion_ms)}"
    )


if __name__ == "__main__":
    main()
