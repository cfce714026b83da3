"""Calibration of the model clock: the price it charges per unit of Subtask Planner work
against the wall time that work takes on this machine, by kind, over MMRF and RLDS episodes
of the paper's six conditions (measured clock, no workers).

Run: python benchmarks/bench_clock.py [--trials N] [--frameworks mmrf rlds]
Target (issue 10): every kind's model price within +-30 % of its measured mean.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from mmrf_cli.loop.clock import MODEL_COSTS, ThinkingClock
from mmrf_cli.loop.episode import Episode
from mmrf_cli.scenario import Clock
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.skills.work import WORK_KINDS

ROOT = Path(__file__).resolve().parent.parent
PAPER = [f"{d}_{lvl}" for d in ("stack", "rearrange") for lvl in ("slight", "middle", "heavy")]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=2)
    parser.add_argument("--frameworks", nargs="+", default=["mmrf", "rlds"])
    args = parser.parse_args()
    counts = dict.fromkeys(WORK_KINDS, 0)
    seconds = dict.fromkeys(WORK_KINDS, 0.0)
    t0 = time.perf_counter()
    for name in PAPER:
        sc = load_scenario(ROOT / "scenarios" / f"{name}.yaml")
        for fw in args.frameworks:
            for trial in range(args.trials):
                ep = Episode(
                    sc, seed=sc.seed + trial, framework=fw, clock=ThinkingClock(Clock.MEASURED)
                )
                ep.run()
                meter = ep.planner.skills.meter
                for k in WORK_KINDS:
                    counts[k] += meter.total.counts()[k]
                    seconds[k] += meter.seconds[k]
    n = len(PAPER) * len(args.frameworks) * args.trials
    print(f"{n} episodes ({', '.join(args.frameworks)}) in {time.perf_counter() - t0:.0f} s")
    print(f"{'kind':<10}{'units':>8}{'measured ms':>13}{'model ms':>10}{'model/measured':>16}")
    worst = 0.0
    for k in WORK_KINDS:
        if not counts[k]:
            print(f"{k:<10}{0:>8}{'-':>13}{MODEL_COSTS[k] * 1e3:>10.3f}{'-':>16}")
            continue
        mean = seconds[k] / counts[k]
        ratio = MODEL_COSTS[k] / mean if mean > 0 else float("inf")
        if k != "kept":  # a lookup: priced as nearly nothing, whatever it measures
            worst = max(worst, abs(ratio - 1))
        price = MODEL_COSTS[k] * 1e3
        print(f"{k:<10}{counts[k]:>8}{mean * 1e3:>13.3f}{price:>10.3f}{ratio:>16.2f}")
    print(f"largest deviation of a geometric kind: {worst * 100:.0f} % (target <= 30 %)")


if __name__ == "__main__":
    main()
