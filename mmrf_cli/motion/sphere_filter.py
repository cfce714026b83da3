"""The sphere model in front of the exact check: free in the model is free, the rest is asked.

A planning world that can describe itself as primitives (``collision_scene(held)``, a
:class:`~mmrf_cli.core.primitives.CollisionScene`) gets a filter: configurations the sphere
model calls free are free (the model covers every mesh, ``tests/test_sphere_model.py``), and
only the others go to the world's exact check. The exact check so stays the final word on
every configuration the model cannot clear: near a grasp, a placement or a tight shelf, the
same answers as before, in the open a few microseconds instead of ~50.

Scenes are packed once and kept while the world's geometry is the same (a small cache keyed
on the scene itself).
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Collection
from typing import NamedTuple

import numpy as np

from mmrf_cli.core.primitives import CollisionScene
from mmrf_cli.motion.sphere_model import SphereScene

#: Scenes kept packed (a planner alternates between a few: free, holding, blocks allowed).
CACHE_SIZE = 16
_cache: OrderedDict[tuple, SphereScene] = OrderedDict()


def sphere_scene(scene: CollisionScene, allowed: Collection[str] = ()) -> SphereScene:
    """The packed sphere scene of a collision scene, solids named in ``allowed`` left out."""
    key = (scene.solids, scene.base, frozenset(allowed))
    hit = _cache.get(key)
    if hit is not None:
        _cache.move_to_end(key)
        return hit
    base = np.eye(4)
    base[:3, 3] = scene.base
    solids = [(s.primitive, 1 if s.spares_base else 0) for s in scene.solids
              if s.name not in allowed]
    packed = SphereScene(solids, base)
    _cache[key] = packed
    if len(_cache) > CACHE_SIZE:
        _cache.popitem(last=False)
    return packed


def forget_scenes() -> None:
    """Empties the cache of packed scenes: the next query of every world packs its scene
    again (a benchmark timing first queries)."""
    _cache.clear()


class SceneFilter(NamedTuple):
    """A world's scene on the sphere model, for one held block and allowed set.

    Attributes:
        packed: the packed scene.
        finger: each finger's opening [m].
        held: the held cube (half size, position, quaternion in the grasp frame) or None.
    """

    packed: SphereScene
    finger: float
    held: tuple | None

    def free(self, qs: np.ndarray, stop_at_first: bool = False) -> np.ndarray:
        """(M, 7) -> (M,) free in the sphere model (``stop_at_first``: the rows after the
        first colliding one left False, unchecked)."""
        return self.packed.free(qs, finger=self.finger, held=self.held,
                                stop_at_first=stop_at_first)


def sphere_filter(world: object, held: object, allowed: Collection[str]) -> SceneFilter | None:
    """``world`` holding ``held`` with ``allowed`` solids spared, on the sphere model; None
    when the world cannot describe itself as primitives."""
    describe = getattr(world, "collision_scene", None)
    if describe is None:
        return None
    scene = describe(held)
    return SceneFilter(sphere_scene(scene, allowed), scene.finger, scene.held)
