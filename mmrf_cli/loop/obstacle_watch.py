"""What the loop knows of the obstacles between decisions: where they are measured, whether
they move, and whether one has left where a verdict saw it.

A verdict that fell because an obstacle stood in the way is worth verifying again as soon as
the obstacle has moved, not when a timer says so: :meth:`ObstacleWatch.moved_from` is the
test, on measured centres (with the scenario's noise) against the poses the verdict was made
from, beyond the tolerance within which the Subtask Planner lets a verdict stand (a smaller
move would give the same verdict). An obstacle is *about* (:meth:`ObstacleWatch.about`) while
it is measured away from where the scenario put it or moving: a person's hand, which the next
look may find gone.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from mmrf_cli.core.geometry import Pose
from mmrf_cli.core.obstacle_track import ObstacleTrack
from mmrf_cli.sim.world import World


class ObstacleWatch:
    """The obstacles of one world, measured when asked.

    Args:
        world: the physics world.
        tolerance: how far [m] an obstacle must be from a verdict's pose to count as moved
            (the Subtask Planner's pose tolerance).
    """

    def __init__(self, world: World, tolerance: float) -> None:
        scenario = world.scenario
        self.world = world
        self.names = tuple(o.name for o in scenario.obstacles)
        self.tolerance = float(tolerance)
        self.track = ObstacleTrack(self.names, scenario.sensing.position_noise)
        self._rest = np.array([o.position for o in scenario.obstacles], dtype=float).reshape(-1, 3)

    def measure(self) -> np.ndarray:
        """(M, 3) obstacle centres measured now [m]; the track takes them."""
        positions, _ = self.world.measure_obstacles()
        self.track.update(self.world.time, positions)
        return positions

    def moved_from(self, poses: Mapping[str, Pose]) -> tuple[str, ...]:
        """The obstacles measured now farther than the tolerance from ``poses`` (name ->
        pose, as a verdict's start state has them)."""
        if not self.names:
            return ()
        now = self.measure()
        return tuple(
            name
            for k, name in enumerate(self.names)
            if name in poses
            and float(np.linalg.norm(now[k] - np.asarray(poses[name][0], dtype=float)))
            > self.tolerance
        )

    def about(self, poses: Mapping[str, Pose]) -> tuple[str, ...]:
        """The obstacles that, in ``poses`` (name -> measured pose), stand away from where the
        scenario put them, or that were measured moving within the track's baseline (an older
        measurement says nothing of now: the track is updated only while a verdict waits)."""
        track = self.track
        recent = track.time is not None and self.world.time - track.time <= track.baseline
        moving = track.moving if recent else np.zeros(len(self.names), dtype=bool)
        out = []
        for k, name in enumerate(self.names):
            pose = poses.get(name)
            away = pose is not None and (
                float(np.linalg.norm(np.asarray(pose[0], dtype=float) - self._rest[k]))
                > max(self.tolerance, self.track.tolerance)
            )
            if away or bool(moving[k]):
                out.append(name)
        return tuple(out)
