"""Interference: what a person does to the scene, applied to the physics world.

A person's hand is modelled as teleporting a block (displace, restore, put) or as a temporary
static obstacle (block). A teleported block is set down at rest on whatever is under its new
footprint, the table or the highest block there, a hair above it, and physics then settles it.
Blocks standing on a moved block are left where they are and fall as physics has it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Protocol

import numpy as np

from mmrf_cli.core.geometry import Pose, footprint, overlap, quaternion_yaw, yaw_quaternion
from mmrf_cli.core.snapshot import Hand, Vec3
from mmrf_cli.errors import MmrfError
from mmrf_cli.scenario import Action, ActionKind, Region, Scenario

DROP_GAP = 5e-4  # [m] a set-down block starts this far above its support
HAND_GAP = 0.01  # [m] between a block's top and the hand held over it
REGION_CLEARANCE = 0.01  # [m] a block put in a region keeps this far from the others
REGION_GRID = 0.005  # [m] spacing of the candidate spots in a region


class Scene(Protocol):
    """What a person's hand can see and do in the physics world
    (:class:`mmrf_cli.sim.world.World`, whose :meth:`~mmrf_cli.sim.world.World.apply` calls
    :func:`apply_interference`)."""

    scenario: Scenario
    start_poses: Mapping[str, Pose]
    hand_half_extents: Vec3

    def block_names(self) -> tuple[str, ...]: ...

    def block_pose(self, name: str) -> Pose: ...

    def block_aabb(self, name: str) -> tuple[Vec3, Vec3]: ...

    def set_block_pose(
        self, name: str, position: Sequence[float], orientation: Sequence[float]
    ) -> None: ...

    def add_hand(self, block: str, position: Sequence[float], duration: float) -> Hand: ...

    def run(self, duration: float) -> None: ...


def apply_interference(world: Scene, action: Action, *, settle: float = 0.2) -> str:
    """Applies an interference action to the physics world.

    Args:
        world: the physics world.
        action: what the person does.
        settle: physics time to run afterwards so the scene comes to rest [s]; it advances
            the world's clock. 0 leaves settling to the caller's own steps.

    Returns:
        A short description for the event log.

    Raises:
        UnknownNameError: a block or region the scenario does not have.
        MmrfError: an action missing what its kind needs, or putting a block on itself.
    """
    _validate(world, action)
    name = action.target
    pos, orn = world.block_pose(name)
    yaw = quaternion_yaw(orn)
    if action.kind is ActionKind.DISPLACE:
        assert action.offset is not None
        dx, dy, dyaw = action.offset
        _set_down(world, name, pos[0] + dx, pos[1] + dy, yaw + dyaw)
    elif action.kind is ActionKind.RESTORE:
        (x, y, _), start_orn = world.start_poses[name]
        _set_down(world, name, x, y, quaternion_yaw(start_orn))
    elif action.kind is ActionKind.PUT:
        if action.on is not None:
            (x, y, _), on_orn = world.block_pose(action.on)
            _set_down(world, name, x, y, quaternion_yaw(on_orn))
        elif action.region is not None:
            x, y = free_spot(world, name, world.scenario.region(action.region), yaw)
            _set_down(world, name, x, y, yaw)
        else:
            assert action.at is not None
            _set_down(world, name, action.at[0], action.at[1], yaw)
    else:
        assert action.duration is not None
        # Over whatever stands on the block too: a hand inside a tower would knock it over.
        on_it = set(world.block_names()) - set(_others(world, name))
        top = max(_top(world, b) for b in on_it)
        hz = world.hand_half_extents[2]
        world.add_hand(name, (pos[0], pos[1], top + HAND_GAP + hz), action.duration)
    if settle > 0:
        world.run(settle)
    return str(action)


def _validate(world: Scene, action: Action) -> None:
    scenario = world.scenario
    scenario.block(action.target)
    kind = action.kind
    if kind is ActionKind.DISPLACE and action.offset is None:
        raise MmrfError(f"displace {action.target}: needs an offset (dx, dy, dyaw)")
    if kind is ActionKind.BLOCK and not (action.duration is not None and action.duration > 0):
        raise MmrfError(f"block {action.target}: needs a duration > 0 s, got {action.duration}")
    if kind is ActionKind.PUT:
        given = [v for v in (action.on, action.region, action.at) if v is not None]
        if len(given) != 1:
            raise MmrfError(f"put {action.target}: needs exactly one of on, region, at")
        if action.on is not None:
            scenario.block(action.on)
            if action.on == action.target:
                raise MmrfError(f"put {action.target}: cannot put a block on itself")
        if action.region is not None:
            scenario.region(action.region)
        if action.at is not None and not scenario.table.contains(*action.at):
            raise MmrfError(
                f"put {action.target} at {action.at}: not on the table "
                f"(centre {scenario.table.center}, size {scenario.table.size})"
            )


def _others(world: Scene, name: str) -> list[str]:
    """Blocks other than ``name`` and other than the ones standing on it (directly or not)."""
    pos, orn = world.block_pose(name)
    size = world.scenario.block(name).size
    own = footprint(pos[0], pos[1], quaternion_yaw(orn), size)
    out = []
    for other in world.block_names():
        if other == name:
            continue
        opos, oorn = world.block_pose(other)
        osize = world.scenario.block(other).size
        above = opos[2] > pos[2] + size / 4
        if above and overlap(own, footprint(opos[0], opos[1], quaternion_yaw(oorn), osize)):
            continue
        out.append(other)
    return out


def _top(world: Scene, name: str) -> float:
    """Highest z of block ``name`` [m]."""
    return world.block_aabb(name)[1][2]


def support_height(world: Scene, name: str, x: float, y: float, yaw: float) -> float:
    """Height [m] a block set down at (x, y, yaw) would rest on: the table (0) or a block top."""
    size = world.scenario.block(name).size
    fp = footprint(x, y, yaw, size)
    height = 0.0
    for other in _others(world, name):
        opos, oorn = world.block_pose(other)
        osize = world.scenario.block(other).size
        if overlap(fp, footprint(opos[0], opos[1], quaternion_yaw(oorn), osize)):
            height = max(height, _top(world, other))
    return height


def free_spot(world: Scene, name: str, region: Region, yaw: float) -> tuple[float, float]:
    """The spot in ``region`` nearest its centre where block ``name`` fits without touching
    another block (``REGION_CLEARANCE`` apart), wholly inside; the centre when none is free."""
    size = world.scenario.block(name).size
    reach = size / 2 * (abs(math.cos(yaw)) + abs(math.sin(yaw)))
    others = []
    for other in _others(world, name):
        opos, oorn = world.block_pose(other)
        osize = world.scenario.block(other).size
        others.append(footprint(opos[0], opos[1], quaternion_yaw(oorn), osize))
    cx, cy = region.center
    hx, hy = region.size[0] / 2 - reach, region.size[1] / 2 - reach
    if hx < 0 or hy < 0:
        return cx, cy
    xs = (
        cx
        + np.arange(-math.floor(hx / REGION_GRID), math.floor(hx / REGION_GRID) + 1) * REGION_GRID
    )
    ys = (
        cy
        + np.arange(-math.floor(hy / REGION_GRID), math.floor(hy / REGION_GRID) + 1) * REGION_GRID
    )
    spots = sorted(
        ((x, y) for x in xs for y in ys), key=lambda s: (s[0] - cx) ** 2 + (s[1] - cy) ** 2
    )
    for x, y in spots:
        fp = footprint(x, y, yaw, size)
        if not any(overlap(fp, o, REGION_CLEARANCE) for o in others):
            return float(x), float(y)
    return cx, cy


def _set_down(world: Scene, name: str, x: float, y: float, yaw: float) -> None:
    """Teleports block ``name`` upright to (x, y, yaw), resting on what is under it."""
    size = world.scenario.block(name).size
    z = support_height(world, name, x, y, yaw) + size / 2 + DROP_GAP
    world.set_block_pose(name, (x, y, z), yaw_quaternion(yaw))
