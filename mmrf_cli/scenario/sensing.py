"""How the State Evaluator sees the scene (``sensing:``): the simulator's ground truth with
Gaussian noise (``mode: truth``, the default), or a simulated RGB-D camera reading ArUco markers
on the blocks (``mode: camera``)."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from typing import TYPE_CHECKING

from mmrf_cli.scenario.ranges import DEVIATION

if TYPE_CHECKING:
    from mmrf_cli.scenario.yaml_lines import Fields

SENSING_KEYS = ("position_noise", "mode", "camera", "cameras")
CAMERA_KEYS = ("eye", "target", "resolution", "fov", "rate", "depth_noise")


class SensingMode(str, Enum):
    """Where block poses come from."""

    TRUTH = "truth"
    CAMERA = "camera"


@dataclass(frozen=True)
class CameraSpec:
    """A fixed RGB-D camera across the table from the robot, as the paper's D435i beside it
    (Section IV-B). The default sees the whole workspace (x 0.3-0.65 m, y +-0.4 m): 39 of 40
    random block poses found, 1.8 mm median error, 151 ms a frame (measured here).

    Attributes:
        eye: (x, y, z) of the camera [m].
        target: (x, y, z) it looks at [m].
        resolution: (width, height) [px].
        fov: vertical field of view [deg].
        rate: frames per simulated second [Hz].
        depth_noise: std of Gaussian noise on each depth reading [m].
    """

    eye: tuple[float, float, float] = (1.0, 0.0, 0.75)
    target: tuple[float, float, float] = (0.45, 0.0, 0.0)
    resolution: tuple[int, int] = (960, 720)
    fov: float = 50.0
    rate: float = 5.0
    depth_noise: float = 0.001


@dataclass(frozen=True)
class Sensing:
    """Sensor model.

    Attributes:
        position_noise: std of Gaussian noise on measured positions in ``truth`` mode [m].
        mode: ``truth`` (ground truth plus noise) or ``camera``.
        camera: the camera of ``camera`` mode (the first, when there are several).
        more_cameras: the others (``sensing.cameras``): every block's estimate is the newest
            any of them has, each looking for the blocks around that estimate.
    """

    position_noise: float = 0.0
    mode: SensingMode = SensingMode.TRUTH
    camera: CameraSpec = field(default_factory=CameraSpec)
    more_cameras: tuple[CameraSpec, ...] = ()

    @property
    def cameras(self) -> tuple[CameraSpec, ...]:
        """Every camera, the first first."""
        return (self.camera, *self.more_cameras)


def read_sensing(fields: Fields, value: object) -> Sensing:
    """The ``sensing:`` section; every key optional, every error reported with its key."""
    if value is None:
        return Sensing()
    spec = fields.mapping(value, "sensing", SENSING_KEYS)
    if spec is None:
        return Sensing()
    noise = (
        fields.number(spec["position_noise"], "sensing.position_noise", **DEVIATION)
        if "position_noise" in spec
        else None
    )
    mode = None
    if "mode" in spec:
        name = fields.choice(spec["mode"], "sensing.mode", [m.value for m in SensingMode], "mode")
        mode = SensingMode(name) if name is not None else None
    cameras = [_camera(fields, spec.get("camera"), "sensing.camera")] if "camera" in spec else []
    if "cameras" in spec:
        if "camera" in spec:
            fields.error("sensing.cameras", "give sensing.camera (one camera) or "
                         "sensing.cameras (a list of them), not both", "conflict")  # fmt: skip
        cameras = _camera_list(fields, spec["cameras"])
    first, *more = cameras or [CameraSpec()]
    return Sensing(
        position_noise=Sensing.position_noise if noise is None else noise,
        mode=mode or SensingMode.TRUTH,
        camera=first,
        more_cameras=tuple(more),
    )


#: Cameras a scenario may have at most: each frame of each costs tens of milliseconds.
MOST_CAMERAS = 4


def _camera_list(fields: Fields, value: object) -> list[CameraSpec]:
    if not isinstance(value, list) or not value or len(value) > MOST_CAMERAS:
        fields.error("sensing.cameras", f"expected a list of 1 to {MOST_CAMERAS} cameras (each "
                     "a mapping as sensing.camera), got "
                     f"{len(value) if isinstance(value, list) else type(value).__name__}",
                     "type")  # fmt: skip
        return []
    return [_camera(fields, v, f"sensing.cameras[{i}]") for i, v in enumerate(value)]


def _camera(fields: Fields, value: object, at: str) -> CameraSpec:
    spec = fields.mapping(value, at, CAMERA_KEYS) or {}
    out: dict[str, object] = {}
    for key in ("eye", "target"):
        if key in spec:
            v = fields.vector(spec[key], f"{at}.{key}", "[x, y, z]", (3,), ge=-5, le=5)
            if v is not None:
                out[key] = v
    if "resolution" in spec:
        v = fields.vector(spec["resolution"], f"{at}.resolution", "[width, height]",
                          (2,), ge=64, le=4096)  # fmt: skip
        if v is not None:
            out["resolution"] = (int(v[0]), int(v[1]))
    bounds = {"fov": {"gt": 1.0, "le": 170.0}, "rate": {"gt": 0.0, "le": 60.0},
              "depth_noise": {"ge": 0.0, "le": 0.05}}  # fmt: skip
    for key, b in bounds.items():
        if key in spec:
            v = fields.number(spec[key], f"{at}.{key}", **b)
            if v is not None:
                out[key] = v
    if "eye" in out and out.get("eye") == out.get("target", CameraSpec.target):
        fields.error(f"{at}.target", "the camera looks at its own eye; move one", "range")
    return CameraSpec(**out)  # type: ignore[arg-type]
