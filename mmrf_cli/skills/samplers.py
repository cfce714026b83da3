"""Samplers of the TAMP Solver (PDDLStream's streams): grasps and relative placements.

Every sampler draws from a numpy Generator the caller seeds, and yields object-centric
parameters: a grasp is the block's pose in the gripper frame, a placement the block's pose in
its surface's frame, so both stay right when the objects move. IK and motions are sampled by
:mod:`mmrf_cli.skills.skill_set` from these.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Mapping, Sequence
from typing import TYPE_CHECKING

import numpy as np

from mmrf_cli.core.geometry import (
    Pose,
    footprint,
    overlap,
    quat_rotate,
    quaternion_yaw,
    relative_pose,
    top_down_orientation,
    wrap_angle,
    yaw_quaternion,
)
from mmrf_cli.core.subtask import Grasp, Placement
from mmrf_cli.skills.clearance import hand_in_obstacles, in_obstacles
from mmrf_cli.skills.packing import packed_cells
from mmrf_cli.skills.surfaces import PLACE_GAP, TABLE, placement_pose
from mmrf_cli.validation.reach import reach_radius

if TYPE_CHECKING:
    from mmrf_cli.scenario import Scenario

#: Clearance kept between a placed block and its neighbours [m].
NEIGHBOUR_CLEARANCE = 0.01
#: Gap between neighbouring cells of a region's lattice [m]: the open fingers releasing a 5 cm
#: block reach up to 4.5 cm past its sides (their collision boxes).
PACK_GAP = 0.05
#: How much nearer a stack counts for each block it still grows by [m], when a block is set
#: down on the table: the hand and wrist picking it later must clear the stack at its full
#: height (a tower of 5 more counts 12.5 cm nearer).
STACK_MARGIN = 0.025
#: Table placements stay within this distance band from the robot base [m].
TABLE_REACH = (0.35, 0.65)


#: Largest yaw perturbation of a grasp off the block's faces [rad]: a cube of side s closed on
#: at yaw t spreads the fingers to s (cos t + sin t), and at 0.08 rad that stays within the
#: State Evaluator's width tolerance of ``holding`` (6 mm for a 5 cm cube), so a grip that the
#: Robot Controller accepts is one the evaluator sees.
GRASP_TURN = 0.08


def grasps(
    block: str,
    pose: Pose,
    current_yaw: float,
    rng: np.random.Generator,
    tries: int = 8,
    blocked: Callable[[float], bool] | None = None,
) -> Iterator[Grasp]:
    """Top-down grasps of a cube at its centre, fingers on two opposite faces.

    The four face-aligned yaws come first, the one nearest the gripper's current yaw first
    (least wrist rotation), those whose fingers would land on something beside the block
    (``blocked``) after the others; after them, the same yaws slightly perturbed.

    Args:
        block: its name.
        pose: its current pose (the grasp is computed relative to it).
        current_yaw: the gripper's current yaw about z [rad].
        rng: draws the perturbations.
        tries: grasps yielded at most.
        blocked: the finger axis [rad, seen from above] -> whether the open fingers would land
            on a neighbour there (default: never).
    """
    block_yaw = quaternion_yaw(tuple(pose[1]))
    yaws = [wrap_angle(block_yaw + k * math.pi / 2) for k in range(4)]
    yaws.sort(key=lambda y: abs(wrap_angle(y - current_yaw)))
    if blocked is not None:
        yaws.sort(key=lambda y: blocked(_finger_axis(y)))  # stable: nearest first otherwise
    for i in range(tries):
        if i < 4:
            yield top_down_grasp(block, pose, yaws[i])
        else:
            turn = float(np.clip(rng.normal(0.0, 0.15), -GRASP_TURN, GRASP_TURN))
            yield top_down_grasp(block, pose, yaws[int(rng.integers(4))] + turn)


def top_down_grasp(block: str, pose: Pose, yaw: float) -> Grasp:
    """The top-down grasp of a cube at ``pose`` at its centre, the gripper turned ``yaw``
    [rad] about z."""
    pos, orn = np.asarray(pose[0], dtype=float), np.asarray(pose[1], dtype=float)
    rel_pos, rel_orn = relative_pose(pos, top_down_orientation(yaw), pos, orn)
    return Grasp(block, tuple(map(float, rel_pos)), tuple(map(float, rel_orn)))  # type: ignore[arg-type]


def _finger_axis(yaw: float) -> float:
    """Direction [rad] of the finger axis, seen from above, of a top-down grasp at ``yaw``."""
    ax, ay, _ = quat_rotate(top_down_orientation(yaw), np.array([0.0, 1.0, 0.0]))
    return math.atan2(ay, ax)


def placements(
    scenario: Scenario,
    block: str,
    surface: str,
    poses: Mapping[str, Pose],
    rng: np.random.Generator,
    tries: int = 40,
    obstacles: Mapping[str, Pose] | None = None,
    grasp: Grasp | None = None,
    packed: bool = False,
    avoid: Sequence[tuple[float, float, int]] = (),
) -> Iterator[Placement]:
    """Relative placements of ``block`` onto ``surface``, collision-free in the current scene.

    On a block: centred on it, aligned with it first, then turned by random yaws. In a region:
    the cells of a lattice that fit, roomiest first; then its centre (unless a cell was it)
    and uniform points whose footprint lies wholly inside, roomiest first. On the table:
    uniform points within reach, outside every region. Candidates whose footprint comes within
    :data:`NEIGHBOUR_CLEARANCE` of another block at the same height, or within
    :data:`OBSTACLE_CLEARANCE` of an obstacle at its height, are skipped.

    With the grasp that carries the block there, the hand is considered too: a region or
    table point is tried a quarter turn round as well (a cube looks the same, the hand does
    not), and the placements where the hand's outline keeps clear of every obstacle standing
    higher than its underside come first, the others after them.

    Args:
        scenario: the scene's geometry.
        block: the block to place.
        surface: a block, a region or ``table``.
        poses: where every block is now (``block`` itself is ignored).
        rng: draws the candidates.
        tries: candidates drawn at most; the fitting ones among them are yielded.
        obstacles: obstacle name -> pose now (default: none is considered).
        grasp: the grasp the block is placed with (default: the hand is not considered).
        packed: in a region, with ``grasp``: its packed cells first (:mod:`.packing`, tight
            across the fingers, far to near), those the hand clears first; then the rest.
        avoid: (x, y [m], n) where stacks still grow by n blocks: on the table, spots far
            from them come first (the roomiest-first order counts each n STACK_MARGIN nearer).
    """
    obstacles = obstacles or {}
    if packed and grasp is not None and surface != TABLE and surface not in poses:
        yield from _packed(scenario, block, surface, poses, obstacles, grasp)
    drawn = _candidates(scenario, block, surface, poses, rng, tries, obstacles, avoid)
    if grasp is None or not obstacles:
        yield from drawn
        return
    turns = (0.0,) if surface in poses else (0.0, math.pi / 2)
    clear, blocked = [], []
    for candidate in drawn:
        for yaw in turns:
            turned = candidate
            if yaw:
                turned = candidate._replace(orientation=yaw_quaternion(yaw))
            if not hand_in_obstacles(scenario, turned, poses, obstacles, grasp):
                clear.append(turned)
                break
        else:
            blocked.append(candidate)
    yield from clear
    yield from blocked


def _packed(
    scenario: Scenario,
    block: str,
    region: str,
    poses: Mapping[str, Pose],
    obstacles: Mapping[str, Pose],
    grasp: Grasp,
) -> Iterator[Placement]:
    """The packed cells of ``region`` that fit, those the hand and wrist clear first."""
    fitting = [
        c for c in packed_cells(scenario, block, region, grasp)
        if _fits(scenario, block, c, poses, obstacles)
    ]
    clear = [c for c in fitting if not hand_in_obstacles(scenario, c, poses, obstacles, grasp)]
    yield from clear
    yield from (c for c in fitting if c not in clear)


def _candidates(
    scenario: Scenario,
    block: str,
    surface: str,
    poses: Mapping[str, Pose],
    rng: np.random.Generator,
    tries: int,
    obstacles: Mapping[str, Pose],
    avoid: Sequence[tuple[float, float, int]] = (),
) -> Iterator[Placement]:
    """The fitting placements of :func:`placements`, in its order (without the hand); lazy on
    a block, so the draws the caller never asks for are never made."""
    size = scenario.block(block).size
    others = [(n, p) for n, p in poses.items() if n not in (block, surface)]
    if surface in poses:
        lift = (scenario.block(surface).size + size) / 2 + PLACE_GAP
        for i in range(tries):
            yaw = 0.0 if i == 0 else float(rng.uniform(-math.pi / 4, math.pi / 4))
            candidate = Placement(surface, (0.0, 0.0, lift), yaw_quaternion(yaw))
            if _fits(scenario, block, candidate, poses, obstacles):
                yield candidate
        return
    z = size / 2 + PLACE_GAP
    drawn: list[Placement] = []
    cells: list[Placement] = []
    if surface != TABLE:
        # The cells of a lattice first: packed so, a region takes as many blocks as fit with
        # a finger's room between them, which random points do not find once it fills up.
        cells = [
            Placement(surface, (x, y, z), (0.0, 0.0, 0.0, 1.0))
            for x, y in _lattice(scenario.region(surface).size, size)
        ]
        fitting = [c for c in cells if _fits(scenario, block, c, poses, obstacles)]
        yield from sorted(fitting, key=lambda c: -_clearance(scenario, c, poses, others))
    for i in range(tries):
        if surface == TABLE:
            x, y = _table_point(scenario, size, rng)
            cx, cy = scenario.table.center
            rel = (x - cx, y - cy, z)
        else:
            region = scenario.region(surface)
            hx, hy = region.size[0] / 2 - size / 2, region.size[1] / 2 - size / 2
            if hx < 0 or hy < 0:
                return  # the block cannot fit inside the region at all
            if i == 0:
                rel = (0.0, 0.0, z)
            else:
                rel = (float(rng.uniform(-hx, hx)), float(rng.uniform(-hy, hy)), z)
        candidate = Placement(surface, rel, (0.0, 0.0, 0.0, 1.0))
        if candidate not in cells and _fits(scenario, block, candidate, poses, obstacles):
            drawn.append(candidate)
    # Roomiest first: far from the other blocks, so fingers and later blocks find space.
    away = avoid if surface == TABLE else ()
    yield from sorted(drawn, key=lambda c: -_clearance(scenario, c, poses, others, away))


def _lattice(region: tuple[float, float], size: float) -> list[tuple[float, float]]:
    """Centres (x, y) [m] of a lattice in a region's frame: cells of ``size`` with
    :data:`PACK_GAP` between them, as many as the region holds, centred in it."""
    axes = []
    for side in region:
        k = int((side - size) // (size + PACK_GAP)) + 1 if side >= size else 0
        axes.append((np.arange(k) - (k - 1) / 2) * (size + PACK_GAP))
    return [(float(x), float(y)) for x in axes[0] for y in axes[1]]


def _clearance(
    scenario: Scenario,
    placement: Placement,
    poses: Mapping[str, Pose],
    others: list[tuple[str, Pose]],
    avoid: Sequence[tuple[float, float, int]] = (),
) -> float:
    """Horizontal distance [m] from a placed block to the nearest other block (capped), a
    stack still to grow by n blocks (``avoid``) counting n :data:`STACK_MARGIN` nearer."""
    (x, y, _), _ = placement_pose(scenario, placement, poses)
    gaps = [math.hypot(p[0] - x, p[1] - y) for _, (p, _) in others]
    gaps += [math.hypot(ax - x, ay - y) - n * STACK_MARGIN for ax, ay, n in avoid]
    return min([0.15, *gaps])


def _table_point(scenario: Scenario, size: float, rng: np.random.Generator) -> tuple[float, float]:
    """A uniform point of the reachable band of the table, outside every region."""
    bx, by = scenario.robot.base
    for _ in range(1000):
        r = float(rng.uniform(*TABLE_REACH))
        a = float(rng.uniform(-math.pi / 2.5, math.pi / 2.5))
        x, y = bx + r * math.cos(a), by + r * math.sin(a)
        if not scenario.table.contains(x, y, margin=size):
            continue
        if any(reg.contains(x, y, margin=-size) for reg in scenario.regions):
            continue
        return x, y
    return scenario.table.center


def _fits(
    scenario: Scenario,
    block: str,
    placement: Placement,
    poses: Mapping[str, Pose],
    obstacles: Mapping[str, Pose],
) -> bool:
    """Whether the placed block keeps clear of every other block and obstacle near its height,
    and stands where the arm can reach it from above at all (:func:`reach_radius`)."""
    (x, y, z), _ = placement_pose(scenario, placement, poses)
    bx, by = scenario.robot.base
    if math.hypot(x - bx, y - by) > reach_radius(z):
        return False
    if _side_by_side(scenario, block, placement, poses, NEIGHBOUR_CLEARANCE):
        return False
    return not obstacles or not in_obstacles(scenario, block, placement, poses, obstacles)


def obstructions(
    scenario: Scenario, block: str, placement: Placement, poses: Mapping[str, Pose]
) -> tuple[str, ...]:
    """Blocks in the way of ``placement``: those the placed block would overlap or stand in.

    Used to tell the symbolic search which block to move first when no placement fits.
    """
    return _side_by_side(scenario, block, placement, poses, 0.0)


def _side_by_side(
    scenario: Scenario,
    block: str,
    placement: Placement,
    poses: Mapping[str, Pose],
    clearance: float,
) -> tuple[str, ...]:
    """Blocks (not ``block``, not its surface) at the placed block's height whose footprint
    comes within ``clearance`` [m] of its footprint."""
    (x, y, z), orn = placement_pose(scenario, placement, poses)
    size = scenario.block(block).size
    fp = footprint(x, y, quaternion_yaw(orn), size)
    out = []
    for name, (opos, oorn) in poses.items():
        if name in (block, placement.surface):
            continue
        osize = scenario.block(name).size
        if abs(opos[2] - z) >= (size + osize) / 2:
            continue  # wholly above or below: no contact side by side
        other = footprint(opos[0], opos[1], quaternion_yaw(tuple(oorn)), osize)
        if overlap(fp, other, clearance):
            out.append(name)
    return tuple(out)
