"""A planning world with the obstacles' predicted volumes added: where a detour is planned.

Each obstacle is a box to keep out of (:func:`predicted_volumes`): a moving one's swept volume
over a stretch of the future (:meth:`~mmrf_cli.core.obstacle_track.ObstacleTrack.swept`, from
measured centres only) grown by a margin, a still one grown by the planning clearance
(:data:`~mmrf_cli.sim.planning_world.OBSTACLE_CLEARANCE`). :class:`PredictedWorld` checks them
on the sphere model, which covers the arm (free there is free), beside the planning world's
own exact check; a motion planner takes it as a world.
"""

from __future__ import annotations

from collections.abc import Collection, Sequence

import numpy as np

from mmrf_cli.core.obstacle_track import ObstacleTrack
from mmrf_cli.core.primitives import CollisionScene, Kind, Primitive, Solid
from mmrf_cli.core.subtask import Grasp
from mmrf_cli.motion.sphere_filter import sphere_scene
from mmrf_cli.sim.planning_world import OBSTACLE_CLEARANCE, PlanningWorld


class PredictedWorld:
    """A planning world with volumes added: the arm must keep out of them too (checked on the
    sphere model, which covers the arm: free there is free).

    Args:
        world: the planning world, as measured; it must stand still while this is used.
        volumes: the solids to keep out of.
    """

    def __init__(self, world: PlanningWorld, volumes: tuple[Solid, ...]) -> None:
        self._world = world
        self._volumes = volumes
        self._scenes: dict[Grasp | None, CollisionScene] = {}  # the world's, per held block

    def collision_scene(self, held: Grasp | None = None) -> CollisionScene:
        scene = self._scene(held)
        return scene._replace(solids=scene.solids + self._volumes)

    def check(
        self, q: Sequence[float], held: Grasp | None = None, allowed: Collection[str] = ()
    ) -> bool:
        if not self._world.check(q, held, allowed):
            return False
        scene = self._scene(held)._replace(solids=self._volumes)
        row = np.asarray(q, dtype=float)[None]
        return bool(sphere_scene(scene).free(row, finger=scene.finger, held=scene.held)[0])

    def _scene(self, held: Grasp | None) -> CollisionScene:
        """The world's scene holding ``held``, described once (it stands still meanwhile)."""
        if held not in self._scenes:
            self._scenes[held] = self._world.collision_scene(held)
        return self._scenes[held]


def predicted_volumes(
    track: ObstacleTrack,
    orientations: np.ndarray,
    halves: Sequence[np.ndarray],
    start: float,
    horizon: float,
    margin: float,
    moving: bool = True,
) -> tuple[Solid, ...]:
    """Every obstacle of ``track`` as a box to keep out of: a moving one's swept volume over
    ``horizon`` [s] from ``start`` [s] grown by ``margin`` [m] (none without ``moving``), a
    still one grown by the planning clearance.

    Args:
        track: the obstacles' measured motion.
        orientations: (M, 4) their quaternions.
        halves: (3,) half extents of each [m].
        start, horizon: the stretch of the future [s], >= 0.
        margin: kept from a moving obstacle's volume [m].
        moving: include the moving obstacles.
    """
    out = []
    for k, name in enumerate(track.names):
        orn = orientations[k]
        if track.moving[k]:
            if not moving:
                continue
            box = track.swept(k, orn, halves[k], horizon, start)
            centre, half = box.center, box.half_extents + margin
        else:
            centre, half = track.positions[k], halves[k] + OBSTACLE_CLEARANCE
        prim = Primitive(
            f"{name} (predicted)", Kind.BOX, tuple(map(float, half)),
            tuple(map(float, centre)), tuple(map(float, orn)),  # type: ignore[arg-type]
        )
        out.append(Solid(prim, prim.name))
    return tuple(out)
