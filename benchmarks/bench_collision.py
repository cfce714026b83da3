"""Planning-world collision checks, IK and physics throughput.

Run: python benchmarks/bench_collision.py [--checks N] [--repeats R] [--seed S]
Target: a collision check <= 60 us (with or without a held block).
Prints the median over the repeats (each repeat times N checks, N IK queries, N*2 steps).
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from pathlib import Path

import numpy as np

from mmrf_cli.core.geometry import grasp_yaw, gripper_yaw, top_down_orientation
from mmrf_cli.core.panda import HOME_Q, Q_LOWER, Q_UPPER
from mmrf_cli.core.subtask import Grasp
from mmrf_cli.scenario import COLORS, Block, Scenario
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.sim.world import World

SCENE = Scenario(
    name="bench",
    domain=Path("blocks.pddl"),
    blocks=(
        Block("red", color=COLORS["red"], position=(0.35, 0.0)),
        Block("green", color=COLORS["green"], position=(0.45, 0.2), yaw=0.5),
        Block("blue", color=COLORS["blue"], position=(0.3, -0.25)),
        Block("yellow", color=COLORS["yellow"], on="blue"),
        Block("white", color=COLORS["white"], position=(0.55, -0.1)),
    ),
)


def bench_checks(pw: PlanningWorld, qs: np.ndarray, held: Grasp | None, repeats: int) -> list:
    """Microseconds per check, one figure per repeat."""
    out = []
    rows = [q.tolist() for q in qs]
    for _ in range(repeats):
        t = time.perf_counter()
        for q in rows:
            pw.check(q, held)
        out.append((time.perf_counter() - t) / len(rows) * 1e6)
    return out


def bench_ik(pw: PlanningWorld, n: int, rng: np.random.Generator) -> tuple[list, int]:
    """Milliseconds per top-down IK over the table, and the number of misses."""
    times, misses, q = [], 0, HOME_Q
    for _ in range(n):
        target = rng.uniform((0.3, -0.35, 0.025), (0.7, 0.35, 0.25))
        yaw = grasp_yaw(rng.uniform(-math.pi, math.pi), gripper_yaw(pw.kinematics.fk(q)[1]))
        t = time.perf_counter()
        res = pw.kinematics.ik(target, top_down_orientation(yaw), q)
        times.append((time.perf_counter() - t) * 1e3)
        misses += not res
        q = res.q if res else HOME_Q
    return times, misses


def bench_physics(steps: int, repeats: int) -> tuple[list, list]:
    """Physics steps per second: holding still, and along a Python-driven quintic motion."""
    still, moving = [], []
    with World(SCENE) as world:
        for _ in range(repeats):
            t = time.perf_counter()
            world.step(steps)
            still.append(steps / (time.perf_counter() - t))
            target = HOME_Q + np.array([0.5, 0.3, 0.0, 0.3, 0.0, 0.0, 0.0])
            t = time.perf_counter()
            world.move_to(target, steps * world.time_step)
            moving.append(steps / (time.perf_counter() - t))
            world.move_to(HOME_Q, 0.5)
    return still, moving


def bench_snapshots(repeats: int) -> dict[str, list]:
    """Milliseconds per snapshot (exact and plain) and per restore."""
    out: dict[str, list] = {"exact": [], "plain": [], "restore": []}
    with World(SCENE) as world:
        for _ in range(repeats):
            for kind in ("exact", "plain"):
                t = time.perf_counter()
                snap = world.snapshot(exact=kind == "exact")
                out[kind].append((time.perf_counter() - t) * 1e3)
            t = time.perf_counter()
            world.restore(snap)
            out["restore"].append((time.perf_counter() - t) * 1e3)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--checks", type=int, default=2000, help="checks per repeat")
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    print(f"seed {args.seed}, {args.checks} per repeat, {args.repeats} repeats (medians)")
    with PlanningWorld(SCENE, seed=args.seed) as pw:
        qs = rng.uniform(Q_LOWER, Q_UPPER, (args.checks, 7))
        free = sum(pw.check(q) for q in qs) / len(qs)
        for label, held in (("no held block", None), ("held block", Grasp.centered("green"))):
            us = bench_checks(pw, qs, held, args.repeats)
            print(
                f"collision check, {label}: {statistics.median(us):.1f} us "
                f"(min {min(us):.1f}, max {max(us):.1f}; {free:.0%} of configurations free)"
            )
        ik, misses = bench_ik(pw, args.checks // 4, rng)
        print(
            f"IK top-down over the table: median {np.median(ik):.2f} ms, "
            f"p95 {np.percentile(ik, 95):.2f} ms, {misses} misses in {len(ik)}"
        )
        far = [pw.kinematics.ik((2.0, 0.0, 0.3), top_down_orientation(0.0)) for _ in range(20)]
        t = time.perf_counter()
        pw.kinematics.ik((0.05, 0.0, 0.1), top_down_orientation(0.0))
        print(
            f"IK unreachable: {(time.perf_counter() - t) * 1e3:.2f} ms inside the reach sphere "
            f"(all {len(far)} 2 m away rejected: {all(not r for r in far)})"
        )
    still, moving = bench_physics(args.checks, args.repeats)
    print(
        f"physics, Panda + 5 cubes at 240 Hz: {statistics.median(still):,.0f} steps/s holding, "
        f"{statistics.median(moving):,.0f} steps/s along a quintic move"
    )
    snaps = bench_snapshots(args.repeats * 4)
    print(
        f"snapshot: exact {statistics.median(snaps['exact']):.2f} ms, "
        f"plain {statistics.median(snaps['plain']):.3f} ms, "
        f"restore {statistics.median(snaps['restore']):.3f} ms"
    )


if __name__ == "__main__":
    main()
