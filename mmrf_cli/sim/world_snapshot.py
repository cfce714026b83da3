"""Snapshots of the physics world: everything that evolves, copied and put back exactly."""

from __future__ import annotations

import copy
import weakref
from typing import TYPE_CHECKING, Any

from mmrf_cli.core.panda import MOVABLE_JOINTS
from mmrf_cli.core.snapshot import BodyState, Hand, MotorCommand, WorldSnapshot
from mmrf_cli.errors import MmrfError

if TYPE_CHECKING:
    import numpy as np

    from mmrf_cli.sim.obstacle_driver import ObstacleDriver
    from mmrf_cli.sim.scene import SceneBodies


class Snapshots:
    """:meth:`snapshot` and :meth:`restore` of :class:`~mmrf_cli.sim.world.World`, which
    provides the attributes declared here and ``time``, ``joint_state``, ``block_names``,
    ``_place_hand`` and ``_send_motors``."""

    _p: Any
    client: int
    _closed: bool
    bodies: SceneBodies
    _steps: int
    _hands_present: dict[int, Hand]
    _motors: MotorCommand
    _noise: np.random.Generator
    _driver: ObstacleDriver
    _origin: tuple[int, int]

    def snapshot(self, *, exact: bool = True) -> WorldSnapshot:
        """Copies everything that evolves: bodies, joints, motors, hands, obstacles, clock, noise.

        Args:
            exact: also keep pybullet's in-memory state (contact caches included), so that a
                :meth:`restore` in this world is bit for bit the state of the snapshot, and
                physics continues bit for bit as it did after it. Costs ~2 ms. Without it
                (or in another world) a restore matches to ~1e-16 (quaternions pass through
                rotation matrices) and the continuation to ~1e-13 (solver warm starts).

        Returns:
            The snapshot; a plain value, also usable in another World of the same scenario.
        """
        p, cid = self._p, self.client
        blocks = []
        for name, body in self.bodies.blocks.items():
            pos, orn = p.getBasePositionAndOrientation(body, physicsClientId=cid)
            lin, ang = p.getBaseVelocity(body, physicsClientId=cid)
            blocks.append((name, BodyState(tuple(pos), tuple(orn), tuple(lin), tuple(ang))))
        jp, jv = self.joint_state()
        state_id = p.saveState(physicsClientId=cid) if exact else -1
        snap = WorldSnapshot(
            steps=self._steps,
            time=self.time,
            blocks=tuple(blocks),
            joint_positions=tuple(float(v) for v in jp),
            joint_velocities=tuple(float(v) for v in jv),
            gripper_width=float(jp[7:].sum()),
            hands=tuple(sorted(self._hands_present.items())),
            motors=self._motors,
            noise_state=copy.deepcopy(self._noise.bit_generator.state),
            obstacles=self._driver.states(),
            motions=self._driver.motions,
            state_id=state_id,
            origin=self._origin,
        )
        if exact:
            weakref.finalize(snap, _release_state, weakref.ref(self), state_id)
        return snap

    def restore(self, snapshot: WorldSnapshot) -> None:
        """Puts the world back exactly into the state of ``snapshot``.

        Args:
            snapshot: from :meth:`snapshot` of this world or of one of the same scenario.
        """
        if tuple(n for n, _ in snapshot.blocks) != self.block_names():
            raise MmrfError(
                f"snapshot has blocks {[n for n, _ in snapshot.blocks]}, "
                f"this world {list(self.block_names())}"
            )
        p, cid = self._p, self.client
        if snapshot.state_id >= 0 and snapshot.origin == self._origin:
            p.restoreState(snapshot.state_id, physicsClientId=cid)
        else:
            for name, s in snapshot.blocks:
                body = self.bodies.blocks[name]
                p.resetBasePositionAndOrientation(
                    body, s.position, s.orientation, physicsClientId=cid
                )
                p.resetBaseVelocity(body, s.linear, s.angular, physicsClientId=cid)
            for j, qj, vj in zip(
                MOVABLE_JOINTS, snapshot.joint_positions, snapshot.joint_velocities, strict=True
            ):
                p.resetJointState(self.bodies.robot, j, qj, vj, physicsClientId=cid)
        for slot in list(self._hands_present):
            self._place_hand(slot, None)
        for slot, ob in snapshot.hands:
            self._place_hand(slot, ob)
        self._driver.restore(snapshot.obstacles, snapshot.motions)
        self._steps = snapshot.steps
        self._motors = snapshot.motors
        self._send_motors()
        self._noise.bit_generator.state = copy.deepcopy(snapshot.noise_state)


def _release_state(world_ref: weakref.ref[Snapshots], state_id: int) -> None:
    """Frees a snapshot's pybullet state once the snapshot is gone, if its world is still open."""
    world = world_ref()
    if world is not None and not world._closed:
        world._p.removeState(state_id, physicsClientId=world.client)
