"""Subtask Planner (paper, Section III-C and Algorithm 2): motion-level verification of P_a.

Each cycle walks the actual plan in order: the start state of a subtask is the end state of the
one before (the first starts at chi_curr); its target comes from its object-centric params and
its start state; its previous params are kept unless they now collide, then they are resampled;
the first subtask infeasible at motion level ends the cycle and is reported, for the TAMP Solver.

Verification is incremental. A subtask whose params are unchanged and whose start state is its
last verified start within the tolerances of :mod:`mmrf_cli.skills.binding` keeps its verdict
without any geometry computed; otherwise its target is computed again and its kept path is
first checked again against the new scene (re-aimed at new ends), and searched again only when
that check fails. :meth:`SubtaskPlanner.improve` is the anytime step apart: kept paths
shortened a little more, once a plan is verified (like AnytimeRRT).

Since every subtask's end state follows from its target alone (pi_n does not change it), all
start states are known once the targets are: the motions can then be planned in parallel
worker processes, each with a planning world of its own (``workers``,
:mod:`mmrf_cli.components.planner_pool`).
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from enum import Enum
from typing import TYPE_CHECKING

import numpy as np

from mmrf_cli.components.planner_pool import MotionJob, PlannerPool, anytime
from mmrf_cli.core.closing import Closing
from mmrf_cli.core.subtask import Motion, PlanState, Subtask
from mmrf_cli.errors import MmrfError
from mmrf_cli.motion.motion_planner import MotionPlanner
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.skills.binding import Binder, BindFailure, Binding
from mmrf_cli.skills.skill_result import Target
from mmrf_cli.skills.skill_set import Skills
from mmrf_cli.skills.work import Work

if TYPE_CHECKING:
    from mmrf_cli.scenario import Scenario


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
        kept: verdicts kept whole, with no geometry computed.
        shortened: joint-space length the anytime step removed [rad] (:meth:`improve`).
        work: the work done in this process, in order (all of it without workers).
        parallel: the work each worker process did, at once.
        progress: the work done here by the time each subtask of ``plan`` was verified,
            without workers (with workers, every subtask is verified when the cycle ends).
    """

    status: CycleStatus
    plan: tuple[Subtask, ...]
    infeasible: int | None = None
    reason: str = ""
    obstructing: tuple[str, ...] = ()
    time: float = 0.0
    reused_params: int = 0
    reused_motions: int = 0
    kept: int = 0
    shortened: float = 0.0
    work: Work = field(default_factory=Work)
    parallel: tuple[Work, ...] = ()
    progress: tuple[Work, ...] = ()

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
        workers: worker processes for the motions (0: plan them here, in order).
        raw_paths: transit paths as the OMPL planner found them, not rope-shortened.
    """

    def __init__(
        self,
        scenario: Scenario,
        world: PlanningWorld,
        *,
        seed: int = 0,
        planner: str = "rrtconnect",
        budget: float = 1.0,
        workers: int = 0,
        raw_paths: bool = False,
    ) -> None:
        if workers < 0:
            raise MmrfError(f"workers must be >= 0, got {workers}")
        self.scenario = scenario
        self.world = world
        self.workers = workers
        self.motion_planner = MotionPlanner(world, seed=seed)
        self.skills = Skills(
            scenario,
            world,
            self.motion_planner,
            planner=planner,
            budget=budget,
            shorten=not raw_paths,
        )
        self.binder = Binder(scenario, self.skills, np.random.default_rng(seed), backtracks=0)
        self._pool: PlannerPool | None = None
        if workers:
            self._pool = PlannerPool(
                scenario,
                seed=seed,
                planner=planner,
                budget=budget,
                workers=workers,
                shorten=not raw_paths,
            )

    def cycle(
        self, actual: Sequence[Subtask], current: PlanState, *, budget: float = 10.0
    ) -> CycleResult:
        """One pass of Algorithm 2 over the actual plan.

        Args:
            actual: P_a, each subtask with its params (and its motion, verified start and end
                from the last cycle: what is unchanged keeps its verdict).
            current: chi_curr, the start of the first subtask.
            budget: wall-clock limit of the cycle [s].

        Returns:
            The verdict with the updated plan, and the work it took.
        """
        if not budget > 0:
            raise MmrfError(f"budget must be > 0 s, got {budget!r}")
        t0 = time.perf_counter()
        chain = tuple(actual)
        if not chain:
            return CycleResult(CycleStatus.FEASIBLE, (), time=0.0)
        before = self.skills.meter.total
        deadline = t0 + budget
        parallel: tuple[Work, ...] = ()
        progress: tuple[Work, ...] = ()
        if self._pool is None:
            bound = self.binder.bind(chain, current, chain, deadline)
            if isinstance(bound, Binding):
                progress = tuple(w - before for w in bound.progress)
        else:
            bound, parallel = self._bind_parallel(chain, current, deadline)
        work = self.skills.meter.total - before
        if isinstance(bound, BindFailure):
            return CycleResult(
                CycleStatus.INFEASIBLE,
                bound.prefix,
                bound.index,
                bound.reason,
                bound.obstructing,
                time.perf_counter() - t0,
                work=work,
                parallel=parallel,
            )
        return CycleResult(
            CycleStatus.FEASIBLE,
            bound.plan,
            time=time.perf_counter() - t0,
            reused_params=bound.reused_params,
            reused_motions=bound.reused_motions,
            kept=sum(bound.kept),
            work=work,
            parallel=parallel,
            progress=progress,
        )

    def improve(
        self,
        verified: CycleResult,
        *,
        shorten: bool = True,
        sweep: bool = True,
        subtasks: int | None = None,
    ) -> CycleResult:
        """The anytime step over a feasible cycle's plan, here in this process: every kept
        transit path shortened a little more (never made invalid), and the boxes around what
        each motion sweeps computed where missing, so that a block that moves clear of them
        later leaves the verdict standing.

        Args:
            verified: a feasible cycle.
            shorten: shorten kept transit paths.
            sweep: compute the missing boxes.
            subtasks: improve this many subtasks at most (those with something to do, in
                order), so that the step can stop soon when newer work comes; None: all.

        Returns:
            The same verdict with the shorter paths, the length saved and the work it took.
        """
        if not verified:
            raise MmrfError("only a feasible cycle's plan can be improved")
        t0 = time.perf_counter()
        before = self.skills.meter.total
        out, saved, done = [], 0.0, 0
        for st in verified.plan:
            if subtasks is not None and done >= subtasks:
                out.append(st)
                continue
            motion, start = st.motion, st.start
            if motion is None or not _unswept(motion):
                out.append(st)  # improved already: its boxes are made
                continue
            if shorten and start is not None:
                motion, gain = anytime(self.skills, st, start, motion)
                saved += gain
            if sweep and motion is not None:
                motion = self.skills.sweep(motion)
            done += 1
            out.append(replace(st, motion=motion))
        return replace(
            verified,
            plan=tuple(out),
            time=time.perf_counter() - t0,
            shortened=saved,
            work=self.skills.meter.total - before,
            parallel=(),
            progress=(),
        )

    def can_improve(self, verified: CycleResult) -> bool:
        """Whether :meth:`improve` has anything to do on ``verified``: a motion new since the
        last step (each new path is shortened once and its boxes made)."""
        return bool(verified) and any(
            st.motion is not None and _unswept(st.motion) for st in verified.plan
        )

    def _bind_parallel(
        self, chain: tuple[Subtask, ...], current: PlanState, deadline: float
    ) -> tuple[Binding | BindFailure, tuple[Work, ...]]:
        """Targets here, in order; each motion not kept sent to a worker the moment its
        target is known; every answer gathered at the end."""
        pool = self._pool
        assert pool is not None
        tickets: dict[int, int] = {}

        def start_motion(i: int, st: Subtask, start: PlanState, target: Target) -> None:
            tickets[i] = pool.send(MotionJob(st, start, target, chain[i].motion))

        targets = self.binder.bind(
            chain, current, chain, deadline, motions=False, on_target=start_motion
        )
        answers, work = pool.gather()
        if isinstance(targets, BindFailure):
            return targets, work
        out = list(targets.plan)
        todo = [i for i, kept in enumerate(targets.kept) if not kept]
        for i in todo:
            result = answers[tickets[i]]  # the last one sent for i: its params are final
            if not result:
                prefix = tuple(out[:i])
                failure = BindFailure(
                    i, result.reason, result.obstructing, status=result.status, prefix=prefix
                )
                return failure, work
            out[i] = replace(out[i], motion=result.motion)
        reused = sum(targets.kept) + sum(answers[tickets[i]].reused for i in todo)
        binding = Binding(tuple(out), targets.targets, targets.reused_params, reused, targets.kept)
        return binding, work

    def close(self) -> None:
        """Stops the worker processes."""
        if self._pool is not None:
            self._pool.close()
            self._pool = None


def _unswept(motion: Motion) -> bool:
    return any(seg.sweep is None for seg in motion.segments)
