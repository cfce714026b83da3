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
   rooted again: first at the end of the hand's straight retreat, when it goes far enough
   (the way out of a shelf), then at the end of the longest straight step out the exact
   check passes.
3. **The path**: rope-shortened (or only checked, ``shorten=False``) at the search's
   resolution and then checked at ``resolution`` in the model,
   so every stretch is free in the model at the resolution of a result; should a stretch fail
   there, the search runs again at ``resolution``. The exact check then confirms every
   waypoint between the ends (the model is conservative by test; this guards the model's
   inputs; the ends were checked as the query began).
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from mmrf_cli.core.panda import Q_LOWER, Q_UPPER
from mmrf_cli.core.primitives import Kind, primitive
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
#: Every this many slices (about 1,000 samples), a tree of at most CORNERED nodes, or
#: CORNERED_SHARE of the other tree's, is cornered and rooted again out of its pocket, up
#: to CORNER_TRIES times: at the end of a retreat of the hand, else of a straight step with
#: CORNER_ESCAPES directions per length (the way out of a shelf is a narrow cone).
CORNER_SLICES = 4
CORNERED = 2
CORNERED_SHARE = 0.01
CORNER_TRIES = 3
CORNER_ESCAPES = 128
#: A retreat this many steps long (of 1 cm) ends the search for a better direction.
RETREAT_ENOUGH = 5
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
        # Per end, the configurations from it (excluded) to its tree's root (included),
        # each straight step free: empty while the end is its own root.
        leads: list[list[np.ndarray]] = []
        for q in (a, b):
            lead = [] if self._free(q) else self._leave(q, res, rng)
            if lead is None:
                return None, None, UNCLEARED
            leads.append(lead)
        detail = "Timeout"
        for attempt, search_res in enumerate(resolutions):
            raw = self._search(leads, (a, b), search_res, res, deadline, attempt, rng)
            if raw is None:
                break
            inner = self._shorten(raw, search_res, res, attempt) if do_shorten else (
                raw if path_free(raw, res, self.args, self.tally) else raw[:0])
            if len(inner) == 0:
                detail = "the path found touches an obstacle between the search's checks"
                continue
            path, found = self._ends(a, b, inner, leads), self._ends(a, b, raw, leads)
            if do_shorten:
                path = self._tighten(path, res, (len(leads[0]), len(leads[1])))
            # The ends were checked when the query began (by the model or exactly).
            if not all(self.exact(q) for q in path[1:-1]):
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
        short = shorten(raw, ROPE_DELTA, fine, self.args, self.tally)
        if len(short) == 0 and path_free(raw, fine, self.args, self.tally):
            # The rope's states lie between the checks of the path's own: one of them can
            # graze an obstacle the path passes. The path as found is still a path.
            return raw
        return short

    def _free(self, q: np.ndarray) -> bool:
        return bool(self.scene.free(q, finger=self.finger, held=self.held)[0])

    def _leave(
        self, q: np.ndarray, res: float, rng: np.random.Generator
    ) -> list[np.ndarray] | None:
        """The lead out of an end the model calls colliding: a short random step, else a
        straight retreat of the hand, else many more random directions (None: none)."""
        out = self._escape(q, res, rng)
        if out is not None:
            return [out]
        lead, _ = self._retreat(q, res)
        if lead:
            return lead
        out = self._escape(q, res, rng, tries=CORNER_ESCAPES)
        return None if out is None else [out]

    def _retreat(self, q: np.ndarray, res: float) -> tuple[list[np.ndarray], int]:
        """A lead out of ``q`` along a straight retreat of the hand
        (:mod:`~mmrf_cli.motion.retreat`): the farthest configuration of the retreat each
        straight step reaches (the exact check deciding what the model does not clear), to
        the last one free in the model. The first direction whose lead goes all that way and
        at least :data:`RETREAT_ENOUGH` steps, else the longest; ([], 0) when none leaves ``q``.
        The second item is how many steps of its retreat the lead covers."""
        chain, best, best_reach = self.args[0], [], 0
        for direction in retreat_directions(q, chain, self.finger):
            way = retreat(q, direction, chain, self.finger)
            free = np.flatnonzero(self.scene.free(way, finger=self.finger, held=self.held))
            if not len(free):
                continue
            lead, reach = self._along(q, way[: free[-1] + 1], res)
            while lead and not self._free(lead[-1]):
                lead.pop()
            if lead and reach > best_reach:
                best, best_reach = lead, reach
            if lead and reach == free[-1] + 1 and reach >= RETREAT_ENOUGH:
                break
        return best, best_reach

    def _along(
        self, q: np.ndarray, way: np.ndarray, res: float
    ) -> tuple[list[np.ndarray], int]:
        """(configurations of ``way`` joined by straight free steps from ``q``, the farthest
        each step reaches; how many rows of ``way`` they cover)."""
        lead, at, cur = [], -1, q
        while at < len(way) - 1:
            for j in _farthest_first(at, len(way)):
                if self.dense(np.vstack([cur, way[j]]), res, first=False):
                    break
            else:
                break
            lead.append(way[j])
            at, cur = j, way[j]
        return lead, at + 1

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
        self, leads: list[list[np.ndarray]], given: tuple[np.ndarray, np.ndarray], res: float,
        fine: float, deadline: float, attempt: int, rng: np.random.Generator,
    ) -> np.ndarray | None:
        """RRT-Connect between the ends of ``leads`` in slices until ``deadline``. A tree that
        has not grown after :data:`CORNER_SLICES` slices is rooted in a pocket of the model (a
        grasp deep in a shelf: every step from it meets the model's padding); it is rooted
        again at the end of a straight retreat of the hand, or of the longest straight step
        out, that the exact check passes, and ``leads`` says so."""
        a, b = (lead[-1] if lead else q for lead, q in zip(leads, given, strict=True))
        if np.array_equal(a, b):
            return np.vstack([a, b])
        # Only the first ``counts[t]`` rows are ever read: left unwritten, the pages of a
        # large tree are not touched unless it grows (filling them took about 45 us a search).
        trees = np.empty((2, TREE_CAPACITY, 7))
        parents = np.empty((2, TREE_CAPACITY), dtype=np.int64)
        parents[:, 0] = -1  # a root, also once rooted again
        counts = np.array([1, 1, 0], dtype=np.int64)
        trees[0, 0], trees[1, 0] = a, b
        seed = (self.seed * 1_000_003 + attempt) % (2**31 - 1)
        retreated = [False, False]
        while time.perf_counter() < deadline:
            path = rrt_connect(trees, parents, counts, Q_LOWER, Q_UPPER, self.step, res,
                               SLICE, seed, self.args, self.tally)
            if len(path):
                return path
            if counts[0] >= TREE_CAPACITY - 1 or counts[1] >= TREE_CAPACITY - 1:
                return None
            if counts[2] % CORNER_SLICES == 0 and counts[2] <= CORNER_SLICES * CORNER_TRIES:
                for t in (0, 1):
                    if counts[t] > max(CORNERED, CORNERED_SHARE * counts[1 - t]):
                        continue
                    lead = self._corner(given[t], fine, rng, retreated[t])
                    retreated[t] = True
                    if lead:
                        leads[t] = lead
                        trees[t, 0], counts[t] = lead[-1], 1
        return None

    def _corner(
        self, q: np.ndarray, res: float, rng: np.random.Generator, retreated: bool
    ) -> list[np.ndarray]:
        """A new lead out of the pocket at ``q``: the first time, the hand's straight retreat
        when it goes at least :data:`RETREAT_ENOUGH` steps (the way out of a shelf); else,
        and every later time, the longest random straight step out ([] when none is free).
        The retreat is deterministic: tried once, its end is a pocket again."""
        if not retreated:
            lead, reach = self._retreat(q, res)
            if reach >= RETREAT_ENOUGH:
                return lead
        out = self._escape(q, res, rng, longest=True, tries=CORNER_ESCAPES)
        return [] if out is None else [out]

    def _tighten(self, path: np.ndarray, res: float, leads: tuple[int, int]) -> np.ndarray:
        """The leads' configurations (``leads``: how many follow the start, how many precede
        the goal) skipped where a straight step past them is free (the exact check deciding
        what the model does not clear): the arm stops at every waypoint."""
        path = self._skip_lead(path, res, leads[0])
        return self._skip_lead(path[::-1], res, leads[1])[::-1].copy()

    def _skip_lead(self, path: np.ndarray, res: float, n: int) -> np.ndarray:
        """``path`` without the lead configurations (``n`` after its start) that a straight
        free step from the start to a later waypoint skips, the farthest such step first."""
        if n and len(path) > 2:
            for j in _farthest_first(0, min(n + 2, len(path))):
                if j >= 2 and self.dense(path[[0, j]], res, first=False):
                    return np.delete(path, np.s_[1:j], axis=0)
        return path

    @staticmethod
    def _ends(
        a: np.ndarray, b: np.ndarray, inner: np.ndarray, leads: list[list[np.ndarray]]
    ) -> np.ndarray:
        """The whole path: ``a``, its lead, ``inner`` (root to root), the goal's lead back,
        ``b``."""
        rows = [inner]
        if leads[0]:
            rows.insert(0, np.array([a, *leads[0][:-1]]))
        if leads[1]:
            rows.append(np.array([*leads[1][:-1][::-1], b]))
        return np.vstack(rows)


