"""Looking again: where the arm goes so that the camera sees a block it may be hiding.

A grasp that closes on nothing puts the block's estimate in doubt: the camera may not have seen
the block since the hand came over it (a camera above the table sees the back of the hand
then). Before the next try the arm moves to where the camera model says it hides nothing of
the block's surroundings, and waits there for a frame.

Candidates, nearest first: the hand straight up from where it is (:data:`LIFTS`), the arm swung
about its base (:data:`SWINGS`), and the home configuration. One is taken when one camera's rays
to the block's top and to points around it at that height (:data:`AROUND`: where a nudge the
camera missed may have put it) all meet no link of the arm, the configuration is collision-free,
and a motion to it is found (straight first, else planned).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from mmrf_cli.core.geometry import Pose
from mmrf_cli.core.panda import HOME_Q, Q_LOWER, Q_UPPER

if TYPE_CHECKING:
    from mmrf_cli.core.camera_model import Pinhole
    from mmrf_cli.core.subtask import Grasp
    from mmrf_cli.motion.motion_planner import MotionPlanner
    from mmrf_cli.sim.kinematics import Kinematics
    from mmrf_cli.sim.planning_world import PlanningWorld

#: Radius around the last estimate the camera must see [m]: a nudge it missed moves a block a
#: few centimetres.
AROUND = 0.06
#: Points on that circle.
RING = 8
#: Lifts of the hand tried, straight up [m].
LIFTS = (0.15, 0.3)
#: Turns of the arm about its base tried [rad].
SWINGS = (0.7, -0.7, 1.4, -1.4)
#: Search time of a planned motion to a candidate [s].
BUDGET = 0.5


def targets(position: np.ndarray, size: float) -> np.ndarray:
    """(1 + RING, 3) points a camera must see [m]: the top of the block at ``position`` and
    points around it at that height."""
    top = np.asarray(position, dtype=float) + np.array([0.0, 0.0, size / 2])
    angles = np.linspace(0.0, 2 * math.pi, RING, endpoint=False)
    ring = np.stack([np.cos(angles), np.sin(angles), np.zeros(RING)], axis=1) * AROUND
    return np.vstack([top, top + ring])


class Viewpoint:
    """Finds where the arm hides nothing of a block from one of the cameras.

    Args:
        world: the planning world, with the blocks and obstacles as measured.
        motion: plans the motion there.
        kinematics: the planning world's kinematics (for the lifts).
        cameras: the scenario's cameras.
    """

    def __init__(
        self,
        world: PlanningWorld,
        motion: MotionPlanner,
        kinematics: Kinematics,
        cameras: Sequence[Pinhole],
    ) -> None:
        self.world, self.motion, self.kinematics = world, motion, kinematics
        self.cameras = tuple(cameras)

    def hides(self, q: np.ndarray, points: np.ndarray, held: Grasp | None = None) -> bool:
        """Whether the arm at ``q`` (holding ``held``) stands, for every camera, between it
        and one of ``points`` ((N, 3) [m]): no camera sees them all."""
        return all(
            bool(np.any(self.world.robot_in_view(q, camera.eye, points, held)))
            for camera in self.cameras
        )

    def find(
        self, q: np.ndarray, block: Pose, size: float, held: Grasp | None = None
    ) -> np.ndarray | None:
        """(n, 7) path [rad] from ``q`` to a configuration from which the camera sees the block
        last estimated at ``block`` (edge ``size`` [m]) and its surroundings; None when no
        candidate does (or when ``q`` itself hides nothing)."""
        points = targets(np.asarray(block[0], dtype=float), size)
        q = np.asarray(q, dtype=float)
        if not self.hides(q, points, held):
            return None
        for candidate in self._candidates(q):
            if not self.world.check(candidate, held) or self.hides(candidate, points, held):
                continue
            if self.world.check_motion(q, candidate, held):
                return np.array([q, candidate])
            found = self.motion.plan(q, candidate, held=held, budget=BUDGET)
            if found:
                return np.asarray(found.path, dtype=float)
        return None

    def _candidates(self, q: np.ndarray) -> list[np.ndarray]:
        out = []
        pos, orn = self.kinematics.fk(q)
        for lift in LIFTS:
            found = self.kinematics.ik(pos + np.array([0.0, 0.0, lift]), orn, q)
            if found:
                out.append(np.asarray(found.q, dtype=float))
        for swing in SWINGS:
            turned = q.copy()
            turned[0] += swing
            if Q_LOWER[0] <= turned[0] <= Q_UPPER[0]:
                out.append(turned)
        out.append(np.asarray(HOME_Q, dtype=float))
        return out
