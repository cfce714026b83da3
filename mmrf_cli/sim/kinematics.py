"""Panda kinematics in a pybullet client: forward and inverse kinematics of the grasp target.

Forward and inverse kinematics run on a Panda body in a pybullet client, normally the planning
world's (:attr:`mmrf_cli.sim.planning_world.PlanningWorld.kinematics`); they move that body's
joints, within the datasheet limits of :mod:`mmrf_cli.core.panda`. Quaternions are
(x, y, z, w), as pybullet has them.
"""

from __future__ import annotations

import math
from collections import OrderedDict
from enum import Enum
from typing import NamedTuple

import numpy as np

from mmrf_cli.core.geometry import quat_angle, quat_conjugate, quat_multiply
from mmrf_cli.core.panda import (
    FINGER_OPEN,
    GRASP_LINK,
    HOME_Q,
    MOVABLE_JOINTS,
    Q_LOWER,
    Q_UPPER,
    SHOULDER_HEIGHT,
)
from mmrf_cli.errors import MmrfError

IK_TOLERANCE = 1e-4  # [m] position error a solution must reach
IK_ANGLE_TOLERANCE = 1e-3  # [rad] orientation error a solution must reach
IK_ROUNDS = 6  # from the seed, from home, then up to 4 from random configurations
#: Rounds that draw no random restart (the seed's and home's).
DETERMINISTIC_ROUNDS = 2
#: Queries remembered: the Subtask Planner asks the same poses from the same seeds every
#: cycle while the blocks they belong to stand still.
MEMO_SIZE = 1024
IK_ITERATIONS = 100
IK_RESIDUAL = 1e-5
REFINE_STEPS = 12
REFINE_DAMPING = 1e-6  # Levenberg damping of the refinement [m^2]
#: Farther than this from the shoulder no pose is reachable [m] (arm 0.855 + hand 0.17, rounded up).
REACH = 1.1


class IKStatus(str, Enum):
    """Outcome of an inverse-kinematics query."""

    SUCCESS = "success"
    UNREACHABLE = "unreachable"


class IKResult(NamedTuple):
    """Result of :meth:`Kinematics.ik`.

    Attributes:
        status: SUCCESS when ``q`` reaches the pose within the tolerances, else UNREACHABLE.
        q: (7,) the solution [rad]; on failure the best configuration tried (within limits).
        error: position error of ``q`` [m] (inf when nothing was tried).
        angle_error: orientation error of ``q`` [rad].
        rounds: IK rounds used.
    """

    status: IKStatus
    q: np.ndarray
    error: float
    angle_error: float
    rounds: int

    def __bool__(self) -> bool:
        """Whether the pose was reached."""
        return self.status is IKStatus.SUCCESS


