"""The paper's motion planner on this machine: pybullet-planning against our OMPL planner.

Run: pip install -e '.[bench]'; python benchmarks/bench_paper_planner.py [--seeds N] [--json FILE]

The paper plans motions with PDDLStream's pure-Python planners: pybullet-planning's
``plan_joint_motion`` (the direct path, then bidirectional RRT with random restarts, then
smoothing). Both planners get the same queries in the same planning world (bench_motion.py's
moves: from home to above each block with the hand empty, and between blocks holding one; in the
stack scene as it is and with a tower of five cubes among the blocks). Each query is planned by
our MotionPlanner (rrtconnect, straight line first, then shortening) and by
``plan_joint_motion`` at its defaults (0.05 rad extension steps, 2 restarts, 20 smoothing
iterations). Prints, per scene, kind of move (free, held) and whether our straight line was
blocked (searched) or not (direct), the median time of each and their ratio, and then R, the
ratio of the medians over all queries: the ``--compute-scale`` at which our clock prices
thinking like the paper's software on this machine."""

from __future__ import annotations

import argparse
import dataclasses
import random
import statistics
import time
from collections import defaultdict
from typing import Any

import numpy as np
import pybullet_planning as pp
from bench_json import add_json_option, write_json
from bench_motion import SCENARIO, TOWER_AT, moves

from mmrf_cli.core.panda import ARM_JOINTS, FINGER_JOINTS, GRASP_LINK, HAND_LINK, WRIST_LINK
from mmrf_cli.core.subtask import Grasp
from mmrf_cli.motion.motion_planner import MotionPlanner
from mmrf_cli.scenario import Block, Scenario
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.sim.planning_world import PlanningWorld


def paper_plan(pw: PlanningWorld, start: np.ndarray, goal: np.ndarray, held: str) -> float:
    """Wall time [s] of ``plan_joint_motion`` from ``start`` to ``goal`` (holding ``held``)."""
    robot, blocks = pw.bodies.robot, pw.bodies.blocks
    pw.kinematics.set_q(start)  # it plans from the robot's current configuration
    attachments, extra = [], set()
    if held:
        grasp = Grasp.centered(held)
        attachment = pp.Attachment(
            robot, GRASP_LINK, (grasp.position, grasp.orientation), blocks[held]
        )
        attachment.assign()
        attachments = [attachment]
        # The fingers and the hand hold the block: their contact is not a collision.
        extra = {((robot, link), (blocks[held], -1)) for link in (HAND_LINK, *FINGER_JOINTS)}
    obstacles = [pw.bodies.table, *(b for name, b in blocks.items() if name != held)]
    t0 = time.perf_counter()
    path = pp.plan_joint_motion(
        robot,
        list(ARM_JOINTS),
        list(map(float, goal)),
        obstacles=obstacles,
        attachments=attachments,
        self_collisions=True,
        disabled_collisions={(WRIST_LINK, HAND_LINK)},  # their meshes always overlap
        extra_disabled_collisions=extra,
    )
    elapsed = time.perf_counter() - t0
    if path is None:
        raise RuntimeError(
            f"plan_joint_motion found no path ({'held ' + held if held else 'free'})"
        )
    return elapsed


def with_tower(scenario: Scenario) -> Scenario:
    """The scene with five cubes stacked among the blocks (as bench_motion.py has it)."""
    tower = [Block("t0", position=TOWER_AT)] + [
        Block(f"t{i}", on=f"t{i - 1}") for i in (1, 2, 3, 4)
    ]
    return dataclasses.replace(scenario, blocks=scenario.blocks + tuple(tower))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=3, help="planner seeds per query")
    add_json_option(parser)
    args = parser.parse_args()
    started = time.perf_counter()
    base = load_scenario(SCENARIO)
    ours_all, paper_all = [], []
    groups: list[dict[str, Any]] = []
    for label, scenario in (("stack scene", base), ("with a tower", with_tower(base))):
        times: dict[str, dict[str, list[float]]] = defaultdict(lambda: defaultdict(list))
        with PlanningWorld(scenario) as pw:
            pp.set_client(pw.client)
            blocks = [b.name for b in base.blocks]
            queries = moves(pw, blocks)
            for seed in range(args.seeds):
                ours = MotionPlanner(pw, seed=seed)
                random.seed(seed)
                np.random.seed(seed)
                for kind, start, goal, held in queries:
                    grasp = Grasp.centered(held) if held else None
                    res = ours.plan(start, goal, held=grasp)
                    if not res:
                        raise RuntimeError(f"our planner found no path: {res.status.value}")
                    poses = {b: pw.block_pose(b) for b in blocks}
                    paper = paper_plan(pw, start, goal, held)
                    for group in (kind, "searched" if not res.straight_line else "direct"):
                        times[group]["ours"].append(res.time)
                        times[group]["paper"].append(paper)
                    for b, pose in poses.items():  # the attachment moved the held block
                        pw.set_block_pose(b, *pose)
        for kind, t in times.items():
            o, p = statistics.median(t["ours"]), statistics.median(t["paper"])
            print(
                f"{label}, {kind} ({len(t['ours'])} queries): ours {o * 1e3:.1f} ms, "
                f"plan_joint_motion {p * 1e3:.1f} ms, ratio {p / o:.1f}"
            )
            groups.append(
                {
                    "scene": label,
                    "group": kind,
                    "queries": len(t["ours"]),
                    "ours_median_ms": o * 1e3,
                    "paper_median_ms": p * 1e3,
                    "ratio": p / o,
                }
            )
            if kind in ("free", "held"):
                ours_all += t["ours"]
                paper_all += t["paper"]
    ours_med, paper_med = statistics.median(ours_all), statistics.median(paper_all)
    r = paper_med / ours_med
    print(
        f"R = {r:.0f} (median {paper_med * 1e3:.1f} ms against "
        f"{ours_med * 1e3:.1f} ms over {len(ours_all)} queries): "
        f"mmrf compare --compute-scale {r:.0f} prices thinking like the paper's planner here"
    )
    results = {
        "seeds": args.seeds,
        "groups": groups,
        "queries": len(ours_all),
        "ours_median_ms": ours_med * 1e3,
        "paper_median_ms": paper_med * 1e3,
        "r": r,
        "compute_scale": round(r),
    }
    write_json(args.json, results, started)


if __name__ == "__main__":
    main()
