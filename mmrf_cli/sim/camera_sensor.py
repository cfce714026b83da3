"""The camera State Evaluator's eye: a fixed RGB-D camera that finds the blocks' ArUco markers
and estimates each visible block's pose (paper, Section IV-B: ArUco markers seen by a D435i).

Each frame is rendered headless (TinyRenderer) with depth; Gaussian noise is added to the
depth readings. Markers are found with OpenCV's detector. A marker's pose is taken from the
depth image, not from its corners alone: PnP on a 24 px marker at 0.6 m puts the block 37 mm
off along the viewing ray (median, measured here), the depth image 1-2 mm. The face's plane
comes from four points unprojected just inside the marker's corners; the block's centre lies
half an edge behind the marker's centre, along the face normal. Of the faces seen, the one
facing up gives the yaw (a cube looks the same turned by a quarter). A block not seen keeps its
last estimate, with the time it was seen.

A frame is not searched whole: each block's markers are looked for in a window around where it
was last seen (:mod:`mmrf_cli.sim.image_windows`), the held one's around the hand. A block that
is not in its window (moved further, or hidden) and not in the hand makes the frame search the
whole image too, at most :data:`WHOLE_RATE` times a second; so does a block never seen.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from mmrf_cli.core.camera_model import Pinhole
from mmrf_cli.core.geometry import wrap_quarter_turn, yaw_quaternion
from mmrf_cli.sim.client import bullet
from mmrf_cli.sim.image_windows import Window, merged, square
from mmrf_cli.sim.markers import dictionary, marker_ids, opencv

if TYPE_CHECKING:
    from mmrf_cli.scenario import Scenario
    from mmrf_cli.scenario.sensing import CameraSpec

#: Near and far planes of the depth buffer [m].
NEAR, FAR = 0.05, 5.0
#: The face points are taken this far from the marker's centre towards its corners (1: the
#: corners themselves, where depth jumps at the face's edge in a view from the side).
CORNER_PULL = 0.7
#: A block is looked for this far around where it was last seen, beyond its half diagonal [m]:
#: more than an arm at full speed carries it between two frames at 5 Hz.
SEARCH_MARGIN = 0.05
#: While a block is lost, the whole image is searched at most this often [Hz].
WHOLE_RATE = 1.0


@dataclass(frozen=True)
class Estimate:
    """Where the camera last saw a block.

    Attributes:
        position: (3,) centre [m].
        orientation: (4,) quaternion (x, y, z, w): the yaw seen, upright.
        seen: simulated time of the frame [s].
        faces: markers of it found in that frame.
    """

    position: tuple[float, float, float]
    orientation: tuple[float, float, float, float]
    seen: float
    faces: int


class CameraSensor:
    """A camera on the physics world in ``client``.

    Args:
        client: the world's pybullet client (its blocks carry markers).
        scenario: the blocks (their sizes and marker ids).
        spec: pose, resolution, field of view, rate and depth noise of the camera.
        rng: draws the depth noise.
        estimates: block -> estimate, shared with other cameras of the scene (each writes what
            it sees, and looks for each block around the newest estimate); default: its own.
    """

    def __init__(
        self,
        client: int,
        scenario: Scenario,
        spec: CameraSpec,
        rng: np.random.Generator,
        estimates: dict[str, Estimate] | None = None,
    ) -> None:
        cv2 = opencv()
        self.client, self.spec, self.rng = client, spec, rng
        self.ids = {i: name for name, i in marker_ids(scenario).items()}
        self.sizes = {b.name: b.size for b in scenario.blocks}
        self.estimates: dict[str, Estimate] = {} if estimates is None else estimates
        width, height = spec.resolution
        p = bullet()
        self.view = Pinhole.looking(spec.eye, spec.target, spec.fov, spec.resolution)
        self._view = p.computeViewMatrix(spec.eye, spec.target, self.view.up)
        self.focal = self.view.focal  # [px]
        self._rotation = self.view.rotation  # world <- camera (OpenCV)
        self._eye = self.view.eye
        self._detector = cv2.aruco.ArucoDetector(dictionary(), cv2.aruco.DetectorParameters())
        self._last: float | None = None
        self._last_whole: float | None = None
        self._image = Window(0, 0, width, height)
        #: Frames searched whole, and pixels rendered in all (windows and whole images).
        self.whole_frames = 0
        self.pixels = 0

    def due(self, t: float) -> bool:
        """Whether a frame is due at simulated time ``t`` [s]."""
        return self._last is None or t - self._last >= 1.0 / self.spec.rate - 1e-9

    def observe(
        self, t: float, *, held: frozenset[str] = frozenset(), whole: bool = False
    ) -> set[str]:
        """Takes a frame at ``t`` [s] and updates the estimates of the blocks found in it.

        Args:
            t: simulated time of the frame [s].
            held: blocks in the hand, looked for around their estimate but never searched
                for in the whole image (the encoders know where they are).
            whole: search the whole image, not the windows around the estimates.

        Returns:
            The blocks seen.
        """
        self._last = t
        windows = None if whole else self._windows()
        seen = self._look(windows)
        lost = set(self.sizes) - set(seen) - held
        due = self._last_whole is None or t - self._last_whole >= 1.0 / WHOLE_RATE - 1e-9
        if windows is not None and lost and due:
            windows, seen = None, self._look(None)
        if windows is None:
            self._last_whole = t
            self.whole_frames += 1
        for name, faces in seen.items():
            self.estimates[name] = self._estimate(name, faces, t)
        return set(seen)

    def frame(self, window: Window | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(h, w, 3) uint8 RGB and (h, w) depth [m], with the depth noise, of ``window`` (the
        whole image if None): the pixels the whole image has there."""
        p = bullet()
        box = window or self._image
        width, height = self.spec.resolution
        near = NEAR / self.focal  # [m] on the near plane per pixel
        proj = p.computeProjectionMatrix(
            (box.left - width / 2) * near,
            (box.right - width / 2) * near,
            (height / 2 - box.bottom) * near,
            (height / 2 - box.top) * near,
            NEAR,
            FAR,
        )
        _, _, rgba, buffer, _ = p.getCameraImage(
            box.width,
            box.height,
            self._view,
            proj,
            shadow=0,
            renderer=p.ER_TINY_RENDERER,
            flags=p.ER_NO_SEGMENTATION_MASK,
            physicsClientId=self.client,
        )
        self.pixels += box.pixels
        rgb = np.asarray(rgba, dtype=np.uint8).reshape(box.height, box.width, 4)[:, :, :3]
        d = np.asarray(buffer, dtype=np.float64).reshape(box.height, box.width)
        depth = FAR * NEAR / (FAR - (FAR - NEAR) * d)
        if self.spec.depth_noise > 0:
            depth = depth + self.rng.normal(0.0, self.spec.depth_noise, depth.shape)
        return rgb, depth

    def markers(self, rgb: np.ndarray) -> list[tuple[str, np.ndarray]]:
        """(block, (4, 2) corner pixels) of every marker found, in the detector's order."""
        cv2 = opencv()
        corners, ids, _ = self._detector.detectMarkers(cv2.cvtColor(rgb, cv2.COLOR_RGB2GRAY))
        if ids is None:
            return []
        return [
            (self.ids[int(i)], c.reshape(4, 2))
            for c, i in zip(corners, ids.ravel(), strict=True)
            if int(i) in self.ids
        ]

    # -- private ---------------------------------------------------------------------------

    def _windows(self) -> list[Window] | None:
        """A window around each block's estimate, overlaps merged; None while a block has
        never been seen (the whole image is searched then)."""
        if len(self.estimates) < len(self.sizes):
            return None
        width, height = self.spec.resolution
        out = []
        for name, estimate in self.estimates.items():
            x, y, z = self._rotation.T @ (np.asarray(estimate.position) - self._eye)
            if z <= NEAR:
                continue  # behind the camera: lost, looked for in the whole image
            reach = self.sizes[name] * math.sqrt(3) / 2 + SEARCH_MARGIN
            u, v = self.focal * x / z + width / 2, self.focal * y / z + height / 2
            box = square(u, v, self.focal * reach / z, width, height)
            if box is not None:
                out.append(box)
        return merged(out)

    def _look(
        self, windows: list[Window] | None
    ) -> dict[str, list[tuple[np.ndarray, np.ndarray, np.ndarray]]]:
        """The faces of each block found in ``windows`` (the whole image if None)."""
        seen: dict[str, list[tuple[np.ndarray, np.ndarray, np.ndarray]]] = {}
        for box in [self._image] if windows is None else windows:
            rgb, depth = self.frame(box)
            offset = np.array([box.left, box.top], dtype=float)
            for name, corners in self.markers(rgb):
                face = self._face(name, corners + offset, depth, box)
                if face is not None:
                    seen.setdefault(name, []).append(face)
        return seen

    def _unproject(self, u: float, v: float, depth: np.ndarray, box: Window) -> np.ndarray | None:
        """The world point at image pixel (u, v), of ``depth`` rendered in ``box``."""
        col, row = round(float(u)) - box.left, round(float(v)) - box.top
        if not (0 <= row < box.height and 0 <= col < box.width):
            return None
        z = depth[row, col]
        w, h = self.spec.resolution
        point = np.array([(u - w / 2) * z / self.focal, (v - h / 2) * z / self.focal, z])
        return self._rotation @ point + self._eye

    def _face(
        self, name: str, corners: np.ndarray, depth: np.ndarray, box: Window
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
        """(block centre, face normal, the marker's x axis) in the world, or None."""
        centre_px = corners.mean(axis=0)
        pulled = centre_px + CORNER_PULL * (corners - centre_px)
        points = [self._unproject(u, v, depth, box) for u, v in pulled]
        middle = self._unproject(*centre_px, depth, box)
        if middle is None or any(q is None for q in points):
            return None
        a, b, _, d = points  # top-left, top-right, bottom-right, bottom-left
        normal = np.cross(b - a, d - a)
        if np.linalg.norm(normal) < 1e-9:
            return None
        normal /= np.linalg.norm(normal)
        if np.dot(normal, self._eye - middle) < 0:  # a face faces the camera that sees it
            normal = -normal
        x_axis = (b - a) / max(np.linalg.norm(b - a), 1e-9)
        return middle - normal * self.sizes[name] / 2, normal, x_axis

    def _estimate(
        self, name: str, faces: list[tuple[np.ndarray, np.ndarray, np.ndarray]], t: float
    ) -> Estimate:
        centre = np.mean([c for c, _, _ in faces], axis=0)
        _, normal, x_axis = max(faces, key=lambda f: f[1][2])  # the face most facing up
        if normal[2] > 0.7:  # the top: its marker's x axis turns with the block
            yaw = math.atan2(x_axis[1], x_axis[0])
        else:  # a side: its normal turns with the block
            yaw = math.atan2(normal[1], normal[0])
        return Estimate(
            tuple(float(v) for v in centre),  # type: ignore[arg-type]
            yaw_quaternion(wrap_quarter_turn(yaw)),
            t,
            len(faces),
        )
