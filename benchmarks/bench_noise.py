"""Sensor noise against MMRF: rearrange_noisy with and without its 2 mm noise, on a slower
computer, completion time and what the Subtask Planner computed.

Run: python benchmarks/bench_noise.py [--scale 30] [--clock model] [--trials N] [--json FILE]
Target (issue 10): at scale 30, completion with noise within 5 % of completion without.
"""

from __future__ import annotations

import argparse
import statistics
import time
from dataclasses import replace
from pathlib import Path
from typing import Any

from bench_json import add_json_option, write_json

from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.episode import Episode
from mmrf_cli.scenario import Clock
from mmrf_cli.scenario.loader import load_scenario

ROOT = Path(__file__).resolve().parent.parent
TARGET = 1.05  # median completion with noise / without


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scale", type=float, default=30.0)
    parser.add_argument("--clock", default="model", choices=[c.value for c in Clock])
    parser.add_argument("--framework", default="mmrf")
    parser.add_argument("--trials", type=int, default=3)
    add_json_option(parser)
    args = parser.parse_args()
    started = time.perf_counter()
    noisy = load_scenario(ROOT / "scenarios" / "rearrange_noisy.yaml")
    quiet = replace(noisy, sensing=replace(noisy.sensing, position_noise=0.0))
    clock = ThinkingClock.of(noisy, args.clock, args.scale * noisy.compute_scale)
    print(
        f"rearrange_noisy, {args.framework}, {args.clock} clock, compute scale "
        f"{args.scale:g} x the scenario's {noisy.compute_scale:g}, {args.trials} trials"
    )
    times: dict[str, list[float]] = {}
    runs: list[dict[str, Any]] = []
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
            runs.append(
                {
                    "condition": label,
                    "position_noise_m": sc.sensing.position_noise,
                    "seed": sc.seed + trial,
                    "success": r.success,
                    "completion_s": r.completion_time if r.success else None,
                    "pause_s": r.planning_pause,
                    "searches": work["search"],
                    "targets": work["target"],
                    "rechecks": work["recheck"],
                    "kept": work["kept"],
                }
            )
            if r.success and r.completion_time is not None:
                times.setdefault(label, []).append(r.completion_time)
    a, b = statistics.median(times["noise 2 mm"]), statistics.median(times["no noise"])
    print(f"median completion with noise / without: {a / b:.3f} (target <= {TARGET:g})")
    results = {
        "scenario": noisy.name,
        "framework": args.framework,
        "clock": args.clock,
        "scale": args.scale,
        "scenario_compute_scale": noisy.compute_scale,
        "trials": args.trials,
        "runs": runs,
        "median_completion_noise_s": a,
        "median_completion_quiet_s": b,
        "ratio": a / b,
        "target_ratio": TARGET,
        "met": a / b <= TARGET,
    }
    write_json(args.json, results, started)


if __name__ == "__main__":
    main()
