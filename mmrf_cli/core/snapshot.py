"""Frozen records of the physics world's evolving state: snapshots and a person's hands.

A :class:`WorldSnapshot` is a plain value: :meth:`mmrf_cli.sim.world.World.restore` puts a world
back into it, and :meth:`mmrf_cli.sim.planning_world.PlanningWorld.set_snapshot` copies its block
poses for collision checking.
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

from mmrf_cli.core.geometry import Pose
from mmrf_cli.errors import UnknownNameError

Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]


@dataclass(frozen=True)
class BodyState:
    """Pose and velocity of one body's base.

    Attributes:
        position: (x, y, z) [m].
        orientation: (x, y, z, w) quaternion.
        linear: linear velocity [m/s].
        angular: angular velocity [rad/s].
    """

    position: Vec3
    orientation: Quat
    linear: Vec3
    angular: Vec3


@dataclass(frozen=True)
class Hand:
    """A temporary static box: a person's hand held over a block (the ``block`` action).

    Attributes:
        block: the block it is held over.
        position: (x, y, z) centre [m].
        half_extents: (x, y, z) half sizes [m].
        until: simulated time it disappears at [s].
    """

    block: str
    position: Vec3
    half_extents: Vec3
    until: float


@dataclass(frozen=True)
class ObstacleMotion:
    """A scripted motion of an obstacle: its centre along a polyline, piecewise linear in time.

    Attributes:
        obstacle: the obstacle's name.
        times: (K,) increasing simulated times [s] at which it is at each point.
        points: (K,) (x, y, z) centres [m]; two equal points in a row make a hold.
    """

    obstacle: str
    times: tuple[float, ...]
    points: tuple[Vec3, ...]

    @property
    def until(self) -> float:
        """When it ends, at its last point [s]."""
        return self.times[-1]

    def at(self, t: float) -> tuple[Vec3, Vec3]:
        """(centre [m], velocity [m/s]) at simulated time ``t`` [s] (held at both ends)."""
        times, points = self.times, self.points
        if t <= times[0]:
            return points[0], (0.0, 0.0, 0.0)
        if t >= times[-1]:
            return points[-1], (0.0, 0.0, 0.0)
        k = next(i for i in range(1, len(times)) if t < times[i])
        t0, t1 = times[k - 1], times[k]
        a, b = points[k - 1], points[k]
        u = (t - t0) / (t1 - t0)
        pos = tuple(a[i] + u * (b[i] - a[i]) for i in range(3))
        vel = tuple((b[i] - a[i]) / (t1 - t0) for i in range(3))
        return pos, vel  # type: ignore[return-value]


@dataclass(frozen=True)
class MotorCommand:
    """The motor targets in force; a restore re-sends them (pybullet does not save them).

    Attributes:
        arm_q: (7,) arm joint position targets [rad].
        arm_qdot: (7,) arm joint velocity targets [rad/s].
        finger_target: position target of each finger [m].
        finger_force: largest force of each finger [N].
    """

    arm_q: tuple[float, ...]
    arm_qdot: tuple[float, ...]
    finger_target: float
    finger_force: float


@dataclass(frozen=True)
class WorldSnapshot:
    """A frozen copy of everything that evolves in a :class:`World`.

    Attributes:
        steps: physics steps taken; the time is ``steps * TIME_STEP``.
        time: simulated time [s].
        blocks: (name, state) of every block, in scenario order.
        joint_positions: positions of the 9 movable joints (7 arm, 2 fingers) [rad, m].
        joint_velocities: their velocities [rad/s, m/s].
        gripper_width: sum of the finger positions [m].
        hands: the hands held over blocks now, with their pool slot.
        motors: the motor targets in force.
        noise_state: state of the sensor-noise generator.
        obstacles: (name, state) of every scenario obstacle, in scenario order (the
            velocities are those of their scripted motion).
        motions: the obstacles' scripted motions under way.
        state_id: pybullet in-memory state (contacts included) for an exact restore in the
            same world, or -1.
        origin: (process id, world serial) of the world it was taken in.
    """

    steps: int
    time: float
    blocks: tuple[tuple[str, BodyState], ...]
    joint_positions: tuple[float, ...]
    joint_velocities: tuple[float, ...]
    gripper_width: float
    hands: tuple[tuple[int, Hand], ...]
    motors: MotorCommand
    noise_state: dict[str, Any]
    obstacles: tuple[tuple[str, BodyState], ...] = ()
    motions: tuple[ObstacleMotion, ...] = ()
    state_id: int = -1
    origin: tuple[int, int] = (0, 0)

    def __reduce__(self) -> tuple[object, ...]:
        # pybullet's saved state lives in its world's memory only: a copy restores by value.
        values = {f.name: getattr(self, f.name) for f in fields(self)}
        values["state_id"] = -1
        return (_rebuild, (values,))

    def block_pose(self, name: str) -> Pose:
        """((x, y, z), quaternion) of block ``name`` in the snapshot."""
        for n, s in self.blocks:
            if n == name:
                return s.position, s.orientation
        raise UnknownNameError("block", name, [n for n, _ in self.blocks])

    def obstacle_pose(self, name: str) -> Pose:
        """((x, y, z), quaternion) of obstacle ``name`` in the snapshot."""
        for n, s in self.obstacles:
            if n == name:
                return s.position, s.orientation
        raise UnknownNameError("obstacle", name, [n for n, _ in self.obstacles])


def _rebuild(values: dict[str, Any]) -> WorldSnapshot:
    return WorldSnapshot(**values)