def _farthest_first(at: int, n: int) -> list[int]:
    """Indices after ``at`` below ``n`` to try, farthest first, then halving the way back
    to ``at + 1``: a few tries, not all of them."""
    out, span = [], n - 1 - at
    while span >= 1:
        j = at + span
        if not out or j != out[-1]:
            out.append(j)
        span //= 2
    if out and out[-1] != at + 1:
        out.append(at + 1)
    return out


def warm_up() -> None:
    """Runs every compiled kernel of a query once on a small scene, so that a timed query
    does not pay for loading the machine code (or compiling it, once per installation)."""
    scene = SphereScene([(primitive("box", Kind.BOX, (0.1, 0.1, 0.1), (0.6, 0.0, 0.3)), 0)])
    args, tally = scene.kernel_scene(), np.zeros(1, dtype=np.int64)
    q = 0.5 * (Q_LOWER + Q_UPPER)
    scene.free(np.vstack([q, q]))
    trees, parents = np.zeros((2, 64, 7)), -np.ones((2, 64), dtype=np.int64)
    trees[0, 0], trees[1, 0] = q, np.clip(q + 0.3, Q_LOWER, Q_UPPER)
    rrt_connect(trees, parents, np.array([1, 1, 0], dtype=np.int64), Q_LOWER, Q_UPPER, 0.5,
                0.02, 4, 0, args, tally)
    path = np.vstack([q, trees[1, 0]])
    shorten(path, ROPE_DELTA, 0.02, args, tally)
    path_free(path, 0.02, args, tally)
    for direction in retreat_directions(q, args[0], 0.04)[:1]:
        retreat(q, direction, args[0], 0.04)
