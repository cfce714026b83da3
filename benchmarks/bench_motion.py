"""Motion planning of typical subtask moves in the stack scene.

Run: python benchmarks/bench_motion.py [--seeds N] [--planner NAME] [--budget S] [--recheck R]
Moves: home -> 0.1 m above each block (free), and 0.1 m above one block -> above another
holding the first (held, every ordered pair), in the stack scene as it is and with a tower of
five cubes standing among the blocks. Each seed is a MotionPlanner seed. Prints, per kind of
move: median and p95 ms per plan, straight-line fraction, median length before and after
shortening (rad, and their ratio over the searched paths), collision checks per plan, the
cost of still_valid on the returned paths (ms, full cost since they are valid) and on the
same paths with a cube put across them (ms, early exit), the fraction of returned paths that
touch something when re-checked every R rad (five times finer than the planner), and the
median execution time of the paths at the scenario's speed.
"""

from __future__ import annotations

import argparse
import dataclasses
import statistics
import time
from collections import defaultdict
from pathlib import Path

import numpy as np

from mmrf_cli.core.geometry import top_down_orientation
from mmrf_cli.core.panda import HOME_Q
from mmrf_cli.core.subtask import Grasp
from mmrf_cli.motion.motion_planner import MotionPlanner
from mmrf_cli.motion.path_sampling import interpolate
from mmrf_cli.motion.planners import DEFAULT_PLANNER, PLANNERS
from mmrf_cli.motion.trajectory import time_parameterize
from mmrf_cli.scenario import Block
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.sim.planning_world import PlanningWorld

SCENARIO = Path(__file__).resolve().parent.parent / "scenarios" / "stack_none.yaml"
HEIGHT = 0.1  # [m] of the grasp target above a block's top
TOWER_AT = (0.47, -0.02)  # [m] among red, green, blue and yellow
UPRIGHT = (0.0, 0.0, 0.0, 1.0)


def above(pw: PlanningWorld, block: str) -> np.ndarray:
    """Top-down configuration HEIGHT above a block's top."""
    (x, y, z), _ = pw.block_pose(block)
    size = pw.scenario.block(block).size
    res = pw.kinematics.ik((x, y, z + size / 2 + HEIGHT), top_down_orientation(0.0))
    if not res:
        raise RuntimeError(f"no IK above {block}")
    return res.q


def moves(pw: PlanningWorld, blocks: list[str]) -> list[tuple[str, np.ndarray, np.ndarray, str]]:
    """(kind, start, goal, held block or "") of every benchmarked move."""
    tops = {b: above(pw, b) for b in blocks}
    out = [("free", HOME_Q, tops[b], "") for b in blocks]
    out += [("held", tops[a], tops[b], a) for a in blocks for b in blocks if a != b]
    return out


def blocker(pw: PlanningWorld, path: np.ndarray) -> tuple[float, float, float]:
    """Where a cube sits across ``path``: at the grasp target halfway along it."""
    dense = interpolate(path, 0.01)
    pos, _ = pw.kinematics.fk(dense[len(dense) // 2])
    return tuple(map(float, pos))  # type: ignore[return-value]


def run(pw: PlanningWorld, label: str, args: argparse.Namespace, blocks: list[str]) -> None:
    stats: dict[str, dict[str, list[float]]] = defaultdict(lambda: defaultdict(list))
    todo = moves(pw, blocks)
    speed = pw.scenario.robot.speed
    for seed in range(args.seeds):
        mp = MotionPlanner(pw, seed=seed)
        for kind, start, goal, held_name in todo:
            held = Grasp.centered(held_name) if held_name else None
            res = mp.plan(start, goal, held=held, planner=args.planner, budget=args.budget)
            s = stats[kind]
            s["ok"].append(bool(res))
            s["ms"].append(res.time * 1e3)
            s["checks"].append(res.checks)
            if not res:
                continue
            s["straight"].append(res.straight_line)
            if not res.straight_line:
                s["search_ms"].append(res.time * 1e3)
                s["raw"].append(res.length_raw)
                s["short"].append(res.length)
                s["ratio"].append(res.length / res.length_raw)
            t = time.perf_counter()
            mp.still_valid(res.path, held=held)
            s["valid_ms"].append((time.perf_counter() - t) * 1e3)
            spare = "yellow" if held_name != "yellow" else "blue"
            if seed == 0:
                home = pw.block_pose(spare)
                pw.set_block_pose(spare, blocker(pw, res.path), UPRIGHT)
                t = time.perf_counter()
                crossed = mp.still_valid(res.path, held=held)
                s["blocked_ms"].append((time.perf_counter() - t) * 1e3)
                s["blocked_found"].append(not crossed)
                pw.set_block_pose(spare, *home)
            if args.recheck > 0:
                dense = interpolate(res.path, args.recheck)
                s["touch"].append(not all(pw.check(q, held) for q in dense))
            s["exec_s"].append(time_parameterize(res.path, speed).duration)
    for kind, s in stats.items():
        ms = np.array(s["ms"])
        line = (
            f"{label}, {kind} ({len(ms)} plans, {sum(s['ok'])} solved): "
            f"median {np.median(ms):.1f} ms, p95 {np.percentile(ms, 95):.1f} ms, "
            f"straight line {np.mean(s['straight']):.0%}, "
            f"checks/plan median {np.median(s['checks']):.0f}"
        )
        print(line)
        if s["ratio"]:
            print(
                f"  {len(s['ratio'])} searched: median {np.median(s['search_ms']):.1f} ms, "
                f"p95 {np.percentile(s['search_ms'], 95):.1f} ms, length {np.median(s['raw']):.2f}"
                f" -> {np.median(s['short']):.2f} rad (median ratio {np.median(s['ratio']):.2f})"
            )
        blocked = (
            f"{statistics.median(s['blocked_ms']):.2f} ms with a cube across it "
            f"({sum(s['blocked_found'])}/{len(s['blocked_found'])} seen)"
            if s["blocked_ms"]
            else ""
        )
        print(f"  still_valid: {statistics.median(s['valid_ms']):.2f} ms on the path, {blocked}")
        touch = f"{np.mean(s['touch']):.2%} touch at {args.recheck} rad, " if s["touch"] else ""
        print(f"  {touch}execution {np.median(s['exec_s']):.2f} s at speed {speed}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--planner", default=DEFAULT_PLANNER, choices=sorted(PLANNERS))
    parser.add_argument("--budget", type=float, default=1.0, help="search budget per plan [s]")
    parser.add_argument("--recheck", type=float, default=0.001, help="re-check step [rad]")
    args = parser.parse_args()
    scenario = load_scenario(SCENARIO)
    blocks = [b.name for b in scenario.blocks]
    tower = [Block("t0", position=TOWER_AT)] + [
        Block(f"t{i}", on=f"t{i - 1}") for i in (1, 2, 3, 4)
    ]
    print(
        f"{SCENARIO.name}, planner {args.planner}, budget {args.budget} s, seeds 0-{args.seeds - 1}"
    )
    with PlanningWorld(scenario) as pw:
        run(pw, "stack scene", args, blocks)
    with PlanningWorld(dataclasses.replace(scenario, blocks=scenario.blocks + tuple(tower))) as pw:
        run(pw, "with a 0.25 m tower", args, blocks)


if __name__ == "__main__":
    main()
