"""Solid primitives at any pose: the obstacles of a motion problem as both checks see them.

A box has its half extents along its own axes, a cylinder its radius and half length along
its own z axis, a sphere its radius. The pose is the solid's centre and orientation, a (4,)
quaternion (x, y, z, w) as pybullet has it. numpy is imported where it is used: the scenario
reader takes :func:`rpy_quat` from here, and ``mmrf --help`` imports no numpy.
"""

from __future__ import annotations

import math
from enum import Enum
from typing import TYPE_CHECKING, NamedTuple

from mmrf_cli.errors import MmrfError

if TYPE_CHECKING:
    import numpy as np


class Kind(str, Enum):
    """The shape of a primitive."""

    BOX = "box"
    CYLINDER = "cylinder"
    SPHERE = "sphere"


class Primitive(NamedTuple):
    """A solid at a pose.

    Attributes:
        name: what it is called in its scene.
        kind: box, cylinder or sphere.
        dims: box: (3,) half extents [m]; cylinder: (radius, half length) [m]; sphere:
            (radius,) [m].
        position: (3,) centre [m].
        orientation: (4,) unit quaternion (x, y, z, w).
    """

    name: str
    kind: Kind
    dims: tuple[float, ...]
    position: tuple[float, float, float]
    orientation: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 1.0)

    def grown(self, margin: float) -> Primitive:
        """The same solid with every surface moved out by ``margin`` [m] (a box's corners
        stay square: a conservative growth)."""
        return self._replace(dims=tuple(d + margin for d in self.dims))

    def rotation(self) -> np.ndarray:
        """(3, 3) rotation matrix of the orientation."""
        return quat_matrix(self.orientation)

    def bounding_radius(self) -> float:
        """Radius of the smallest sphere about the centre that holds the solid [m]."""
        if self.kind is Kind.BOX:
            return float(math.sqrt(sum(d * d for d in self.dims)))
        if self.kind is Kind.CYLINDER:
            return float(math.hypot(*self.dims))
        return float(self.dims[0])


_DIMS = {Kind.BOX: 3, Kind.CYLINDER: 2, Kind.SPHERE: 1}


def primitive(
    name: str,
    kind: Kind | str,
    dims: tuple[float, ...] | list[float],
    position: tuple[float, ...] | list[float],
    orientation: tuple[float, ...] | list[float] = (0.0, 0.0, 0.0, 1.0),
) -> Primitive:
    """A checked :class:`Primitive`, its quaternion normalised.

    Raises:
        MmrfError: an unknown kind, the wrong number of dims, a dim not > 0, a position not
            (3,) or a quaternion not (4,) or of zero length.
    """
    try:
        k = Kind(kind)
    except ValueError:
        raise MmrfError(
            f"unknown primitive kind {kind!r}; choose from {', '.join(x.value for x in Kind)}"
        ) from None
    import numpy as np

    d = tuple(float(v) for v in dims)
    if len(d) != _DIMS[k] or not all(v > 0 and math.isfinite(v) for v in d):
        raise MmrfError(f"{name}: a {k.value} takes {_DIMS[k]} dims > 0, got {list(d)}")
    pos = tuple(float(v) for v in position)
    q = np.asarray(orientation, dtype=float)
    if len(pos) != 3 or q.shape != (4,) or not np.all(np.isfinite(q)) or not np.any(q):
        raise MmrfError(f"{name}: a pose is (3,) position and (4,) quaternion x, y, z, w")
    q = q / np.linalg.norm(q)
    return Primitive(name, k, d, pos, tuple(float(v) for v in q))  # type: ignore[arg-type]


Rows = tuple[tuple[float, float, float], tuple[float, float, float], tuple[float, float, float]]


def quat_rows(q: tuple[float, ...] | np.ndarray) -> Rows:
    """The rows of the rotation matrix of a unit quaternion (x, y, z, w), without numpy."""
    x, y, z, w = (float(v) for v in q)
    return (
        (1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)),
        (2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)),
        (2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)),
    )


def quat_matrix(q: tuple[float, ...] | np.ndarray) -> np.ndarray:
    """(3, 3) rotation matrix of a unit quaternion (x, y, z, w)."""
    import numpy as np

    return np.array(quat_rows(q))


def rpy_quat(roll: float, pitch: float, yaw: float) -> tuple[float, float, float, float]:
    """The quaternion (x, y, z, w) of fixed-axis roll, pitch, yaw [rad] (URDF's and
    pybullet's convention: R = Rz(yaw) Ry(pitch) Rx(roll))."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
        cr * cp * cy + sr * sp * sy,
    )


class Solid(NamedTuple):
    """An obstacle of a collision scene.

    Attributes:
        primitive: its shape at its pose.
        name: the block's or obstacle's name ("table" for the table).
        spares_base: the robot base never collides with it (the table it stands on).
    """

    primitive: Primitive
    name: str
    spares_base: bool = False


class CollisionScene(NamedTuple):
    """What a planning world holds, as primitives, for a check that is not pybullet's.

    Attributes:
        solids: every solid the arm may meet (a held block's own body left out).
        base: (3,) position of the robot base [m] (its orientation is the world's).
        finger: each finger's opening in a check [m].
        held: (half size [m], (3,) position, (4,) quaternion in the grasp frame) of a held
            cube, or None.
    """

    solids: tuple[Solid, ...]
    base: tuple[float, float, float]
    finger: float
    held: tuple[float, tuple[float, ...], tuple[float, ...]] | None = None
