"""Block poses as the camera sees them (``sensing.mode: camera``), and how far they are from
the truth: what :meth:`mmrf_cli.sim.world.World.numeric_state` reports in camera mode."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from mmrf_cli.errors import MmrfError
from mmrf_cli.sim.camera_sensor import CameraSensor

if TYPE_CHECKING:
    from mmrf_cli.core.geometry import Pose
    from mmrf_cli.scenario import Scenario


class SensedPoses:
    """The camera's estimates of the blocks, a frame every 1 / rate of simulated time.

    Args:
        client: the physics world's client (its blocks carry markers).
        scenario: the scene.
        rng: draws the depth noise.
    """

    def __init__(self, client: int, scenario: Scenario, rng: np.random.Generator) -> None:
        self.sensor = CameraSensor(client, scenario, scenario.sensing.camera, rng)
        self.names = [b.name for b in scenario.blocks]
        self.frames = 0
        self.errors: list[float] = []  # [m], each block seen in each frame
        self.turns: list[float] = []  # [rad]
        self.missed = 0  # (frame, block) pairs not seen: hidden, out of view or misread

    def poses(self, t: float, truth: list[Pose]) -> tuple[np.ndarray, np.ndarray]:
        """(N, 3) positions and (N, 4) orientations of the blocks at ``t`` [s] as last seen.

        Raises:
            MmrfError: a block the camera has never seen (named, with the camera's pose).
        """
        if self.sensor.due(t):
            seen = self.sensor.observe(t)
            self.frames += 1
            self.missed += len(self.names) - len(seen)
            for name, (position, orientation) in zip(self.names, truth, strict=True):
                if name in seen:
                    estimate = self.sensor.estimates[name]
                    self.errors.append(math.dist(estimate.position, position))
                    self.turns.append(_yaw_error(estimate.orientation, orientation))
        unseen = [n for n in self.names if n not in self.sensor.estimates]
        if unseen:
            spec = self.sensor.spec
            raise MmrfError(
                f"the camera at {list(spec.eye)} looking at {list(spec.target)} has not seen "
                f"{', '.join(unseen)}; move sensing.camera so that it sees every block, or use "
                "sensing.mode: truth"
            )
        estimates = [self.sensor.estimates[n] for n in self.names]
        positions = np.array([e.position for e in estimates], dtype=float).reshape(-1, 3)
        orientations = np.array([e.orientation for e in estimates], dtype=float).reshape(-1, 4)
        return positions, orientations

    def ages(self, t: float) -> dict[str, float]:
        """How long ago each block was last seen [s]."""
        return {n: t - e.seen for n, e in self.sensor.estimates.items()}

    def stats(self) -> dict[str, Any]:
        """For the episode record: frames, misses and the error of the estimates seen."""
        out: dict[str, Any] = {"mode": "camera", "frames": self.frames, "missed": self.missed}
        if self.errors:
            out["position_error_median_mm"] = round(float(np.median(self.errors)) * 1e3, 2)
            out["position_error_p90_mm"] = round(float(np.percentile(self.errors, 90)) * 1e3, 2)
            out["yaw_error_median_deg"] = round(math.degrees(float(np.median(self.turns))), 2)
        return out


def _yaw_error(estimated: tuple[float, ...], true: tuple[float, ...]) -> float:
    """The yaw between two orientations, modulo a cube's quarter turns [rad]."""
    from mmrf_cli.core.geometry import quaternion_yaw

    d = quaternion_yaw(tuple(estimated)) - quaternion_yaw(tuple(true))
    return abs((d + math.pi / 4) % (math.pi / 2) - math.pi / 4)
