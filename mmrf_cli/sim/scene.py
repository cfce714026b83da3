"""Scene construction shared by the physics world and the planning world.

Both worlds build the same geometry from a :class:`~mmrf_cli.scenario.Scenario`: a static table
box whose top is the plane z = 0, the Panda with a fixed base on it, the blocks as cubes made
with ``createMultiBody`` (pybullet_data's cube URDF has a unit inertia), the obstacles as static
boxes and upright cylinders (a moving one is moved kinematically), and, in the physics
world only, the regions as flat markers without collision. Every call names its client:
nothing here touches pybullet's default client.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

import numpy as np

from mmrf_cli.core.geometry import Pose, yaw_quaternion
from mmrf_cli.core.panda import FINGER_JOINTS, FINGER_OPEN, HOME_Q
from mmrf_cli.scenario import Block, Obstacle, Region, Robot, Scenario, Shape, Table
from mmrf_cli.sim.client import bullet

PANDA_URDF = "franka_panda/panda.urdf"
TABLE_THICKNESS = 0.05  # [m]
TABLE_FRICTION = 1.0
REGION_MARKER_HEIGHT = 0.001  # [m], drawn just above the table top
#: Where bodies that are not in use wait, far from everything [m]; see :func:`parking_spot`.
PARKING = (50.0, 50.0, -50.0)


def parking_spot(body: int) -> tuple[float, float, float]:
    """Where body ``body`` waits while not in use: far away, 1 m from any other parked body
    (parked bodies that overlapped would still cost the broad phase a contact pair)."""
    return (PARKING[0] + float(body), PARKING[1], PARKING[2])


def start_poses(scenario: Scenario, rng: np.random.Generator | None = None) -> dict[str, Pose]:
    """Start pose of every block, in scenario order.

    Args:
        scenario: the blocks.
        rng: draws the layout jitter: each table-standing block moves by N(0,
            ``scenario.layout_jitter``) in x and y, and a stacked block stays on the one below.
            None: no jitter.

    Returns:
        Block name -> ((x, y, z) centre [m], quaternion).
    """
    out: dict[str, Pose] = {}
    shift: dict[str, tuple[float, float]] = {}
    for b, (x, y, z) in zip(scenario.blocks, scenario.start_positions().values(), strict=True):
        if b.on is not None:
            shift[b.name] = shift[b.on]
        elif rng is not None and scenario.layout_jitter > 0:
            dx, dy = rng.normal(0.0, scenario.layout_jitter, 2)
            shift[b.name] = (float(dx), float(dy))
        else:
            shift[b.name] = (0.0, 0.0)
        dx, dy = shift[b.name]
        out[b.name] = ((x + dx, y + dy, z), yaw_quaternion(b.yaw))
    return out


@dataclass(frozen=True)
class SceneBodies:
    """Body ids of one built scene in one client.

    Attributes:
        client: the pybullet client id.
        robot: the Panda.
        table: the table box.
        blocks: block name -> body id, in scenario order.
        regions: region name -> marker body id (empty in the planning world).
        gear: id of the constraint coupling the fingers, or None.
        obstacles: obstacle name -> body id, in scenario order.
    """

    client: int
    robot: int
    table: int
    blocks: Mapping[str, int] = field(default_factory=dict)
    regions: Mapping[str, int] = field(default_factory=dict)
    gear: int | None = None
    obstacles: Mapping[str, int] = field(default_factory=dict)


def obstacle_pose(obstacle: Obstacle) -> Pose:
    """An obstacle's start pose: ((x, y, z) centre [m], its orientation as a quaternion)."""
    return obstacle.position, obstacle.quaternion


