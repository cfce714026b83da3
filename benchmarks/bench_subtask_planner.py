"""Subtask Planner: re-verification of a stack plan's remaining subtasks, cycles per second,
without workers and with two.

Run: python benchmarks/bench_subtask_planner.py [--cycles N] [--seed S] [--json FILE]
Modes: a static scene (every verdict kept); yellow, which no subtask touches, moved 5 mm every
cycle (every kept path checked again); every motion planned afresh (no prior motions, a new
scene every cycle).
Targets: >= 10 Hz with 2 workers when paths are checked again; 2 workers >= 1.6x the rate of
none when every motion is planned afresh (issue 10).
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np
from bench_json import add_json_option, write_json

from mmrf_cli.components.scenario_plan import plan_scenario
from mmrf_cli.components.state_evaluator import StateEvaluator
from mmrf_cli.components.subtask_planner import SubtaskPlanner
from mmrf_cli.components.tamp_solver import start_state
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.sim.start import settled_start
from mmrf_cli.sim.world import World

ROOT = Path(__file__).resolve().parent.parent
MOVING_HZ = 10.0  # target: cycles per second with 2 workers when kept paths are checked again
FRESH_GAIN = 1.6  # target: 2 workers / none when every motion is planned afresh


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cycles", type=int, default=20)
    parser.add_argument("--seed", type=int, default=0)
    add_json_option(parser)
    args = parser.parse_args()
    started = time.perf_counter()
    scenario = load_scenario(ROOT / "scenarios" / "stack_none.yaml")
    made = plan_scenario(scenario, seed=args.seed)
    plan = made.result.plan
    with World(scenario, seed=args.seed) as world:
        numeric = settled_start(world).numeric
    current = start_state(numeric, StateEvaluator().evaluate(numeric))
    print(f"stack_none, {len(plan)} subtasks, seed {args.seed}, median over {args.cycles} cycles")
    modes = {
        "static": "static scene (verdicts kept)",
        "moving": "yellow moved 5 mm every cycle (kept paths checked again)",
        "fresh": "every motion planned afresh",
    }
    rates: dict[tuple[str, int], float] = {}
    rows: list[dict[str, Any]] = []
    for mode, label in modes.items():
        print(label + ":")
        for workers in (0, 2):
            with (
                PlanningWorld(scenario, seed=args.seed) as pw,
                SubtaskPlanner(scenario, pw, seed=args.seed, workers=workers) as planner,
            ):
                chain = planner.cycle(plan, current).plan  # warm-up
                # A cycle that keeps every verdict sends nothing to the workers: one that plans
                # every motion afresh makes them start and load their worlds before the timing.
                (x, y, z), orn = current.poses["yellow"]
                planner.cycle(
                    tuple(replace(st, motion=None, start=None) for st in chain),
                    current.moved("yellow", ((x - 0.005, y, z), orn)),
                )
                times = []
                for k in range(args.cycles):
                    state = current
                    if mode != "static":
                        (x, y, z), orn = current.poses["yellow"]
                        state = current.moved("yellow", ((x + 0.005 * (k + 1), y, z), orn))
                    todo = chain
                    if mode == "fresh":
                        todo = tuple(replace(st, motion=None, start=None) for st in chain)
                    t0 = time.perf_counter()
                    result = planner.cycle(todo, state)
                    times.append(time.perf_counter() - t0)
                    chain = result.plan
            med = float(np.median(times))
            rates[(mode, workers)] = 1 / med
            name = "sequential" if workers == 0 else f"{workers} workers"
            w = result.work
            print(
                f"  {name:<11} {med * 1e3:6.1f} ms/cycle = {1 / med:6.1f} Hz; feasible "
                f"{bool(result)}; work here: {w.search} searches, {w.recheck} re-checks, "
                f"{w.kept} kept"
            )
            rows.append(
                {
                    "mode": mode,
                    "workers": workers,
                    "median_ms": med * 1e3,
                    "rate_hz": 1 / med,
                    "feasible": bool(result),
                    "searches": w.search,
                    "rechecks": w.recheck,
                    "kept": w.kept,
                }
            )
    gains: dict[str, float] = {}
    for mode in ("moving", "fresh"):
        gains[mode] = rates[(mode, 2)] / rates[(mode, 0)]
        target = f" (target >= {FRESH_GAIN:g}x)" if mode == "fresh" else ""
        print(f"{mode}: 2 workers / none = {gains[mode]:.2f}x{target}")
    results = {
        "scenario": scenario.name,
        "subtasks": len(plan),
        "seed": args.seed,
        "cycles": args.cycles,
        "modes": rows,
        "gain_moving": gains["moving"],
        "gain_fresh": gains["fresh"],
        "targets": [
            {
                "name": "moving, 2 workers [Hz]",
                "target": MOVING_HZ,
                "value": rates[("moving", 2)],
                "met": rates[("moving", 2)] >= MOVING_HZ,
            },
            {
                "name": "fresh, 2 workers / none",
                "target": FRESH_GAIN,
                "value": gains["fresh"],
                "met": gains["fresh"] >= FRESH_GAIN,
            },
        ],
    }
    write_json(args.json, results, started)


if __name__ == "__main__":
    main()
