"""What a placement keeps clear of: obstacles beside the placed block, and above it, where the
hand and wrist set it down (footprints seen from above, conservative)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import TYPE_CHECKING

import numpy as np

from mmrf_cli.core.geometry import (
    Pose,
    footprint,
    overlap,
    quat_conjugate,
    quat_multiply,
    quat_rotate,
    quaternion_yaw,
)
from mmrf_cli.core.subtask import Grasp, Placement
from mmrf_cli.skills.surfaces import placement_pose

if TYPE_CHECKING:
    from mmrf_cli.scenario import Scenario

#: Clearance kept between a placed block and an obstacle [m]: the fingers, open 4 cm wider
#: than a 5 cm block, reach 2 cm beyond its sides.
OBSTACLE_CLEARANCE = 0.025
#: Half sides [m] of the hand and wrist seen from above, across and along the finger axis
#: (the Panda hand's collision box is 7.2 x 21.2 cm; link 7 above it stays inside 9 x 22 cm).
HAND_HALF = (0.045, 0.11)
#: Height [m] of the hand's underside above the grasp point (the fingers reach below it).
HAND_BOTTOM = 0.035
#: The wrist seen from above: a disc of this radius [m] whose centre is this far from the
#: hand's axis towards the robot base (where joint 6 sits, 8.8 cm off the flange axis, in the
#: elbow-up solutions IK finds), from this height [m] above the grasp point up.
WRIST_RADIUS = 0.07
WRIST_OFFSET = 0.088
WRIST_BOTTOM = 0.13
#: Clearance kept between the hand's outline and an obstacle when it sets a block down [m].
HAND_CLEARANCE = 0.015
#: Corners of the polygon standing in for a cylinder's circular footprint (circumscribed).
_CIRCLE_CORNERS = 12


def in_obstacles(
    scenario: Scenario,
    block: str,
    placement: Placement,
    poses: Mapping[str, Pose],
    obstacles: Mapping[str, Pose],
    clearance: float = OBSTACLE_CLEARANCE,
) -> tuple[str, ...]:
    """Obstacles at the placed block's height whose footprint comes within ``clearance`` [m]
    of the placed block's footprint (or whose bottom lies within ``clearance`` above its top)."""
    (x, y, z), orn = placement_pose(scenario, placement, poses)
    size = scenario.block(block).size
    fp = footprint(x, y, quaternion_yaw(orn), size)
    out = []
    for name, (opos, oorn) in obstacles.items():
        shape = scenario.obstacle(name)
        half_z = shape.size[2] / 2
        if opos[2] - half_z >= z + size / 2 + clearance or opos[2] + half_z <= z - size / 2:
            continue
        if overlap(fp, obstacle_footprint(scenario, name, (opos, oorn)), clearance):
            out.append(name)
    return tuple(out)


def hand_in_obstacles(
    scenario: Scenario,
    placement: Placement,
    poses: Mapping[str, Pose],
    obstacles: Mapping[str, Pose],
    grasp: Grasp,
    clearance: float = HAND_CLEARANCE,
) -> tuple[str, ...]:
    """Obstacles in the way of the hand and wrist setting the block down by ``placement``
    held by ``grasp``: those standing higher than the hand's underside whose footprint comes
    within ``clearance`` [m] of the hand's outline (:data:`HAND_HALF`), and those standing
    higher than the wrist (:data:`WRIST_BOTTOM`) that come as near its disc."""
    (x, y, z), orn = placement_pose(scenario, placement, poses)
    # The grasp is the block's pose in the gripper frame: gripper = block * grasp^-1.
    gripper = quat_multiply(np.asarray(orn), quat_conjugate(np.asarray(grasp.orientation)))
    gx, gy, gz = np.array([x, y, z]) - quat_rotate(gripper, np.asarray(grasp.position))
    ax, ay, _ = quat_rotate(gripper, np.array([0.0, 1.0, 0.0]))  # the finger axis
    across, along = HAND_HALF
    hand = footprint(gx, gy, math.atan2(ay, ax), 2 * along, 2 * across)
    bx, by = scenario.robot.base
    to_base = math.atan2(by - gy, bx - gx)
    wx, wy = gx + WRIST_OFFSET * math.cos(to_base), gy + WRIST_OFFSET * math.sin(to_base)
    wrist = _disc(wx, wy, WRIST_RADIUS)
    out = []
    for name, (opos, oorn) in obstacles.items():
        top = opos[2] + scenario.obstacle(name).size[2] / 2
        outline = obstacle_footprint(scenario, name, (opos, oorn))
        hits_hand = top > gz + HAND_BOTTOM and overlap(hand, outline, clearance)
        if hits_hand or (top > gz + WRIST_BOTTOM and overlap(wrist, outline, clearance)):
            out.append(name)
    return tuple(out)


