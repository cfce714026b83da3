"""A motion query on the sphere model: the ends freed, the compiled search, the path checked.

1. **The ends.** A start or goal the sphere model calls colliding (a grasp a centimetre from
   a can, a block about to be placed) is left by a short straight step the exact check
   passes (:meth:`SphereSearch._escape`: random directions, growing lengths); the search runs
   between the escape points, and the steps are put back at the ends. The exact check so
   decides near them. When no step is found, the query says :data:`UNCLEARED` and the
   motion planner runs OMPL's search on the exact check instead: the model never makes a
   valid problem unsolvable.
2. **The search**: :func:`~mmrf_cli.motion.sphere_rrt.rrt_connect` in slices until the
   budget is spent, motions checked at ``search_resolution``. A tree that does not grow
   (an end free in the model but in a pocket of it, where every step meets its padding) is
   rooted again at the end of the longest straight step out the exact check passes.
3. **The path**: rope-shortened (or only checked, ``shorten=False``) at the search's
   resolution and then checked at ``resolution`` in the model,
   so every stretch is free in the model at the resolution of a result; should a stretch fail
   there, the search runs again at ``resolution``. The exact check then confirms every
   waypoint (the model is conservative by test; this guards the model's inputs).
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from mmrf_cli.core.panda import Q_LOWER, Q_UPPER
from mmrf_cli.motion.retreat import retreat, retreat_directions
from mmrf_cli.motion.sphere_model import SphereScene
from mmrf_cli.motion.sphere_rrt import path_free, rrt_connect, shorten

#: Nodes per tree: a search that fills a tree stops (the budget would be spent by then).
TREE_CAPACITY = 20_000
#: Samples per compiled slice, between two looks at the clock (~1-5 ms).
SLICE = 256
#: Spacing of the states the rope shortcut tries to join [rad] (as ``MotionPlanner``'s).
ROPE_DELTA = 0.25
#: Escape steps: lengths tried [rad] and directions per length.
ESCAPE_LENGTHS = (0.05, 0.1, 0.2, 0.35, 0.5, 0.75, 1.0)
ESCAPE_TRIES = 32
#: Every this many slices (about 1,000 samples), a tree of at most CORNERED nodes is
#: cornered and rooted again out of its pocket, up to CORNER_TRIES times, with
#: CORNER_ESCAPES directions per length (the way out of a shelf is a narrow cone).
CORNER_SLICES = 4
CORNERED = 2
CORNER_TRIES = 3
CORNER_ESCAPES = 128
#: The detail of a query whose start or goal the model could not leave: the caller's exact
#: planner takes it.
UNCLEARED = "the sphere model cannot clear the space around an end"


class SphereSearch:
    """One query's search on the sphere model.

    Args:
        scene: the packed scene.
        finger, held: the fingers' opening [m] and the held cube, as :meth:`SphereScene.free`.
        exact: (7,) -> bool, the world's exact check.
        dense: (path (K, 7), resolution, first) -> bool, every configuration along a path
            free (the model first, then the exact check: ``QueryChecker.dense``).
        step: the search's extension step [rad].
        seed: the query's seed.
    """

    def __init__(
        self,
        scene: SphereScene,
        finger: float,
        held: tuple | None,
        exact: Callable[[np.ndarray], bool],
        dense: Callable[..., bool],
        step: float,
        seed: int,
    ) -> None:
        self.scene, self.finger, self.held = scene, finger, held
        self.args = scene.kernel_scene(finger, held)
        self.exact, self.dense, self.step, self.seed = exact, dense, step, seed
        self.tally = np.zeros(1, dtype=np.int64)  # configurations checked in compiled code

    def plan(
        self, a: np.ndarray, b: np.ndarray, resolutions: list[float], deadline: float,
        do_shorten: bool,
    ) -> tuple[np.ndarray | None, np.ndarray | None, str]:
        """(path, path as found, detail) from ``a`` to ``b`` (both exactly free), or
        (None, None, why)."""
        res = resolutions[-1]
        rng = np.random.default_rng(self.seed)
        ends = []
        for q in (a, b):
            e = q if self._free(q) else self._leave(q, res, rng)
            if e is None:
                return None, None, UNCLEARED
            ends.append(e)
        detail = "Timeout"
        for attempt, search_res in enumerate(resolutions):
            raw = self._search(ends, (a, b), search_res, res, deadline, attempt, rng)
            if raw is None:
                break
            inner = self._shorten(raw, search_res, res, attempt) if do_shorten else (
                raw if path_free(raw, res, self.args, self.tally) else raw[:0])
            if len(inner) == 0:
                detail = "the path found touches an obstacle between the search's checks"
                continue
            path, found = self._ends(a, b, inner, ends), self._ends(a, b, raw, ends)
            if do_shorten:
                path = self._tighten(path, res, escaped=(ends[0] is not a, ends[1] is not b))
            if not all(self.exact(q) for q in path):
                detail = "the exact check refused a waypoint the sphere model passed"
                continue
            return path, found, "Exact solution"
        return None, None, detail

    def _shorten(self, raw: np.ndarray, coarse: float, fine: float, attempt: int) -> np.ndarray:
        """Shortened at the search's resolution, then checked at the result's; shortened at
        the result's when that check fails. (0, 7) when the path itself fails there."""
        if coarse > fine:
            short = shorten(raw, ROPE_DELTA, coarse, self.args, self.tally)
            if len(short) and path_free(short, fine, self.args, self.tally):
                return short
        return shorten(raw, ROPE_DELTA, fine, self.args, self.tally)

    def _free(self, q: np.ndarray) -> bool:
        return bool(self.scene.free(q, finger=self.finger, held=self.held)[0])

    def _leave(self, q: np.ndarray, res: float, rng: np.random.Generator) -> np.ndarray | None:
        """An end the model calls colliding left: a short random step, else a straight
        retreat of the hand, else many more random directions (None: none found)."""
        for find in (lambda: self._escape(q, res, rng), lambda: self._retreat(q, res),
                     lambda: self._escape(q, res, rng, tries=CORNER_ESCAPES)):
            out = find()
            if out is not None:
                return out
        return None

    def _retreat(self, q: np.ndarray, res: float) -> np.ndarray | None:
        """The farthest configuration of a straight retreat of the hand from ``q``
        (:mod:`~mmrf_cli.motion.retreat`) free in the model whose straight step from ``q`` is
        free (the exact check deciding what the model does not clear), or None."""
        chain = self.args[0]
        for direction in retreat_directions(q, chain, self.finger):
            way = retreat(q, direction, chain, self.finger)
            if not len(way):
                continue
            free = self.scene.free(way, finger=self.finger, held=self.held)
            for c in way[free][::-1]:
                if self.dense(np.vstack([q, c]), res, first=False):
                    return c
        return None

    def _escape(
        self, q: np.ndarray, res: float, rng: np.random.Generator, longest: bool = False,
        tries: int = ESCAPE_TRIES,
    ) -> np.ndarray | None:
        """A configuration near ``q`` free in the model whose straight step from ``q`` is free
        (the exact check deciding what the model does not clear), or None: the shortest such
        step, or with ``longest`` the longest (out of a pocket, into the open); ``tries``
        directions per length."""
        for length in ESCAPE_LENGTHS[::-1] if longest else ESCAPE_LENGTHS:
            d = rng.normal(size=(tries, 7))
            cand = np.clip(q + length * d / np.linalg.norm(d, axis=1, keepdims=True),
                           Q_LOWER, Q_UPPER)
            free = self.scene.free(cand, finger=self.finger, held=self.held)
            for c in cand[free]:
                if self.dense(np.vstack([q, c]), res, first=False):
                    return c
        return None

    def _search(
        self, ends: list, given: tuple[np.ndarray, np.ndarray], res: float, fine: float,
        deadline: float, attempt: int, rng: np.random.Generator,
    ) -> np.ndarray | None:
        """RRT-Connect between ``ends`` in slices until ``deadline``. A tree that has not grown
        after :data:`CORNER_SLICES` slices is rooted in a pocket of the model (a grasp deep in a
        shelf: every step from it meets the model's padding); it is rooted again at the end of
        the longest straight step out that the exact check passes, and ``ends`` says so."""
        a, b = ends
        if np.array_equal(a, b):
            return np.vstack([a, b])
        trees = np.zeros((2, TREE_CAPACITY, 7))
        parents = -np.ones((2, TREE_CAPACITY), dtype=np.int64)
        counts = np.array([1, 1, 0], dtype=np.int64)
        trees[0, 0], trees[1, 0] = a, b
        seed = (self.seed * 1_000_003 + attempt) % (2**31 - 1)
        while time.perf_counter() < deadline:
            path = rrt_connect(trees, parents, counts, Q_LOWER, Q_UPPER, self.step, res,
                               SLICE, seed, self.args, self.tally)
            if len(path):
                return path
            if counts[0] >= TREE_CAPACITY - 1 or counts[1] >= TREE_CAPACITY - 1:
                return None
            if counts[2] % CORNER_SLICES == 0 and counts[2] <= CORNER_SLICES * CORNER_TRIES:
                for t in (0, 1):
                    if counts[t] > CORNERED:
                        continue
                    out = self._retreat(given[t], fine)
                    if out is None:
                        out = self._escape(given[t], fine, rng, longest=True,
                                           tries=CORNER_ESCAPES)
                    if out is not None:
                        ends[t] = out
                        trees[t, 0], counts[t] = out, 1
        return None

    def _tighten(self, path: np.ndarray, res: float, escaped: tuple[bool, bool]) -> np.ndarray:
        """The escape points dropped where the straight line past them is free (the exact
        check deciding what the model does not clear): the arm stops at every waypoint."""
        if escaped[0] and len(path) > 2 and self.dense(path[[0, 2]], res, first=False):
            path = np.delete(path, 1, axis=0)
        if escaped[1] and len(path) > 2 and self.dense(path[[-3, -1]], res, first=False):
            path = np.delete(path, -2, axis=0)
        return path

    @staticmethod
    def _ends(a: np.ndarray, b: np.ndarray, inner: np.ndarray, ends: list) -> np.ndarray:
        rows = [inner]
        if ends[0] is not a:
            rows.insert(0, a[None])
        if ends[1] is not b:
            rows.append(b[None])
        return np.vstack(rows)
