"""Sensor noise against MMRF: rearrange_noisy with and without its 2 mm noise, on a slower
computer, completion time and what the Subtask Planner computed.

Run: python benchmarks/bench_noise.py [--scale 30] [--clock model] [--trials N]
Target (issue 10): at scale 30, completion with noise within 5 % of completion without.
"""

from __future__ import annotations

import argparse
import statistics
from dataclasses import replace
from pathlib import Path

from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.episode import Episode
from mmrf_cli.scenario import Clock
from mmrf_cli.scenario.loader import load_scenario

ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scale", type=float, default=30.0)
    parser.add_argument("--clock", default="model", choices=[c.value for c in Clock])
    parser.add_argument("--framework", default="mmrf")
    parser.add_argument("--trials", type=int, default=3)
    args = parser.parse_args()
    noisy = load_scenario(ROOT / "scenarios" / "rearrange_noisy.yaml")
    quiet = replace(noisy, sensing=replace(noisy.sensing, position_noise=0.0))
    clock = ThinkingClock(Clock(args.clock), args.scale * noisy.compute_scale)
    print(
        f"rearrange_noisy, {args.framework}, {args.clock} clock, compute scale "
        f"{args.scale:g} x the scenario's {noisy.compute_scale:g}, {args.trials} trials"
    )
    times: dict[str, list[float]] = {}
    for label, sc in (("noise 2 mm", noisy), ("no noise", quiet)):
        for trial in range(args.trials):
            r = Episode(sc, seed=sc.seed + trial, framework=args.framework, clock=clock).run()
            work = r.planner_work
            print(
                f"  {label:<11} seed {sc.seed + trial}: "
                + (f"{r.completion_time:6.1f} s" if r.success else "failed  ")
                + f", pause {r.planning_pause:5.2f} s, searches {work['search']}, "
                f"targets {work['target']}, re-checks {work['recheck']}, kept {work['kept']}"
            )
            if r.success and r.completion_time is not None:
                times.setdefault(label, []).append(r.completion_time)
    a, b = statistics.median(times["noise 2 mm"]), statistics.median(times["no noise"])
    print(f"median completion with noise / without: {a / b:.3f} (target <= 1.05)")


if __name__ == "__main__":
    main()