class Kinematics:
    """Forward and inverse kinematics of one Panda body in one pybullet client.

    Both move the body's arm joints (the planning world resets them before every check anyway).

    Args:
        client: pybullet client id.
        robot: body id of the Panda in that client.
        seed: seed of the generator for random IK restarts.
        memo: IK queries remembered (0: none).
    """

    def __init__(self, client: int, robot: int, seed: int = 0, memo: int = MEMO_SIZE) -> None:
        from mmrf_cli.sim.client import bullet

        self._p = bullet()
        self._cid = client
        self._robot = robot
        self._rng = np.random.default_rng(seed)
        base = self._p.getBasePositionAndOrientation(robot, physicsClientId=client)[0]
        self._shoulder = np.array([base[0], base[1], base[2] + SHOULDER_HEIGHT])
        self._fingers = [[FINGER_OPEN], [FINGER_OPEN]]
        self._memo: OrderedDict[tuple, IKResult] = OrderedDict()
        self._memo_size = memo

    def set_q(self, q: np.ndarray) -> None:
        """Puts the arm at the (7,) configuration ``q`` [rad] (fingers open)."""
        self._p.resetJointStatesMultiDof(
            self._robot,
            MOVABLE_JOINTS,
            [[float(v)] for v in q] + self._fingers,
            physicsClientId=self._cid,
        )

    def fk(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Forward kinematics of the grasp target (link 11).

        Args:
            q: (7,) joint angles [rad].

        Returns:
            (3,) position [m] and (4,) orientation quaternion of ``panda_grasptarget``.
        """
        q = np.asarray(q, dtype=float)
        if q.shape != (7,):
            raise MmrfError(f"q must have shape (7,), got {q.shape}")
        self.set_q(q)
        return self._grasp_pose()

    def _grasp_pose(self) -> tuple[np.ndarray, np.ndarray]:
        s = self._p.getLinkState(
            self._robot, GRASP_LINK, computeForwardKinematics=1, physicsClientId=self._cid
        )
        return np.array(s[4]), np.array(s[5])

    def ik(
        self,
        position: np.ndarray,
        orientation: np.ndarray,
        seed_q: np.ndarray | None = None,
        *,
        tolerance: float = IK_TOLERANCE,
        angle_tolerance: float = IK_ANGLE_TOLERANCE,
        rounds: int = IK_ROUNDS,
    ) -> IKResult:
        """Inverse kinematics of the grasp target, within the joint limits.

        Each round runs pybullet's damped least squares (100 iterations, residual 1e-5),
        brings the answer into the joint limits and refines it with Gauss-Newton steps that
        respect the limits, checking by forward kinematics. The first round starts from
        ``seed_q``, the second from :data:`HOME_Q`, the others from random configurations,
        until both errors are below their tolerances or the rounds are spent. A query solved
        without a random restart is remembered (the same arguments give the same answer,
        without moving the body).

        Args:
            position: (3,) target position [m].
            orientation: (4,) target orientation quaternion.
            seed_q: (7,) configuration to start from [rad]; default :data:`HOME_Q`.
            tolerance: position tolerance [m].
            angle_tolerance: orientation tolerance [rad].
            rounds: rounds at most.

        Returns:
            An IKResult; an unreachable pose gives status UNREACHABLE, never an exception.
        """
        position = np.asarray(position, dtype=float).reshape(3)
        orientation = np.asarray(orientation, dtype=float).reshape(4)
        orientation = orientation / np.linalg.norm(orientation)
        seed = HOME_Q if seed_q is None else np.asarray(seed_q, dtype=float).reshape(7)
        if np.linalg.norm(position - self._shoulder) > REACH:
            return IKResult(IKStatus.UNREACHABLE, seed.copy(), math.inf, math.inf, 0)
        key = (position.tobytes(), orientation.tobytes(), seed.tobytes(), tolerance,
               angle_tolerance, rounds)
        hit = self._memo.get(key)
        if hit is not None:
            self._memo.move_to_end(key)
            return hit._replace(q=hit.q.copy())
        result = self._solve(position, orientation, seed, tolerance, angle_tolerance, rounds)
        # Kept only when no random restart was drawn: a later query then gets what solving
        # again would give, and the generator is where it would be.
        if result and result.rounds <= DETERMINISTIC_ROUNDS and self._memo_size:
            self._memo[key] = result._replace(q=result.q.copy())
            if len(self._memo) > self._memo_size:
                self._memo.popitem(last=False)
        return result

    def _solve(
        self,
        position: np.ndarray,
        orientation: np.ndarray,
        start: np.ndarray,
        tolerance: float,
        angle_tolerance: float,
        rounds: int,
    ) -> IKResult:
        best = (math.inf, math.inf, np.clip(start, Q_LOWER, Q_UPPER))
        for r in range(1, rounds + 1):
            q = self._bullet_ik(position, orientation, start)
            q, err, ang = self._refine(q, position, orientation, tolerance, angle_tolerance)
            if err < tolerance and ang < angle_tolerance:
                return IKResult(IKStatus.SUCCESS, q, err, ang, r)
            if err + 0.1 * ang < best[0] + 0.1 * best[1]:
                best = (err, ang, q)
            # A seed far along a chain of solutions can sit in an awkward branch: restart
            # from home first (the branch top-down grasps live in), then at random.
            start = HOME_Q if r == 1 else self._rng.uniform(Q_LOWER, Q_UPPER)
        return IKResult(IKStatus.UNREACHABLE, best[2], best[0], best[1], rounds)

    def _bullet_ik(
        self, position: np.ndarray, orientation: np.ndarray, start: np.ndarray
    ) -> np.ndarray:
        """pybullet's damped least squares from ``start``, brought into the joint limits."""
        self.set_q(start)
        sol = self._p.calculateInverseKinematics(
            self._robot,
            GRASP_LINK,
            position.tolist(),
            orientation.tolist(),
            maxNumIterations=IK_ITERATIONS,
            residualThreshold=IK_RESIDUAL,
            physicsClientId=self._cid,
        )
        q = np.array(sol[:7])
        # Revolute joints may come back a full turn off.
        q = np.where(q > Q_UPPER, q - 2 * math.pi, q)
        q = np.where(q < Q_LOWER, q + 2 * math.pi, q)
        return np.clip(q, Q_LOWER, Q_UPPER)

    def _refine(
        self,
        q: np.ndarray,
        position: np.ndarray,
        orientation: np.ndarray,
        tolerance: float,
        angle_tolerance: float,
    ) -> tuple[np.ndarray, float, float]:
        """Gauss-Newton steps on the 6-D pose error, within the limits.

        pybullet's solver slows to a factor of ~2.5 per call near the target; these steps
        converge quadratically, so a few reach 1e-6 m.

        Returns:
            The configuration, its position error [m] and orientation error [rad].
        """
        p, zeros = self._p, [0.0] * len(MOVABLE_JOINTS)
        for _ in range(REFINE_STEPS):
            pos, orn = self.fk(q)
            dp = position - pos
            rel = quat_multiply(orientation, quat_conjugate(orn))
            if rel[3] < 0:
                rel = -rel
            s = float(np.linalg.norm(rel[:3]))
            ang = 2.0 * math.atan2(s, rel[3])
            err = float(np.linalg.norm(dp))
            if err < tolerance and ang < angle_tolerance:
                return q, err, ang
            dw = rel[:3] * (ang / s) if s > 1e-12 else np.zeros(3)
            lin, rot = p.calculateJacobian(
                self._robot,
                GRASP_LINK,
                [0.0, 0.0, 0.0],
                [*map(float, q), FINGER_OPEN, FINGER_OPEN],
                zeros,
                zeros,
                physicsClientId=self._cid,
            )
            jac = np.vstack([np.array(lin)[:, :7], np.array(rot)[:, :7]])
            e = np.concatenate([dp, dw])
            damping = REFINE_DAMPING * np.eye(6)
            step = jac.T @ np.linalg.solve(jac @ jac.T + damping, e)
            # A joint at its limit that the step pushes further out is frozen and the others
            # take up its share, instead of stalling on the clipped step.
            blocked = ((q <= Q_LOWER) & (step < 0)) | ((q >= Q_UPPER) & (step > 0))
            if blocked.any():
                jac[:, blocked] = 0.0
                step = jac.T @ np.linalg.solve(jac @ jac.T + damping, e)
            q = np.clip(q + step, Q_LOWER, Q_UPPER)
        pos, orn = self.fk(q)
        return q, float(np.linalg.norm(position - pos)), quat_angle(orn, orientation)
