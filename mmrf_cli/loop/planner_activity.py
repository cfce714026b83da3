"""The Subtask Planner as an activity of its own beside the Robot Controller (paper,
Algorithm 2's ``while True`` loop), on the simulated clock.

The planner always works on the newest input it was given: the actual plan P_a and the state
it starts from (chi_curr while the robot waits; the expected end of the running subtask, with
the blocks as measured, while it moves). A cycle is computed when it begins, but its verdict is
known only once its price (:meth:`~mmrf_cli.loop.clock.ThinkingClock.cycle`) has elapsed on the
planner's own timeline; the robot's timeline is charged only while it waits for a verdict. An
input that matches the last verified one within the verdict tolerances
(:mod:`mmrf_cli.skills.binding`) costs nothing: the planner is idle, or takes the anytime step
(:meth:`~mmrf_cli.components.subtask_planner.SubtaskPlanner.improve`: shorter paths, and the
boxes around what each motion sweeps) once per verified plan.
An infeasible verdict is verified again every ``recheck`` seconds: the samplers may find
params the last cycle did not.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import NamedTuple

from mmrf_cli.components.subtask_planner import CycleResult, SubtaskPlanner
from mmrf_cli.core.subtask import PlanState, Subtask
from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.plan_memory import PlanMemory, Slot
from mmrf_cli.skills.verdict_reuse import SAME_Q, SAME_TURN, moved_obstacles, obstacles_clear
from mmrf_cli.skills.work import Work


class Verdict(NamedTuple):
    """A cycle of the planner on its timeline.

    Attributes:
        result: the cycle.
        refs: the P_a it verified, by the places of its subtasks in P_n.
        sources: that P_a's subtasks as P_n has them.
        start: the state it started from.
        begun: when it began [s, simulated].
        ready: when its whole verdict is known [s].
        first_ready: when the verdict on its first subtask is known [s].
        improved: it is the anytime step over a verified plan.
    """

    result: CycleResult
    refs: tuple[Slot, ...]
    sources: tuple[Subtask, ...]
    start: PlanState
    begun: float
    ready: float
    first_ready: float
    improved: bool = False


@dataclass
class _Input:
    actual: tuple[Subtask, ...]
    refs: tuple[Slot, ...]
    start: PlanState
    since: float


class PlannerActivity:
    """Runs Subtask Planner cycles on the planner's own simulated timeline.

    Args:
        planner: the Subtask Planner.
        clock: prices each cycle.
        optimize: take the anytime step once per verified plan.
        recheck: how often an infeasible verdict is verified again [s].
    """

    def __init__(
        self, planner: SubtaskPlanner, clock: ThinkingClock, *, optimize: bool, recheck: float
    ) -> None:
        self.planner = planner
        self.clock = clock
        self.optimize = optimize
        self.recheck = recheck
        self.same_pose = planner.binder.same_pose
        self.memory = PlanMemory()
        self.latest: Verdict | None = None  # the newest verdict known
        self.running: Verdict | None = None  # begun, not known yet
        self._input: _Input | None = None
        # (verdict, input, whether the verdict is stale for it): asked every physics step,
        # answered once per pair.
        self._stale: tuple[Verdict | None, _Input, bool] | None = None
        self._free_at = 0.0
        self.cycles = 0  # cycles begun (verifications and anytime steps)
        self.busy = 0.0  # simulated seconds the planner worked [s]
        self.work = Work()  # all it did, workers included

    def reset(self, nominal: tuple[Subtask, ...], now: float) -> None:
        """A new nominal plan: what the planner remembers and was doing is dropped."""
        self.memory = PlanMemory(nominal)
        self.latest = self.running = self._input = None
        self._free_at = now

    def want(self, actual: tuple[Subtask, ...], start: PlanState, now: float) -> None:
        """The newest input: verify ``actual`` from ``start`` (as of ``now`` [s])."""
        refs = self.memory.slots(actual)
        if self._input is None or not self._same(self._input.refs, self._input.start, refs, start):
            self._input = _Input(tuple(actual), refs, start, now)
            run = self.running
            if run is not None and run.improved and run.begun <= now:
                # The anytime step gives way to the new input: what it did so far is lost.
                self.running = None
                self._free_at = now
        self.poll(now)

    def poll(self, now: float) -> None:
        """Advances the planner's timeline to ``now``: cycles end, the next ones begin."""
        while True:
            if self.running is not None:
                if self.running.ready > now:
                    return
                self._finish(self.running)
            nxt = self._next(now)
            if nxt is None:
                return
            self.running = nxt

    def usable(
        self, actual: tuple[Subtask, ...], current: PlanState, now: float, *, prefix: bool
    ) -> CycleResult | None:
        """The verdict the robot may act on now, or None (it has to wait).

        Args:
            actual: P_a now.
            current: chi_curr.
            now: the time [s].
            prefix: the first subtask may start once its own motion is verified (False: once
                a cycle over all of P_a has passed from a state that still holds, the paper).
        """
        self.poll(now)
        refs, done, run = self.memory.slots(actual), self.latest, self.running
        if done is not None and self._same(done.refs, done.start, refs, current):
            return done.result
        if (
            prefix
            and run is not None
            and run.first_ready <= now
            and run.result.plan
            and self._same(run.refs, run.start, refs, current)
        ):
            return run.result
        return None

    def blocking(self, chain: tuple[Subtask, ...], start: PlanState) -> CycleResult:
        """A cycle the robot waits for, run now (RC and RLDS plan each motion so)."""
        result = self.planner.cycle(chain, start)
        self._count(result)
        return result

    def blocking_improve(self, verified: CycleResult) -> CycleResult:
        """The anytime step over a feasible cycle, the robot waiting for it."""
        result = self.planner.improve(verified, sweep=False)
        self._count(result)
        return result

    @property
    def next_ready(self) -> float | None:
        """When the running cycle's verdict will be known [s], or None when idle."""
        return None if self.running is None else self.running.ready

    # -- the planner's timeline ----------------------------------------------------------------

    def _next(self, now: float) -> Verdict | None:
        wanted, done = self._input, self.latest
        if wanted is None:
            return None
        begin = max(self._free_at, wanted.since)
        if begin > now:
            return None
        memo = self._stale
        if memo is not None and memo[0] is done and memo[1] is wanted:
            stale = memo[2]
        else:
            stale = done is None or not self._same(done.refs, done.start, wanted.refs, wanted.start)
            self._stale = (done, wanted, stale)
        retry = done is not None and not done.result and now - done.ready >= self.recheck
        if stale or retry:
            if retry and not stale:
                begin = max(begin, done.ready + self.recheck)  # type: ignore[union-attr]
            result = self.planner.cycle(self.memory.chain(wanted.actual), wanted.start)
            return self._verdict(
                result, wanted.refs, wanted.actual, wanted.start, begin, improved=False
            )
        if done is not None and self.planner.can_improve(done.result):
            # One subtask at a time, so that newer input waits one small step at most.
            better = self.planner.improve(done.result, shorten=self.optimize, subtasks=1)
            # Still the verdict from where it was verified: only the paths improve.
            return self._verdict(
                better, done.refs, done.sources, done.start, begin, improved=True
            )
        return None

    def _verdict(
        self,
        result: CycleResult,
        refs: tuple[Slot, ...],
        sources: tuple[Subtask, ...],
        start: PlanState,
        begin: float,
        *,
        improved: bool,
    ) -> Verdict:
        price = self._count(result)
        first = price
        if result.progress:
            first = min(price, self.clock.work(result.progress[0]))
        return Verdict(result, refs, sources, start, begin, begin + price, begin + first, improved)

    def _count(self, result: CycleResult) -> float:
        """Adds a cycle to the planner's record; its price [s]."""
        price = self.clock.cycle(result)
        self.work = sum(result.parallel, self.work + result.work)
        self.busy += price
        self.cycles += 1
        return price

    def _finish(self, verdict: Verdict) -> None:
        self.running = None
        self._free_at = verdict.ready
        self.latest = verdict
        self.memory.put(verdict.sources, verdict.result.plan)

    def _same(
        self,
        refs: tuple[Slot, ...],
        verified_from: PlanState,
        other: tuple[Slot, ...],
        now: PlanState,
    ) -> bool:
        """Whether P_a ``other`` from ``now`` is P_a ``refs`` from ``verified_from``, within
        the verdict tolerances, or but for obstacles that moved clear of every motion of the
        newest feasible verdict on it (a hand moving about elsewhere changes no verdict)."""
        if refs != other:
            return False
        if verified_from.same_as(now, self.same_pose, SAME_Q, SAME_TURN):
            return True
        done = self.latest
        if done is None or not done.result or done.refs != refs:
            return False
        gone = moved_obstacles(verified_from, now, self.same_pose)
        if not gone:
            return False
        moved = {n: now.obstacles[n] for n in gone}
        shifted = replace(verified_from, obstacles={**verified_from.obstacles, **moved})
        return shifted.same_as(now, self.same_pose, SAME_Q, SAME_TURN) and obstacles_clear(
            self.planner.scenario, (st.motion for st in done.result.plan), moved
        )

