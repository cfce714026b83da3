"""A planning world as primitives: what the sphere model checks in place of pybullet.

The same solids as the planning world's bodies: the table (the robot base never collides
with it), every block at its pose but the held one, every obstacle at its pose grown by the
world's clearance; the fingers as the world sets them (open, or at the held block's width).
"""

from __future__ import annotations

from collections.abc import Mapping

from mmrf_cli.core.geometry import Pose
from mmrf_cli.core.panda import FINGER_OPEN
from mmrf_cli.core.primitives import CollisionScene, Kind, Primitive, Solid
from mmrf_cli.core.subtask import Grasp
from mmrf_cli.scenario import Scenario, Shape
from mmrf_cli.sim.scene import TABLE_THICKNESS, obstacle_pose


def collision_scene(
    scenario: Scenario,
    blocks: Mapping[str, Pose],
    obstacles: Mapping[str, Pose],
    clearance: float,
    held: Grasp | None,
) -> CollisionScene:
    """The scene as primitives.

    Args:
        scenario: the scene's geometry.
        blocks: block name -> its pose in the world.
        obstacles: obstacle name -> its pose, where it has moved (else its start).
        clearance: how much every obstacle is grown on every side [m].
        held: the block in the gripper and how it sits there, or None.
    """
    table = scenario.table
    solids = [Solid(Primitive(
        "table", Kind.BOX, (table.size[0] / 2, table.size[1] / 2, TABLE_THICKNESS / 2),
        (table.center[0], table.center[1], -TABLE_THICKNESS / 2)), "table", True)]
    sizes = {b.name: b.size for b in scenario.blocks}
    for name, (pos, orn) in blocks.items():
        if held is None or name != held.block:
            half = sizes[name] / 2
            solids.append(Solid(Primitive(name, Kind.BOX, (half,) * 3, _f(pos), _f(orn)), name))
    for o in scenario.obstacles:
        pos, orn = obstacles.get(o.name) or obstacle_pose(o)
        pos, orn = _f(pos), _f(orn)
        if o.shape is Shape.SPHERE:
            prim = Primitive(o.name, Kind.SPHERE, (o.radius + clearance,), pos, orn)
        elif o.shape is Shape.CYLINDER:
            prim = Primitive(o.name, Kind.CYLINDER,
                             (o.radius + clearance, o.size[2] / 2 + clearance), pos, orn)
        else:
            prim = Primitive(o.name, Kind.BOX,
                             tuple(h + clearance for h in o.half_extents), pos, orn)
        solids.append(Solid(prim, o.name))
    base = (float(scenario.robot.base[0]), float(scenario.robot.base[1]), 0.0)
    if held is None:
        return CollisionScene(tuple(solids), base, FINGER_OPEN)
    half = sizes[held.block] / 2
    grip = (half, tuple(held.position), tuple(held.orientation))
    return CollisionScene(tuple(solids), base, min(FINGER_OPEN, half), grip)


def _f(v: object) -> tuple[float, ...]:
    """A hashable tuple of floats (scenes are cache keys)."""
    return tuple(float(x) for x in v)  # type: ignore[attr-defined]
