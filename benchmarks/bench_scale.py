"""Initial plans at scale: towers of 3-12 and rearranging 4-16 blocks, and the paper's stack.

Run: python benchmarks/bench_scale.py [--seeds N] [--towers 3,4,...] [--rearranges 4,...]

Per size: the median over the seeds of the initial plan's time (the TAMP Solver's solve, as
``mmrf plan`` reports it: symbolic search, binding, motions, plan check; not the world's
set-up), its symbolic search time, and its length against the
shortest. The shortest is known: every block but the tower's base, or every block of a
rearrangement, starts off its goal and needs one move of 4 subtasks (move_free, pick, move_hold,
place), and these layouts let each block go straight to its goal, so 4 (N - 1) and 4 N are
both lower bounds and reached. Then the exponent of plan time against N fitted on log-log for
the towers. The layouts are ``scale_layouts.py``'s, without interference.

Targets: tower 12 <= 3 s, rearrange 16 <= 3 s, plan length the shortest, the paper's stack
(scenarios/stack_none.yaml) <= 0.15 s, growth exponent for towers <= 2.
"""

from __future__ import annotations

import argparse
import statistics
from pathlib import Path

import numpy as np
from scale_layouts import rearrange, tower

from mmrf_cli.components.scenario_plan import plan_scenario
from mmrf_cli.scenario.loader import load_scenario, parse_scenario

ROOT = Path(__file__).resolve().parent.parent


def sizes(text: str) -> list[int]:
    return [int(n) for n in text.split(",") if n]


def measure(scenario, seeds) -> tuple[float, float, int, int]:
    """(median plan time, median search time, plan length of seed 0, solved seeds)."""
    times, searches, length, solved = [], [], -1, 0
    for seed in seeds:
        result = plan_scenario(scenario, seed=seed).result  # timed inside: the solve only
        times.append(result.time)
        searches.append(result.search_time)
        solved += bool(result)
        if seed == seeds[0]:
            length = len(result.plan) if result else -1
    return statistics.median(times), statistics.median(searches), length, solved


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--towers", type=sizes, default=list(range(3, 13)))
    ap.add_argument("--rearranges", type=sizes, default=[4, 6, 8, 10, 12, 14, 16])
    args = ap.parse_args()
    seeds = list(range(args.seeds))
    print(f"initial plans, medians over seeds 0-{args.seeds - 1} (search 'optimal')")
    print(f"{'problem':<16}{'plan s':>8}{'search s':>10}{'length':>8}{'shortest':>10}  solved")
    stack = load_scenario(ROOT / "scenarios" / "stack_none.yaml")
    t, s, n_plan, ok = measure(stack, seeds)
    print(f"{'paper stack':<16}{t:>8.3f}{s:>10.3f}{n_plan:>8}{8:>10}  {ok}/{len(seeds)}")
    tower_times = []
    for kind, ns, text, shortest in (
        ("tower", args.towers, tower, lambda n: 4 * (n - 1)),
        ("rearrange", args.rearranges, rearrange, lambda n: 4 * n),
    ):
        for n in ns:
            scenario = parse_scenario(text(n, interference=False))
            t, s, n_plan, ok = measure(scenario, seeds)
            if kind == "tower":
                tower_times.append((n, t))
            flag = "" if n_plan == shortest(n) else "  (not the shortest)"
            label, best = f"{kind} {n}", shortest(n)
            print(f"{label:<16}{t:>8.3f}{s:>10.3f}{n_plan:>8}{best:>10}  {ok}/{len(seeds)}{flag}")
    if len(tower_times) >= 2:
        ns, ts = np.array(tower_times, dtype=float).T
        exponent = float(np.polyfit(np.log(ns), np.log(ts), 1)[0])
        print(f"towers {int(ns[0])}-{int(ns[-1])}: plan time ~ N^{exponent:.2f} (target <= 2)")


if __name__ == "__main__":
    main()
