"""How much a moving obstacle leaves to win: the best MMRF / RLDS completion ratio a framework
could reach on each moving-obstacle scenario (issue target: <= 0.85 on every one).

Run: python benchmarks/bench_moving_bound.py [--seeds N] [--json FILE]

No framework finishes a task sooner than it does with the people gone: the same scenario, its
interference timeline removed (the obstacles stay where the scenario puts them), is a lower
bound on any framework's completion time. Each scenario of ``mmrf compare --suite moving`` runs
at the model clock, seeds 0..N-1: RLDS and MMRF with the interference, and both without. Printed
per scenario: the means, the bound (the quicker framework's time without the people over RLDS's
time with them), MMRF's ratio, and the share of RLDS's delay MMRF wins back ((RLDS - MMRF) /
(RLDS - unobstructed)). A bound above 0.85 means the target cannot be reached there: the
obstacle costs RLDS less than 15 % of the task.
"""

from __future__ import annotations

import argparse
import statistics
import time
from dataclasses import replace
from pathlib import Path

from bench_json import add_json_option, write_json

from mmrf_cli.experiments.suites import SUITES
from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.episode import Episode
from mmrf_cli.scenario import Clock
from mmrf_cli.scenario.loader import load_scenario

ROOT = Path(__file__).resolve().parent.parent
FRAMEWORKS = ("rlds", "mmrf")
#: The issue's target for MMRF / RLDS on every moving-obstacle scenario.
TARGET = 0.85


def mean_time(scenario, framework: str, seeds: int) -> float:
    """Mean completion time [s] over seeds 0..seeds-1 (model clock); every run must succeed."""
    times = []
    for seed in range(seeds):
        clock = ThinkingClock(Clock.MODEL, scenario.compute_scale)
        result = Episode(scenario, seed=scenario.seed + seed, framework=framework,
                         clock=clock).run()  # fmt: skip
        if not result.success:
            raise SystemExit(f"{scenario.name} ({framework}, seed {seed}): "
                             f"{result.failure_reason}")  # fmt: skip
        times.append(result.completion_time)
    return statistics.fmean(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=3)
    add_json_option(parser)
    args = parser.parse_args()
    started = time.perf_counter()
    rows = []
    for path in SUITES["moving"].files(ROOT / "scenarios"):
        sc = load_scenario(path)
        bare = replace(sc, interference=())
        row = {"scenario": sc.name}
        for fw in FRAMEWORKS:
            row[fw] = mean_time(sc, fw, args.seeds)
            row[f"{fw}_unobstructed"] = mean_time(bare, fw, args.seeds)
        floor = min(row[f"{fw}_unobstructed"] for fw in FRAMEWORKS)
        row["bound"] = floor / row["rlds"]
        row["ratio"] = row["mmrf"] / row["rlds"]
        delay = row["rlds"] - floor
        row["won_back"] = (row["rlds"] - row["mmrf"]) / delay if delay > 1e-9 else None
        rows.append(row)
        won = "-" if row["won_back"] is None else f"{row['won_back']:.0%}"
        print(f"{sc.name:<12} unobstructed {floor:5.2f} s  rlds {row['rlds']:5.2f} s  "
              f"mmrf {row['mmrf']:5.2f} s  best ratio {row['bound']:.2f}  "
              f"mmrf / rlds {row['ratio']:.2f}  delay won back {won}")  # fmt: skip
    reachable = [r["scenario"] for r in rows if r["bound"] <= TARGET]
    print(f"target <= {TARGET} reachable at all on: {', '.join(reachable) or 'none'}")
    write_json(args.json, {"seeds": args.seeds, "target": TARGET, "scenarios": rows}, started)


if __name__ == "__main__":
    main()
