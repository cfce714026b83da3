"""A camera on the physics world: named views of the workspace and headless frames.

Frames come from pybullet's ``ER_TINY_RENDERER`` in the world's own DIRECT client: no GPU, no
display, and nothing in the world changes. The world loads the Panda without its visual
meshes (:func:`mmrf_cli.sim.scene.add_robot`), so the arm is drawn by its collision shapes,
and shadows are off: a 320x240 frame costs about 8 ms instead of 25-60 ms (measured here).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from mmrf_cli.errors import MmrfError, UnknownNameError
from mmrf_cli.sim.client import bullet

if TYPE_CHECKING:
    import numpy as np


@dataclass(frozen=True)
class Camera:
    """A view of the workspace, as pybullet's debug camera is set.

    Attributes:
        distance: from the target [m].
        yaw: about the vertical axis [deg]; 0 looks along +y, 90 along -x (from the front
            of a robot facing +x).
        pitch: up-down [deg]; negative looks down.
        target: (x, y, z) the camera looks at [m]; None: 20 cm above the point halfway
            between the robot's base and the table's centre.
        fov: vertical field of view [deg].
        sensor: stands for the scenario's sensing camera (``--camera sensor``), placed by
            :func:`looking` from ``sensing.camera`` once the scenario is known.
    """

    distance: float
    yaw: float
    pitch: float
    target: tuple[float, float, float] | None = None
    fov: float = 50.0
    sensor: bool = False

    def aimed(self, base: tuple[float, float], table_center: tuple[float, float]) -> Camera:
        """This camera with its target set, from the robot's ``base`` and the table's centre
        (x, y) [m] when it had none."""
        if self.target is not None:
            return self
        x, y = ((b + c) / 2 for b, c in zip(base, table_center, strict=True))
        return Camera(self.distance, self.yaw, self.pitch, (x, y, 0.2), self.fov)


#: Named views: ``front`` faces the robot across the table, ``side`` from its right,
#: ``top`` from above, ``iso`` at an angle from front right, ``back`` over the robot's shoulder.
CAMERAS: Mapping[str, Camera] = {
    "iso": Camera(1.35, 50.0, -30.0),
    "front": Camera(1.4, 90.0, -25.0),
    "side": Camera(1.6, 0.0, -20.0),
    "top": Camera(1.5, 90.0, -89.0),
    "back": Camera(1.5, -90.0, -55.0),
}
DEFAULT_CAMERA = "iso"
#: The view of the scenario's own camera, the one the camera State Evaluator sees through.
SENSOR = "sensor"


def looking(eye: Sequence[float], target: Sequence[float], fov: float = 50.0) -> Camera:
    """The view from ``eye`` towards ``target`` ((x, y, z) [m]) with a vertical field of view
    ``fov`` [deg], as distance, yaw and pitch."""
    d = [t - e for e, t in zip(eye, target, strict=True)]
    flat = math.hypot(d[0], d[1])
    yaw = math.degrees(math.atan2(-d[0], d[1]))  # 0 looks along +y, 90 along -x
    pitch = math.degrees(math.atan2(d[2], flat))
    x, y, z = (float(v) for v in target)
    return Camera(math.dist(eye, target), yaw, pitch, (x, y, z), fov)


def parse_camera(text: str) -> Camera:
    """A named view (a key of :data:`CAMERAS`), :data:`SENSOR` (the scenario's own camera), or
    a custom one, ``distance,yaw,pitch[,x,y,z]`` ([m], [deg], [deg], target [m]).

    Raises:
        UnknownNameError: a name that is no view and no number list.
        MmrfError: a custom view with the wrong count of numbers or a bad distance.
    """
    if text in CAMERAS:
        return CAMERAS[text]
    if text == SENSOR:
        return Camera(1.0, 0.0, 0.0, sensor=True)
    parts = text.split(",")
    try:
        values = [float(v) for v in parts]
    except ValueError:
        if len(parts) == 1:
            raise UnknownNameError("camera", text, [*CAMERAS, SENSOR]) from None
        raise MmrfError(
            f"camera {text!r}: a custom view is numbers, distance,yaw,pitch[,x,y,z]"
        ) from None
    if len(values) not in (3, 6):
        raise MmrfError(
            f"camera {text!r}: a custom view has 3 numbers (distance,yaw,pitch) or 6 "
            f"(with the target x,y,z), got {len(values)}"
        )
    if values[0] <= 0:
        raise MmrfError(f"camera {text!r}: the distance must be > 0 m, got {values[0]:g}")
    target = tuple(values[3:]) if len(values) == 6 else None
    return Camera(values[0], values[1], values[2], target)  # type: ignore[arg-type]


def render(client: int, camera: Camera, width: int, height: int) -> np.ndarray:
    """One frame of the world in ``client``.

    Args:
        client: the pybullet client id.
        camera: the view, its target set (:meth:`Camera.aimed`).
        width, height: frame size [px].

    Returns:
        (height, width, 3) uint8 RGB.
    """
    import numpy as np

    if camera.target is None:
        raise MmrfError("the camera has no target; aim it at the table first (Camera.aimed)")
    p = bullet()
    view = p.computeViewMatrixFromYawPitchRoll(
        camera.target, camera.distance, camera.yaw, camera.pitch, 0.0, 2
    )
    proj = p.computeProjectionMatrixFOV(camera.fov, width / height, 0.05, 10.0)
    _, _, rgba, _, _ = p.getCameraImage(
        width,
        height,
        view,
        proj,
        shadow=0,
        renderer=p.ER_TINY_RENDERER,
        flags=p.ER_NO_SEGMENTATION_MASK,
        physicsClientId=client,
    )
    return np.asarray(rgba, dtype=np.uint8).reshape(height, width, 4)[:, :, :3]
