"""Joint-space motion planning: the straight line first, else an OMPL planner, then shortening.

Valid means free at every configuration :func:`interpolate` gives at ``resolution`` (0.005
rad, as ``PlanningWorld.check_motion``), and every segment of a returned path was checked so.
A first search checks every 0.04 rad, eight times cheaper; should a stretch of its path fail at
``resolution``, it runs again at ``resolution``, as anytime planners do at once (their paths
lie taut along obstacles). Searched paths are shortened by a rope shortcut (each state joined
to the farthest it reaches), unless the query asks for the path as found (``shorten=False``).
Sampling misses contacts thinner than its step: ``benchmarks/bench_motion.py`` counts paths
that touch something when checked 5x finer.

Repeatability: the k-th query of a planner seeded s draws its random numbers (OMPL's
process-wide generator; numpy's in ``shorten``) from (s, k): the same queries in the same
scene give the same paths, except where the wall clock decides (a search cut by its budget
on a slower machine, anytime planners, ``shorten``). OMPL is imported on first use, and no
OMPL object outlives its call (in module globals they make nanobind report leaks at exit).
"""

from __future__ import annotations

import functools
import math
import time
from collections.abc import Collection, Sequence
from enum import Enum
from types import ModuleType
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from mmrf_cli.core.panda import Q_LOWER, Q_UPPER
from mmrf_cli.core.path import path_length
from mmrf_cli.errors import MmrfError, UnknownNameError
from mmrf_cli.motion.path_sampling import interpolate, swept_boxes
from mmrf_cli.motion.planners import DEFAULT_PLANNER, PLANNERS, PlannerSpec
from mmrf_cli.motion.query_checker import QueryChecker, motion_validator
from mmrf_cli.motion.sphere_search import UNCLEARED, SphereSearch

if TYPE_CHECKING:
    from mmrf_cli.core.subtask import Grasp
    from mmrf_cli.sim.planning_world import PlanningWorld

    PathLike = np.ndarray | Sequence[Sequence[float]]

RESOLUTION = 0.005  # [rad] largest joint step between checked configurations of a result
SEARCH_RESOLUTION = 0.04  # [rad] the same during a search by a planner that is not anytime
# (0.02 took a third longer on MotionBenchMaker: benchmarks/bench_mbm.py --search-resolution)
ROPE_DELTA = 0.25  # [rad] spacing of the states the rope shortcut tries to connect
LIMIT_TOLERANCE = 1e-6  # [rad] outside the joint limits by at most this: clipped, not refused
MIN_RETRY_TIME = 0.1  # [s] a search at the fine resolution gets at least this, over budget


class MotionStatus(str, Enum):
    """Outcome of a motion query."""

    SOLVED = "solved"
    START_INVALID = "start_invalid"  # the start configuration collides
    GOAL_INVALID = "goal_invalid"  # the goal configuration collides
    NO_PATH = "no_path"  # no exact solution within the budget


class MotionResult(NamedTuple):
    """Result of :meth:`MotionPlanner.plan`.

    Attributes:
        status: SOLVED, or why not.
        path: (K, 7) waypoints [rad], K >= 2, start to goal; None unless SOLVED.
        length_raw: joint-space length of the path as found [rad] (nan unless SOLVED).
        length: joint-space length of ``path``, after shortening if any [rad] (nan unless
            SOLVED).
        time: wall time of the query [s].
        checks: configurations checked (by the sphere model or the world's exact check; a
            clearance evaluation, which clears the steps after it too, counts once).
        planner: the planner's name (also when the straight line did it).
        straight_line: whether ``path`` is the straight line from start to goal.
        detail: what OMPL said ("Exact solution", "Timeout", ...), "" when not asked.
        exact_checks: of ``checks``, those the world's exact check made (the sphere model
            could not clear them).
    """

    status: MotionStatus
    path: np.ndarray | None
    length_raw: float
    length: float
    time: float
    checks: int
    planner: str
    straight_line: bool
    detail: str = ""
    exact_checks: int = 0

    def __bool__(self) -> bool:
        """Whether a path was found."""
        return self.status is MotionStatus.SOLVED


@functools.cache
def _ompl() -> tuple[ModuleType, ModuleType, ModuleType]:
    """OMPL's base, geometric and util modules, imported once, Info lines silenced."""
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import util as ou

    ou.setLogLevel(ou.LogLevel.LOG_WARN)
    return ob, og, ou


