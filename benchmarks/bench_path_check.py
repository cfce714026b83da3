"""A path's final check on the sphere model: by clearance against every step sampled.

Run: python benchmarks/bench_path_check.py [DIR] [--limit N] [--repeats R] [--json FILE]

Plans the first N problems of each scene of a MotionBenchMaker folder (default
``tests/data/mbm-dev``) and keeps every path that reaches its final check (the shortened
path, checked every 0.005 rad in the model). On each such path, timed R times each and
interleaved, so that the machine's changing speed falls on both alike: the clearance check
(:func:`~mmrf_cli.motion.sphere_rrt.path_free`, which the planner uses) and the plain check
of every step (:func:`~mmrf_cli.motion.sphere_rrt.edge_free` per stretch). Prints the median
time per path of each, their ratio, the configurations each evaluated, and whether the two
ever disagreed (they must not).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from bench_json import add_json_option, write_json

import mmrf_cli.motion.sphere_search as sphere_search
from mmrf_cli.core.panda import within_limits
from mmrf_cli.motion.motion_planner import LIMIT_TOLERANCE, RESOLUTION, MotionPlanner
from mmrf_cli.motion.sphere_rrt import edge_free, path_free, scratch
from mmrf_cli.scenario.motionbench import read_dataset
from mmrf_cli.sim.primitive_world import PrimitiveWorld

ROOT = Path(__file__).resolve().parent.parent


def final_paths(folder: Path, limit: int) -> list[tuple[tuple, np.ndarray]]:
    """(kernel scene, shortened path) of every query that reached its final check."""
    kept: list[tuple[tuple, np.ndarray]] = []
    shorten = sphere_search.SphereSearch._shorten

    def keep(search: sphere_search.SphereSearch, *args: object) -> np.ndarray:
        out = shorten(search, *args)
        if len(out):
            kept.append((search.args, out.copy()))
        return out

    sphere_search.SphereSearch._shorten = keep  # type: ignore[method-assign]
    try:
        for problems in read_dataset(folder).values():
            for p in problems[:limit]:
                if not all(within_limits(q, -LIMIT_TOLERANCE) for q in (p.start, p.goal)):
                    continue
                with PrimitiveWorld(p.obstacles) as world:
                    if world.check(p.start) and world.check(p.goal):
                        MotionPlanner(world).plan(p.start, p.goal)
    finally:
        sphere_search.SphereSearch._shorten = shorten  # type: ignore[method-assign]
    return kept


def clearance_free(path: np.ndarray, args: tuple, tally: np.ndarray) -> bool:
    """The planner's final check: by clearance."""
    return bool(path_free(path, RESOLUTION, args, tally))


def sampled_free(path: np.ndarray, args: tuple, tally: np.ndarray) -> bool:
    """Every step of every stretch checked, coarse to fine."""
    scr = scratch(args, tally)
    return all(edge_free(path[i], path[i + 1], RESOLUTION, args, scr)
               for i in range(len(path) - 1))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir", type=Path, nargs="?", default=ROOT / "tests" / "data" / "mbm-dev")
    ap.add_argument("--limit", type=int, default=15, help="problems per scene")
    ap.add_argument("--repeats", type=int, default=5, help="timings per path and check")
    add_json_option(ap)
    args = ap.parse_args()
    started = time.perf_counter()
    sphere_search.warm_up()
    paths = final_paths(args.dir, args.limit)
    if not paths:
        print(f"{args.dir}: no path reached its final check", file=sys.stderr)
        return 1
    sampled_free(paths[0][1], paths[0][0], np.zeros(1, dtype=np.int64))  # loaded first
    times: dict[str, list[float]] = {"clearance": [], "sampled": []}
    evaluated = {"clearance": 0, "sampled": 0}
    disagree = 0
    for scene, path in paths:
        best = {"clearance": np.inf, "sampled": np.inf}
        for _ in range(args.repeats):
            answers = []
            for name, check in (("clearance", clearance_free), ("sampled", sampled_free)):
                tally = np.zeros(1, dtype=np.int64)
                t0 = time.perf_counter()
                answers.append(check(path, scene, tally))
                best[name] = min(best[name], time.perf_counter() - t0)
                evaluated[name] += int(tally[0])
            disagree += answers[0] != answers[1]
        for name in times:
            times[name].append(best[name] * 1e6)
    med = {name: statistics.median(v) for name, v in times.items()}
    ratio = med["clearance"] / med["sampled"]
    print(f"{args.dir}: {len(paths)} final paths (first {args.limit} problems per scene), "
          f"best of {args.repeats} per path")
    print(f"  clearance: median {med['clearance']:.0f} us per path, "
          f"{evaluated['clearance'] // args.repeats} configurations evaluated")
    print(f"  every step: median {med['sampled']:.0f} us per path, "
          f"{evaluated['sampled'] // args.repeats} configurations evaluated")
    print(f"  clearance / every step: {ratio:.2f}; answers that differ: {disagree}")
    write_json(args.json, {
        "paths": len(paths), "limit": args.limit, "repeats": args.repeats,
        "clearance_us": round(med["clearance"], 1), "sampled_us": round(med["sampled"], 1),
        "ratio": round(ratio, 3), "disagree": disagree,
        "evaluated": {k: v // args.repeats for k, v in evaluated.items()},
    }, started)
    return 0 if disagree == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
