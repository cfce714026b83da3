"""The pinhole model of the scenario's camera, and how large a block's markers look in it.

The camera State Evaluator (:mod:`mmrf_cli.sim.camera_sensor`) renders and reads frames through
this model; ``mmrf validate`` uses it without rendering anything, to say before a run which
blocks the camera will not be able to read (:mod:`mmrf_cli.validation.camera_view`).

Camera axes are OpenCV's: x to the right of the image, y down it, z along the view.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

#: White margin around a block's marker, as a fraction of the face on each side.
MARKER_BORDER = 0.2
#: The marker's side as a fraction of the block's edge.
MARKER_FRACTION = 1.0 - 2 * MARKER_BORDER


@dataclass(frozen=True, eq=False)
class Pinhole:
    """A pinhole camera.

    Attributes:
        eye: (3,) its centre [m].
        rotation: (3, 3) world <- camera rotation.
        up: (3,) the world direction that is up in the image (for pybullet's view matrix).
        focal: focal length [px].
        width, height: image size [px].
    """

    eye: np.ndarray
    rotation: np.ndarray
    up: tuple[float, float, float]
    focal: float
    width: int
    height: int

    @classmethod
    def looking(
        cls,
        eye: Sequence[float],
        target: Sequence[float],
        fov: float,
        resolution: Sequence[int],
    ) -> Pinhole:
        """The camera at ``eye`` looking at ``target`` ((3,) [m]) with vertical field of view
        ``fov`` [deg] and ``resolution`` (width, height) [px]. Up in the image is the world's
        z, or its y for a camera looking straight down or up."""
        e, t = np.asarray(eye, dtype=float), np.asarray(target, dtype=float)
        forward = (t - e) / np.linalg.norm(t - e)
        up = (0.0, 0.0, 1.0) if abs(forward[2]) < 0.99 else (0.0, 1.0, 0.0)
        right = np.cross(forward, up)
        right /= np.linalg.norm(right)
        down = np.cross(forward, right)
        width, height = int(resolution[0]), int(resolution[1])
        focal = height / (2 * math.tan(math.radians(fov) / 2))
        return cls(e, np.stack([right, down, forward], axis=1), up, focal, width, height)

    def to_camera(self, points: np.ndarray) -> np.ndarray:
        """(N, 3) world points [m] in the camera's frame [m]."""
        return (np.asarray(points, dtype=float).reshape(-1, 3) - self.eye) @ self.rotation

    def project(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(N, 2) pixel coordinates (u right, v down) and (N,) depths [m] of (N, 3) world
        points; a point behind the camera has a depth <= 0 and meaningless pixels."""
        c = self.to_camera(points)
        z = c[:, 2]
        safe = np.where(z > 1e-9, z, 1e-9)
        uv = np.stack([self.focal * c[:, 0] / safe + self.width / 2,
                       self.focal * c[:, 1] / safe + self.height / 2], axis=1)  # fmt: skip
        return uv, z

    def inside(self, uv: np.ndarray) -> bool:
        """Whether every (N, 2) pixel lies within the image."""
        uv = np.asarray(uv, dtype=float).reshape(-1, 2)
        return bool(np.all((uv >= 0) & (uv <= [self.width, self.height])))


@dataclass(frozen=True)
class MarkerView:
    """How a block's best-seen marker looks from a camera.

    Attributes:
        pixels: the marker's apparent side, the square root of its area in the image [px]
            (0 when no face of the block faces the camera).
        inside: that marker lies wholly within the image.
    """

    pixels: float
    inside: bool


def marker_view(
    camera: Pinhole,
    centre: Sequence[float],
    yaw: float,
    size: float,
    *,
    top: bool = True,
) -> MarkerView:
    """The block's best-seen marker from ``camera``: among its faces that face the camera (the
    top only if ``top``: nothing stands on it), the one whose marker looks largest, preferring
    one within the image.

    Args:
        camera: the camera.
        centre: (3,) the block's centre [m].
        yaw: its turn about z [rad].
        size: its edge [m].
        top: whether its top face may be seen.
    """
    c = np.asarray(centre, dtype=float)
    cos, sin = math.cos(yaw), math.sin(yaw)
    axes = [np.array([cos, sin, 0.0]), np.array([-sin, cos, 0.0]), np.array([0.0, 0.0, 1.0])]
    faces = [(axes[2], axes[0], axes[1])] if top else []
    for k in range(4):  # the sides: normal, and two axes along the face
        n = axes[0] * math.cos(k * math.pi / 2) + axes[1] * math.sin(k * math.pi / 2)
        faces.append((n, np.cross(axes[2], n), axes[2]))
    best = MarkerView(0.0, False)
    half = size * MARKER_FRACTION / 2
    for normal, a, b in faces:
        middle = c + normal * size / 2
        if float(np.dot(normal, camera.eye - middle)) <= 0:
            continue  # faces away
        corners = np.array([middle + half * (sa * a + sb * b)
                            for sa, sb in ((-1, -1), (1, -1), (1, 1), (-1, 1))])  # fmt: skip
        uv, depth = camera.project(corners)
        if np.any(depth <= 0):
            continue
        x, y = uv[:, 0], uv[:, 1]
        area = 0.5 * abs(float(np.dot(x, np.roll(y, 1)) - np.dot(y, np.roll(x, 1))))
        seen = MarkerView(math.sqrt(area), camera.inside(uv))
        if (seen.inside, seen.pixels) > (best.inside, best.pixels):
            best = seen
    return best