class MotionPlanner:
    """Plans collision-free joint paths for the arm in a planning world.

    Args:
        world: the planning world; its current block poses are the obstacles.
        resolution: largest joint step between checked configurations of a returned path,
            and in :meth:`still_valid` [rad].
        search_resolution: the same in a first, cheaper search [rad]; at least ``resolution``.
        seed: seed of the random numbers (see the module docstring for what repeats).
        spheres: clear configurations with the sphere model first, where the world can
            describe itself as primitives (the answers stay the exact check's).
        step: the compiled search's extension step [rad] (None: the planner's own).
    """

    def __init__(
        self,
        world: PlanningWorld,
        *,
        resolution: float = RESOLUTION,
        search_resolution: float = SEARCH_RESOLUTION,
        seed: int = 0,
        spheres: bool = True,
        step: float | None = None,
    ) -> None:
        for name, value in (("resolution", resolution), ("search_resolution", search_resolution)):
            if not value > 0:
                raise MmrfError(f"{name} must be > 0 rad, got {value}")
        self.world = world
        self.resolution = float(resolution)
        self.search_resolution = max(float(search_resolution), self.resolution)
        self.seed = int(seed)
        self.spheres = bool(spheres)
        self.step = step
        self._queries = 0

    def plan(
        self,
        q_start: Sequence[float],
        q_goal: Sequence[float],
        *,
        held: Grasp | None = None,
        allowed: Collection[str] = (),
        planner: str = DEFAULT_PLANNER,
        budget: float = 1.0,
        shorten: bool = True,
    ) -> MotionResult:
        """A collision-free joint path from ``q_start`` to ``q_goal``.

        Args:
            q_start, q_goal: (7,) configurations within the joint limits [rad].
            held: the block carried all along and how it sits in the gripper, or None.
            allowed: blocks the robot may touch (e.g. the one about to be grasped).
            planner: a name in :data:`PLANNERS`.
            budget: search time [s], > 0; shortening adds a few to tens of ms, a (rare) second
                search at the fine resolution at least 0.1 s.
            shorten: rope-shorten a searched path (False: the path as the planner found it,
                checked at ``resolution`` all the same; ``length`` then equals ``length_raw``).

        Returns:
            A MotionResult (a colliding start or goal and a failed search are statuses).

        Raises:
            MmrfError: a bad configuration (size, not finite, outside the limits) or budget;
                UnknownNameError for an unknown planner or held block.
        """
        a, b = self._config(q_start, "q_start"), self._config(q_goal, "q_goal")
        if planner not in PLANNERS:
            raise UnknownNameError("planner", planner, PLANNERS)
        if not budget > 0:
            raise MmrfError(f"budget must be > 0 s, got {budget}")
        self._queries += 1
        t0 = time.perf_counter()
        checker = QueryChecker(self.world, held, allowed, self.spheres)
        spec = PLANNERS[planner]
        status, path, raw, detail = self._plan(a, b, checker, spec, t0 + budget, shorten)
        lengths = [path_length(p) if p is not None else math.nan for p in (raw, path)]
        straight = status is MotionStatus.SOLVED and not detail
        dt = time.perf_counter() - t0
        checks = checker.count + checker.compiled
        return MotionResult(
            status, path, *lengths, dt, checks, planner, straight, detail, checker.exact_count
        )

    def still_valid(
        self, path: PathLike, *, held: Grasp | None = None, allowed: Collection[str] = ()
    ) -> bool:
        """Whether a (K, 7) path [rad] is free in the world as it is now (``interpolate`` at
        ``resolution``, coarse to fine, so an obstacle across it shows after a few checks)."""
        checker = QueryChecker(self.world, held, allowed, self.spheres)
        return checker.dense(self._path(path), self.resolution)

    def sweep(self, path: PathLike, *, held: Grasp | None = None) -> np.ndarray:
        """Boxes that hold everything the arm (and ``held``) sweeps along a (K, 7) path [rad]:
        (L, 2, 3) [m], one per link (:func:`~mmrf_cli.motion.path_sampling.swept_boxes`, at
        ``resolution``)."""
        return swept_boxes(self.world, self._path(path), held, self.resolution)

    def shorten(
        self,
        path: PathLike,
        *,
        held: Grasp | None = None,
        allowed: Collection[str] = (),
        budget: float = 0.05,
    ) -> np.ndarray:
        """A shorter valid path with the same ends, or ``path`` itself: anytime improvement.

        The rope shortcut, then random shortcuts between two points of the path until
        ``budget`` [s] is spent, every new segment checked at ``resolution``. A path that is
        not valid comes back unchanged; ``held`` and ``allowed`` as in :meth:`plan`.
        """
        p = self._path(path)
        if not budget > 0:
            raise MmrfError(f"budget must be > 0 s, got {budget}")
        self._queries += 1
        deadline = time.perf_counter() + budget
        checker = QueryChecker(self.world, held, allowed, self.spheres)
        rope = self._rope(p, checker)
        if rope is None:
            return p
        rng = np.random.default_rng([self.seed, self._queries])
        while time.perf_counter() < deadline and len(rope) > 2:
            rope = self._shortcut(rope, checker, rng)
        return rope if path_length(rope) < path_length(p) else p

    # ----- private --------------------------------------------------------------------------
    def _plan(
        self,
        a: np.ndarray,
        b: np.ndarray,
        checker: QueryChecker,
        spec: PlannerSpec,
        deadline: float,
        shorten: bool = True,
    ) -> tuple[MotionStatus, np.ndarray | None, np.ndarray | None, str]:
        """(status, path, path as found, OMPL's word: "" for the straight line) of a query."""
        if not checker(a.tolist()):
            return MotionStatus.START_INVALID, None, None, ""
        if not checker(b.tolist()):
            return MotionStatus.GOAL_INVALID, None, None, ""
        line = np.vstack([a, b])
        if checker.dense(line, self.resolution, first=False):
            return MotionStatus.SOLVED, line, line, ""
        resolutions = [self.resolution]
        if not spec.anytime and self.search_resolution > self.resolution:
            resolutions.insert(0, self.search_resolution)
        detail = ""
        if spec.compiled and checker.fast is not None:
            path, raw, detail = self._compiled(a, b, checker, spec, resolutions, deadline, shorten)
            if path is not None:
                return MotionStatus.SOLVED, path, raw, detail
            if detail != UNCLEARED:
                return MotionStatus.NO_PATH, None, None, detail
            # An end the model cannot clear: OMPL's search, the exact check deciding.
        for attempt, res in enumerate(resolutions):
            remaining = deadline - time.perf_counter()
            remaining = max(remaining, MIN_RETRY_TIME) if attempt else remaining
            if remaining <= 0:
                break
            raw, detail = self._search(line, checker, spec, res, remaining)
            if raw is None:
                break
            short = self._rope(raw, checker) if shorten else None
            if short is not None:
                return MotionStatus.SOLVED, short, raw, detail
            if checker.dense(raw, self.resolution, first=False):
                return MotionStatus.SOLVED, raw, raw, detail
            detail = "the path found touches an obstacle between the search's checks"
        return MotionStatus.NO_PATH, None, None, detail

    def _compiled(
        self,
        a: np.ndarray,
        b: np.ndarray,
        checker: QueryChecker,
        spec: PlannerSpec,
        resolutions: list[float],
        deadline: float,
        shorten: bool,
    ) -> tuple[np.ndarray | None, np.ndarray | None, str]:
        """The compiled search on the sphere model (:class:`SphereSearch`)."""
        scene = checker.scene
        seed = int(np.random.SeedSequence([self.seed, self._queries]).generate_state(1)[0])
        search = SphereSearch(
            scene.packed, scene.finger, scene.held, checker.exact, checker.dense,
            self.step or spec.range or 1.0, seed % (2**31 - 1),
        )
        try:
            return search.plan(a, b, resolutions, deadline, shorten)
        finally:
            checker.compiled += int(search.tally[0])

    def _search(
        self, ends: np.ndarray, checker: QueryChecker, spec: PlannerSpec, res: float, budget: float
    ) -> tuple[np.ndarray | None, str]:
        """Runs the OMPL planner from ends[0] to ends[1] for at most ``budget`` [s], motions
        checked as :func:`interpolate` cuts them at ``res``: (exact path or None, status)."""
        ob, og, ou = _ompl()
        self._reseed(ou, res)
        space, bounds = ob.RealVectorStateSpace(7), ob.RealVectorBounds(7)
        bounds.low, bounds.high = Q_LOWER.tolist(), Q_UPPER.tolist()
        space.setBounds(bounds)
        si = ob.SpaceInformation(space)
        si.setStateValidityChecker(lambda s: checker([s[i] for i in range(7)]))
        # Some planners size their steps by OMPL's own resolution: a fraction of the extent.
        si.setStateValidityCheckingResolution(res / space.getMaximumExtent())
        si.setMotionValidator(motion_validator(ob, si, checker, res))
        si.setup()
        ss = og.SimpleSetup(si)
        start, goal = space.allocState(), space.allocState()
        start[0:7], goal[0:7] = ends.tolist()
        ss.setStartAndGoalStates(start, goal)
        planner = getattr(og, spec.ompl_class)(si)
        if spec.range is not None:
            planner.setRange(spec.range)
        ss.setPlanner(planner)
        status = ss.solve(budget)
        if status.getStatus() != ob.PlannerStatus.PlannerStatusType.EXACT_SOLUTION:
            return None, status.asString()
        states = ss.getSolutionPath().getStates()
        return np.array([[s[i] for i in range(7)] for s in states]), status.asString()

    def _rope(self, path: np.ndarray, checker: QueryChecker) -> np.ndarray | None:
        """Rope shortcut: states every ROPE_DELTA along the path, each connected to the
        farthest later one it reaches, forwards and then backwards; every connection is
        checked at ``resolution``. None when a stretch of the path itself collides there."""
        best, p, res = None, path, self.resolution
        for backwards in (False, True):
            nodes, keep = interpolate(p, ROPE_DELTA), [0]
            while keep[-1] < len(nodes) - 1:
                i = keep[-1]
                far = range(len(nodes) - 1, i, -1)
                j = next((j for j in far if checker.dense(nodes[[i, j]], res, first=False)), None)
                if j is None:
                    return best
                keep.append(j)
            p = nodes[keep][::-1]
            best = p if backwards else p[::-1]
        return best

    def _shortcut(
        self, path: np.ndarray, checker: QueryChecker, rng: np.random.Generator
    ) -> np.ndarray:
        """One random shortcut: two points of the path joined straight, if that is free."""
        cum = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])
        at = np.sort(rng.uniform(0.0, cum[-1], 2))
        (i, j) = np.clip(np.searchsorted(cum, at, side="right") - 1, 0, len(path) - 2)
        if i == j:
            return path
        t = ((at - cum[[i, j]]) / np.maximum(cum[[i + 1, j + 1]] - cum[[i, j]], 1e-12))[:, None]
        cut = path[[i, j]] + (path[[i + 1, j + 1]] - path[[i, j]]) * t
        new = np.vstack([path[: i + 1], cut, path[j + 1 :]])
        if path_length(new) >= cum[-1] - 1e-9:
            return path
        # What is left of the two cut segments is checked too: its checks move.
        return new if checker.dense(new[i : i + 4], self.resolution, first=False) else path

    def _reseed(self, ou: ModuleType, res: float) -> None:
        """Reseeds OMPL from (seed, query, resolution), quietly: OMPL logs an error when
        reseeded after its first number, yet generators made afterwards repeat (measured)."""
        key = [self.seed, self._queries, round(res * 1e6)]
        seed = np.random.SeedSequence(key).generate_state(1)[0]
        level = ou.getLogLevel()
        ou.setLogLevel(ou.LogLevel.LOG_NONE)
        try:
            ou.RNG.setSeed(int(seed) % (2**31 - 2) + 1)  # OMPL refuses 0
        finally:
            ou.setLogLevel(level)

    def _config(self, q: Sequence[float], what: str) -> np.ndarray:
        v = np.asarray(q, dtype=float)
        if v.shape != (7,):
            raise MmrfError(f"{what} must have 7 joint angles, got shape {v.shape}")
        if not np.all(np.isfinite(v)):
            raise MmrfError(f"{what} must be finite, got {v.tolist()}")
        out = (v < Q_LOWER - LIMIT_TOLERANCE) | (v > Q_UPPER + LIMIT_TOLERANCE)
        if out.any():
            j = int(np.flatnonzero(out)[0])
            raise MmrfError(
                f"{what} joint {j + 1} = {v[j]:.4f} rad is outside its limits "
                f"[{Q_LOWER[j]:.4f}, {Q_UPPER[j]:.4f}]"
            )
        return np.clip(v, Q_LOWER, Q_UPPER)

    @staticmethod
    def _path(path: PathLike) -> np.ndarray:
        p = np.asarray(path, dtype=float)
        if p.ndim != 2 or p.shape[1] != 7 or len(p) < 2 or not np.all(np.isfinite(p)):
            raise MmrfError(f"a path must be a finite (K, 7) array, K >= 2; got shape {p.shape}")
        return p
