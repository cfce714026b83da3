"""The planning world: the scene's geometry in a second pybullet client, for collision checks.

No gravity and nothing ever steps: the table and the blocks are static bodies put where a
numeric state (or a world snapshot) says, and a check only moves the arm and asks pybullet's
narrow phase. One check costs ~50 us (see ``benchmarks/bench_collision.py``).

What counts as a collision:
- any robot link penetrating (distance < 0) the table, a block, an obstacle, or another robot
  link, except
  the robot base against the table, and the wrist link 6 against the hand (link 8), whose meshes
  overlap in every configuration (parent-child link pairs are never checked);
- a held block penetrating the table, another block, an obstacle or the arm (links 0-6) by more
  than
  ``held_tolerance`` (3.5 mm). The tolerance is deliberate: at the grasp and at the placement
  the held block touches its support, and a block lifted from beside a block it touches turns
  slightly on the joint-space line of its ascent (2.5-2.8 mm into the neighbour at a corner,
  measured); neither contact may reject the configuration. The held block against the hand
  and fingers never counts: they hold it;
- nothing that touches a block named in ``allowed`` (e.g. the block about to be grasped); an
  obstacle is never allowed.

Obstacles stand where the last numeric state (or :meth:`PlanningWorld.set_obstacles`) put them:
the planning world follows their measured poses, never a script. They are grown by
``obstacle_clearance`` (1 cm) on every side, so that planned paths keep that far from them.

The fingers stand open in a free check and at the held block's width when holding one.

Near misses (distance >= 0) that pybullet's contact query also reports never count.
"""

from __future__ import annotations

import math
from collections.abc import Collection, Mapping, Sequence
from typing import NamedTuple

import numpy as np

from mmrf_cli.core.geometry import Pose
from mmrf_cli.core.panda import (
    FINGER_JOINTS,
    FINGER_OPEN,
    GRASP_LINK,
    HAND_LINK,
    MOVABLE_JOINTS,
    WRIST_LINK,
)
from mmrf_cli.core.primitives import CollisionScene
from mmrf_cli.core.snapshot import WorldSnapshot
from mmrf_cli.core.state import NumericState
from mmrf_cli.core.subtask import Grasp
from mmrf_cli.errors import MmrfError
from mmrf_cli.scenario import Scenario
from mmrf_cli.sim.client import ClientOwner, bullet, detect_collisions
from mmrf_cli.sim.kinematics import Kinematics
from mmrf_cli.sim.planning_scene import collision_scene
from mmrf_cli.sim.scene import SceneBodies, add_box, build_scene, parking_spot, start_poses

HELD_TOLERANCE = 3.5e-3  # [m] penetration of a held block that still counts as touching
#: Every obstacle is grown by this on every side [m]: planned paths keep this far from its
#: measured surface, so the Robot Controller's tracking error (< 1e-3 rad, about a millimetre
#: at the hand) and its guard, which checks the true size, never meet it.
OBSTACLE_CLEARANCE = 0.01
#: Robot links that hold a block and so never collide with it.
_GRIPPING_LINKS = (HAND_LINK, *FINGER_JOINTS)


class Collision(NamedTuple):
    """One colliding pair found by :meth:`PlanningWorld.collisions`.

    Attributes:
        a: "robot" or the held block's name.
        link_a: link index on ``a`` (-1 for a block or the robot base).
        b: "robot", "table" or a block name.
        link_b: link index on ``b``.
        distance: signed distance, negative is penetration [m].
    """

    a: str
    link_a: int
    b: str
    link_b: int
    distance: float


