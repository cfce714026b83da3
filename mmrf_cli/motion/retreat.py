"""Straight retreats of the hand: the way out of a shelf, a box or a cage.

A configuration deep among obstacles (a grasp in a shelf) is left along a narrow cone of joint
space: random joint-space directions rarely find it, while the hand drawn straight back
along its approach, or lifted, does. A retreat is a chain of configurations that move the
grasp point by ``step`` at a time along a fixed world direction, the hand's orientation
kept, by damped least squares on the arm's Jacobian (from the sphere model's forward
kinematics, which are pybullet's to within a micrometre). Nothing here checks collisions:
the caller picks which configurations of a chain it can reach.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from mmrf_cli.core.panda import Q_LOWER, Q_UPPER
from mmrf_cli.motion.sphere_kernels import HELD, frames

#: Grasp-point displacement per configuration of a retreat [m].
RETREAT_STEP = 0.01
#: How far a retreat goes at most [m]: out of a shelf 25-40 cm deep from its front, past
#: the hand's length.
RETREAT_LENGTH = 0.3
#: Damping of the least squares [m]: keeps a step finite near a singularity.
DAMPING = 0.02
#: A retreat ends where one step turns a joint by more than this [rad] (a singularity).
MAX_JOINT_STEP = 0.15
#: ... or where the grasp point is farther than this from the line [m].
OFF_LINE = 0.005


def jacobian(q: np.ndarray, chain: np.ndarray, finger: float) -> tuple[np.ndarray, np.ndarray]:
    """(6, 7) Jacobian of the grasp point's linear and angular velocity [m/rad, 1], and the
    (4, 4) grasp frame at ``q``. Every joint turns about its frame's z."""
    return _jacobian(np.asarray(q, dtype=float), chain, float(finger))


@njit(cache=True)
def _jacobian(q: np.ndarray, chain: np.ndarray, finger: float) -> tuple[np.ndarray, np.ndarray]:
    fr = frames(q, chain, finger)
    tip = fr[HELD, :3, 3]
    jac = np.empty((6, 7))
    for j in range(7):
        z, o = fr[j + 1, :3, 2], fr[j + 1, :3, 3]
        r = tip - o
        jac[0, j] = z[1] * r[2] - z[2] * r[1]
        jac[1, j] = z[2] * r[0] - z[0] * r[2]
        jac[2, j] = z[0] * r[1] - z[1] * r[0]
        jac[3:, j] = z
    return jac, fr[HELD].copy()


def retreat(
    q: np.ndarray, direction: np.ndarray, chain: np.ndarray, finger: float,
    step: float = RETREAT_STEP, length: float = RETREAT_LENGTH,
) -> np.ndarray:
    """(K, 7) configurations [rad] whose grasp point moves from ``q``'s along ``direction``
    (unit, world frame) by ``step`` each, the hand's orientation kept; ``q`` excluded.

    Each step aims at the next point of the line from where the last one ended (closed
    loop: errors do not add up). A joint the step would take past its limit is held and the
    others solve; the retreat ends early (fewer rows, (0, 7) at once) where two joints are
    held, a step turns a joint by more than :data:`MAX_JOINT_STEP`, or the hand leaves the
    line by more than :data:`OFF_LINE`.
    """
    cur = np.asarray(q, dtype=float).copy()
    d = np.asarray(direction, dtype=float)
    _jac, start = jacobian(cur, chain, finger)
    out = []
    for k in range(1, round(length / step) + 1):
        jac, frame = jacobian(cur, chain, finger)
        twist = np.concatenate([start[:3, 3] + k * step * d - frame[:3, 3],
                                _rotation_error(start[:3, :3], frame[:3, :3])])
        locked = np.zeros(7, dtype=bool)
        while True:
            task = np.where(locked, 0.0, jac)
            dq = task.T @ np.linalg.solve(task @ task.T + DAMPING**2 * np.eye(6), twist)
            past = ~locked & ((cur + dq < Q_LOWER) | (cur + dq > Q_UPPER))
            if not past.any():
                break
            locked |= past
        if np.max(np.abs(dq)) > MAX_JOINT_STEP or locked.sum() > 1:
            break
        cur = cur + dq
        tip = jacobian(cur, chain, finger)[1][:3, 3] - start[:3, 3]
        if np.linalg.norm(tip - (tip @ d) * d) > OFF_LINE:
            break
        out.append(cur)
    return np.array(out).reshape(-1, 7)


def _rotation_error(want: np.ndarray, have: np.ndarray) -> np.ndarray:
    """(3,) small rotation [rad] that turns ``have`` into ``want`` (world frame)."""
    r = want @ have.T
    return 0.5 * np.array([r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]])


def retreat_directions(q: np.ndarray, chain: np.ndarray, finger: float) -> list[np.ndarray]:
    """The directions worth a retreat from ``q``, most likely first: back along the hand's
    approach (its z), up, and toward the robot's base in the horizontal plane."""
    _jac, grasp = jacobian(np.asarray(q, dtype=float), chain, finger)
    back = -grasp[:3, 2]
    toward_base = chain[0][:3, 3] - grasp[:3, 3]
    toward_base[2] = 0.0
    dirs = [back, np.array([0.0, 0.0, 1.0])]
    if np.linalg.norm(toward_base) > 1e-6:
        dirs.append(toward_base / np.linalg.norm(toward_base))
    return dirs
