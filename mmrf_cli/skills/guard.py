"""The Robot Controller's look-out: the coming stretch of a motion checked against the
measured obstacles while the arm moves, so that it stops short of one in its way.

The paper never switches a subtask mid-execution; a real robot must still not drive into a
person's arm. Every :data:`LOOK_PERIOD` the :class:`ObstacleGuard` measures the obstacles (the
same, optionally noisy, measurement the State Evaluator reads) and checks the reference of the
next :data:`HORIZON` against them, in a planning world of its own where the obstacles have
their true size. A moving obstacle (one measured to move,
:mod:`mmrf_cli.core.obstacle_track`) is checked where it will be if it keeps its velocity, with
a margin for what it can do before the next look; a still one only for contact, as the Subtask
Planner already kept its paths clear of it (its planning world inflates obstacles by
:data:`~mmrf_cli.sim.planning_world.OBSTACLE_CLEARANCE`). When the stretch ahead comes too
near, the tracker stops the arm on its path
(:func:`mmrf_cli.motion.tracker.stop_profile`) and the subtask fails naming the obstacle.

The horizon: stopping from the Panda's velocity limits within its acceleration limits (both
scaled by the same speed fraction) takes at most 1.5 max(qdot_max / qddot_max) = 0.44 s of
motion (joint 2: 2.175 rad/s at 7.5 rad/s^2), and the arm covers at most another look period
before the next look sees anything: 0.6 s covers both with a margin. A still obstacle whose
measurement has not changed is not checked twice at the same configuration, so a static scene
costs one check per configuration of the reference.
"""

from __future__ import annotations

import math

import numpy as np

from mmrf_cli.core.closing import Closing
from mmrf_cli.core.obstacle_track import ObstacleTrack
from mmrf_cli.core.subtask import Grasp, Motion
from mmrf_cli.motion.tracker import Halt
from mmrf_cli.motion.trajectory import GRIPPER_TIME, time_parameterize
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.sim.world import World

#: How often the guard looks while the arm moves [s] (20 Hz).
LOOK_PERIOD = 0.05
#: How far ahead on the reference it looks [s] (see the module docstring).
HORIZON = 0.6
#: Spacing of the checked configurations along the reference [physics steps]: at the Panda's
#: full speed 3/240 s is 0.03 rad, finer than the 1 cm margin a moving obstacle keeps.
STRIDE = 3
#: Distance a moving obstacle must keep from the arm, besides what it covers until the next
#: look [m].
MOVING_MARGIN = 0.02
#: How far into a motion not yet started :func:`would_stop` looks [s]: the guard's horizon
#: and as long again, about as long as a person's hand keeps a velocity (a reach of 30-60 cm
#: at 0.3-0.5 m/s); a prediction further out is the next look's to make.
START_HORIZON = 1.2


