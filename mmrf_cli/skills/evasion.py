"""The Robot Controller's way out of an obstacle's way: an obstacle coming at the still arm.

The guard (:mod:`mmrf_cli.skills.guard`) stops the arm short of an obstacle in its path; a
person's arm that keeps coming would then touch the still robot. While the robot holds still,
:class:`Evasion` looks every look period: it measures the obstacles (the noisy measurement
the State Evaluator reads), estimates their motion (:mod:`mmrf_cli.core.obstacle_track`) and
checks the still arm against where each moving obstacle will be over :data:`HORIZON`, if it
keeps its velocity. When one would come within :data:`MARGIN` of it, it plans a retreat: the
hand drawn straight along a few directions (up, toward the robot's base, sideways out of the
obstacle's way, back along its approach; :func:`~mmrf_cli.motion.retreat.retreat`), each
tried at growing lengths, and up and away at once; the quickest one whose every configuration
on the way is free of the scene (the blocks as measured, the still obstacles) and of the
moving obstacles where they will be when the arm passes, and whose end stays clear of them
for a whole horizon after it gets there; failing that, the one (touching nothing on the way)
whose end they reach the latest, if later than where the arm is. The arm comes back by the
plan: the loop measures the state again, and the next subtask's motion starts from where the
retreat left the arm.

The horizon: a retreat of 10-20 cm at the scenario's speed takes 0.5-1 s, and a person's hand
moves at up to about 0.5 m/s across a table; looking 1.2 s ahead sees a hand 60 cm away, in
time to be gone before it arrives.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from mmrf_cli.core.obstacle_track import ObstacleTrack
from mmrf_cli.core.subtask import Grasp
from mmrf_cli.motion.retreat import jacobian, retreat
from mmrf_cli.motion.sphere_model import panda_model
from mmrf_cli.motion.trajectory import time_parameterize
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.sim.world import World

#: How far ahead the still arm is checked against a moving obstacle [s] (module docstring).
HORIZON = 1.2
#: Spacing of the predicted obstacle poses [s]: at 0.5 m/s, 5 cm apart, within the margin
#: together with the margin's share for the look period.
SAMPLE = 0.1
#: Distance a moving obstacle must keep from the arm [m].
MARGIN = 0.04
#: An obstacle comes at the arm when it is to come nearer than now by more than this [m]
#: (one that stands near the arm and moves away is no threat).
APPROACH = 0.005
#: Distances are measured up to this [m]; farther counts as this far.
REACH = 0.5
#: Fraction of the Panda's limits a retreat moves at (the task's own motions go at
#: ``robot.speed``, 0.3 in the scenarios): a reflex, out of the way in 0.5-0.8 s for 10-20 cm
#: of hand. Full speed did not spare the one contact left in the moving suite (two_arms).
EVADE_SPEED = 0.8
#: Retreat lengths tried, shortest first [m].
LENGTHS = (0.08, 0.12, 0.16, 0.22, 0.3)
#: Configurations checked along one retreat (a straight joint-space segment).
CHECKS = 12
#: Each finger's opening for the retreat's kinematics [m] (the grasp point does not depend
#: on it).
FINGER = 0.04


class Retreat(NamedTuple):
    """A way out for the still arm.

    Attributes:
        path: (2, 7) from the arm's configuration to the retreat's end [rad].
        obstacle: the obstacle it gets out of the way of.
        direction: (3,) the hand's direction of motion (unit, world frame).
        duration: the time the arm takes to get there [s].
    """

    path: np.ndarray
    obstacle: str
    direction: np.ndarray
    duration: float


class Evasion:
    """Looks out for obstacles coming at the still arm, and plans its retreat.

    Args:
        world: the physics world (the obstacles and blocks are measured there).
        checker: the planning world to check in, with the obstacles at their true size (the
            guard's, :meth:`~mmrf_cli.skills.guard.ObstacleGuard.checker`: the guard looks only
            while the arm moves, the evasion only while it is still); its owner closes it.
    """

    def __init__(self, world: World, checker: Callable[[], PlanningWorld]) -> None:
        scenario = world.scenario
        self.world = world
        self.names = tuple(o.name for o in scenario.obstacles)
        self.track = ObstacleTrack(self.names, scenario.sensing.position_noise)
        self.speed = max(scenario.robot.speed, EVADE_SPEED)
        self._orientations = [tuple(map(float, o.quaternion)) for o in scenario.obstacles]
        self._checker = checker
        self._chain: np.ndarray | None = None
        self.looks = 0

    def moving(self) -> bool:
        """Measures the obstacles; whether one is moving."""
        if not self.names:
            return False
        self.looks += 1
        positions, _ = self.world.measure_obstacles()
        self.track.update(self.world.time, positions)
        return bool(self.track.moving.any())

    def threat(self, q: np.ndarray, held: Grasp | None) -> str | None:
        """The moving obstacle (last measured) that comes at the arm at ``q`` ((7,) [rad],
        holding ``held``): nearer than MARGIN within HORIZON, and nearer than now."""
        q = np.asarray(q, dtype=float)
        checker = self._world()
        times = np.arange(0.0, HORIZON + 1e-9, SAMPLE)
        for k in np.flatnonzero(self.track.moving):
            name = self.names[k]
            gaps = []
            for t in times:
                checker.set_obstacles({name: self._poses_at(float(t))[0][name]})
                near = checker.nearest_obstacle(q, held, {name: REACH})
                gaps.append(REACH if near is None else near[1])
            if min(gaps) < MARGIN and min(gaps) < gaps[0] - APPROACH:
                return name
        return None

    def way_out(self, q: np.ndarray, held: Grasp | None, obstacle: str) -> Retreat | None:
        """The quickest retreat from ``q`` out of the way of the moving obstacles, or None."""
        q = np.asarray(q, dtype=float)
        checker = self._world()
        assert self._chain is not None
        self._measure_blocks(checker)
        # What the arm touches already (a block in the open gripper) does not stop it leaving.
        allowed = tuple(
            c.b for c in checker.collisions(q, held, ()) if c.b in checker.bodies.blocks
        )
        best: Retreat | None = None
        # None clear for a whole horizon: the one met the latest, if later than where it is.
        partial, partial_at = None, self._first_meet(q, held, 0.0, HORIZON) or 0.0
        for direction in self._directions(q, obstacle):
            way = retreat(q, direction, self._chain, FINGER)
            for length in LENGTHS:
                k = round(length / 0.01) - 1
                if k >= len(way):
                    break
                target = way[k]
                duration = time_parameterize(np.array([q, target]), self.speed).duration
                if best is not None and duration >= best.duration:
                    break
                kept = self._path_clear(q, target, held, allowed, duration)
                if not kept and not self._path_clear(q, target, held, allowed, duration, 0.0):
                    continue  # it would touch something on the way
                met = self._first_meet(target, held, duration, duration + HORIZON)
                if met is None and kept:
                    best = Retreat(np.array([q, target]), obstacle, direction, duration)
                    break
                met = duration + HORIZON if met is None else met
                if met > partial_at:
                    partial = Retreat(np.array([q, target]), obstacle, direction, duration)
                    partial_at = met
        return best if best is not None else partial

    # -- pieces --------------------------------------------------------------------------

    def _world(self) -> PlanningWorld:
        checker = self._checker()
        if self._chain is None:
            base = np.eye(4)
            base[:3, 3] = checker.collision_scene(None).base
            self._chain = panda_model().chain(base)
        return checker

    def _measure_blocks(self, checker: PlanningWorld) -> None:
        numeric = self.world.numeric_state()
        for i, name in enumerate(numeric.blocks):
            checker.set_block_pose(
                name, tuple(map(float, numeric.positions[i])),
                tuple(map(float, numeric.orientations[i])),
            )

    def _poses_at(self, t: float) -> tuple[dict, dict]:
        """The obstacles' poses ``t`` [s] after the last measurement (the moving ones where
        their velocity takes them), and the margin each must keep."""
        moving = self.track.moving
        poses, margins = {}, {}
        ahead = self.track.ahead(t)
        for i, name in enumerate(self.names):  # obstacles move with their orientation kept
            poses[name] = (tuple(map(float, ahead[i])), self._orientations[i])
            margins[name] = MARGIN if moving[i] else 0.0
        return poses, margins

    def _first_meet(
        self, q: np.ndarray, held: Grasp | None, t0: float, t1: float
    ) -> float | None:
        """The first moment in [t0, t1] [s] an obstacle comes too near the arm at ``q``."""
        if not self.track.moving.any():
            return None
        checker = self._world()
        for t in np.arange(t0, t1 + 1e-9, SAMPLE):
            poses, margins = self._poses_at(float(t))
            checker.set_obstacles(poses)
            if checker.nearest_obstacle(q, held, margins) is not None:
                return float(t)
        return None

    def _meets(self, q: np.ndarray, held: Grasp | None, t0: float, t1: float) -> bool:
        """Whether an obstacle comes too near the arm at ``q`` in [t0, t1] [s]."""
        return self._first_meet(q, held, t0, t1) is not None

    def _path_clear(
        self, q: np.ndarray, target: np.ndarray, held: Grasp | None, allowed: tuple[str, ...],
        duration: float, margin: float = MARGIN,
    ) -> bool:
        """Whether the straight motion q -> target (``duration`` [s]) is clear of the scene
        and keeps ``margin`` [m] from the obstacles where they will be as the arm passes."""
        checker = self._world()
        for j in range(1, CHECKS + 1):
            s = j / CHECKS
            c = q + (target - q) * s
            checker.set_obstacles(self._poses_at(duration * s)[0])
            if not checker.check(c, held, allowed):
                return False  # the scene, or an obstacle where it will be then
            if margin > 0 and self._meets(c, held, duration * s, duration * s):
                return False
        return True

    def _directions(self, q: np.ndarray, obstacle: str) -> list[np.ndarray]:
        """The directions worth a retreat from ``q`` (:func:`escape_directions`)."""
        assert self._chain is not None
        _, grasp = jacobian(q, self._chain, FINGER)
        k = self.names.index(obstacle)
        return escape_directions(
            grasp, self._chain[0][:3, 3], self.track.positions[k], self.track.velocity[k]
        )


def escape_directions(
    grasp: np.ndarray, base: np.ndarray, centre: np.ndarray, velocity: np.ndarray
) -> list[np.ndarray]:
    """Up, toward the base, sideways out of an obstacle's way, ahead of it, back along the
    approach, and up and away at once: the directions worth moving the hand out of the way of
    an obstacle, most likely first (unit (3,) vectors, world frame).

    Args:
        grasp: (4, 4) the grasp frame.
        base: (3,) the robot base's position [m].
        centre: (3,) the obstacle's measured centre [m].
        velocity: (3,) its measured velocity [m/s].
    """
    hand = grasp[:3, 3]
    v = np.asarray(velocity, dtype=float)
    offset = hand - np.asarray(centre, dtype=float)
    dirs = [np.array([0.0, 0.0, 1.0])]
    toward_base = np.asarray(base, dtype=float) - hand
    toward_base[2] = 0.0
    if np.linalg.norm(toward_base) > 1e-6:
        dirs.append(toward_base / np.linalg.norm(toward_base))
    speed = float(np.linalg.norm(v))
    if speed > 0:
        side = offset - (offset @ v) / speed**2 * v  # across the obstacle's motion
        side[2] = 0.0
        if np.linalg.norm(side) > 1e-6:
            dirs.append(side / np.linalg.norm(side))
        dirs.append(v / speed)  # ahead of it, when it comes from behind
    dirs.append(-grasp[:3, 2])
    # up and away at once, where neither alone is free (two people reaching in)
    dirs += [(dirs[0] + d) / np.linalg.norm(dirs[0] + d) for d in dirs[1:3]
             if np.linalg.norm(dirs[0] + d) > 1e-6]
    return dirs
