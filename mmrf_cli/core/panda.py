"""The Franka Panda's numbers: joint and link indices, joint limits, the home pose, the
gripper, and the torque limits (datasheet values; the URDF shipped with pybullet_data has
slightly wider position limits, so these are the binding ones)."""

from __future__ import annotations

import numpy as np

#: Arm joint indices in the URDF.
ARM_JOINTS: tuple[int, ...] = (0, 1, 2, 3, 4, 5, 6)
#: Finger joint indices (left, right); each opens from 0 to :data:`FINGER_OPEN` [m].
FINGER_JOINTS: tuple[int, int] = (9, 10)
#: All movable joints, the order pybullet's IK and dynamics want their arrays in.
MOVABLE_JOINTS: tuple[int, ...] = (*ARM_JOINTS, *FINGER_JOINTS)
#: Link ``panda_link7``, whose mesh always overlaps the hand's.
WRIST_LINK = 6
#: Link ``panda_hand``.
HAND_LINK = 8
#: Link ``panda_grasptarget``: the point between the fingertips; z points out of the hand.
GRASP_LINK = 11
#: (7,) lower joint limits [rad].
Q_LOWER = np.array([-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973])
#: (7,) upper joint limits [rad].
Q_UPPER = np.array([2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973])
#: (7,) joint velocity limits [rad/s].
QDOT_MAX = np.array([2.175] * 4 + [2.61] * 3)
#: (7,) joint acceleration limits [rad/s^2].
QDDOT_MAX = np.array([15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0])
#: (7,) home configuration: the hand above the table, pointing down [rad].
#: Height of the shoulder (joints 1 and 2) above the robot base [m] (the URDF's joint 1 origin).
SHOULDER_HEIGHT = 0.333
HOME_Q = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
FINGER_OPEN = 0.04  # [m] per finger
#: The largest block the open fingers close on with room to spare [m].
GRASPABLE_SIZE = 2 * FINGER_OPEN - 0.01
GRIP_FORCE = 20.0  # [N] per finger when closing
FINGER_MAX_FORCE = 20.0  # [N] per finger when opening or holding a width
#: Arm joint torque limits [N m] (Franka datasheet).
ARM_MAX_FORCE = (87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0)


def within_limits(q: np.ndarray, margin: float = 0.0) -> bool:
    """Whether the (7,) configuration ``q`` [rad] lies within the joint limits less ``margin``."""
    q = np.asarray(q, dtype=float)
    return bool(np.all(q >= Q_LOWER + margin) and np.all(q <= Q_UPPER - margin))
