"""What a scrubbable recording of a run needs beyond its record: the robot, blocks and
obstacles sampled in simulated time, and every motion planned, as the run went.

:class:`ReplayCapture` is a :class:`~mmrf_cli.loop.pacing.StepWatcher`: every 1/rate of
simulated time it copies the world's joints and bodies (a snapshot without pybullet's
in-memory state, about 0.2 ms) and changes nothing, so a captured run under the model clock
gives the result an uncaptured one gives, event for event. It also keeps each motion the
moment it appears: a nominal plan's (the TAMP Solver's, each new P_n) and the one each
executed subtask follows (as the Subtask Planner verified it: the actual plan's). The
recording itself (:mod:`mmrf_cli.experiments.replay`) is written from this and the episode's
record once the run has ended.

Size: a sample is 9 joint values and 7 numbers per block and obstacle; at 20 Hz a 40 s run
with 4 blocks takes 800 samples, about 250 kB in memory.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from mmrf_cli.errors import MmrfError

if TYPE_CHECKING:
    from mmrf_cli.core.snapshot import BodyState, WorldSnapshot
    from mmrf_cli.core.subtask import Motion, Subtask
    from mmrf_cli.loop.episode_record import View
    from mmrf_cli.sim.world import World

#: Samples per simulated second, by default: smooth enough to scrub through a 0.3 m/s motion
#: (1.5 cm apart) and small enough for the size target.
DEFAULT_RATE = 20.0
#: World states kept per simulated second for the cameras' frames of a camera run (rendered
#: after it, :mod:`mmrf_cli.sim.sensor_frames`): a frame costs 20-50 ms to render and about
#: 40 kB as JPEG, so 2 Hz keeps a 40 s run's frames near 3 s and 4 MB.
FRAME_RATE = 2.0


@dataclass(frozen=True)
class PlannedMotion:
    """A motion as it was planned.

    Attributes:
        t: simulated time it appeared [s].
        plan: "nominal" (a TAMP Solver's P_n) or "actual" (what an executed subtask followed).
        subtask: the subtask's written form, e.g. ``place green red``.
        path: (K, 7) its waypoints, every segment in order [rad].
        held: (K,) the block held at each waypoint ("" for none).
    """

    t: float
    plan: str
    subtask: str
    path: np.ndarray
    held: tuple[str, ...]


@dataclass(frozen=True)
class ReplayLog:
    """A run, sampled.

    Attributes:
        times: (N,) simulated seconds since execution started [s].
        joints: (N, 9) the 7 arm joints [rad] and the 2 fingers [m].
        blocks: block names, in scenario order.
        block_poses: (N, B, 7) each block's position [m] and quaternion (x, y, z, w).
        obstacles: obstacle names, in scenario order.
        obstacle_poses: (N, O, 7) likewise.
        motions: every motion planned, in the order they appeared.
        rate: samples per simulated second.
        busy: (N,) simulated seconds the Subtask Planner had worked by each sample [s].
        states: (simulated time [s], world state) kept for the cameras' frames, if any.
    """

    times: np.ndarray
    joints: np.ndarray
    blocks: tuple[str, ...]
    block_poses: np.ndarray
    obstacles: tuple[str, ...]
    obstacle_poses: np.ndarray
    motions: tuple[PlannedMotion, ...]
    rate: float
    busy: np.ndarray = field(default_factory=lambda: np.zeros(0))
    states: tuple[tuple[float, WorldSnapshot], ...] = ()


class ReplayCapture:
    """Samples a run for a recording (see the module docstring).

    Args:
        rate: samples per simulated second, in [1, 240].
        frame_rate: world states kept per simulated second for camera frames, in [0, rate]
            (0: none).
    """

    def __init__(self, rate: float = DEFAULT_RATE, frame_rate: float = 0.0) -> None:
        if not 1.0 <= rate <= 240.0:
            raise MmrfError(f"a recording's rate must be 1-240 samples per second, got {rate}")
        if not 0.0 <= frame_rate <= rate:
            raise MmrfError(f"frame_rate must be 0-{rate:g} per second, got {frame_rate}")
        self.rate = float(rate)
        self.frame_rate = float(frame_rate)
        self._next_frame = 0.0
        self._states: list[tuple[float, WorldSnapshot]] = []
        self._next = 0.0
        self._times: list[float] = []
        self._joints: list[tuple[float, ...]] = []
        self._blocks: list[np.ndarray] = []
        self._obstacles: list[np.ndarray] = []
        self._busy: list[float] = []
        self._names: tuple[tuple[str, ...], tuple[str, ...]] | None = None
        self._motions: list[PlannedMotion] = []
        self._seen: set[tuple[int, str]] = set()  # (id of a motion kept, its plan)
        self._keep: list[Motion] = []  # holds them, so that an id is never reused

    def __call__(self, world: World, view: View, t: float) -> None:
        """Takes a sample when its time has come, and any motion not seen yet."""
        self._plans(view, t)
        if t + 1e-9 < self._next:
            return
        self._next += 1.0 / self.rate
        while self._next <= t:
            self._next += 1.0 / self.rate
        snap = world.snapshot(exact=False)
        if self._names is None:
            self._names = (
                tuple(n for n, _ in snap.blocks), tuple(n for n, _ in snap.obstacles)
            )
        self._times.append(float(t))
        self._joints.append(tuple(snap.joint_positions))
        self._blocks.append(_poses(snap.blocks))
        self._obstacles.append(_poses(snap.obstacles))
        self._busy.append(float(view.planner_busy))
        if self.frame_rate > 0 and t + 1e-9 >= self._next_frame:
            self._states.append((float(t), snap))
            while self._next_frame <= t + 1e-9:
                self._next_frame += 1.0 / self.frame_rate

    def _plans(self, view: View, t: float) -> None:
        for st in view.nominal:
            self._keep_motion(st, "nominal", t)
        if view.running is not None:
            self._keep_motion(view.running, "actual", t)

    def _keep_motion(self, subtask: Subtask, plan: str, t: float) -> None:
        motion = subtask.motion
        if motion is None or (id(motion), plan) in self._seen:
            return
        self._seen.add((id(motion), plan))
        self._keep.append(motion)
        path = np.concatenate([np.asarray(s.path, dtype=float) for s in motion.segments])
        held = tuple(
            "" if s.held is None else s.held.block
            for s in motion.segments
            for _ in range(len(s.path))
        )
        self._motions.append(PlannedMotion(float(t), plan, str(subtask), path, held))

    def log(self) -> ReplayLog:
        """What was captured.

        Raises:
            MmrfError: nothing was (the run never stepped).
        """
        if self._names is None:
            raise MmrfError("nothing was captured: the run took no physics step")
        blocks, obstacles = self._names
        return ReplayLog(
            times=np.array(self._times),
            joints=np.array(self._joints, dtype=float),
            blocks=blocks,
            block_poses=np.array(self._blocks, dtype=float).reshape(len(self._times), -1, 7),
            obstacles=obstacles,
            obstacle_poses=np.array(self._obstacles, dtype=float).reshape(
                len(self._times), -1, 7
            ),
            motions=tuple(self._motions),
            rate=self.rate,
            busy=np.array(self._busy),
            states=tuple(self._states),
        )


def _poses(bodies: tuple[tuple[str, BodyState], ...]) -> np.ndarray:
    """(n, 7) position and quaternion of each (name, BodyState)."""
    return np.array([[*b.position, *b.orientation] for _, b in bodies], dtype=float).reshape(
        -1, 7
    )
