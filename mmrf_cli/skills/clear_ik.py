"""Approach configurations whose descent clears the obstacles: the arm's other elbows tried.

The Panda reaches a pose with a one-parameter family of elbow positions; IK seeded at the
current configuration returns the one nearest it. Beside a tall obstacle that one may swing
the forearm through it on the way down (a 26 cm box beside the placement: the place's
descent collides, whatever grasp or placement is drawn, and the plan is called infeasible).
:func:`approach_above` keeps IK's answer when its descent is clear of every obstacle, and
otherwise seeds IK with the elbow turned (joint 3, then joint 1 against it) and then at
random configurations (seeded: the same query gives the same answer) until one is. Beside a
26-35 cm box the free ones are rare (6-7 in 80 random seeds): the shoulder turned away and
the elbow swung round over the box.
Blocks are not looked at here: a block in the way is an obstruction the planner handles.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from mmrf_cli.core.geometry import Pose
from mmrf_cli.core.panda import Q_LOWER, Q_UPPER, WRIST_LINK
from mmrf_cli.core.subtask import Grasp
from mmrf_cli.skills.primitives import STRAIGHT_RESOLUTION, gripper_pose

if TYPE_CHECKING:
    from mmrf_cli.skills.primitives import Primitives

#: Seeds tried after IK's own answer: (joint 1, joint 3) offsets from the seed [rad].
ELBOW_SEEDS = ((0.0, 0.6), (0.0, -0.6), (-0.3, 1.2), (0.3, -1.2), (-0.5, 1.8), (0.5, -1.8))
#: Random seeds tried after them.
RANDOM_SEEDS = 40
#: Queries remembered at most.
MEMO_SIZE = 256


def approach_above(
    tools: Primitives,
    block_pose: Pose,
    grasp: Grasp,
    rise: float,
    seed: tuple[float, ...],
    held: Grasp | None,
) -> tuple[np.ndarray | None, str]:
    """(7,) configuration ``rise`` [m] above a grasp or placement at ``block_pose`` whose
    straight descent to it meets no obstacle (carrying ``held``), or IK's own answer when no
    seed gives one (its failure is then reported where it was before); None and why when
    the pose cannot be reached."""
    q, why = tools.ik_above(block_pose, grasp, rise, seed)
    if q is None or _clear(tools, q, block_pose, grasp, held):
        return q, why
    if _hand_blocked(tools, q, block_pose, grasp, held):
        return q, why  # the hand's own poses meet the obstacle: no elbow frees them
    # The binder asks again for the same pose while it redraws other params: answer once.
    world = tools.world
    key = (block_pose, grasp, rise, held, tuple(round(float(v), 4) for v in seed),
           tuple((n, world.obstacle_pose(n)) for n in sorted(world.bodies.obstacles)))
    memo = tools.approach_memo
    if key not in memo:
        if len(memo) >= MEMO_SIZE:  # obstacles that move make new keys: keep it bounded
            memo.clear()
        memo[key] = _other_elbow(tools, block_pose, grasp, rise, seed, held)
    found = memo[key]
    return (q, why) if found is None else (found.copy(), "")


def _other_elbow(
    tools: Primitives,
    block_pose: Pose,
    grasp: Grasp,
    rise: float,
    seed: tuple[float, ...],
    held: Grasp | None,
) -> np.ndarray | None:
    """The first configuration from the turned and random seeds whose descent is clear."""
    base = np.asarray(seed, dtype=float)
    turned = [np.clip(base + np.array([d1, 0, d3, 0, 0, 0, 0]), Q_LOWER, Q_UPPER)
              for d1, d3 in ELBOW_SEEDS]
    rng = np.random.default_rng(len(turned))
    for s in [*turned, *rng.uniform(Q_LOWER, Q_UPPER, (RANDOM_SEEDS, 7))]:
        c, _ = tools.ik_above(block_pose, grasp, rise, tuple(map(float, s)))
        if c is not None and _clear(tools, c, block_pose, grasp, held):
            return c
    return None


def _hand_blocked(tools: Primitives, q: np.ndarray, block_pose: Pose, grasp: Grasp,
                  held: Grasp | None) -> bool:
    """Whether the hand (or the block it holds) meets an obstacle above or at the target:
    poses every elbow shares (a person's hand held over the block, not a wall beside it)."""
    obstacles = set(tools.world.bodies.obstacles)
    down, _ = tools.ik_at(gripper_pose(block_pose, grasp, 0.0), tuple(map(float, q)))
    for c in (q, down):
        if c is None:
            continue
        for hit in tools.world.collisions(c, held, ()):
            if hit.b in obstacles and (hit.a != "robot" or hit.link_a >= WRIST_LINK):
                return True
    return False


def _clear(tools: Primitives, q: np.ndarray, block_pose: Pose, grasp: Grasp,
           held: Grasp | None) -> bool:
    """Whether ``q`` and the straight descent from it meet no obstacle."""
    down, _ = tools.ik_at(gripper_pose(block_pose, grasp, 0.0), tuple(map(float, q)))
    if down is None:
        return True  # unreachable down there: said where the descent is planned
    obstacles = set(tools.world.bodies.obstacles)
    if not obstacles:
        return True
    n = max(1, int(np.ceil(np.max(np.abs(down - q)) / STRAIGHT_RESOLUTION)))
    for i in range(n + 1):
        c = q + (down - q) * (i / n)
        if any(hit.b in obstacles for hit in tools.world.collisions(c, held, ())):
            return False
    return True
