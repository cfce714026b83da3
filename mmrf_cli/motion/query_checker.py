"""The collision checks of one motion query: counted, locked, the sphere model first.

A :class:`QueryChecker` holds one query's held block and allowed blocks. It asks the sphere
model first where the world can describe itself as primitives
(:mod:`~mmrf_cli.motion.sphere_filter`), a whole stretch in one call, and the world's exact
check for what the model cannot clear: the answers are the exact check's.
"""

from __future__ import annotations

import threading
from collections.abc import Collection, Sequence
from types import ModuleType
from typing import TYPE_CHECKING, Any

import numpy as np

from mmrf_cli.motion.path_sampling import interpolate, refinement_order
from mmrf_cli.motion.sphere_filter import SceneFilter, sphere_filter

if TYPE_CHECKING:
    from mmrf_cli.core.subtask import Grasp
    from mmrf_cli.sim.planning_world import PlanningWorld


class QueryChecker:
    """Counting collision checks of one query (held and allowed blocks fixed); locked, as
    OMPL may call from a helper thread (PRM has one) and a check is several pybullet calls.

    With ``spheres``, the sphere model clears what it can first, a whole stretch in one call
    (:mod:`~mmrf_cli.motion.sphere_filter`); only what it cannot clear is asked of the
    world's exact check, so the answers are the exact check's."""

    def __init__(
        self,
        world: PlanningWorld,
        held: Grasp | None,
        allowed: Collection[str],
        spheres: bool = True,
    ):
        self.world, self.held, self.allowed = world, held, frozenset(allowed)
        self.count = 0  # configurations checked, either way
        self.exact_count = 0  # of those, by the world's exact check
        self.scene: SceneFilter | None = (
            sphere_filter(world, held, self.allowed) if spheres else None
        )
        self.fast = None if self.scene is None else self.scene.free
        self.compiled = 0  # configurations checked in compiled searches
        self._lock = threading.Lock()

    def exact(self, q: Sequence[float]) -> bool:
        with self._lock:
            self.count += 1
            self.exact_count += 1
            return self.world.check(q, self.held, self.allowed)

    def __call__(self, q: Sequence[float]) -> bool:
        if self.fast is not None and self.fast(np.asarray(q, dtype=float)[None])[0]:
            self.count += 1
            return True
        return self.exact(q)

    def dense(self, path: np.ndarray, resolution: float, *, first: bool = True) -> bool:
        """Whether all of ``interpolate(path, resolution)`` is free: the far end first, then
        coarse to fine (``first=False``: the first configuration is known to be free)."""
        rows = interpolate(path, resolution)
        rest = refinement_order(len(rows))[0 if first else 1 :]
        order = np.array([len(rows) - 1, *rest[rest != len(rows) - 1].tolist()])
        if self.fast is None:
            return all(self.exact(rows[i]) for i in order.tolist())
        # The model up to its first refusal, then the exact check on that one: a stretch
        # across an obstacle is refused after a few checks, not after all of them.
        todo = rows[order]
        at = 0
        while at < len(todo):
            free = self.fast(todo[at:], stop_at_first=True)
            k = len(free) if free.all() else int(np.argmin(free))
            self.count += k
            if k == len(free) or not self.exact(todo[at + k]):
                return k == len(free)
            at += k + 1
        return True


def motion_validator(ob: ModuleType, si: Any, checker: QueryChecker, resolution: float) -> Any:
    """An OMPL motion validator checking what :func:`interpolate` gives, the first state
    assumed free. The 2.0.1 bindings route checkMotion(s1, s2, lastValid) here without
    filling in lastValid: the registered planners then drop the motion, but OMPL's
    PathSimplifier inserts the unchecked state (so it is not used)."""

    class DenseMotionValidator(ob.MotionValidator):
        def checkMotion(self, s1: Any, s2: Any) -> bool:
            ab = np.array([[s1[i] for i in range(7)], [s2[i] for i in range(7)]])
            return checker.dense(ab, resolution, first=False)

    return DenseMotionValidator(si)