def _disc(x: float, y: float, radius: float) -> np.ndarray:
    """(K, 2) corners [m] of a polygon around the circle of ``radius`` centred at (x, y)."""
    k = np.arange(_CIRCLE_CORNERS) * (2 * math.pi / _CIRCLE_CORNERS)
    r = radius / math.cos(math.pi / _CIRCLE_CORNERS)
    return np.stack([x + r * np.cos(k), y + r * np.sin(k)], axis=1)


def obstacle_footprint(scenario: Scenario, name: str, pose: Pose) -> np.ndarray:
    """(K, 2) corners [m] of obstacle ``name``'s footprint at ``pose``: its turned rectangle,
    or for a cylinder a polygon around its circle."""
    from mmrf_cli.scenario import Shape

    shape = scenario.obstacle(name)
    (x, y, _), orn = pose
    if shape.shape is Shape.SPHERE or (shape.shape is Shape.CYLINDER
                                       and shape.orientation is None):
        return _disc(x, y, shape.radius)
    if shape.orientation is not None:  # turned at will: its bounding box's footprint
        ex, ey, _ = shape.extents
        return footprint(x, y, 0.0, 2 * ex, 2 * ey)
    return footprint(x, y, quaternion_yaw(tuple(orn)), shape.size[0], shape.size[1])


#: Where the open fingers reach past a grasped block's sides along the finger axis [m], and
#: how wide they are across it (the Panda's finger pads, with a margin).
FINGER_REACH, FINGER_WIDTH = 0.045, 0.03


def fingers_blocked(
    scenario: Scenario,
    block: str,
    poses: Mapping[str, Pose],
    obstacles: Mapping[str, Pose],
    finger_axis: float,
) -> bool:
    """Whether the open fingers, closing on ``block`` where it stands along ``finger_axis``
    [rad, seen from above], would land on another block or an obstacle beside it (one whose
    height range meets the block's)."""
    (x, y, z), _ = poses[block]
    size = scenario.block(block).size
    ux, uy = math.cos(finger_axis), math.sin(finger_axis)
    d = size / 2 + FINGER_REACH / 2
    zones = [footprint(x + k * d * ux, y + k * d * uy, finger_axis, FINGER_REACH, FINGER_WIDTH)
             for k in (-1, 1)]
    lo, hi = z - size / 2, z + size / 2
    for name, (opos, oorn) in poses.items():
        osize = scenario.block(name).size
        if name == block or opos[2] - osize / 2 >= hi or opos[2] + osize / 2 <= lo:
            continue
        other = footprint(opos[0], opos[1], quaternion_yaw(tuple(oorn)), osize)
        if any(overlap(zone, other) for zone in zones):
            return True
    for name, (opos, oorn) in obstacles.items():
        half = scenario.obstacle(name).size[2] / 2
        if opos[2] - half >= hi or opos[2] + half <= lo:
            continue
        outline = obstacle_footprint(scenario, name, (opos, oorn))
        if any(overlap(zone, outline) for zone in zones):
            return True
    return False
