"""What the arm provably cannot do from above: a reach bound, and the verdicts it proves.

Every grasp and placement in this project is top-down: the grasp target (``panda_grasptarget``)
points straight down, so joint 7's origin stands :data:`TOOL_LENGTH` above it (flange 0.107 m,
hand to grasp target 0.105 m). Joint 6's origin lies :data:`WRIST_OFFSET` from joint 7's, and
at most :data:`ARM_REACH` from the shoulder (joint 2's origin, :data:`SHOULDER_HEIGHT` above the
base): the two links' lengths, with their 8.25 cm offsets (the URDF's joint origins; rotations
keep lengths, so the triangle inequality bounds every configuration). A grasp point farther
than :func:`reach_radius` from the base's axis is reached by no configuration at all,
whatever the joint limits and obstacles: a proof, not a failed search.

From it: a block to be moved that stands beyond the bound; a goal that sets a block on one
beyond it; and a region whose part within reach cannot hold the blocks the goal sends there
(n blocks of side s inside the region have disjoint footprints of area s^2, every point of
each within s / sqrt(2) of its centre, and every centre within reach).
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from mmrf_cli.core.panda import SHOULDER_HEIGHT

if TYPE_CHECKING:
    from mmrf_cli.core.predicates import Fact
    from mmrf_cli.scenario import Region, Scenario

#: Longest distance from the shoulder to joint 6's origin [m]: |(0.316, 0.0825)| + |(0.384,
#: 0.0825)|.
ARM_REACH = math.hypot(0.316, 0.0825) + math.hypot(0.384, 0.0825)
#: Joint 6's origin to joint 7's [m].
WRIST_OFFSET = 0.088
#: Joint 7's origin above the grasp point of a top-down grasp [m].
TOOL_LENGTH = 0.107 + 0.105
#: Side of the cells a region's reachable area is counted in [m] (over-approximated: a cell
#: counts when any point of it is within reach).
AREA_CELL = 0.002


def reach_radius(z: float) -> float:
    """Largest horizontal distance [m] from the base's axis of a top-down grasp point at
    height ``z`` [m] (0 when none is reachable at that height)."""
    dz = z + TOOL_LENGTH - SHOULDER_HEIGHT
    far = ARM_REACH + WRIST_OFFSET
    return math.sqrt(far * far - dz * dz) if abs(dz) < far else 0.0


class RegionReach(NamedTuple):
    """A region's part within reach from above, for blocks of one size.

    Attributes:
        area: an upper bound of the area [m^2] the footprints of reachable blocks can cover.
        capacity: the most blocks of that size it can hold.
    """

    area: float
    capacity: int


def region_reach(region: Region, base: tuple[float, float], size: float) -> RegionReach:
    """The part of ``region`` within reach from above of blocks of side ``size`` [m] standing
    on the table, the robot's base at ``base``; see the module docstring."""
    radius = reach_radius(size / 2) + size / math.sqrt(2)
    (cx, cy), (sx, sy) = region.center, region.size
    nx, ny = max(1, math.ceil(sx / AREA_CELL)), max(1, math.ceil(sy / AREA_CELL))
    xs = cx - sx / 2 + (np.arange(nx) + 0.5) * (sx / nx)
    ys = cy - sy / 2 + (np.arange(ny) + 0.5) * (sy / ny)
    gx, gy = np.meshgrid(xs - base[0], ys - base[1])
    # a cell's nearest point to the base's axis is at most half its diagonal nearer
    near = np.hypot(gx, gy) - math.hypot(sx / nx, sy / ny) / 2
    area = float(np.count_nonzero(near <= radius)) * (sx / nx) * (sy / ny)
    return RegionReach(area, math.floor(area / (size * size) + 1e-6))


def infeasibility(
    scenario: Scenario, goal: Sequence[Fact], positions: Mapping[str, tuple[float, ...]]
) -> str | None:
    """A proof that ``goal`` cannot be reached from blocks at ``positions`` (name -> (x, y,
    z) [m]), or None when the reach bound proves nothing.

    Args:
        scenario: the scene (robot base, blocks, regions).
        goal: the goal facts.
        positions: where each block stands now.
    """
    base = scenario.robot.base
    moved = {f.args[0] for f in goal if f.predicate in ("on", "in", "on-table")}
    for name in sorted(moved):
        if name in positions:
            x, y, z = positions[name][:3]
            r = math.hypot(x - base[0], y - base[1])
            if r > reach_radius(z):
                return (f"block {name} stands {r:.2f} m from the robot base: no top-down grasp "
                        f"reaches farther than {reach_radius(z):.2f} m at its height")
    for f in goal:
        if f.predicate == "on" and f.args[1] in positions:
            x, y, z = positions[f.args[1]][:3]
            r = math.hypot(x - base[0], y - base[1])
            top = z + scenario.block(f.args[1]).size / 2 + scenario.block(f.args[0]).size / 2
            if r > reach_radius(top):
                return (f"{f}: {f.args[1]} stands {r:.2f} m from the robot base, farther than "
                        f"a block can be set onto it from above ({reach_radius(top):.2f} m)")
    return region_overflow(scenario, goal)


def region_overflow(scenario: Scenario, goal: Sequence[Fact]) -> str | None:
    """The first region whose part within reach cannot hold the blocks ``goal`` puts in it,
    said with the figures; None when every one can."""
    found = overflowing_regions(scenario, goal)
    return found[0][1] if found else None


def overflowing_regions(scenario: Scenario, goal: Sequence[Fact]) -> list[tuple[str, str]]:
    """(region, what is proved) for every region whose part within reach cannot hold the
    blocks ``goal`` puts in it, in the scenario's order."""
    out = []
    sent = Counter(f.args[1] for f in goal if f.predicate == "in")
    for region in scenario.regions:
        n = sent.get(region.name, 0)
        if not n:
            continue
        size = max(scenario.block(f.args[0]).size for f in goal
                   if f.predicate == "in" and f.args[1] == region.name)
        reach = region_reach(region, scenario.robot.base, size)
        if n > reach.capacity:
            out.append((region.name, (
                f"region {region.name} holds at most {reach.capacity} of the {n} "
                f"block{'s' if n != 1 else ''} the goal puts in it: its part within reach "
                f"from above is "
                f"{reach.area * 1e4:.0f} cm^2, and a {size * 100:g} cm block covers "
                f"{size * size * 1e4:.0f} cm^2")))
    return out
