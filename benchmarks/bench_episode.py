"""Whole MMRF episodes: simulated seconds per wall second for each paper scenario.

Run: python benchmarks/bench_episode.py [--seeds N] [--workers W]
Target: >= 10x real time.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from mmrf_cli.loop.episode import Episode
from mmrf_cli.scenario.loader import load_scenario

ROOT = Path(__file__).resolve().parent.parent
NAMES = [
    f"{d}_{lvl}" for d in ("stack", "rearrange") for lvl in ("none", "slight", "middle", "heavy")
]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--workers", type=int, default=0)
    args = parser.parse_args()
    print(
        f"MMRF episodes, seeds 0-{args.seeds - 1}, {args.workers} planner workers, measured clock"
    )
    print(f"{'scenario':<18}{'success':>8}{'sim s':>8}{'wall s':>8}{'x real':>8}{'replans':>8}")
    for name in NAMES:
        scenario = load_scenario(ROOT / "scenarios" / f"{name}.yaml")
        runs = [Episode(scenario, seed=s, workers=args.workers).run() for s in range(args.seeds)]
        ok = [r for r in runs if r.success]
        sim = float(np.median([r.completion_time for r in ok])) if ok else float("nan")
        wall = float(np.median([r.wall_time for r in runs]))
        factor = float(np.median([r.completion_time / r.wall_time for r in ok])) if ok else 0.0
        replans = float(np.median([r.tamp_replans for r in runs]))
        print(
            f"{name:<18}{len(ok):>5}/{len(runs)}{sim:>8.1f}{wall:>8.2f}{factor:>8.1f}{replans:>8.0f}"
            + ("" if factor >= 10 else "  (below 10x)")
        )


if __name__ == "__main__":
    main()
