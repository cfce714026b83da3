"""Whether the arm can take a block at all: IK solutions of its top-down grasps, checked.

Run: python benchmarks/grasp_reach.py SCENARIO BLOCK [--yaws N] [--seeds K] [--clearance M]
[--seed S]

For N grasp yaws evenly around the block (top-down, fingers on two faces, at its start
pose) and for the pose at the grasp and the approach pose above it, IK from K random
seeds within the joint limits; each solution within the limits is checked in the planning
world with the obstacles grown by M (0 by default: the bodies as they are). Prints, per
pose, how many solutions are free and what the others hit. Evidence, not a proof: when
none is free, the block is very likely out of reach for the pick skill (the TAMP Solver
then says "no plan found", not "infeasible").
"""

from __future__ import annotations

import argparse
import collections
import math
import sys
from pathlib import Path

import numpy as np

from mmrf_cli.core.geometry import yaw_quaternion
from mmrf_cli.core.panda import Q_LOWER, Q_UPPER, within_limits
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.skills.primitives import gripper_pose
from mmrf_cli.skills.samplers import top_down_grasp
from mmrf_cli.skills.skill import APPROACH


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario", type=Path)
    ap.add_argument("block")
    ap.add_argument("--yaws", type=int, default=72, help="grasp yaws around the block")
    ap.add_argument("--seeds", type=int, default=40, help="IK seeds per yaw and pose")
    ap.add_argument("--clearance", type=float, default=0.0, help="obstacle growth [m]")
    ap.add_argument("--seed", type=int, default=0, help="seed of the IK seeds")
    args = ap.parse_args()
    scenario = load_scenario(args.scenario)
    starts = scenario.start_positions()
    if args.block not in starts:
        ap.error(f"unknown block {args.block!r}; the blocks: {', '.join(sorted(starts))}")
    pose = (starts[args.block], yaw_quaternion(scenario.block(args.block).yaw))
    rng = np.random.default_rng(args.seed)
    tally: dict[str, collections.Counter[str]] = {"grasp": collections.Counter(),
                                                  "approach": collections.Counter()}
    with PlanningWorld(scenario, seed=args.seed, obstacle_clearance=args.clearance) as world:
        for yaw in np.linspace(-math.pi, math.pi, args.yaws, endpoint=False):
            grasp = top_down_grasp(args.block, pose, float(yaw))
            for name, lift in (("grasp", 0.0), ("approach", APPROACH)):
                target = gripper_pose(pose, grasp, lift)
                for _ in range(args.seeds):
                    found = world.kinematics.ik(np.asarray(target[0]), np.asarray(target[1]),
                                                rng.uniform(Q_LOWER, Q_UPPER))
                    if not found:
                        tally[name]["no IK solution"] += 1
                        continue
                    q = np.asarray(found.q, dtype=float)
                    if not within_limits(q, 0.0):
                        tally[name]["outside the joint limits"] += 1
                        continue
                    hits = world.collisions(q, None, {args.block})
                    what = ", ".join(sorted({h.b for h in hits}))
                    tally[name]["free" if not hits else f"hits {what}"] += 1
    print(f"{scenario.name}: {args.block} at {tuple(round(v, 3) for v in pose[0])}, "
          f"{args.yaws} grasp yaws x {args.seeds} IK seeds (seed {args.seed}), "
          f"obstacles grown by {args.clearance:g} m")
    for name, counts in tally.items():
        parts = ", ".join(f"{k} {v}" for k, v in counts.most_common())
        print(f"  {name}: {counts['free']} free of {sum(counts.values())} ({parts})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
