"""A region packed: cells as tight as the hand allows, filled far to near.

The loose lattice of :func:`~mmrf_cli.skills.samplers.placements` keeps a finger's room on
every side of a block, so that any grasp can set it down: a 20 x 16 cm bin then holds four
5 cm cubes, fewer beside a wall. Packed, the room is kept only along the finger axis. Across
it, nothing of the hand reaches past the block's sides at a neighbour's height: the fingers
close on the two faces along the axis, and the hand's underside passes above a neighbour as
tall (:data:`~mmrf_cli.skills.clearance.HAND_BOTTOM` above the grasp point, over a top half a
side above it). Each cell is turned a quarter turn where needed so that the grasp that carries
the block puts its fingers along the lattice's loose axis.

Two lattices, fingers along the region's x or its y; the one with more cells comes first. In
it, the cells farthest from the robot base come first, so that a later block is never carried
over an earlier one and the near cells, the easiest to reach, are left for last.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from mmrf_cli.core.geometry import quat_conjugate, quat_rotate, wrap_angle, yaw_quaternion
from mmrf_cli.core.subtask import Grasp, Placement
from mmrf_cli.skills.surfaces import PLACE_GAP

if TYPE_CHECKING:
    from mmrf_cli.scenario import Scenario

#: Gap between packed neighbours across the finger axis [m]: the samplers keep 1 cm
#: (NEIGHBOUR_CLEARANCE) between blocks; half a centimetre more absorbs a placement's error.
PACK_ACROSS = 0.015
#: Gap along the finger axis [m]: the open fingers reach up to 4.5 cm past a 5 cm block's
#: sides (as the loose lattice's PACK_GAP).
PACK_ALONG = 0.05


def finger_yaw(grasp: Grasp) -> float:
    """Direction [rad] of the finger axis in the block's own frame, seen from above: a grasp
    is the block's pose in the gripper frame, and the fingers close along the gripper's y."""
    ax, ay, _ = quat_rotate(quat_conjugate(np.asarray(grasp.orientation)), np.array([0, 1.0, 0]))
    return math.atan2(ay, ax)


def packed_cells(
    scenario: Scenario, block: str, region: str, grasp: Grasp
) -> list[Placement]:
    """The packed cells of ``region`` for ``block`` carried by ``grasp``, in the order they
    are filled (see the module docstring); overlap with blocks already there is not judged
    here (the caller's fit test does).

    Args:
        scenario: the scene's geometry.
        block: the block to place (its size sets the cells).
        region: the region's name.
        grasp: the grasp the block is carried with.
    """
    size = scenario.block(block).size
    reg = scenario.region(region)
    z = size / 2 + PLACE_GAP
    fingers = finger_yaw(grasp)
    lattices = []
    for axis in (0, 1):  # the fingers along the region's x, then along its y
        pitch = [size + PACK_ACROSS, size + PACK_ACROSS]
        pitch[axis] = size + PACK_ALONG
        centres = [_centres(side, size, p) for side, p in zip(reg.size, pitch, strict=True)]
        cells = [(float(x), float(y)) for x in centres[0] for y in centres[1]]
        # A quarter turn of the cube where needed: fingers at ``fingers + yaw`` along ``axis``.
        want = 0.0 if axis == 0 else math.pi / 2
        yaw = min((0.0, math.pi / 2), key=lambda t: abs(wrap_angle(2 * (fingers + t - want))))
        lattices.append((cells, yaw))
    lattices.sort(key=lambda lat: -len(lat[0]))  # stable: fingers along x first on a tie
    bx, by = scenario.robot.base
    cx, cy = reg.center
    out = []
    for cells, yaw in lattices:
        far_first = sorted(cells, key=lambda c: -math.hypot(cx + c[0] - bx, cy + c[1] - by))
        out += [Placement(region, (x, y, z), yaw_quaternion(yaw)) for x, y in far_first]
    return out


def _centres(side: float, size: float, pitch: float) -> np.ndarray:
    """Centres [m] of as many cells of ``size`` at ``pitch`` as a side of ``side`` holds,
    centred on it."""
    k = int((side - size) // pitch) + 1 if side >= size else 0
    return (np.arange(k) - (k - 1) / 2) * pitch
