"""A planning world of primitives: the Panda among boxes, cylinders and spheres at any pose.

The exact check of a motion problem that is not a scenario (a MotionBenchMaker scene): a
pybullet client of its own, the robot with self-collision (parent and child links excluded,
the wrist against the hand ignored, as in :class:`~mmrf_cli.sim.planning_world.PlanningWorld`),
and every obstacle a static body at its pose, not grown. A configuration collides when a
robot link penetrates (distance < 0) an obstacle or another link. As primitives
(:meth:`PrimitiveWorld.collision_scene`) the solids the robot base does not penetrate are
marked as sparing it: the base is still, so pybullet's answer for it holds everywhere.
"""

from __future__ import annotations

from collections.abc import Collection, Sequence

from mmrf_cli.core.panda import FINGER_OPEN, HAND_LINK, MOVABLE_JOINTS, WRIST_LINK
from mmrf_cli.core.primitives import CollisionScene, Kind, Primitive, Solid
from mmrf_cli.errors import MmrfError
from mmrf_cli.sim.client import ClientOwner, bullet, detect_collisions
from mmrf_cli.sim.scene import PANDA_URDF


class PrimitiveWorld(ClientOwner):
    """Exact collision checks of the Panda (base at the origin) among primitives.

    Args:
        obstacles: the solids, at their poses.
    """

    def __init__(self, obstacles: Sequence[Primitive]) -> None:
        self._p = p = bullet()
        super().__init__()
        cid = self.client
        self.obstacles = tuple(obstacles)
        self.robot = p.loadURDF(
            PANDA_URDF,
            useFixedBase=True,
            flags=p.URDF_USE_SELF_COLLISION | p.URDF_IGNORE_VISUAL_SHAPES,
            physicsClientId=cid,
        )
        self._names: dict[int, str] = {}
        for prim in self.obstacles:
            self._names[self._add(prim)] = prim.name
        self._fingers = [[FINGER_OPEN], [FINGER_OPEN]]
        # The base never moves: whether it meets a solid is decided once, exactly, so that a
        # floor flush with it is not a collision of the (rounder) sphere model in every
        # configuration.
        self._spares_base = frozenset(
            name for body, name in self._names.items()
            if not any(c[8] < 0 for c in p.getClosestPoints(
                self.robot, body, 0.0, linkIndexA=-1, physicsClientId=cid))
        )

    def _add(self, prim: Primitive) -> int:
        p, cid = self._p, self.client
        if prim.kind is Kind.BOX:
            col = p.createCollisionShape(p.GEOM_BOX, halfExtents=prim.dims, physicsClientId=cid)
        elif prim.kind is Kind.CYLINDER:
            col = p.createCollisionShape(
                p.GEOM_CYLINDER, radius=prim.dims[0], height=2 * prim.dims[1], physicsClientId=cid
            )
        else:
            col = p.createCollisionShape(p.GEOM_SPHERE, radius=prim.dims[0], physicsClientId=cid)
        return p.createMultiBody(
            baseMass=0.0,
            baseCollisionShapeIndex=col,
            basePosition=prim.position,
            baseOrientation=prim.orientation,
            physicsClientId=cid,
        )

    def check(self, q: Sequence[float], held: object = None, allowed: Collection[str] = ()) -> bool:
        """Whether the arm at ``q`` ((7,) [rad], fingers open) is collision-free.

        Args:
            q: (7,) joint angles [rad].
            held: must be None (nothing is held in a primitive world).
            allowed: names of obstacles the robot may touch.
        """
        if len(q) != 7:
            raise MmrfError(f"q must have 7 joint angles, got {len(q)}")
        if held is not None:
            raise MmrfError("a primitive world holds no block; pass held=None")
        return not self.collisions(q, allowed)

    def collisions(
        self, q: Sequence[float], allowed: Collection[str] = ()
    ) -> list[tuple[str, int, float]]:
        """(what, robot link, distance [m]) of every penetrating contact at ``q``."""
        p, cid, robot = self._p, self.client, self.robot
        p.resetJointStatesMultiDof(
            robot, MOVABLE_JOINTS, [[float(v)] for v in q] + self._fingers, physicsClientId=cid
        )
        detect_collisions(cid)
        found = []
        for c in p.getContactPoints(bodyA=robot, physicsClientId=cid):
            if c[8] >= 0:
                continue
            if c[2] == robot:
                if {c[3], c[4]} == {WRIST_LINK, HAND_LINK}:
                    continue
                found.append((f"robot link {c[4]}", c[3], c[8]))
            elif self._names.get(c[2]) not in allowed:
                found.append((self._names.get(c[2], "?"), c[3], c[8]))
        return found

    def collision_scene(self, held: object = None) -> CollisionScene:
        """The world as primitives, for the sphere model (nothing is held here)."""
        if held is not None:
            raise MmrfError("a primitive world holds no block; pass held=None")
        solids = tuple(Solid(p, p.name, p.name in self._spares_base) for p in self.obstacles)
        return CollisionScene(solids, (0.0, 0.0, 0.0), FINGER_OPEN)