def add_obstacle(cid: int, obstacle: Obstacle, *, inflate: float = 0.0) -> int:
    """Adds an obstacle at its start pose: a static box, cylinder or sphere.

    Static bodies take no forces: a moving obstacle is moved kinematically (its pose and
    velocity set every step), and the blocks it meets are pushed by the contact.

    Args:
        cid: client id.
        obstacle: the obstacle.
        inflate: grow it by this on every side [m] (the planning world's clearance).

    Returns:
        The body id.
    """
    p = bullet()
    if obstacle.shape is Shape.SPHERE:
        r = obstacle.radius + inflate
        col = p.createCollisionShape(p.GEOM_SPHERE, radius=r, physicsClientId=cid)
        vis = p.createVisualShape(
            p.GEOM_SPHERE, radius=r, rgbaColor=obstacle.color, physicsClientId=cid
        )
    elif obstacle.shape is Shape.CYLINDER:
        r, h = obstacle.radius + inflate, obstacle.size[2] + 2 * inflate
        col = p.createCollisionShape(p.GEOM_CYLINDER, radius=r, height=h, physicsClientId=cid)
        vis = p.createVisualShape(
            p.GEOM_CYLINDER, radius=r, length=h, rgbaColor=obstacle.color, physicsClientId=cid
        )
    else:
        half = tuple(v + inflate for v in obstacle.half_extents)
        col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=cid)
        vis = p.createVisualShape(
            p.GEOM_BOX, halfExtents=half, rgbaColor=obstacle.color, physicsClientId=cid
        )
    position, orientation = obstacle_pose(obstacle)
    body = p.createMultiBody(
        baseMass=0.0,
        baseCollisionShapeIndex=col,
        baseVisualShapeIndex=vis,
        basePosition=position,
        baseOrientation=orientation,
        physicsClientId=cid,
    )
    p.changeDynamics(body, -1, lateralFriction=TABLE_FRICTION, physicsClientId=cid)
    return body


def add_table(cid: int, table: Table) -> int:
    """Adds the table: a static box whose top is z = 0.

    Args:
        cid: client id.
        table: its size and centre.

    Returns:
        The body id.
    """
    p = bullet()
    half = (table.size[0] / 2, table.size[1] / 2, TABLE_THICKNESS / 2)
    col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=cid)
    vis = p.createVisualShape(
        p.GEOM_BOX, halfExtents=half, rgbaColor=(0.75, 0.6, 0.45, 1.0), physicsClientId=cid
    )
    body = p.createMultiBody(
        baseMass=0.0,
        baseCollisionShapeIndex=col,
        baseVisualShapeIndex=vis,
        basePosition=(table.center[0], table.center[1], -TABLE_THICKNESS / 2),
        physicsClientId=cid,
    )
    p.changeDynamics(body, -1, lateralFriction=TABLE_FRICTION, physicsClientId=cid)
    return body


def add_robot(cid: int, robot: Robot, *, self_collision: bool, visuals: bool = False) -> int:
    """Adds the Panda with a fixed base at ``robot.base`` on the table, at the home pose.

    Args:
        cid: client id.
        robot: its base position.
        self_collision: load with self-collision (parent-child pairs excluded), for the
            planning world.
        visuals: load its visual meshes too (for a window; physics is the same without).

    Returns:
        The body id.
    """
    p = bullet()
    # Headless, nothing needs them: without its visual meshes the Panda loads 3-4x faster.
    flags = p.URDF_USE_INERTIA_FROM_FILE | (0 if visuals else p.URDF_IGNORE_VISUAL_SHAPES)
    if self_collision:
        flags |= p.URDF_USE_SELF_COLLISION
    body = p.loadURDF(
        PANDA_URDF,
        basePosition=(robot.base[0], robot.base[1], 0.0),
        useFixedBase=True,
        flags=flags,
        physicsClientId=cid,
    )
    for j, q in enumerate(HOME_Q):
        p.resetJointState(body, j, float(q), physicsClientId=cid)
    for j in FINGER_JOINTS:
        p.resetJointState(body, j, FINGER_OPEN, physicsClientId=cid)
    return body


def finger_gear(cid: int, robot: int) -> int:
    """Couples the two fingers with a gear constraint (ratio -1) so a grasp stays centred.

    Returns:
        The constraint id.
    """
    p = bullet()
    gear = p.createConstraint(
        robot,
        FINGER_JOINTS[0],
        robot,
        FINGER_JOINTS[1],
        p.JOINT_GEAR,
        (1, 0, 0),
        (0, 0, 0),
        (0, 0, 0),
        physicsClientId=cid,
    )
    p.changeConstraint(gear, gearRatio=-1, erp=0.1, maxForce=50, physicsClientId=cid)
    return gear


