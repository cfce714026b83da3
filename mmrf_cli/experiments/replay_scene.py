"""What both recordings draw, computed once from a run's record and its capture: the robot's
links as the sphere model's spheres in each link's frame, where each link was at each sample,
the grasp-point path of each planned motion, the scene's boxes, and the timeline's spans.

The robot is drawn as the sphere model the planners check (:mod:`mmrf_cli.motion.sphere_model`:
it covers the arm, and its forward kinematics is numpy, no physics client), not as the Panda's
meshes: the meshes would add megabytes to each file.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from mmrf_cli.core.camera_model import Pinhole
from mmrf_cli.loop.replay_capture import PlannedMotion, ReplayLog
from mmrf_cli.motion.path_sampling import interpolate
from mmrf_cli.motion.sphere_kernels import HELD, frames
from mmrf_cli.motion.sphere_model import panda_model
from mmrf_cli.scenario.sensing import SensingMode
from mmrf_cli.sim.sensor_frames import SensorFrame, sensor_frames

if TYPE_CHECKING:
    from mmrf_cli.scenario import Scenario

#: Resolution of a planned motion's grasp-point path [rad of the largest joint step].
PATH_RESOLUTION = 0.05
#: Each finger's opening where the capture has none (a planned motion) [m].
FINGER = 0.04
#: JPEG quality of the cameras' frames: markers stay readable, a 960x720 frame about 60 kB.
JPEG_QUALITY = 80
#: The words of an infeasible verdict's event.
INFEASIBLE = "infeasible at motion level"
#: The timeline's lanes drawn as on/off plots (the others are moments, in the event log).
PLOTTED_LANES = ("subtask", "planning", "replan", "hold", "retreat", "look")


@dataclass(frozen=True)
class Box:
    """A box of the scene.

    Attributes:
        name: the block, region, obstacle or ``table``.
        kind: block, region, obstacle or table.
        center: (3,) its centre at the start [m].
        half: (3,) half sizes [m].
        color: (4,) RGBA in [0, 1].
    """

    name: str
    kind: str
    center: np.ndarray
    half: np.ndarray
    color: np.ndarray


class ReplayScene:
    """A run's geometry for a recording.

    Args:
        record: the episode's JSON record (``EpisodeResult.to_dict()``).
        log: what was captured while it ran.
        scenario: the scenario it ran (the robot's base, the table, the cameras).
    """

    def __init__(self, record: dict[str, Any], log: ReplayLog, scenario: Scenario) -> None:
        self.record = record
        self.log = log
        self.scenario = scenario
        model = panda_model()
        b = np.eye(4)
        b[:2, 3] = scenario.robot.base
        self._chain = model.chain(b)
        #: Model link -> (n, 4) its spheres in its own frame (centre [m], radius [m]).
        self.link_spheres = dict(sorted(model.link_spheres.items()))
        (sx, sy), (cx, cy) = scenario.table.size, scenario.table.center
        self.table = Box("table", "table", np.array([cx, cy, -0.01]),
                         np.array([sx / 2, sy / 2, 0.01]), np.array([0.8, 0.8, 0.78, 1.0]))

    @functools.cached_property
    def link_frames(self) -> np.ndarray:
        """(N, 12, 4, 4) every model link's world frame at each sample."""
        j = self.log.joints
        return np.array([frames(q[:7], self._chain, float(q[7])) for q in j]).reshape(
            len(j), -1, 4, 4
        )

    @functools.cached_property
    def camera_frames(self) -> list[SensorFrame]:
        """Each sensing camera's frames of the states kept, with their markers (none for a
        run without a camera)."""
        if not self.log.states:
            return []
        return list(sensor_frames(self.scenario, int(self.record["seed"]), self.log.states))

    def cameras(self) -> list[Pinhole]:
        """The sensing cameras' pinholes, in ``sensing.cameras`` order (none without)."""
        if self.scenario.sensing.mode is not SensingMode.CAMERA:
            return []
        return [Pinhole.looking(c.eye, c.target, c.fov, c.resolution)
                for c in self.scenario.sensing.cameras]  # fmt: skip

    def grasp_path(self, path: np.ndarray) -> np.ndarray:
        """(K, 3) the grasp point along a joint path's straight segments [m]."""
        qs = interpolate(np.asarray(path, dtype=float), PATH_RESOLUTION)
        return np.array([frames(q, self._chain, FINGER)[HELD][:3, 3] for q in qs])

    def boxes(self) -> list[Box]:
        """The table, and the record's blocks, regions and obstacles as they started."""
        out = [self.table]
        for item in self.record["trace"]["scene"]:
            out.append(Box(item["name"], item["kind"], np.asarray(item["center"], dtype=float),
                           np.asarray(item["size"], dtype=float) / 2,
                           np.asarray(item["color"], dtype=float)))  # fmt: skip
        return out

    def nominal_plans(self) -> list[tuple[float, list[PlannedMotion]]]:
        """Each nominal plan P_n: (when it appeared [s], its motions in order)."""
        plans: dict[float, list[PlannedMotion]] = {}
        for m in self.log.motions:
            if m.plan == "nominal":
                plans.setdefault(m.t, []).append(m)
        return sorted(plans.items())

    def actual_motions(self) -> list[PlannedMotion]:
        """The motion each executed subtask followed, in order."""
        return [m for m in self.log.motions if m.plan == "actual"]

    def spans(self, lane: str) -> list[tuple[float, float, str]]:
        """(start, end [s], label) of each of the record's spans on ``lane``."""
        return [(s[1], s[2], s[3]) for s in self.record["trace"]["spans"] if s[0] == lane]

    def pause_totals(self) -> list[tuple[float, float]]:
        """(time [s], the thinking the robot waited for so far [s]) at the end of each
        planning or replan span, in order."""
        out, total = [], 0.0
        for start, end, _ in sorted(self.spans("planning") + self.spans("replan")):
            total += end - start
            out.append((end, total))
        return out

    def infeasible_times(self) -> list[float]:
        """When each infeasible verdict was logged [s], in order."""
        return sorted(e["t"] for e in self.record["events"] if INFEASIBLE in e["detail"])

    def executed_path(self, start: float, end: float) -> np.ndarray:
        """(K, 3) the grasp point from ``start`` to ``end`` [s] as sampled, a sample either
        side included (a stop short of an obstacle may last less than a sample period)."""
        t = self.log.times
        lo = max(0, int(np.searchsorted(t, start, side="right")) - 1)
        hi = min(len(t), int(np.searchsorted(t, end, side="left")) + 1)
        return self.link_frames[lo:hi, HELD, :3, 3]


def jpeg(rgb: np.ndarray, quality: int = JPEG_QUALITY) -> bytes:
    """(h, w, 3) uint8 RGB as JPEG bytes."""
    import io

    from PIL import Image

    buf = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(rgb)).save(buf, "JPEG", quality=quality)
    return buf.getvalue()


def event_severity(level: str, detail: str) -> int:
    """An event's severity: 2 info, 3 warning (a failure, an infeasible verdict, a person's
    interference), 4 error (the run failed)."""
    if detail.startswith("failed: "):
        return 4
    if level == "interference" or "failed" in detail or "infeasible" in detail:
        return 3
    return 2
