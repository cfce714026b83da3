"""Initial plans at scale: towers of 3-12 and rearranging 4-16 blocks, and the paper's stack.

Run: python benchmarks/bench_scale.py [--seeds N] [--towers 3,4,...] [--rearranges 4,...]
         [--json FILE]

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
import time
from pathlib import Path
from typing import Any

import numpy as np
from bench_json import add_json_option, write_json
from scale_layouts import rearrange, tower

from mmrf_cli.components.scenario_plan import plan_scenario
from mmrf_cli.scenario import Scenario
from mmrf_cli.scenario.loader import load_scenario, parse_scenario

ROOT = Path(__file__).resolve().parent.parent
#: Targets: plan time [s] of the paper's stack and of the largest tower and rearrangement.
STACK_S, TOWER_12_S, REARRANGE_16_S = 0.15, 3.0, 3.0
EXPONENT = 2.0  # target: growth exponent of the towers' plan time


def sizes(text: str) -> list[int]:
    return [int(n) for n in text.split(",") if n]


def measure(scenario: Scenario, seeds: list[int]) -> tuple[float, float, int, int]:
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
    add_json_option(ap)
    args = ap.parse_args()
    started = time.perf_counter()
    seeds = list(range(args.seeds))
    print(f"initial plans, medians over seeds 0-{args.seeds - 1} (search 'optimal')")
    print(f"{'problem':<16}{'plan s':>8}{'search s':>10}{'length':>8}{'shortest':>10}  solved")
    stack = load_scenario(ROOT / "scenarios" / "stack_none.yaml")
    t, s, n_plan, ok = measure(stack, seeds)
    print(f"{'paper stack':<16}{t:>8.3f}{s:>10.3f}{n_plan:>8}{8:>10}  {ok}/{len(seeds)}")
    rows: list[dict[str, Any]] = [
        {
            "problem": "paper stack",
            "kind": "paper",
            "blocks": len(stack.blocks),
            "plan_s": t,
            "search_s": s,
            "length": n_plan,
            "shortest": 8,
            "solved": ok,
        }
    ]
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
            rows.append(
                {
                    "problem": label,
                    "kind": kind,
                    "blocks": n,
                    "plan_s": t,
                    "search_s": s,
                    "length": n_plan,
                    "shortest": best,
                    "solved": ok,
                }
            )
    exponent = None
    if len(tower_times) >= 2:
        ns, ts = np.array(tower_times, dtype=float).T
        exponent = float(np.polyfit(np.log(ns), np.log(ts), 1)[0])
        print(
            f"towers {int(ns[0])}-{int(ns[-1])}: plan time ~ N^{exponent:.2f} "
            f"(target <= {EXPONENT:g})"
        )
    results = {
        "seeds": seeds,
        "towers": args.towers,
        "rearranges": args.rearranges,
        "problems": rows,
        "tower_exponent": exponent,
        "targets": targets(rows, exponent),
    }
    write_json(args.json, results, started)


def targets(rows: list[dict[str, Any]], exponent: float | None) -> list[dict[str, Any]]:
    """The docstring's targets, each with its value and whether it is met (None when what it
    is about was not measured)."""
    plan = {row["problem"]: row["plan_s"] for row in rows}
    longer = sum(row["length"] != row["shortest"] for row in rows)
    out: list[dict[str, Any]] = [
        {"name": "paper stack plan [s]", "target": STACK_S, "value": plan.get("paper stack")},
        {"name": "tower 12 plan [s]", "target": TOWER_12_S, "value": plan.get("tower 12")},
        {
            "name": "rearrange 16 plan [s]",
            "target": REARRANGE_16_S,
            "value": plan.get("rearrange 16"),
        },
        {"name": "tower growth exponent", "target": EXPONENT, "value": exponent},
        {"name": "plans longer than the shortest", "target": 0, "value": longer},
    ]
    for t in out:
        t["met"] = None if t["value"] is None else t["value"] <= t["target"]
    return out


if __name__ == "__main__":
    main()
