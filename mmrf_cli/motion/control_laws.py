"""Joint tracking laws of the Robot Controller: how a reference (q, qdot, qddot) becomes motor
commands for the next physics step.

- ``impedance`` (the default, as in the paper): joint impedance by computed torque,
  tau = M(q) (qddot_d + wn^2 e + 2 wn edot) + h(q, qdot), one ``calculateInverseDynamics`` call
  per step (the acceleration passed is the bracket; pybullet adds the Coriolis and gravity terms
  h), clipped to the Panda's torque limits. Needs the URDF inertia, which the scene loads.
  pybullet's default joint motors are switched off (VELOCITY_CONTROL, force 0) on every command,
  not only once: :meth:`mmrf_cli.sim.world.World.restore` re-sends the world's position targets and
  so switches them back on, and an applied torque lasts one physics step only.
- ``position``: pybullet's POSITION_CONTROL through :meth:`mmrf_cli.sim.world.World.set_arm_target`
  (position gain 0.3, velocity gain 1, the world's), so a world snapshot keeps the targets.

Both act on the reference at the present instant: the velocity feed-forward of the position
motor and the acceleration feed-forward of the computed torque carry the arm to the next
sample, and aiming at the next sample instead puts it one step ahead (3e-3 rad at 0.7 rad/s).
Measured on a real transit at speed 0.3 (``benchmarks/bench_controller.py``): max error about
1e-4 rad (impedance, wn 40) and 3e-5 rad (position).

The :class:`~mmrf_cli.motion.tracker.Tracker` follows joint paths with a law. A law hands the arm
back with :meth:`TrackingLaw.release`: the world's position motors then hold it, so the world
can be stepped with no controller in the loop.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from mmrf_cli.core.panda import ARM_MAX_FORCE
from mmrf_cli.errors import MmrfError

if TYPE_CHECKING:
    from mmrf_cli.sim.world import World

#: Default natural frequency of the joint impedance [rad/s] (20-60 track within 3e-4 rad).
NATURAL_FREQUENCY = 40.0
#: wn dt above this makes the discrete closed loop ring or diverge at the physics step.
MAX_WN_DT = 0.3


class TrackingLaw:
    """Turns a joint reference into motor commands for one physics step.

    Args:
        world: the physics world whose arm it drives.
        natural_frequency: wn of a law with stiffness [rad/s]; others ignore it.
    """

    name = ""

    def __init__(self, world: World, natural_frequency: float = NATURAL_FREQUENCY) -> None:
        self.world = world

    def command(
        self,
        positions: np.ndarray,
        velocities: np.ndarray,
        q_ref: np.ndarray,
        qd_ref: np.ndarray,
        qdd_ref: np.ndarray,
    ) -> None:
        """Sets the arm's commands for the next physics step.

        Args:
            positions: (9,) measured positions of the movable joints (7 arm [rad], 2 fingers [m]).
            velocities: (9,) their velocities [rad/s, m/s].
            q_ref: (7,) reference joint angles at the present instant [rad].
            qd_ref: (7,) reference velocities [rad/s].
            qdd_ref: (7,) reference accelerations [rad/s^2].
        """
        raise NotImplementedError

    def release(self, q_hold: np.ndarray) -> None:
        """Hands the arm back to the world's position motors, holding (7,) ``q_hold`` [rad]."""
        self.world.set_arm_target(q_hold)


class PositionLaw(TrackingLaw):
    """pybullet's position motors following the reference (targets kept by the World)."""

    name = "position"

    def command(
        self,
        positions: np.ndarray,
        velocities: np.ndarray,
        q_ref: np.ndarray,
        qd_ref: np.ndarray,
        qdd_ref: np.ndarray,
    ) -> None:
        self.world.set_arm_target(q_ref, qd_ref)


class ImpedanceLaw(TrackingLaw):
    """Joint impedance by computed torque, critically damped.

    Args:
        world: the physics world.
        natural_frequency: wn of the error dynamics [rad/s]; stiffness wn^2, damping 2 wn.
    """

    name = "impedance"

    def __init__(self, world: World, natural_frequency: float = NATURAL_FREQUENCY) -> None:
        super().__init__(world)
        limit = MAX_WN_DT / world.time_step
        if not 0.0 < natural_frequency <= limit:
            raise MmrfError(
                f"natural_frequency must be in (0, {limit:.0f}] rad/s at a {world.time_step:.5f} s "
                f"step, got {natural_frequency}"
            )
        self.kp = natural_frequency**2
        self.kd = 2.0 * natural_frequency
        self._limit = np.array(ARM_MAX_FORCE)

    def command(
        self,
        positions: np.ndarray,
        velocities: np.ndarray,
        q_ref: np.ndarray,
        qd_ref: np.ndarray,
        qdd_ref: np.ndarray,
    ) -> None:
        accel = qdd_ref + self.kp * (q_ref - positions[:7]) + self.kd * (qd_ref - velocities[:7])
        tau = self.world.inverse_dynamics(positions, velocities, accel)
        self.world.apply_arm_torques(np.minimum(np.maximum(tau, -self._limit), self._limit))
