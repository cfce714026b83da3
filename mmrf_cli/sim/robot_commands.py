"""Commanding the Panda in the physics world: arm position targets (held until changed), the
gripper, computed torques for one step, and a plain quintic move for scripts.

The targets in force are kept as a :class:`~mmrf_cli.core.snapshot.MotorCommand` (pybullet does
not save them), so a snapshot restores them. Mixed into :class:`mmrf_cli.sim.world.World`.
"""

from __future__ import annotations

from collections.abc import Sequence
from types import ModuleType

import numpy as np

from mmrf_cli.core.panda import (
    ARM_JOINTS,
    ARM_MAX_FORCE,
    FINGER_JOINTS,
    FINGER_MAX_FORCE,
    FINGER_OPEN,
    GRIP_FORCE,
)
from mmrf_cli.core.snapshot import MotorCommand
from mmrf_cli.errors import MmrfError
from mmrf_cli.sim.scene import SceneBodies

POSITION_GAIN = 0.3
VELOCITY_GAIN = 1.0


class RobotCommands:
    """The Panda's motor commands, for a world that has built its scene.

    Attributes:
        client: the pybullet client id.
        bodies: the scene's body ids.
        time_step: physics step [s].
    """

    client: int
    bodies: SceneBodies
    time_step: float
    _p: ModuleType
    _motors: MotorCommand

    def step(self, n: int = 1) -> None:
        """Advances physics by ``n`` steps (the world's)."""
        raise NotImplementedError

    def set_arm_target(self, q: Sequence[float], qdot: Sequence[float] | None = None) -> None:
        """Sets the arm's joint position (and velocity) targets, held until changed.

        Args:
            q: (7,) target joint angles [rad].
            qdot: (7,) target joint velocities [rad/s]; default zero.
        """
        q = tuple(float(v) for v in q)
        qd = (0.0,) * 7 if qdot is None else tuple(float(v) for v in qdot)
        if len(q) != 7 or len(qd) != 7:
            raise MmrfError(f"arm targets need 7 values, got {len(q)} and {len(qd)}")
        m = self._motors
        self._motors = MotorCommand(q, qd, m.finger_target, m.finger_force)
        self._send_motors()

    def open_gripper(self) -> None:
        """Opens the fingers (0.04 m each), dropping their cached contacts with the blocks first.

        Bullet keeps a cached contact's normal in world coordinates: after a held block has
        turned with the wrist, a contact the narrow phase no longer finds points the wrong way,
        and the opening finger reads as sinking into the block, pinned there (the deepest
        contact is always kept). The next step finds the real contacts afresh.
        """
        self._drop_finger_contacts()
        m = self._motors
        self._motors = MotorCommand(m.arm_q, m.arm_qdot, FINGER_OPEN, FINGER_MAX_FORCE)
        self._send_motors()

    def close_gripper(self, force: float = GRIP_FORCE) -> None:
        """Closes the fingers towards 0 with ``force`` [N] each; whatever is between is gripped."""
        if not force > 0:
            raise MmrfError(f"the grip force must be > 0 N, got {force}")
        m = self._motors
        self._motors = MotorCommand(m.arm_q, m.arm_qdot, 0.0, float(force))
        self._send_motors()

    def inverse_dynamics(
        self, positions: np.ndarray, velocities: np.ndarray, arm_accel: np.ndarray
    ) -> np.ndarray:
        """Arm torques that give the arm an acceleration in its present state (the URDF inertia).

        Args:
            positions: (9,) positions of the movable joints (7 arm [rad], 2 fingers [m]).
            velocities: (9,) their velocities [rad/s, m/s].
            arm_accel: (7,) the arm's joint accelerations [rad/s^2] (the fingers' are 0).

        Returns:
            (7,) joint torques [N m], gravity and Coriolis terms included, not clipped.
        """
        # Python lists of all 9 movable joints: numpy arrays crash it, 7 values are refused.
        tau = self._p.calculateInverseDynamics(
            self.bodies.robot,
            positions.tolist(),
            velocities.tolist(),
            [*arm_accel.tolist(), 0.0, 0.0],
            physicsClientId=self.client,
        )
        return np.array(tau[:7])

    def apply_arm_torques(self, tau: np.ndarray) -> None:
        """Drives the arm by (7,) joint torques [N m] for the next physics step only.

        The arm's position motors are switched off first, on every call: an applied torque
        lasts one step, and :meth:`restore` re-sends the position targets.
        """
        p, robot, cid = self._p, self.bodies.robot, self.client
        off = [0.0] * len(ARM_JOINTS)
        p.setJointMotorControlArray(
            robot,
            ARM_JOINTS,
            p.VELOCITY_CONTROL,
            targetVelocities=off,
            forces=off,
            physicsClientId=cid,
        )
        p.setJointMotorControlArray(
            robot, ARM_JOINTS, p.TORQUE_CONTROL, forces=tau.tolist(), physicsClientId=cid
        )

    def _drop_finger_contacts(self) -> None:
        p, robot, cid = self._p, self.bodies.robot, self.client
        for block in self.bodies.blocks.values():
            for link in FINGER_JOINTS:  # a finger's link index is its joint's
                p.setCollisionFilterPair(robot, block, link, -1, 0, physicsClientId=cid)
                p.setCollisionFilterPair(robot, block, link, -1, 1, physicsClientId=cid)

    def _send_motors(self) -> None:
        p, m, robot, cid = self._p, self._motors, self.bodies.robot, self.client
        p.setJointMotorControlArray(
            robot,
            ARM_JOINTS,
            p.POSITION_CONTROL,
            targetPositions=m.arm_q,
            targetVelocities=m.arm_qdot,
            forces=ARM_MAX_FORCE,
            positionGains=(POSITION_GAIN,) * 7,
            velocityGains=(VELOCITY_GAIN,) * 7,
            physicsClientId=cid,
        )
        p.setJointMotorControlArray(
            robot,
            FINGER_JOINTS,
            p.POSITION_CONTROL,
            targetPositions=(m.finger_target,) * 2,
            forces=(m.finger_force,) * 2,
            physicsClientId=cid,
        )

    def move_to(self, q_target: Sequence[float], duration: float) -> None:
        """Moves the arm to ``q_target`` along a quintic joint interpolation, stepping physics.

        A plain helper for scripted motions and tests; the Robot Controller does the real job.

        Args:
            q_target: (7,) joint angles [rad].
            duration: time of the motion [s] (> 0).
        """
        if duration <= 0:
            raise MmrfError(f"duration must be > 0 s, got {duration}")
        q0 = np.array(self._motors.arm_q)
        dq = np.asarray(q_target, dtype=float) - q0
        n = max(1, round(duration / self.time_step))
        for i in range(1, n + 1):
            s = i / n
            blend = s**3 * (10 - 15 * s + 6 * s**2)
            rate = 30 * s**2 * (1 - s) ** 2 / duration
            self.set_arm_target(q0 + blend * dq, rate * dq)
            self.step()
