"""The scenario's obstacles in the physics world: their scripted motions, and the robot's
contacts with them.

An obstacle is a static body (it takes no forces). A ``move`` or ``reach`` action gives it an
:class:`~mmrf_cli.core.snapshot.ObstacleMotion`: before every physics step its pose is set where
the motion has it at the end of the step, and its velocity to the motion's, so that the contact
solver pushes the blocks it meets as a moving body would (a 5 cm block met at 0.3 m/s is pushed
along at the obstacle's speed and left at rest against it, measured). After every step the
robot's contacts with each obstacle are read from the step's contact manifold: a contact that
begins counts once, however long it lasts; contact points that come and go within
:data:`CONTACT_GAP` (a link sliding along a surface) are one contact.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

from mmrf_cli.core.snapshot import BodyState, ObstacleMotion, Vec3
from mmrf_cli.errors import MmrfError
from mmrf_cli.scenario import Action, ActionKind, Scenario
from mmrf_cli.sim.client import bullet

_ZERO: Vec3 = (0.0, 0.0, 0.0)
#: Touching again within this of the last touch is the same contact [s].
CONTACT_GAP = 0.1


def scripted_motion(action: Action, start: Vec3, now: float) -> ObstacleMotion:
    """The motion a ``move`` or ``reach`` action gives its obstacle.

    Args:
        action: the action; its waypoints are gone through in order at ``action.speed``.
        start: (x, y, z) centre of the obstacle when the action fires [m].
        now: simulated time the action fires at [s].

    Returns:
        ``move``: start -> waypoints, staying at the last; ``reach``: the same, a hold of
        ``action.duration`` there, and back the same way to ``start``.
    """
    if action.kind not in (ActionKind.MOVE, ActionKind.REACH):
        raise MmrfError(f"{action}: only move and reach actions move an obstacle")
    if not action.path or action.speed is None or not action.speed > 0:
        raise MmrfError(f"{action}: needs at least one waypoint and a speed > 0 m/s")
    points: list[Vec3] = [tuple(map(float, start))]  # type: ignore[list-item]
    times = [now]

    def go(to: Vec3) -> None:
        step = math.dist(points[-1], to)
        if step > 0:
            points.append(tuple(map(float, to)))  # type: ignore[arg-type]
            times.append(times[-1] + step / float(action.speed))  # type: ignore[arg-type]

    for waypoint in action.path:
        go(waypoint)
    if action.kind is ActionKind.REACH:
        hold = float(action.duration or 0.0)
        if hold > 0:
            points.append(points[-1])
            times.append(times[-1] + hold)
        for waypoint in (*reversed(action.path[:-1]), start):
            go(waypoint)
    return ObstacleMotion(action.target, tuple(times), tuple(points))


class ObstacleDriver:
    """Moves the obstacles of one physics world and counts the robot's contacts with them.

    Args:
        cid: the world's client.
        scenario: the obstacles' shapes and start poses.
        bodies: obstacle name -> body id.
        robot: the Panda's body id.
    """

    def __init__(self, cid: int, scenario: Scenario, bodies: Mapping[str, int], robot: int) -> None:
        self._p, self._cid = bullet(), cid
        self.bodies = dict(bodies)
        self.robot = robot
        self._orn = {o.name: o.quaternion for o in scenario.obstacles}
        self._motions: dict[str, ObstacleMotion] = {}
        self._velocity: dict[str, Vec3] = dict.fromkeys(self.bodies, _ZERO)
        self._last_touch: dict[str, float] = {}
        #: Contacts that began: (simulated time [s], obstacle, robot link).
        self.contact_log: list[tuple[float, str, int]] = []

    @property
    def motions(self) -> tuple[ObstacleMotion, ...]:
        """The scripted motions under way."""
        return tuple(self._motions.values())

    @property
    def moving(self) -> bool:
        """Whether any obstacle has a motion under way."""
        return bool(self._motions)

    def position(self, name: str) -> Vec3:
        """(x, y, z) centre of obstacle ``name`` now [m]."""
        pos, _ = self._p.getBasePositionAndOrientation(self.bodies[name], physicsClientId=self._cid)
        return tuple(pos)  # type: ignore[return-value]

    def start(self, action: Action, now: float) -> ObstacleMotion:
        """Gives an obstacle the motion of a ``move`` or ``reach`` action fired at ``now`` [s];
        it replaces any motion the obstacle had."""
        if action.target not in self.bodies:
            from mmrf_cli.errors import UnknownNameError

            raise UnknownNameError("obstacle", action.target, self.bodies)
        motion = scripted_motion(action, self.position(action.target), now)
        self._motions[action.target] = motion
        return motion

    def advance(self, t: float) -> None:
        """Puts every moving obstacle where its motion has it at ``t`` [s], with its velocity;
        a motion that has ended is dropped, its obstacle at rest."""
        p, cid = self._p, self._cid
        for name, motion in list(self._motions.items()):
            pos, vel = motion.at(t)
            body = self.bodies[name]
            p.resetBasePositionAndOrientation(body, pos, self._orn[name], physicsClientId=cid)
            p.resetBaseVelocity(body, vel, _ZERO, physicsClientId=cid)
            self._velocity[name] = vel
            if t >= motion.until:
                del self._motions[name]

    def touch(self, t: float) -> None:
        """Reads the last step's contacts of the robot with each obstacle (at time ``t`` [s])."""
        p, cid, robot = self._p, self._cid, self.robot
        for name, body in self.bodies.items():
            points = p.getContactPoints(bodyA=robot, bodyB=body, physicsClientId=cid)
            hit = [c for c in points if c[8] < 0]
            if not hit:
                continue
            if t - self._last_touch.get(name, -math.inf) > CONTACT_GAP:
                self.contact_log.append((t, name, int(hit[0][3])))
            self._last_touch[name] = t

    def states(self) -> tuple[tuple[str, BodyState], ...]:
        """(name, pose and velocity) of every obstacle, for a snapshot."""
        p, cid = self._p, self._cid
        out = []
        for name, body in self.bodies.items():
            pos, orn = p.getBasePositionAndOrientation(body, physicsClientId=cid)
            out.append((name, BodyState(tuple(pos), tuple(orn), self._velocity[name], _ZERO)))
        return tuple(out)  # type: ignore[arg-type]

    def restore(
        self, states: tuple[tuple[str, BodyState], ...], motions: tuple[ObstacleMotion, ...]
    ) -> None:
        """Puts the obstacles back where ``states`` has them, with ``motions`` under way."""
        p, cid = self._p, self._cid
        for name, s in states:
            body = self.bodies[name]
            p.resetBasePositionAndOrientation(body, s.position, s.orientation, physicsClientId=cid)
            p.resetBaseVelocity(body, s.linear, _ZERO, physicsClientId=cid)
            self._velocity[name] = s.linear
        self._motions = {m.obstacle: m for m in motions}
