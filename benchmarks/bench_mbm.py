"""MotionBenchMaker through this project's motion planner: solved, times, path lengths.

Run: python benchmarks/bench_mbm.py DIR [--budget S] [--planner NAME] [--no-spheres]
[--limit N] [--seed K] [--repeats R] [--json FILE]

DIR holds one folder per scene, each with ``sceneNNNN.yaml`` and ``requestNNNN.yaml`` files
(MotionBenchMaker's layout; ``tests/data/mbm`` has a few). Per problem: the obstacles as
pybullet bodies at their poses, not grown (:class:`~mmrf_cli.sim.primitive_world
.PrimitiveWorld`); valid when start and goal lie within this project's joint limits and are
free in the exact check; then one :meth:`MotionPlanner.plan` with ``--budget`` seconds,
timed whole (straight line, search, shortening); with ``--repeats R``, R such plans by fresh
planners with the same seed, each packing the scene anew, and the median time kept (this
machine's speed varies from second to second). A returned path counts as solved only
when every configuration :func:`interpolate` gives at 0.005 rad along it is free in the
exact check again (each of the R paths). Prints per scene: problems, valid, solved,
median and 95th percentile time [ms], median path length [rad], and the same over all
scenes.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
from bench_json import add_json_option, write_json

from mmrf_cli.core.panda import within_limits
from mmrf_cli.motion.motion_planner import LIMIT_TOLERANCE, SEARCH_RESOLUTION, MotionPlanner
from mmrf_cli.motion.path_sampling import interpolate
from mmrf_cli.motion.planners import DEFAULT_PLANNER, PLANNERS
from mmrf_cli.motion.sphere_filter import forget_scenes
from mmrf_cli.motion.sphere_search import warm_up
from mmrf_cli.scenario.motionbench import MotionProblem, read_dataset
from mmrf_cli.sim.primitive_world import PrimitiveWorld

RECHECK = 0.005  # [rad]


def run_problem(problem: MotionProblem, args: argparse.Namespace) -> dict[str, Any]:
    """One problem's outcome: valid, solved, time [ms], length [rad], and why not."""
    out: dict[str, Any] = {"problem": problem.name, "valid": False, "solved": False}
    if not all(within_limits(q, -LIMIT_TOLERANCE) for q in (problem.start, problem.goal)):
        out["why"] = "outside the joint limits"
        return out
    with PrimitiveWorld(problem.obstacles) as world:
        for what, q in (("start", problem.start), ("goal", problem.goal)):
            if not world.check(q):
                out["why"] = f"{what} collides"
                return out
        out["valid"] = True
        times, why = [], ""
        for _ in range(args.repeats):  # each a fresh planner with the same seed
            forget_scenes()  # as a first query in a scene: packing it is part of the time
            planner = MotionPlanner(
                world, seed=args.seed, spheres=not args.no_spheres, step=args.step,
                search_resolution=args.search_resolution,
            )
            result = planner.plan(problem.start, problem.goal, planner=args.planner,
                                  budget=args.budget)
            times.append(result.time * 1e3)
            if not result:
                why = why or f"{result.status.value}: {result.detail}"
            elif not all(world.check(q) for q in interpolate(result.path, RECHECK)):
                why = why or "the path collides when re-checked"
        out["ms"], out["checks"] = statistics.median(times), result.checks
        if why:
            out["why"] = why
            return out
        out["solved"], out["length"] = True, result.length
    return out


def summary(rows: list[dict[str, Any]]) -> dict[str, Any]:
    solved = [r for r in rows if r["solved"]]
    times = sorted(r["ms"] for r in rows if r["valid"])  # an unsolved one took its budget
    return {
        "problems": len(rows),
        "valid": sum(r["valid"] for r in rows),
        "solved": len(solved),
        "median_ms": round(statistics.median(times), 3) if times else None,
        "p95_ms": round(float(np.percentile(times, 95)), 3) if times else None,
        "median_length": round(statistics.median(r["length"] for r in solved), 3)
        if solved else None,
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dir", type=Path, help="folder of scene folders")
    ap.add_argument("--budget", type=float, default=1.0, help="seconds per problem")
    ap.add_argument("--planner", default=DEFAULT_PLANNER, choices=sorted(PLANNERS))
    ap.add_argument("--no-spheres", action="store_true", help="exact checks only (pybullet)")
    ap.add_argument("--limit", type=int, default=0, help="first N problems per scene (0: all)")
    ap.add_argument("--seed", type=int, default=0, help="the planner's seed")
    ap.add_argument("--step", type=float, default=None, help="compiled search's step [rad]")
    ap.add_argument("--search-resolution", type=float, default=SEARCH_RESOLUTION,
                    help="the search's check resolution [rad]")
    ap.add_argument("--repeats", type=int, default=1,
                    help="plans per problem, the median time kept (solved: every one)")
    ap.add_argument("--failures", action="store_true", help="print each unsolved problem")
    add_json_option(ap)
    args = ap.parse_args()
    if args.repeats < 1:
        ap.error(f"--repeats must be at least 1, got {args.repeats}")
    started = time.perf_counter()
    dataset = read_dataset(args.dir)
    _warm_up(next(iter(dataset.values()))[0])
    print(f"{args.dir}: planner {args.planner}, budget {args.budget:g} s, seed {args.seed}, "
          f"{'exact checks only' if args.no_spheres else 'sphere model first'}")
    header = f"{'scene':<24}{'problems':>9}{'valid':>7}{'solved':>8}{'median ms':>11}" \
             f"{'p95 ms':>9}{'length':>8}"
    print(header)
    scenes, every = {}, []
    for name, problems in dataset.items():
        rows = [run_problem(p, args) for p in problems[: args.limit or None]]
        every += rows
        scenes[name] = summary(rows)
        _print_row(name, scenes[name])
        if args.failures:
            for r in rows:
                if (r["valid"] and not r["solved"]) or not r["valid"]:
                    print(f"    {r['problem']}: {r.get('why', '')}")
    total = summary(every)
    _print_row("all", total)
    write_json(args.json, {"scenes": scenes, "total": total,
                           "budget": args.budget, "planner": args.planner,
                           "spheres": not args.no_spheres, "seed": args.seed,
                           # the compiled search's step; OMPL's planners keep their own range
                           "step": args.step or PLANNERS[args.planner].range,
                           "search_resolution": args.search_resolution,
                           "repeats": args.repeats}, started)
    return 0


def _warm_up(problem: MotionProblem) -> None:
    """Every compiled kernel run once, and one query, untimed: the compiled code is loaded
    (or compiled, once per install)."""
    warm_up()
    with PrimitiveWorld(problem.obstacles) as world:
        MotionPlanner(world).plan(problem.start, problem.goal, budget=0.5)


def _print_row(name: str, s: dict[str, Any]) -> None:
    def f(v: float | None, spec: str) -> str:
        return "-" if v is None else format(v, spec)

    print(f"{name:<24}{s['problems']:>9}{s['valid']:>7}{s['solved']:>8}"
          f"{f(s['median_ms'], '.2f'):>11}{f(s['p95_ms'], '.1f'):>9}"
          f"{f(s['median_length'], '.2f'):>8}")


if __name__ == "__main__":
    sys.exit(main())