def add_block(
    cid: int, block: Block, pose: Pose, *, static: bool, marker: Path | None = None
) -> int:
    """Adds a block: a cube with the block's size, colour, mass and friction.

    Args:
        cid: client id.
        block: the block.
        pose: ((x, y, z) centre [m], (x, y, z, w) orientation).
        static: give it zero mass (the planning world), else ``block.mass``.
        marker: a texture to draw on every face (an ArUco marker, :mod:`mmrf_cli.sim.markers`),
            on a UV-mapped cube mesh; the collision shape, so the physics, stays the box.

    Returns:
        The body id.
    """
    p = bullet()
    half = (block.size / 2,) * 3
    col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half, physicsClientId=cid)
    if marker is None:
        vis = p.createVisualShape(
            p.GEOM_BOX, halfExtents=half, rgbaColor=block.color, physicsClientId=cid
        )
    else:
        import pybullet_data

        mesh = str(Path(pybullet_data.getDataPath()) / "cube.obj")  # a 1 m cube
        vis = p.createVisualShape(
            p.GEOM_MESH, fileName=mesh, meshScale=[block.size] * 3, physicsClientId=cid
        )
    body = p.createMultiBody(
        baseMass=0.0 if static else block.mass,
        baseCollisionShapeIndex=col,
        baseVisualShapeIndex=vis,
        basePosition=pose[0],
        baseOrientation=pose[1],
        physicsClientId=cid,
    )
    p.changeDynamics(body, -1, lateralFriction=block.friction, physicsClientId=cid)
    if marker is not None:
        texture = p.loadTexture(str(marker), physicsClientId=cid)
        p.changeVisualShape(body, -1, textureUniqueId=texture, physicsClientId=cid)
    return body


def add_box(cid: int, half_extents: tuple[float, float, float], *, mass: float = 0.0) -> int:
    """Adds a plain box at its :func:`parking_spot` (a hand, a held-block proxy).

    Args:
        cid: client id.
        half_extents: (x, y, z) half sizes [m].
        mass: [kg]; 0 makes it static.

    Returns:
        The body id.
    """
    p = bullet()
    col = p.createCollisionShape(p.GEOM_BOX, halfExtents=half_extents, physicsClientId=cid)
    vis = p.createVisualShape(
        p.GEOM_BOX, halfExtents=half_extents, rgbaColor=(0.9, 0.75, 0.65, 1.0), physicsClientId=cid
    )
    body = p.createMultiBody(
        baseMass=mass,
        baseCollisionShapeIndex=col,
        baseVisualShapeIndex=vis,
        basePosition=PARKING,
        physicsClientId=cid,
    )
    p.resetBasePositionAndOrientation(body, parking_spot(body), (0, 0, 0, 1), physicsClientId=cid)
    return body


def add_region_marker(cid: int, region: Region) -> int:
    """Adds a region's flat marker: visual only, nothing collides with it.

    Returns:
        The body id.
    """
    p = bullet()
    half = (region.size[0] / 2, region.size[1] / 2, REGION_MARKER_HEIGHT / 2)
    vis = p.createVisualShape(
        p.GEOM_BOX, halfExtents=half, rgbaColor=region.color, physicsClientId=cid
    )
    return p.createMultiBody(
        baseMass=0.0,
        baseCollisionShapeIndex=-1,
        baseVisualShapeIndex=vis,
        basePosition=(region.center[0], region.center[1], REGION_MARKER_HEIGHT / 2),
        physicsClientId=cid,
    )


def build_scene(
    cid: int,
    scenario: Scenario,
    poses: Mapping[str, Pose],
    *,
    planning: bool,
    obstacle_clearance: float = 0.0,
    visuals: bool = False,
    markers: Mapping[str, Path] | None = None,
) -> SceneBodies:
    """Builds a scenario's whole scene in one client.

    Args:
        cid: client id.
        scenario: the scene to build.
        poses: block name -> pose, for every block.
        planning: build for collision checking: static blocks, robot self-collision on, no
            finger gear and no region markers.
        obstacle_clearance: grow every obstacle by this on every side [m].
        visuals: the robot with its visual meshes (see :func:`add_robot`).
        markers: block name -> its marker texture, for a camera to read (see :func:`add_block`).

    Returns:
        The ids of everything built.
    """
    table = add_table(cid, scenario.table)
    robot = add_robot(cid, scenario.robot, self_collision=planning, visuals=visuals)
    gear = None if planning else finger_gear(cid, robot)
    textures = markers or {}
    blocks = {
        b.name: add_block(cid, b, poses[b.name], static=planning, marker=textures.get(b.name))
        for b in scenario.blocks
    }
    regions = {} if planning else {r.name: add_region_marker(cid, r) for r in scenario.regions}
    obstacles = {
        o.name: add_obstacle(cid, o, inflate=obstacle_clearance) for o in scenario.obstacles
    }
    return SceneBodies(
        client=cid,
        robot=robot,
        table=table,
        blocks=MappingProxyType(blocks),
        regions=MappingProxyType(regions),
        gear=gear,
        obstacles=MappingProxyType(obstacles),
    )
