"""A motion around a wall: RRT-Connect then shortening, against a long RRT* run.

Run: python benchmarks/bench_wall_motion.py [--seeds N] [--star-seeds M] [--star-budget S]
[--shorten B] [--json FILE]

The query is the one the TAMP Solver plans first over the wall of
``scenarios/stack_wall_none.yaml``: ``move_hold green red``, green held 0.1 m above its block,
to 0.1 m above red, the wall standing between them (its straight joint-space line collides).
Prints the median and p95 wall time of the default planner (RRT-Connect, then the rope
shortcut), the median and spread of its path lengths, the shortest path of M RRT* runs of S
seconds each, the ratio of the median shortened path to it, the raw (unshortened) RRT-Connect
lengths for comparison (with ``--shorten B``: each path then shortened further for B seconds
by ``MotionPlanner.shorten``, the anytime step MMRF's Subtask Planner takes, and timed with
it), and the fraction of returned paths that touch the wall or anything
else when re-checked every 0.001 rad (five times finer than the planner).
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from pathlib import Path
from typing import Any

import numpy as np
from bench_json import add_json_option, write_json

from mmrf_cli.components.scenario_plan import plan_scenario
from mmrf_cli.core.path import path_length
from mmrf_cli.motion.motion_planner import MotionPlanner
from mmrf_cli.motion.path_sampling import interpolate
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.sim.planning_world import PlanningWorld

SCENARIO = Path(__file__).resolve().parent.parent / "scenarios" / "stack_wall_none.yaml"
FINE = 0.001  # [rad] re-check resolution


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=30, help="RRT-Connect queries (seeds)")
    ap.add_argument("--star-seeds", type=int, default=3, help="long RRT* runs")
    ap.add_argument("--star-budget", type=float, default=20.0, help="seconds per RRT* run")
    ap.add_argument("--shorten", type=float, default=0.0, help="seconds of further shortening")
    add_json_option(ap)
    args = ap.parse_args()
    started = time.perf_counter()
    scenario = load_scenario(SCENARIO)
    planned = plan_scenario(scenario)
    if not planned.result:
        raise SystemExit(f"no plan: {planned.result.reason}")
    hold = next(st for st in planned.result.plan if str(st) == "move_hold green red")
    assert hold.start is not None and hold.end is not None
    q_a, q_b, held = np.array(hold.start.q), np.array(hold.end.q), hold.start.held
    with PlanningWorld(scenario) as pw:
        for name, (pos, orn) in hold.start.poses.items():
            if name != "green":
                pw.set_block_pose(name, pos, orn)
        pw.set_obstacles(hold.start.obstacles)
        line = MotionPlanner(pw).still_valid(np.vstack([q_a, q_b]), held=held)
        print(f"query: move_hold green red over the wall; straight line free: {line}")
        times, lengths, raws, touching = [], [], [], 0
        queries: list[dict[str, Any]] = []
        for seed in range(args.seeds):
            planner = MotionPlanner(pw, seed=seed)
            t0 = time.perf_counter()
            result = planner.plan(q_a, q_b, held=held, budget=5.0)
            if not result:
                print(f"  seed {seed}: {result.status.value} {result.detail}")
                queries.append(
                    {
                        "seed": seed,
                        "solved": False,
                        "status": result.status.value,
                        "detail": result.detail,
                    }
                )
                continue
            path = result.path
            if args.shorten > 0:
                path = planner.shorten(path, held=held, budget=args.shorten)
            times.append(time.perf_counter() - t0)
            lengths.append(path_length(path))
            raws.append(
                MotionPlanner(pw, seed=seed).plan(q_a, q_b, held=held, shorten=False).length
            )
            rows = interpolate(path, FINE)
            touches = not all(pw.check(q, held) for q in rows)
            touching += touches
            queries.append(
                {
                    "seed": seed,
                    "solved": True,
                    "wall_ms": times[-1] * 1e3,
                    "length_rad": lengths[-1],
                    "raw_length_rad": raws[-1],
                    "touching": touches,
                }
            )
        best = np.inf
        stars: list[dict[str, Any]] = []
        for seed in range(args.star_seeds):
            star = MotionPlanner(pw, seed=1000 + seed).plan(
                q_a, q_b, held=held, planner="rrtstar", budget=args.star_budget
            )
            if star:
                best = min(best, star.length_raw, star.length)
            stars.append(
                {
                    "seed": 1000 + seed,
                    "solved": bool(star),
                    "length_rad": min(star.length_raw, star.length) if star else None,
                }
            )
    ms = sorted(1e3 * t for t in times)
    p95 = ms[min(len(ms) - 1, int(0.95 * len(ms)))]
    med = statistics.median(lengths)
    print(f"rrtconnect + shortening: {len(times)}/{args.seeds} solved")
    print(f"  wall time: median {statistics.median(ms):.1f} ms, p95 {p95:.1f} ms")
    print(
        f"  path: median {med:.3f} rad (min {min(lengths):.3f}, max {max(lengths):.3f}); "
        f"raw RRT-Connect median {statistics.median(raws):.3f} rad"
    )
    print(f"  paths touching something at {FINE} rad: {touching}/{len(times)}")
    print(f"rrtstar, {args.star_seeds} x {args.star_budget:g} s: shortest {best:.3f} rad")
    print(f"ratio median shortened / shortest rrtstar: {med / best:.3f}")
    print(f"({time.perf_counter() - started:.0f} s)")
    results = {
        "seeds": args.seeds,
        "star_seeds": args.star_seeds,
        "star_budget_s": args.star_budget,
        "shorten_s": args.shorten,
        "fine_rad": FINE,
        "straight_line_free": bool(line),
        "queries": queries,
        "solved": len(times),
        "median_ms": statistics.median(ms),
        "p95_ms": p95,
        "median_length_rad": med,
        "min_length_rad": min(lengths),
        "max_length_rad": max(lengths),
        "median_raw_length_rad": statistics.median(raws),
        "touching": touching,
        "rrtstar": stars,
        "rrtstar_shortest_rad": best if math.isfinite(best) else None,
        "ratio_to_rrtstar": med / best if math.isfinite(best) else None,
    }
    write_json(args.json, results, started)


if __name__ == "__main__":
    main()
