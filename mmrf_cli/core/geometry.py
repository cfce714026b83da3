"""Poses and planar geometry: quaternions (x, y, z, w, as pybullet has them), frames,
yaw, top-down grasp orientations and square footprints on the table."""

from __future__ import annotations

import math

import numpy as np

#: A pose: ((x, y, z) position [m], (x, y, z, w) quaternion).
Pose = tuple[tuple[float, float, float], tuple[float, float, float, float]]


def quat_multiply(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product a * b of two (4,) quaternions (x, y, z, w)."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return np.array(
        [
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz,
        ]
    )


def quat_conjugate(a: np.ndarray) -> np.ndarray:
    """Inverse of a (4,) unit quaternion."""
    return np.array([-a[0], -a[1], -a[2], a[3]])


def quat_rotate(a: np.ndarray, v: np.ndarray) -> np.ndarray:
    """(3,) vector ``v`` rotated by the unit quaternion ``a``."""
    # v + 2 u x (u x v + w v), written out: np.cross costs ~20 us a call, this ~2 us, and
    # the operations are numpy's own, in its order, so the results are the same bits.
    ux, uy, uz, w = float(a[0]), float(a[1]), float(a[2]), float(a[3])
    vx, vy, vz = (float(c) for c in v)
    cx = (uy * vz - uz * vy) + w * vx
    cy = (uz * vx - ux * vz) + w * vy
    cz = (ux * vy - uy * vx) + w * vz
    return np.array([vx + 2.0 * (uy * cz - uz * cy), vy + 2.0 * (uz * cx - ux * cz),
                     vz + 2.0 * (ux * cy - uy * cx)])


def quat_angle(a: np.ndarray, b: np.ndarray) -> float:
    """Angle [rad] of the rotation between two unit quaternions, in [0, pi]."""
    rel = quat_multiply(quat_conjugate(np.asarray(a, dtype=float)), np.asarray(b, dtype=float))
    # atan2 keeps precision for tiny angles, where acos of a dot product loses it.
    return 2.0 * math.atan2(float(np.linalg.norm(rel[:3])), abs(float(rel[3])))


#: Rotations taking each of a cube's six face normals (+x, -x, +y, -y, +z, -z) to +z.
_TO_UP = {
    (0, 1.0): np.array([0.0, -math.sqrt(0.5), 0.0, math.sqrt(0.5)]),
    (0, -1.0): np.array([0.0, math.sqrt(0.5), 0.0, math.sqrt(0.5)]),
    (1, 1.0): np.array([math.sqrt(0.5), 0.0, 0.0, math.sqrt(0.5)]),
    (1, -1.0): np.array([-math.sqrt(0.5), 0.0, 0.0, math.sqrt(0.5)]),
    (2, 1.0): np.array([0.0, 0.0, 0.0, 1.0]),
    (2, -1.0): np.array([1.0, 0.0, 0.0, 0.0]),
}


def cube_upright(quat: np.ndarray) -> np.ndarray:
    """The same cube's orientation with its own z axis on the face that points most up.

    A cube tipped onto a side is, as geometry, the same cube standing upright at another yaw:
    planning from this orientation keeps every top-down grasp and every relative placement
    on top of it top-down. The result differs from ``quat`` by one of the cube's symmetries.

    Args:
        quat: (4,) unit quaternion (x, y, z, w).

    Returns:
        (4,) unit quaternion, ``quat`` when its z axis is already the most upward.
    """
    q = np.asarray(quat, dtype=float)
    up = quat_rotate(quat_conjugate(q), np.array([0.0, 0.0, 1.0]))  # world up, in the cube
    axis = int(np.argmax(np.abs(up)))
    if axis == 2 and up[2] > 0:
        return q
    # r maps the upward face's normal to +z; so q * r^-1 has its z axis on that face.
    r = _TO_UP[(axis, float(np.sign(up[axis])))]
    out = quat_multiply(q, quat_conjugate(r))
    return out / np.linalg.norm(out)


