"""Subtask Planner (paper, Section III-C and Algorithm 2): motion-level verification of P_a.

Each cycle walks the actual plan in order: the start state of a subtask is the end state of the
one before (the first starts at chi_curr); its target comes from its object-centric params and
its start state; its previous params are kept unless they now collide, then they are resampled;
its previous path is kept while it is still valid, and shortened a little more every cycle
(anytime, like AnytimeRRT); the first subtask infeasible at motion level ends the cycle and is
reported, for the TAMP Solver.

Since every subtask's end state follows from its target alone (pi_n does not change it), all
start states are known once the targets are: the motions can then be planned in parallel
worker processes, each with a planning world of its own (``workers``).
"""

from __future__ import annotations

import atexit
import multiprocessing
import time
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, replace
from enum import Enum
from typing import TYPE_CHECKING

import numpy as np

from mmrf_cli.core.closing import Closing
from mmrf_cli.core.subtask import Motion, PlanState, Segment, Subtask
from mmrf_cli.errors import MmrfError
from mmrf_cli.motion.motion_planner import MotionPlanner
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.skills.binding import Binder, BindFailure, Binding
from mmrf_cli.skills.registry import skill_of
from mmrf_cli.skills.skill_result import SkillResult, Target
from mmrf_cli.skills.skill_set import Skills

if TYPE_CHECKING:
    from mmrf_cli.scenario import Scenario

#: Time spent shortening each kept path per cycle [s].
SHORTEN_BUDGET = 0.005


class CycleStatus(str, Enum):
    """Verdict of one planning cycle."""

    FEASIBLE = "feasible"  # every subtask of P_a has a motion
    INFEASIBLE = "infeasible"  # the subtask at ``infeasible`` has none


@dataclass(frozen=True, eq=False)
class CycleResult:
    """One cycle of the Subtask Planner.

    Attributes:
        status: the verdict.
        plan: P_a with params, motions and end states (the feasible prefix when INFEASIBLE);
            feed it back as the next cycle's input so its params and paths are kept.
        infeasible: index in P_a of the first subtask infeasible at motion level, or None.
        reason: why that subtask is infeasible.
        obstructing: blocks found in its way, if any.
        time: wall time of the cycle [s].
        reused_params: params kept from the previous cycle.
        reused_motions: motions kept from the previous cycle.
        shortened: joint-space length the anytime step removed this cycle [rad].
    """

    status: CycleStatus
    plan: tuple[Subtask, ...]
    infeasible: int | None = None
    reason: str = ""
    obstructing: tuple[str, ...] = ()
    time: float = 0.0
    reused_params: int = 0
    reused_motions: int = 0
    shortened: float = 0.0

    def __bool__(self) -> bool:
        """Whether the whole actual plan is feasible at motion level."""
        return self.status is CycleStatus.FEASIBLE