class ObstacleGuard(Closing):
    """Checks the coming stretch of the arm's reference against the measured obstacles.

    Args:
        world: the physics world (the obstacles are measured there).
    """

    def __init__(self, world: World) -> None:
        self.world = world
        self.names = tuple(o.name for o in world.scenario.obstacles)
        self.period = max(1, round(LOOK_PERIOD / world.time_step))
        self._checker: PlanningWorld | None = None
        self.track = ObstacleTrack(self.names, world.scenario.sensing.position_noise)
        #: (M, 4) the obstacles' orientations as of the last look.
        self.orientations = np.array(
            [o.quaternion for o in world.scenario.obstacles], dtype=float
        ).reshape(-1, 4)
        self._held: Grasp | None = None
        self._refs: np.ndarray | None = None
        self._clear_to = 0  # rows of the reference found clear of the still obstacles
        self._checked_at: np.ndarray | None = None  # obstacle positions they were checked at
        self._still = np.ones(len(self.names), dtype=bool)  # which obstacles were still then
        self.looks = 0
        self.checks = 0

    def watch(self, held: Grasp | None) -> ObstacleGuard:
        """This guard, watching the next motion (with ``held`` in the gripper)."""
        self._held, self._refs = held, None
        return self

    def look(self, refs: np.ndarray, k: int, dt: float) -> Halt | None:
        """Whether the reference ``refs`` ((n + 1, 7) [rad], one row per step ``dt`` [s]) comes
        too near an obstacle within HORIZON of its row ``k``."""
        if not self.names:
            return None
        self.looks += 1
        checker = self.checker()
        positions, orientations = self.world.measure_obstacles()
        self.orientations = np.asarray(orientations, dtype=float).reshape(-1, 4)
        velocity = self.track.update(self.world.time, positions)
        moving = self.track.moving
        still = ~moving
        if self._refs is not refs:
            self._refs, self._clear_to, self._checked_at = refs, k, None
        end = min(len(refs) - 1, k + math.ceil(HORIZON / dt))
        if (
            self._checked_at is None  # a new motion (``_still`` is set with it)
            or np.any(still != self._still)
            or np.any(
                np.linalg.norm(positions[still] - self._checked_at[still], axis=1)
                > self.track.tolerance
            )
        ):
            self._clear_to = k  # a still obstacle is measured elsewhere, or newly still
        self._checked_at, self._still = positions.copy(), still
        rows = range(k, end + 1, STRIDE)
        for row in rows:
            ahead = (row - k) * dt
            margins: dict[str, float] = {}
            poses = {}
            for i, name in enumerate(self.names):
                if moving[i]:
                    centre = positions[i] + velocity[i] * ahead
                    poses[name] = (tuple(centre), tuple(orientations[i]))
                    speed = float(np.linalg.norm(velocity[i]))
                    margins[name] = MOVING_MARGIN + speed * self.period * dt
                elif row >= self._clear_to:
                    poses[name] = (tuple(positions[i]), tuple(orientations[i]))
                    margins[name] = 0.0
            if not margins:
                continue
            checker.set_obstacles(poses)
            self.checks += 1
            near = checker.nearest_obstacle(refs[row], self._held, margins)
            if near is not None:
                return Halt(near[0], ahead, near[1])
        self._clear_to = max(self._clear_to, end + 1)
        return None

    def close(self) -> None:
        """Frees the guard's planning world, if one was built."""
        if self._checker is not None:
            self._checker.close()
            self._checker = None

    def checker(self) -> PlanningWorld:
        """The planning world the guard checks in (the obstacles at their true size), built
        on first use; the evasion checks in it too, while the arm is still."""
        if self._checker is None:
            self._checker = PlanningWorld(self.world.scenario, obstacle_clearance=0.0)
        return self._checker


def would_stop(
    checker: PlanningWorld,
    track: ObstacleTrack,
    orientations: np.ndarray,
    motion: Motion,
    speed: float,
    dt: float,
    since: float = 0.0,
) -> Halt | None:
    """Whether the guard would stop ``motion`` if it started now: its first
    :data:`START_HORIZON` checked against where each obstacle ``track`` last measured moving
    will be as the arm passes (its velocity kept), at the guard's margin for it.

    Args:
        checker: the planning world to check in (the obstacles at their true size).
        track: the obstacles' measured motion (recent: the caller has just measured).
        orientations: (M, 4) the obstacles' quaternions.
        motion: the motion, from the arm's configuration.
        speed: fraction of the Panda's limits it runs at, in (0, 1].
        dt: the guard's look step [s] (a physics step): a moving obstacle's margin grows by
            what it covers in a look period of them.
        since: how long ago ``track`` last measured [s], >= 0.

    Returns:
        The stop (obstacle, when into the motion [s], distance [m]), or None.
    """
    moving = np.flatnonzero(track.moving)
    if not len(moving):
        return None
    speeds = np.linalg.norm(track.velocity, axis=1)
    period = max(1, round(LOOK_PERIOD / dt))
    margins = {track.names[i]: MOVING_MARGIN + float(speeds[i]) * period * dt for i in moving}
    t0 = 0.0
    for seg in motion.segments:
        traj = time_parameterize(seg.path, speed)
        times = np.arange(0.0, min(traj.duration, START_HORIZON - t0) + 1e-9, STRIDE * dt)
        if len(times):
            qs = traj.sample_many(times)[0]
            for t, q in zip(times, qs, strict=True):
                ahead = track.ahead(since + t0 + float(t))
                checker.set_obstacles({
                    track.names[i]: (tuple(map(float, ahead[i])), tuple(orientations[i]))
                    for i in moving
                })
                near = checker.nearest_obstacle(q, seg.held, margins)
                if near is not None:
                    return Halt(near[0], t0 + float(t), near[1])
        t0 += traj.duration + (GRIPPER_TIME if seg.gripper is not None else 0.0)
        if t0 >= START_HORIZON:
            break
    return None
