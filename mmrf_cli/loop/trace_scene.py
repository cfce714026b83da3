"""The scene of a run's trace: blocks where they started and ended, regions, obstacles."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from mmrf_cli.loop.trace import SceneBox

if TYPE_CHECKING:
    from mmrf_cli.scenario import Scenario
    from mmrf_cli.sim.world import World


def _yaw(q: tuple[float, ...]) -> float:
    """Rotation about z of the quaternion (x, y, z, w) [rad]."""
    x, y, z, w = q
    return math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))


def scene_boxes(scenario: Scenario, world: World) -> list[SceneBox]:
    """The scene as it is in ``world`` now (after the start has settled)."""
    boxes = []
    for b in scenario.blocks:
        pos, orn = world.block_pose(b.name)
        boxes.append(SceneBox(b.name, "block", pos, (b.size,) * 3, _yaw(orn), tuple(b.color)))
    for r in scenario.regions:
        center = (r.center[0], r.center[1], 0.0)
        boxes.append(SceneBox(r.name, "region", center, (*r.size, 0.0), 0.0, tuple(r.color)))
    for o in scenario.obstacles:
        pos, orn = world.obstacle_pose(o.name)
        boxes.append(SceneBox(o.name, "obstacle", pos, tuple(o.size), _yaw(orn), tuple(o.color)))
    return boxes


def with_ends(boxes: list[SceneBox], world: World) -> list[SceneBox]:
    """``boxes`` with each block's position at the end of the run."""
    return [b._replace(end=world.block_pose(b.name)[0]) if b.kind == "block" else b for b in boxes]