class SubtaskPlanner(Closing):
    """Verifies and optimizes the actual plan's motions, cycle after cycle.

    Args:
        scenario: the scene's geometry.
        world: the planning world of this process.
        seed: seed of the samplers and motion planners.
        planner: OMPL planner name.
        budget: time budget of one motion [s].
        optimize: shorten kept paths every cycle (the paper's online optimization).
        workers: worker processes for the motions (0: plan them here, in order).
    """

    def __init__(
        self,
        scenario: Scenario,
        world: PlanningWorld,
        *,
        seed: int = 0,
        planner: str = "rrtconnect",
        budget: float = 1.0,
        optimize: bool = True,
        workers: int = 0,
    ) -> None:
        if workers < 0:
            raise MmrfError(f"workers must be >= 0, got {workers}")
        self.scenario = scenario
        self.world = world
        self.optimize = optimize
        self.workers = workers
        self.motion_planner = MotionPlanner(world, seed=seed)
        self.skills = Skills(scenario, world, self.motion_planner, planner=planner, budget=budget)
        self.binder = Binder(scenario, self.skills, np.random.default_rng(seed))
        self._pool: ProcessPoolExecutor | None = None
        self._saved = 0.0  # length the workers' anytime step removed this cycle [rad]
        if workers:
            self._pool = ProcessPoolExecutor(
                workers,
                mp_context=multiprocessing.get_context("spawn"),
                initializer=_init_worker,
                initargs=(scenario, seed, planner, budget),
            )

    def cycle(
        self, actual: Sequence[Subtask], current: PlanState, *, budget: float = 10.0
    ) -> CycleResult:
        """One pass of Algorithm 2 over the actual plan.

        Args:
            actual: P_a, each subtask with its params (and its motion from the last cycle).
            current: chi_curr, the start of the first subtask.
            budget: wall-clock limit of the cycle [s].

        Returns:
            The verdict with the updated plan.
        """
        if not budget > 0:
            raise MmrfError(f"budget must be > 0 s, got {budget!r}")
        t0 = time.perf_counter()
        self._saved = 0.0
        chain = tuple(actual)
        if not chain:
            return CycleResult(CycleStatus.FEASIBLE, (), time=0.0)
        deadline = t0 + budget
        if self._pool is None:
            bound = self.binder.bind(chain, current, chain, deadline)
        else:
            bound = self._bind_parallel(chain, current, deadline)
        if isinstance(bound, BindFailure):
            return CycleResult(
                CycleStatus.INFEASIBLE,
                (),
                bound.index,
                bound.reason,
                bound.obstructing,
                time.perf_counter() - t0,
            )
        plan, shortened = bound.plan, self._saved
        if self.optimize and self._pool is None:
            plan, shortened = self._shorten(plan, current)
        return CycleResult(
            CycleStatus.FEASIBLE,
            plan,
            time=time.perf_counter() - t0,
            reused_params=bound.reused_params,
            reused_motions=bound.reused_motions,
            shortened=shortened,
        )

    def _bind_parallel(
        self, chain: tuple[Subtask, ...], current: PlanState, deadline: float
    ) -> Binding | BindFailure:
        """Targets here, in order; motions in the workers, all at once."""
        assert self._pool is not None
        targets = self.binder.bind(chain, current, chain, deadline, motions=False)
        if isinstance(targets, BindFailure):
            return targets
        starts = [current, *(st.end for st in targets.plan[:-1])]
        jobs = [
            (st, start, target, prior.motion, self.optimize)
            for st, start, target, prior in zip(
                targets.plan, starts, targets.targets, chain, strict=True
            )
        ]
        results: list[tuple[SkillResult, float]] = list(self._pool.map(_worker_motion, jobs))
        out = []
        for i, (st, (result, _)) in enumerate(zip(targets.plan, results, strict=True)):
            if not result:
                return BindFailure(i, result.reason, result.obstructing, status=result.status)
            out.append(replace(st, motion=result.motion))
        reused = sum(r.reused for r, _ in results)
        self._saved = sum(gain for _, gain in results)
        return Binding(tuple(out), targets.targets, targets.reused_params, reused)

    def _shorten(
        self, plan: tuple[Subtask, ...], current: PlanState
    ) -> tuple[tuple[Subtask, ...], float]:
        """The anytime step over the whole plan, here in this process."""
        out, saved = [], 0.0
        starts = [current, *(st.end for st in plan[:-1])]
        for st, start in zip(plan, starts, strict=True):
            motion, gain = _anytime(self.skills, st, start, st.motion)
            out.append(replace(st, motion=motion))
            saved += gain
        return tuple(out), saved

    def close(self) -> None:
        """Stops the worker processes."""
        if self._pool is not None:
            self._pool.shutdown(cancel_futures=True)
            self._pool = None


# -- worker processes ----------------------------------------------------------------------

_WORKER: dict[str, object] = {}


def _init_worker(scenario: Scenario, seed: int, planner: str, budget: float) -> None:
    world = PlanningWorld(scenario, seed=seed)
    motion = MotionPlanner(world, seed=seed)
    _WORKER["world"] = world
    _WORKER["skills"] = Skills(scenario, world, motion, planner=planner, budget=budget)
    # OMPL objects alive at interpreter exit make nanobind complain: drop them first.
    atexit.register(_WORKER.clear)


def _worker_motion(
    job: tuple[Subtask, PlanState, Target, Motion | None, bool],
) -> tuple[SkillResult, float]:
    subtask, start, target, previous, optimize = job
    skills = _WORKER["skills"]
    assert isinstance(skills, Skills)
    result = skills.motion(subtask, start, target, previous)
    if not (optimize and result and result.reused):
        return result, 0.0
    motion, gain = _anytime(skills, subtask, start, result.motion)
    return replace(result, motion=motion), gain


def _anytime(
    skills: Skills, st: Subtask, start: PlanState, motion: Motion | None
) -> tuple[Motion | None, float]:
    """A kept transit path shortened a little more (never made invalid); the length saved."""
    if motion is None or not skill_of(st).transit or len(motion.segments) != 1:
        return motion, 0.0
    seg = motion.segments[0]
    if len(seg.path) <= 2:
        return motion, 0.0  # a straight line is as short as it gets
    skills.set_scene(start)
    shorter = skills.motion_planner.shorten(seg.path, held=seg.held, budget=SHORTEN_BUDGET)
    gain = seg.length - Segment(shorter).length
    if gain <= 1e-9:
        return motion, 0.0
    return Motion((replace(seg, path=shorter),), motion.planning_time), gain
