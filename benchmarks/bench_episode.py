"""Whole MMRF episodes: simulated seconds per wall second for each scenario of a suite.

Run: python benchmarks/bench_episode.py [--seeds N] [--workers W] [--suite paper|obstacles|all]
[--fresh] [--target X] [--json FILE]

Target: >= 10x real time (the scale suite's is 5x: --target 5). Without --suite: the paper's
domains at the four levels. With --fresh every episode runs in a new process, as ``mmrf run``
does (its lazy imports and first calls inside the episode's wall time); without it, one
process runs them all.
"""

from __future__ import annotations

import argparse
import multiprocessing
import time
from pathlib import Path
from typing import Any

import numpy as np
from bench_json import add_json_option, write_json

from mmrf_cli.experiments.suites import SUITES
from mmrf_cli.loop.episode import Episode
from mmrf_cli.loop.episode_record import EpisodeResult
from mmrf_cli.scenario.loader import load_scenario

ROOT = Path(__file__).resolve().parent.parent


def _episode(job: tuple[Path, int, int]) -> EpisodeResult:
    path, seed, workers = job
    return Episode(load_scenario(path), seed=seed, workers=workers).run()


NAMES = [
    f"{d}_{lvl}" for d in ("stack", "rearrange") for lvl in ("none", "slight", "middle", "heavy")
]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--workers", type=int, default=0)
    parser.add_argument("--suite", choices=sorted(SUITES), default=None)
    parser.add_argument("--fresh", action="store_true", help="each episode in a new process")
    parser.add_argument("--target", type=float, default=10.0, help="real-time factor to flag")
    add_json_option(parser)
    args = parser.parse_args()
    started = time.perf_counter()
    files = (
        SUITES[args.suite].files()
        if args.suite
        else [ROOT / "scenarios" / f"{name}.yaml" for name in NAMES]
    )
    print(
        f"MMRF episodes, seeds 0-{args.seeds - 1}, {args.workers} planner workers, "
        f"{'a new process each' if args.fresh else 'one process'}"
    )
    print(f"{'scenario':<20}{'success':>8}{'sim s':>8}{'wall s':>8}{'x real':>8}{'replans':>8}")
    rows: list[dict[str, Any]] = []
    for path in files:
        name = load_scenario(path).name
        jobs = [(path, s, args.workers) for s in range(args.seeds)]
        if args.fresh:
            with multiprocessing.get_context("spawn").Pool(1, maxtasksperchild=1) as pool:
                runs = pool.map(_episode, jobs, chunksize=1)
        else:
            runs = [_episode(job) for job in jobs]
        ok = [r for r in runs if r.success]
        sim = float(np.median([r.completion_time for r in ok])) if ok else float("nan")
        wall = float(np.median([r.wall_time for r in runs]))
        factor = float(np.median([r.completion_time / r.wall_time for r in ok])) if ok else 0.0
        replans = float(np.median([r.tamp_replans for r in runs]))
        print(
            f"{name:<20}{len(ok):>5}/{len(runs)}{sim:>8.1f}{wall:>8.2f}{factor:>8.1f}{replans:>8.0f}"
            + ("" if factor >= args.target else f"  (below {args.target:g}x)")
        )
        rows.append(
            {
                "scenario": name,
                "successes": len(ok),
                "episodes": len(runs),
                "sim_median_s": sim if ok else None,
                "wall_median_s": wall,
                "real_time_factor_median": factor,
                "replans_median": replans,
                "met": factor >= args.target,
                "runs": [
                    {
                        "seed": seed,
                        "success": r.success,
                        "completion_s": r.completion_time,
                        "wall_s": r.wall_time,
                        "tamp_replans": r.tamp_replans,
                    }
                    for (_, seed, _), r in zip(jobs, runs, strict=True)
                ],
            }
        )
    results = {
        "suite": args.suite,
        "seeds": args.seeds,
        "workers": args.workers,
        "fresh": args.fresh,
        "target": args.target,
        "scenarios": rows,
        "below_target": sum(not row["met"] for row in rows),
    }
    write_json(args.json, results, started)


if __name__ == "__main__":
    main()
