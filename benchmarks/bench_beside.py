"""The Subtask Planner beside execution: MMRF's planning pause and completion time against
RLDS's, in every scenario of ``scenarios/``, at several compute scales and with both clocks.

Run: python benchmarks/bench_beside.py [--scales 1 10 30 100] [--clocks model measured]
         [--frameworks rlds mmrf] [--scenarios GLOB] [--trials N] [--jobs N] [--json FILE]
Targets (issue 10): MMRF's pause <= RLDS's and MMRF / RLDS completion <= 1.00 everywhere.
Each episode runs with seed = the scenario's seed + trial; medians over trials are printed.
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

from bench_json import add_json_option, write_json

ROOT = Path(__file__).resolve().parent.parent
RTF_TARGET = 10.0  # real-time factor of the second framework at scale 1, model clock


def run_one(job: tuple[str, str, str, float, int]) -> dict[str, Any]:
    from mmrf_cli.loop.clock import ThinkingClock
    from mmrf_cli.loop.episode import Episode
    from mmrf_cli.scenario.loader import load_scenario

    path, framework, clock, scale, trial = job
    sc = load_scenario(Path(path))
    ep = Episode(
        sc,
        seed=sc.seed + trial,
        framework=framework,
        clock=ThinkingClock.of(sc, clock, scale * sc.compute_scale),
    )
    r = ep.run()
    return {
        "scenario": sc.name,
        "framework": framework,
        "clock": clock,
        "scale": scale,
        "trial": trial,
        "success": r.success,
        "completion_s": r.completion_time if r.success else float("nan"),
        "pause_s": r.planning_pause,
        "subtasks": r.subtasks_executed,
        "searches": r.planner_work.get("search", 0),
        "wall_s": r.wall_time,
        "sim_s": ep.sim_time,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scales", type=float, nargs="+", default=[1, 10, 30, 100])
    parser.add_argument("--clocks", nargs="+", default=["model", "measured"])
    parser.add_argument("--frameworks", nargs="+", default=["rlds", "mmrf"])
    parser.add_argument("--scenarios", default="*.yaml")
    parser.add_argument("--trials", type=int, default=1)
    parser.add_argument("--jobs", type=int, default=2)
    add_json_option(parser)
    args = parser.parse_args()
    paths = sorted(str(p) for p in (ROOT / "scenarios").glob(args.scenarios))
    jobs = [
        (p, fw, c, s, t)
        for c in args.clocks
        for s in args.scales
        for p in paths
        for fw in args.frameworks
        for t in range(args.trials)
    ]
    started = time.perf_counter()
    with ProcessPoolExecutor(args.jobs) as pool:
        rows = list(pool.map(run_one, jobs))
    episodes_wall = time.perf_counter() - started
    base, other = args.frameworks[0], args.frameworks[-1]
    print(
        f"{len(rows)} episodes in {episodes_wall:.0f} s; "
        f"medians over {args.trials} trial(s); scale multiplies each scenario's own"
    )
    print(
        "compute_scale is the scenario's times the scale below; ratio = "
        f"{other} / {base}; pause in simulated s"
    )
    head = f"{'clock':<9}{'scale':>6}  {'scenario':<26}"
    head += f"{'pause ' + base:>12}{'pause ' + other:>12}{'ratio':>7}{'ok':>4}"
    print(head)
    worst: dict[tuple[str, float], float] = {}
    misses = 0
    cells: list[dict[str, Any]] = []
    for c in args.clocks:
        for s in args.scales:
            for p in paths:
                name = Path(p).stem

                def med(fw: str, key: str, name: str = name, c: str = c, s: float = s) -> float:
                    vals = [
                        float(r[key])
                        for r in rows
                        if r["scenario"] == name
                        and r["framework"] == fw
                        and r["clock"] == c
                        and r["scale"] == s
                    ]
                    return statistics.median(vals)

                pb, po = med(base, "pause_s"), med(other, "pause_s")
                cb, co = med(base, "completion_s"), med(other, "completion_s")
                ratio = co / cb
                ok = pb + 1e-9 >= po and ratio <= 1.0 + 1e-9
                misses += not ok
                worst[(c, s)] = max(worst.get((c, s), 0.0), ratio)
                print(
                    f"{c:<9}{s:>6g}  {name:<26}{pb:>12.2f}{po:>12.2f}{ratio:>7.3f}"
                    f"{'yes' if ok else 'NO':>4}"
                )
                cells.append(
                    {
                        "clock": c,
                        "scale": s,
                        "scenario": name,
                        "base_pause_s": pb,
                        "other_pause_s": po,
                        "base_completion_s": _finite(cb),
                        "other_completion_s": _finite(co),
                        "completion_ratio": _finite(ratio),
                        "met": ok,
                    }
                )
    print(
        f"cells missing the target: {misses} of {len(args.clocks) * len(args.scales) * len(paths)}"
    )
    rtf = [
        float(r["sim_s"]) / float(r["wall_s"])
        for r in rows
        if r["framework"] == other and r["scale"] == 1 and r["clock"] == "model"
    ]
    rtf_median = statistics.median(rtf) if rtf else None
    if rtf_median is not None:
        print(
            f"real-time factor of {other} at scale 1 (model clock): "
            f"median {rtf_median:.1f}x (target >= {RTF_TARGET:g}x)"
        )
    results = {
        "scales": args.scales,
        "clocks": args.clocks,
        "frameworks": args.frameworks,
        "scenarios": [Path(p).stem for p in paths],
        "trials": args.trials,
        "jobs": args.jobs,
        "base": base,
        "other": other,
        "episodes": len(rows),
        "episodes_wall_s": episodes_wall,
        "cells": cells,
        "cells_missed": misses,
        "cells_total": len(cells),
        "worst_ratio": [
            {"clock": c, "scale": s, "completion_ratio": _finite(r)} for (c, s), r in worst.items()
        ],
        "real_time_factor_median": rtf_median,
        "real_time_factor_target": RTF_TARGET,
        "real_time_factor_met": None if rtf_median is None else rtf_median >= RTF_TARGET,
        "runs": [{**r, "completion_s": _finite(r["completion_s"])} for r in rows],
    }
    write_json(args.json, results, started)


def _finite(x: float) -> float | None:
    """``x``, or None for NaN (a median over failed episodes), which JSON cannot hold."""
    return None if math.isnan(x) else x


if __name__ == "__main__":
    main()