def relative_pose(
    frame_pos: np.ndarray, frame_quat: np.ndarray, pos: np.ndarray, quat: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Pose (pos, quat) expressed in the frame (frame_pos, frame_quat): T_frame^-1 * T.

    Used for a grasp: the held block's pose in the grasp-target frame.
    """
    inv = quat_conjugate(np.asarray(frame_quat, dtype=float))
    rel = quat_rotate(inv, np.asarray(pos, dtype=float) - np.asarray(frame_pos, dtype=float))
    return rel, quat_multiply(inv, np.asarray(quat, dtype=float))


def compose_pose(
    frame_pos: np.ndarray, frame_quat: np.ndarray, pos: np.ndarray, quat: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Pose (pos, quat) given in the frame (frame_pos, frame_quat), in world terms: T_frame * T."""
    fq = np.asarray(frame_quat, dtype=float)
    return (
        np.asarray(frame_pos, dtype=float) + quat_rotate(fq, pos),
        quat_multiply(fq, np.asarray(quat, dtype=float)),
    )


def wrap_angle(a: float) -> float:
    """``a`` [rad] wrapped into (-pi, pi]."""
    return math.pi - (math.pi - a) % (2 * math.pi)


def wrap_quarter_turn(a: float) -> float:
    """``a`` [rad] wrapped into [-pi/4, pi/4): a cube looks the same turned by a quarter."""
    return (a + math.pi / 4) % (math.pi / 2) - math.pi / 4


def yaw_quaternion(yaw: float) -> tuple[float, float, float, float]:
    """Quaternion (x, y, z, w) of a rotation by ``yaw`` [rad] about z."""
    return (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))


def quaternion_yaw(quat: tuple[float, ...]) -> float:
    """Yaw [rad] about z of the quaternion (x, y, z, w), in (-pi, pi]."""
    x, y, z, w = quat
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def top_down_orientation(yaw: float) -> np.ndarray:
    """(4,) grasp-target orientation pointing straight down, turned by ``yaw`` [rad] about z.

    At yaw 0 the fingers close along the world y axis (as at :data:`HOME_Q`).
    """
    qz = np.array([0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)])
    return quat_multiply(qz, np.array([1.0, 0.0, 0.0, 0.0]))


def gripper_yaw(orientation: np.ndarray) -> float:
    """Yaw [rad] of a grasp-target orientation: the heading of its x axis in the xy plane."""
    x_axis = quat_rotate(np.asarray(orientation, dtype=float), np.array([1.0, 0.0, 0.0]))
    return math.atan2(x_axis[1], x_axis[0])


def grasp_yaw(block_yaw: float, current_yaw: float = 0.0) -> float:
    """The top-down grasp yaw for a cube: its yaw modulo 90 deg, the one closest to ``current_yaw``.

    Args:
        block_yaw: the cube's yaw [rad].
        current_yaw: the gripper's present yaw [rad] (see :func:`gripper_yaw`).

    Returns:
        A yaw [rad] in (-pi, pi].
    """
    candidates = [wrap_angle(block_yaw + k * math.pi / 2) for k in range(4)]
    return min(candidates, key=lambda y: abs(wrap_angle(y - current_yaw)))


def grasp_orientation(block_orientation: np.ndarray, current_orientation: np.ndarray) -> np.ndarray:
    """(4,) top-down grasp orientation for a cube: see :func:`grasp_yaw`.

    Args:
        block_orientation: (4,) the cube's orientation (upright).
        current_orientation: (4,) the gripper's present orientation.
    """
    yaw = grasp_yaw(quaternion_yaw(tuple(block_orientation)), gripper_yaw(current_orientation))
    return top_down_orientation(yaw)


def footprint(
    x: float, y: float, yaw: float, size: float, size_y: float | None = None
) -> np.ndarray:
    """(4, 2) corners [m] of a footprint centred at (x, y), turned by ``yaw``: a cube's square
    of side ``size``, or a box's ``size`` x ``size_y`` rectangle."""
    c, s = math.cos(yaw), math.sin(yaw)
    h, k = size / 2, (size if size_y is None else size_y) / 2
    local = np.array([[h, k], [-h, k], [-h, -k], [h, -k]])
    return local @ np.array([[c, s], [-s, c]]) + np.array([x, y])


def overlap(a: np.ndarray, b: np.ndarray, clearance: float = 0.0) -> bool:
    """Whether two convex footprints (corners, (K, 2)) come closer than ``clearance`` [m].

    Separating-axis test over the edge normals of both; with a clearance it is conservative
    near corners (it may report an overlap that is only ``clearance`` away diagonally).
    """
    for poly in (a, b):
        edges = np.roll(poly, -1, axis=0) - poly
        normals = np.stack([edges[:, 1], -edges[:, 0]], axis=1)
        normals /= np.linalg.norm(normals, axis=1, keepdims=True)
        pa, pb = a @ normals.T, b @ normals.T
        if np.any(pa.max(axis=0) + clearance <= pb.min(axis=0)) or np.any(
            pb.max(axis=0) + clearance <= pa.min(axis=0)
        ):
            return False
    return True
