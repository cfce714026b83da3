"""Block poses as the camera sees them (``sensing.mode: camera``), and how far they are from
the truth: what :meth:`mmrf_cli.sim.world.World.numeric_state` reports in camera mode.

A block in the gripper is often hidden by the hand. The encoders still know where the hand is:
a block the fingers close on (the gap about its size, its estimate at the grasp point) moves
with the grasp point from then on, until the fingers open or the camera sees it again.

A block at rest lies on the table or on another block. The camera's height of a block is the
least certain part of its estimate (a block under another shows only its sides: 4 mm off, seen
here), and planning with two stacked blocks a few millimetres into each other finds every grasp
of the upper one in collision with the lower. So a block not held whose estimate is within
:data:`REST_SNAP` of resting on the table, or on a block under it, is reported at exactly that
height.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import TYPE_CHECKING, Any

import numpy as np

from mmrf_cli.core.geometry import quaternion_yaw, wrap_quarter_turn
from mmrf_cli.errors import SensingError
from mmrf_cli.sim.camera_sensor import CameraSensor, Estimate

if TYPE_CHECKING:
    from mmrf_cli.core.geometry import Pose
    from mmrf_cli.scenario import Scenario


#: The fingers hold a block when their gap is within this of its size [m].
CLOSED_MARGIN = 0.01
#: A block held is within this of the grasp point when the fingers close on it [m].
GRASP_REACH = 0.03
#: A block within this of resting on the table or on another block rests there [m] (the
#: State Evaluator's rest_z).
REST_SNAP = 0.008


class SensedPoses:
    """The camera's estimates of the blocks, a frame every 1 / rate of simulated time (the
    first when the world is first measured).

    Args:
        client: the physics world's client (its blocks carry markers).
        scenario: the scene.
        rng: draws the depth noise.
    """

    def __init__(self, client: int, scenario: Scenario, rng: np.random.Generator) -> None:
        shared: dict[str, Estimate] = {}
        #: Every camera, the first first; they share one estimate per block.
        self.sensors = [
            CameraSensor(client, scenario, spec, rng, shared) for spec in scenario.sensing.cameras
        ]
        self.sensor = self.sensors[0]
        self.names = [b.name for b in scenario.blocks]
        self.frames = 0
        self.errors: list[float] = []  # [m], each block seen in each frame
        self.turns: list[float] = []  # [rad]
        self.missed = 0  # (frame, block) pairs not seen: hidden, out of view or misread
        self.sizes = {b.name: b.size for b in scenario.blocks}
        self._carried: dict[str, np.ndarray] = {}  # block -> its offset from the grasp point

    def due(self, t: float) -> bool:
        """Whether the camera's next frame is due at ``t`` [s] (one every 1 / rate)."""
        return self.frames > 0 and any(s.due(t) for s in self.sensors)

    def capture(self, t: float, truth: list[Pose], grasp: np.ndarray, width: float) -> None:
        """Takes the frame due at ``t`` [s]: the camera runs at its rate whether or not anyone
        reads it (:meth:`mmrf_cli.sim.world.World.step` calls this).

        Args:
            t: simulated time [s].
            truth: the blocks' true poses (for the error statistics only).
            grasp: (3,) the grasp point, from the encoders [m].
            width: the gap between the fingers [m].
        """
        held = frozenset(self._carried)
        seen: set[str] = set()
        for sensor in self.sensors:
            if self.frames == 0 or sensor.due(t):
                seen |= sensor.observe(t, held=held)
        self.frames += 1
        self.missed += len(self.names) - len(seen)
        for name, (position, orientation) in zip(self.names, truth, strict=True):
            if name in seen:
                estimate = self.sensor.estimates[name]
                self.errors.append(math.dist(estimate.position, position))
                self.turns.append(_yaw_error(estimate.orientation, orientation))
        if len(self.sensor.estimates) == len(self.names):
            self._carry(t, self._positions(), np.asarray(grasp, dtype=float), width)

    def poses(self, t: float, grasp: np.ndarray, width: float) -> tuple[np.ndarray, np.ndarray]:
        """(N, 3) positions and (N, 4) orientations of the blocks at ``t`` [s] as last seen, a
        held block carried along with the grasp point.

        Args:
            t: simulated time [s].
            grasp: (3,) the grasp point, from the encoders [m].
            width: the gap between the fingers [m].

        Raises:
            SensingError: a block the camera has never seen (named, with the camera's pose).
        """
        unseen = [n for n in self.names if n not in self.sensor.estimates]
        if unseen:
            if len(self.sensors) > 1:
                raise SensingError(
                    f"none of the {len(self.sensors)} cameras has seen {', '.join(unseen)}; "
                    "move sensing.cameras so that they see every block, or use "
                    "sensing.mode: truth",
                    "sensing.cameras",
                )
            spec = self.sensor.spec
            raise SensingError(
                f"the camera at {list(spec.eye)} looking at {list(spec.target)} has not seen "
                f"{', '.join(unseen)}; move sensing.camera so that it sees every block, or use "
                "sensing.mode: truth",
                "sensing.camera",
            )
        positions = self._positions()
        self._carry(t, positions, np.asarray(grasp, dtype=float), width)
        self._rest(positions)
        estimates = [self.sensor.estimates[n] for n in self.names]
        orientations = np.array([e.orientation for e in estimates], dtype=float).reshape(-1, 4)
        return positions, orientations

    def _positions(self) -> np.ndarray:
        estimates = [self.sensor.estimates[n] for n in self.names]
        return np.array([e.position for e in estimates], dtype=float).reshape(-1, 3)

    def _carry(self, t: float, positions: np.ndarray, grasp: np.ndarray, width: float) -> None:
        """Moves a held block's estimate with the grasp point (in place)."""
        for name in list(self._carried):
            if width > self.sizes[name] + CLOSED_MARGIN:  # the fingers opened: let go
                del self._carried[name]
        for i, name in enumerate(self.names):
            fresh = self.sensor.estimates[name].seen == t
            if name in self._carried:
                if fresh:  # seen in the hand: the offset as seen now
                    self._carried[name] = positions[i] - grasp
                else:  # hidden in the hand: where the hand has it, kept when it lets go
                    positions[i] = grasp + self._carried[name]
                    estimate = self.sensor.estimates[name]
                    moved = tuple(float(v) for v in positions[i])
                    self.sensor.estimates[name] = replace(estimate, position=moved)
            elif abs(width - self.sizes[name]) < CLOSED_MARGIN and (
                float(np.linalg.norm(positions[i] - grasp)) < GRASP_REACH
            ):
                self._carried[name] = positions[i] - grasp

    def _rest(self, positions: np.ndarray) -> None:
        """Puts each block not held that nearly rests on the table or on a block below it at
        exactly that height (in place), the lowest first."""
        sizes = np.array([self.sizes[n] for n in self.names])
        below: list[int] = []
        for i in np.argsort(positions[:, 2]):
            if self.names[i] in self._carried:
                continue
            rests = [sizes[i] / 2] + [
                positions[j, 2] + (sizes[i] + sizes[j]) / 2
                for j in below
                if np.linalg.norm(positions[i, :2] - positions[j, :2]) < sizes[j] / 2
            ]
            nearest = min(rests, key=lambda z: abs(z - positions[i, 2]))
            if abs(nearest - positions[i, 2]) < REST_SNAP:
                positions[i, 2] = nearest
            below.append(int(i))

    def ages(self, t: float) -> dict[str, float]:
        """How long ago each block was last seen [s]."""
        return {n: t - e.seen for n, e in self.sensor.estimates.items()}

    def stats(self) -> dict[str, Any]:
        """For the episode record: frames, misses and the error of the estimates seen."""
        out: dict[str, Any] = {
            "mode": "camera",
            "frames": self.frames,
            "missed": self.missed,
            "whole_frames": sum(s.whole_frames for s in self.sensors),
        }
        if self.frames:
            image = sum(s.spec.resolution[0] * s.spec.resolution[1] for s in self.sensors)
            pixels = sum(s.pixels for s in self.sensors)
            out["pixels_per_frame"] = round(pixels / self.frames / image, 3)
        if self.errors:
            out["position_error_median_mm"] = round(float(np.median(self.errors)) * 1e3, 2)
            out["position_error_p90_mm"] = round(float(np.percentile(self.errors, 90)) * 1e3, 2)
            out["yaw_error_median_deg"] = round(math.degrees(float(np.median(self.turns))), 2)
        return out


def _yaw_error(estimated: tuple[float, ...], true: tuple[float, ...]) -> float:
    """The yaw between two orientations, modulo a cube's quarter turns [rad]."""
    d = quaternion_yaw(tuple(estimated)) - quaternion_yaw(tuple(true))
    return abs(wrap_quarter_turn(d))
