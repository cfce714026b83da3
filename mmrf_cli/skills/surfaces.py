"""Surfaces' frames: where a placement, relative to its surface, puts a block in the world."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import TYPE_CHECKING

import numpy as np

from mmrf_cli.core.geometry import Pose, compose_pose
from mmrf_cli.core.subtask import Placement, Subtask, SubtaskType

if TYPE_CHECKING:
    from mmrf_cli.scenario import Scenario

#: The table's name as a surface.
TABLE = "table"
#: Gap left under a placed block: it is released this far above its support [m].
PLACE_GAP = 0.002


def surface_frame(scenario: Scenario, surface: str, poses: Mapping[str, Pose]) -> Pose:
    """Pose of a surface's frame: a block's pose, a region's centre or the table's centre."""
    if surface in poses:
        return poses[surface]
    if surface == TABLE:
        cx, cy = scenario.table.center
    else:
        cx, cy = scenario.region(surface).center
    return ((cx, cy, 0.0), (0.0, 0.0, 0.0, 1.0))


def placement_pose(scenario: Scenario, placement: Placement, poses: Mapping[str, Pose]) -> Pose:
    """World pose of a block placed by ``placement`` with the surface where ``poses`` has it."""
    frame = surface_frame(scenario, placement.surface, poses)
    pos, orn = compose_pose(
        np.asarray(frame[0]), np.asarray(frame[1]), placement.position, placement.orientation
    )
    return (tuple(map(float, pos)), tuple(map(float, orn)))  # type: ignore[return-value]


def table_spots(scenario: Scenario, plan: Iterable[Subtask]) -> list[tuple[float, float]]:
    """(x, y) [m] of every block centre ``plan`` puts down on the table (its ``place b table``
    subtasks' placements), for :meth:`StateEvaluator.put_down_at`."""
    out = []
    for st in plan:
        placement = st.params.placement
        if st.type is SubtaskType.PLACE and placement is not None and placement.surface == TABLE:
            (x, y, _), _ = placement_pose(scenario, placement, {})
            out.append((x, y))
    return out