class PlanningWorld(ClientOwner):
    """Collision checking of arm configurations in a static copy of the scene.

    Args:
        scenario: the scene's geometry.
        seed: seed of the kinematics' random IK restarts.
        held_tolerance: penetration of a held block that still counts as touching [m].
        obstacle_clearance: how much every obstacle is grown on every side [m].
    """

    def __init__(
        self,
        scenario: Scenario,
        *,
        seed: int = 0,
        held_tolerance: float = HELD_TOLERANCE,
        obstacle_clearance: float = OBSTACLE_CLEARANCE,
    ) -> None:
        self._p = p = bullet()
        self.scenario = scenario
        self.held_tolerance = held_tolerance
        self.obstacle_clearance = obstacle_clearance
        super().__init__()
        cid = self.client
        poses = start_poses(scenario)
        self._poses = dict(poses)
        self.bodies: SceneBodies = build_scene(
            cid, scenario, poses, planning=True, obstacle_clearance=obstacle_clearance
        )
        self.kinematics = Kinematics(cid, self.bodies.robot, seed)
        self._names = {self.bodies.table: "table", self.bodies.robot: "robot"}
        self._names.update({body: name for name, body in self.bodies.blocks.items()})
        self._names.update({body: name for name, body in self.bodies.obstacles.items()})
        self._obstacle_poses: dict[str, Pose] = {}
        # A held block is stood in for by a dynamic proxy box of its size (static bodies never
        # collide with static ones, and the table and the blocks are static).
        self._proxies: dict[float, int] = {}
        for b in scenario.blocks:
            if b.size not in self._proxies:
                proxy = add_box(cid, (b.size / 2,) * 3, mass=1.0)
                for link in _GRIPPING_LINKS:
                    p.setCollisionFilterPair(
                        self.bodies.robot, proxy, link, -1, 0, physicsClientId=cid
                    )
                self._proxies[b.size] = proxy
        self._proxy_ids = frozenset(self._proxies.values())
        self._links = p.getNumJoints(self.bodies.robot, physicsClientId=self.client)
        self._sizes = {b.name: b.size for b in scenario.blocks}
        self._held: str | None = None  # block whose body is parked while its proxy is used
        self._fingers_free = [[FINGER_OPEN], [FINGER_OPEN]]

    # ----- the scene ------------------------------------------------------------------------
    def set_block_pose(
        self, name: str, position: Sequence[float], orientation: Sequence[float]
    ) -> None:
        """Puts block ``name`` at a pose: (3,) centre [m], (4,) quaternion."""
        if name not in self.bodies.blocks:
            self.scenario.block(name)  # raises UnknownNameError with the choices
        self._release_held()
        pose = (tuple(map(float, position)), tuple(map(float, orientation)))
        self._poses[name] = pose  # type: ignore[assignment]
        self._p.resetBasePositionAndOrientation(
            self.bodies.blocks[name], pose[0], pose[1], physicsClientId=self.client
        )

    def set_state(self, state: NumericState) -> None:
        """Puts every block and obstacle where ``state`` measures it (unknown names raise)."""
        for i, name in enumerate(state.blocks):
            self.set_block_pose(name, state.positions[i], state.orientations[i])
        self.set_obstacles(state.obstacle_poses())

    def set_snapshot(self, snapshot: WorldSnapshot) -> None:
        """Puts every block and obstacle where a physics-world snapshot has it."""
        for name, body_state in snapshot.blocks:
            self.set_block_pose(name, body_state.position, body_state.orientation)
        self.set_obstacles({n: (s.position, s.orientation) for n, s in snapshot.obstacles})

    def set_obstacles(self, poses: Mapping[str, Pose]) -> None:
        """Puts each named obstacle at its pose ((3,) centre [m], (4,) quaternion); the others
        stay where they are (unknown names raise)."""
        p, cid = self._p, self.client
        for name, (pos, orn) in poses.items():
            if name not in self.bodies.obstacles:
                self.scenario.obstacle(name)  # raises UnknownNameError with the choices
            pose = (tuple(map(float, pos)), tuple(map(float, orn)))
            if self._obstacle_poses.get(name) == pose:
                continue
            self._obstacle_poses[name] = pose  # type: ignore[assignment]
            p.resetBasePositionAndOrientation(
                self.bodies.obstacles[name], pose[0], pose[1], physicsClientId=cid
            )

    def obstacle_pose(self, name: str) -> Pose:
        """The pose obstacle ``name`` has in this world."""
        if name not in self.bodies.obstacles:
            self.scenario.obstacle(name)
        if name not in self._obstacle_poses:
            pos, orn = self._p.getBasePositionAndOrientation(
                self.bodies.obstacles[name], physicsClientId=self.client
            )
            self._obstacle_poses[name] = (tuple(pos), tuple(orn))  # type: ignore[assignment]
        return self._obstacle_poses[name]

    def nearest_obstacle(
        self, q: Sequence[float], held: Grasp | None, margins: Mapping[str, float]
    ) -> tuple[str, float] | None:
        """The obstacle nearer the arm at ``q`` (holding ``held``) than its margin, if any.

        Args:
            q: (7,) joint angles [rad].
            held: the block in the gripper, or None.
            margins: obstacle name -> distance it must keep from the arm and the held block
                [m] (>= 0); obstacles not named are not checked.

        Returns:
            (obstacle, signed distance [m]) of the first one found too near, else None.
        """
        self._check_args(q, held)
        proxy = self._pose(q, held)
        p, cid = self._p, self.client
        movers = [self.bodies.robot] if proxy is None else [self.bodies.robot, proxy]
        for name, margin in margins.items():
            body = self.bodies.obstacles[name]
            for mover in movers:
                points = p.getClosestPoints(mover, body, margin, physicsClientId=cid)
                if points:
                    return name, min(c[8] for c in points)
        return None

    def block_pose(self, name: str) -> Pose:
        """The pose block ``name`` has in this world."""
        if name not in self._poses:
            self.scenario.block(name)
        return self._poses[name]

    def collision_scene(self, held: Grasp | None = None) -> CollisionScene:
        """The world as primitives, for the sphere model (see :mod:`planning_scene`)."""
        if held is not None and held.block not in self._sizes:
            self.scenario.block(held.block)  # raises UnknownNameError with the choices
        return collision_scene(
            self.scenario, self._poses, self._obstacle_poses, self.obstacle_clearance, held
        )

    @property
    def held_body(self) -> int | None:
        """Body id standing in for the block held in the last check, or None."""
        return None if self._held is None else self._proxies[self._sizes[self._held]]

    # ----- checks ---------------------------------------------------------------------------
    def check(
        self, q: Sequence[float], held: Grasp | None = None, allowed: Collection[str] = ()
    ) -> bool:
        """Whether the arm at ``q`` (holding ``held``) is collision-free.

        Args:
            q: (7,) joint angles [rad].
            held: the block in the gripper and how it sits there, or None (fingers open).
            allowed: names of blocks the robot may touch (e.g. the one being grasped).

        Returns:
            True when nothing collides (see the module docstring for what counts).
        """
        self._check_args(q, held)
        return not self._collisions(q, held, allowed, first_only=True)

    def collisions(
        self, q: Sequence[float], held: Grasp | None = None, allowed: Collection[str] = ()
    ) -> tuple[Collision, ...]:
        """The colliding pairs at ``q``, for reports and debugging; arguments as :meth:`check`."""
        self._check_args(q, held)
        return tuple(self._collisions(q, held, allowed, first_only=False))

    def check_motion(
        self,
        q_a: Sequence[float],
        q_b: Sequence[float],
        held: Grasp | None = None,
        allowed: Collection[str] = (),
        resolution: float = 0.02,
    ) -> bool:
        """Whether the straight joint-space segment from ``q_a`` to ``q_b`` is collision-free.

        Args:
            q_a, q_b: (7,) end configurations [rad].
            held, allowed: as :meth:`check`.
            resolution: largest joint step between checked configurations [rad].

        Returns:
            True when every checked configuration, both ends included, is collision-free.
        """
        if not resolution > 0:
            raise MmrfError(f"resolution must be > 0 rad, got {resolution}")
        a, b = np.asarray(q_a, dtype=float), np.asarray(q_b, dtype=float)
        n = max(1, math.ceil(float(np.max(np.abs(b - a))) / resolution))
        # Ends first, then the middle: a collision is usually found sooner.
        order = [0, n, *sorted(range(1, n), key=lambda i: abs(i - n / 2))]
        return all(self.check(a + (b - a) * (i / n), held, allowed) for i in order)

    def robot_in_view(
        self,
        q: Sequence[float],
        eye: Sequence[float],
        points: np.ndarray,
        held: Grasp | None = None,
    ) -> np.ndarray:
        """(N,) whether the arm at ``q`` (holding ``held``) is the first thing on the straight
        line from a camera at ``eye`` ((3,) [m]) to each of ``points`` ((N, 3) [m])."""
        self._check_args(q, held)
        proxy = self._pose(q, held)
        points = np.asarray(points, dtype=float).reshape(-1, 3)
        hits = self._p.rayTestBatch(
            [tuple(map(float, eye))] * len(points),
            [tuple(map(float, pt)) for pt in points],
            physicsClientId=self.client,
        )
        arm = {self.bodies.robot, proxy}
        return np.array([h[0] in arm for h in hits], dtype=bool)

    def _check_args(self, q: Sequence[float], held: Grasp | None) -> None:
        if len(q) != 7:
            raise MmrfError(f"q must have 7 joint angles, got {len(q)}")
        if held is not None and held.block not in self._sizes:
            self.scenario.block(held.block)  # raises UnknownNameError with the choices

    def _park_held(self, held: Grasp) -> int:
        """Swaps the held block's body for its proxy; returns the proxy."""
        p, cid = self._p, self.client
        if self._held != held.block:
            self._release_held()
            body = self.bodies.blocks[held.block]
            p.resetBasePositionAndOrientation(
                body, parking_spot(body), (0, 0, 0, 1), physicsClientId=cid
            )
            self._held = held.block
        return self._proxies[self._sizes[held.block]]

    def _release_held(self) -> None:
        if self._held is None:
            return
        p, cid, name = self._p, self.client, self._held
        proxy = self._proxies[self._sizes[name]]
        p.resetBasePositionAndOrientation(
            proxy, parking_spot(proxy), (0, 0, 0, 1), physicsClientId=cid
        )
        pos, orn = self._poses[name]
        p.resetBasePositionAndOrientation(self.bodies.blocks[name], pos, orn, physicsClientId=cid)
        self._held = None

    def boxes(self, q: Sequence[float], held: Grasp | None = None) -> np.ndarray:
        """Axis-aligned boxes around every robot link and the held block with the arm at
        ``q``: (L, 2, 3) rows of (min corner, max corner) [m]."""
        self._check_args(q, held)
        proxy = self._pose(q, held)
        p, cid, robot = self._p, self.client, self.bodies.robot
        ids = [(robot, link) for link in range(-1, self._links)]
        if proxy is not None:
            ids.append((proxy, -1))
        return np.array(
            [p.getAABB(body, link, physicsClientId=cid) for body, link in ids], dtype=float
        )

    def _pose(self, q: Sequence[float], held: Grasp | None) -> int | None:
        """Sets the arm at ``q`` with ``held`` in its gripper; the held block's proxy, if any."""
        p, cid, robot = self._p, self.client, self.bodies.robot
        proxy = None
        if held is None:
            self._release_held()
            fingers = self._fingers_free
        else:
            proxy = self._park_held(held)
            half = min(FINGER_OPEN, self._sizes[held.block] / 2)
            fingers = [[half], [half]]
        p.resetJointStatesMultiDof(
            robot, MOVABLE_JOINTS, [[float(v)] for v in q] + fingers, physicsClientId=cid
        )
        if held is not None:
            link = p.getLinkState(
                robot, GRASP_LINK, computeForwardKinematics=1, physicsClientId=cid
            )
            pos, orn = p.multiplyTransforms(link[4], link[5], held.position, held.orientation)
            p.resetBasePositionAndOrientation(proxy, pos, orn, physicsClientId=cid)
        return proxy

    def _collisions(
        self, q: Sequence[float], held: Grasp | None, allowed: Collection[str], first_only: bool
    ) -> list[Collision]:
        p, cid, robot = self._p, self.client, self.bodies.robot
        proxy = self._pose(q, held)
        detect_collisions(cid)
        found: list[Collision] = []
        names, table = self._names, self.bodies.table
        for c in p.getContactPoints(bodyA=robot, physicsClientId=cid):
            if c[8] >= 0:
                continue
            other, la, lb = c[2], c[3], c[4]
            if other == robot:
                if {la, lb} == {WRIST_LINK, HAND_LINK}:
                    continue
            elif other == table:
                if la == -1:
                    continue
            elif other in self._proxy_ids:
                continue  # judged below with the held block's tolerance
            elif names[other] in allowed:
                continue
            found.append(Collision("robot", la, names[other], lb, c[8]))
            if first_only:
                return found
        if held is not None:
            limit = -self.held_tolerance
            for c in p.getContactPoints(bodyA=proxy, physicsClientId=cid):
                other, lb = c[2], c[4]
                if c[8] >= limit or (other == robot and lb in _GRIPPING_LINKS):
                    continue
                if other != robot and names[other] in allowed:
                    continue
                found.append(Collision(held.block, -1, names[other], lb, c[8]))
                if first_only:
                    return found
        return found
