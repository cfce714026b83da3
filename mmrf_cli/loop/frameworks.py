"""The frameworks the paper compares (Section IV-C), and ablations: each a policy, the decisions
the shared loop (:class:`~mmrf_cli.loop.episode_loop.EpisodeLoop`) asks of it.

- which actual plan (:meth:`Framework.actual`): the Subtask Scheduler's, or (RC) P_n in order;
- when a subtask may start (:meth:`Framework.verdict`): once its motion is planned as it starts
  (RLDS, RC), or once the Subtask Planner has verified all of P_a beside execution (MMRF);
- what to do when stuck (:meth:`Framework.stuck`, :meth:`Framework.infeasible`): wait, then
  replan at TAMP level, or (RC) wait and try again;
- what to do after a run of a subtask (:meth:`Framework.after`): replan after repeated
  execution failures, or (RC) go on to the next subtask of P_n;
- what the Robot Controller does when a moving obstacle comes into a transit's way
  (:attr:`Framework.reroutes`): MMRF takes a detour while the arm moves, the others stop.

The TAMP Solver's trigger is the same for every framework that has one, as in the paper's
experiment setting (Section IV-B): it replans when the scheduler finds no actual plan for 20 s or
motion planning finds no path for 10 s (the scenario's ``limits``), so that sensor noise does not
cause a replan. For RLDS the motion planning is that of the subtask about to start.
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING, ClassVar

from mmrf_cli.loop.failure_streak import Escalation

if TYPE_CHECKING:
    from mmrf_cli.components.subtask_planner import CycleResult
    from mmrf_cli.core.predicates import Fact
    from mmrf_cli.core.subtask import PlanState, Subtask
    from mmrf_cli.loop.episode_loop import EpisodeLoop

#: How often an infeasible actual plan is verified again while the patience lasts [s].
RECHECK = 2.0


class Framework:
    """What the frameworks that replan at TAMP level decide alike; a subclass is a framework.

    Attributes:
        name: its registry key.
        summary: one line for help texts.
        optimize: the Subtask Planner's anytime step shortens kept paths (a rig option).
        raw_paths: searched transit paths are executed as found, not rope-shortened.
        eager: replan the moment motion planning fails, not after the planner's patience.
        follows_obstacles: a verdict that fell is verified again as soon as an obstacle has
            moved (not at the next recheck), and while an obstacle is about (a person's hand)
            the verified subtasks before an infeasible one start.
        reroutes: a transit the guard would stop for a moving obstacle takes a detour around
            its predicted volume (:mod:`mmrf_cli.skills.detour`); the others stop, and plan
            the subtask again once it restarts.
    """

    name: ClassVar[str]
    summary: ClassVar[str]
    optimize: ClassVar[bool] = False
    raw_paths: ClassVar[bool] = False
    eager: ClassVar[bool] = False
    follows_obstacles: ClassVar[bool] = False
    reroutes: ClassVar[bool] = False

    def actual(self, loop: EpisodeLoop, logic: frozenset[Fact]) -> tuple[Subtask, ...] | None:
        """P_a from L_curr: the Subtask Scheduler's (None: no plan from P_n reaches the goal)."""
        return loop.schedule(logic)

    def verdict(
        self, loop: EpisodeLoop, actual: tuple[Subtask, ...], current: PlanState
    ) -> CycleResult | None:
        """The motion-level verdict P_a's first subtask starts on, or None to look again."""
        raise NotImplementedError

    def beside(self, actual: tuple[Subtask, ...]) -> tuple[Subtask, ...]:
        """What the Subtask Planner verifies while P_a's first subtask runs."""
        return ()

    def stuck(self, loop: EpisodeLoop, waited: float) -> bool:
        """Whether to replan, the scheduler having found no actual plan for ``waited`` [s]."""
        return waited >= loop.limits.scheduler_patience

    def infeasible(self, loop: EpisodeLoop, waited: float) -> float | None:
        """P_a infeasible at motion level for ``waited`` [s]: how long to hold before looking
        again, or None to replan now. The scene may still change by itself (a person's hand
        going away), so it is looked at again now and then while the patience lasts."""
        patience = loop.limits.planner_patience
        if waited >= (0.0 if self.eager else patience):
            return None
        return min(RECHECK, patience - waited)

    def after(
        self, loop: EpisodeLoop, done: Subtask, actual: tuple[Subtask, ...], step: Escalation
    ) -> bool:
        """After ``done`` ran: replan when its failures call for it; False if the run ended."""
        if step is Escalation.REPLAN:
            loop.log.log("tamp", f"{loop.failure(done)}: replanning")
            return loop.replan(*loop.rig.measure(), actual)
        return True


class RLDS(Framework):
    """RLDS with the TAMP Solver: the Subtask Scheduler and TAMP replanning; each subtask's
    motion planned once, when it starts, the robot waiting, with no later optimization.

    Attributes:
        keep_motions: the motion a starting subtask already has (the TAMP Solver's, or its last
            attempt's) is re-verified from the current state and kept while it holds.
        improve: the motion planned at the start is shortened once more before it runs.
    """

    name = "rlds"
    summary = "RLDS + TAMP Solver: scheduler, each motion planned once when its subtask starts"
    keep_motions: ClassVar[bool] = False
    improve: ClassVar[bool] = False

    def verdict(
        self, loop: EpisodeLoop, actual: tuple[Subtask, ...], current: PlanState
    ) -> CycleResult:
        """The first subtask's motion planned afresh (or re-verified), the robot waiting."""
        activity, clock = loop.rig.activity, loop.rig.clock
        first = loop.memory.get(actual[0])
        if not self.keep_motions:
            first = replace(first, motion=None, start=None)
        cycle = activity.blocking((first,), current)
        loop.pacer.pause(clock.cycle(cycle))
        if cycle and self.improve:
            cycle = activity.blocking_improve(cycle)
            loop.pacer.pause(clock.cycle(cycle))
        loop.memory.put(actual[:1], cycle.plan)
        loop.show(cycle)
        return cycle


class RC(RLDS):
    """Reactive Control: P_n in order, no scheduler and no TAMP replanning; the next subtask
    when its L_P holds, else the current one again; each motion planned when it starts."""

    name = "rc"
    summary = "Reactive Control: the nominal plan in order, no scheduler, no TAMP replanning"

    def __init__(self) -> None:
        self.next = 0  # the subtask of P_n to run next

    def actual(self, loop: EpisodeLoop, logic: frozenset[Fact]) -> tuple[Subtask, ...]:
        return loop.nominal[self.next :]

    def stuck(self, loop: EpisodeLoop, waited: float) -> bool:
        return False

    def infeasible(self, loop: EpisodeLoop, waited: float) -> float:
        return RECHECK  # plan it, and try again

    def after(
        self, loop: EpisodeLoop, done: Subtask, actual: tuple[Subtask, ...], step: Escalation
    ) -> bool:
        outcome = loop.rig.controller.result
        nxt = self.next + 1
        if outcome and nxt < len(loop.nominal):
            _, logic = loop.rig.measure()
            if loop.nominal[nxt].pre <= logic:
                self.next = nxt
            else:
                loop.log.log("logic", f"{loop.nominal[nxt]}: L_P does not hold; {done} again")
        elif outcome:
            self.next = nxt  # the plan is through; the goal check decides
        return True


class MMRF(Framework):
    """MMRF: the Subtask Scheduler, and the Subtask Planner verifying the whole P_a every cycle
    beside execution, optimizing; a subtask starts once a cycle over all of P_a has passed
    from a state that still holds (the paper's rule). Beyond the paper, it follows obstacles
    (:attr:`Framework.follows_obstacles`): the paper's rule would keep the arm still while a
    person's hand stands where a later subtask goes, and verify again only at the next recheck.

    Attributes:
        prefix: a subtask starts once its own motion is verified, the rest still verifying.
    """

    name = "mmrf"
    summary = "MMRF: scheduler, look-ahead planner with online optimization, TAMP"
    optimize = True
    follows_obstacles = True
    reroutes = True
    prefix: ClassVar[bool] = False

    def verdict(
        self, loop: EpisodeLoop, actual: tuple[Subtask, ...], current: PlanState
    ) -> CycleResult | None:
        """The planner's verdict on P_a from chi_curr, or None after waiting for it."""
        activity, t = loop.rig.activity, loop.rig.t
        activity.want(actual, current, t)
        cycle = activity.usable(actual, current, t, prefix=self.prefix)
        if cycle is not None:
            loop.show(cycle)
            return cycle
        ready = activity.next_ready
        # The robot holds until the running cycle's verdict is known (at least one step).
        loop.pacer.pause(max(loop.rig.world.time_step, (ready if ready is not None else t) - t))
        return None

    def beside(self, actual: tuple[Subtask, ...]) -> tuple[Subtask, ...]:
        return tuple(actual[1:])


class MMRFNoOpt(MMRF):
    """MMRF without path optimization: kept paths are not shortened further."""

    name = "mmrf-noopt"
    summary = "MMRF without path optimization"
    optimize = False


class MMRFPrefix(MMRF):
    """MMRF starting a subtask as soon as its own motion is verified, while the rest of P_a is
    still being verified (it gives up the guarantee that all of P_a is feasible)."""

    name = "mmrf-prefix"
    summary = "MMRF starting a subtask once its own motion is verified, the rest still verifying"
    prefix = True


class MMRFTimer(MMRF):
    """MMRF as the paper has it where obstacles move: a fallen verdict verified again at the
    next recheck, no subtask started before all of P_a is feasible, and no detour (the arm
    stops short of a moving obstacle)."""

    name = "mmrf-timer"
    summary = "MMRF not following obstacles: rechecks on a timer, all of P_a verified first"
    follows_obstacles = False
    reroutes = False


class MMRFStop(MMRF):
    """MMRF stopping short of a moving obstacle as RLDS does, instead of re-routing around
    it while the arm moves."""

    name = "mmrf-stop"
    summary = "MMRF without re-routing: stops short of a moving obstacle, as RLDS does"
    reroutes = False


class MMRFEager(MMRF):
    """MMRF replanning at TAMP level the moment the Subtask Planner finds P_a infeasible."""

    name = "mmrf-eager"
    summary = "MMRF replanning at TAMP level the moment the Subtask Planner finds P_a infeasible"
    eager = True


class MMRFNoLookahead(RLDS):
    """MMRF without look-ahead: RLDS's rule (each motion planned when its subtask starts),
    with MMRF's optimization of the path it plans."""

    name = "mmrf-nolookahead"
    summary = "MMRF without look-ahead: each motion planned when its subtask starts"
    optimize = True
    improve = True


class RLDSShorten(RLDS):
    """RLDS with the one-shot path shortening MMRF's first cycle uses."""

    name = "rlds-shorten"
    summary = "RLDS with the one-shot path shortening MMRF's first cycle uses"
    improve = True


class RLDSRaw(RLDS):
    """RLDS with RRT-Connect's paths as found, not rope-shortened (the straight line when it is
    free, else the searched path as found): the raw RRT paths the paper's Fig. 7 sets against
    MMRF's optimized ones. Every other framework rope-shortens a searched path."""

    name = "rlds-raw"
    summary = "RLDS with RRT-Connect's paths as found: no shortening at all (the paper's baseline)"
    raw_paths = True


class RLDSKeep(RLDS):
    """RLDS keeping the motion a subtask already has when it starts, re-verified from the
    current state as MMRF's Subtask Planner does (kept when nothing changed, checked again when
    the scene did, searched again only when that fails): what keeping motions alone is worth,
    without look-ahead."""

    name = "rlds-keep"
    summary = "RLDS keeping each subtask's planned motion while it still holds, re-verified"
    keep_motions = True


class RLDSEager(RLDS):
    """RLDS replanning at TAMP level the moment a subtask's motion planning fails."""

    name = "rlds-eager"
    summary = "RLDS replanning at TAMP level the moment a subtask's motion planning fails"
    eager = True


#: Every framework, by name: the paper's three, then the ablations.
FRAMEWORKS: dict[str, type[Framework]] = {
    f.name: f
    for f in (
        MMRF, RLDS, RC, MMRFNoOpt, MMRFPrefix, MMRFNoLookahead, RLDSShorten, RLDSRaw, RLDSKeep,
        MMRFEager, RLDSEager, MMRFTimer, MMRFStop,
    )
}  # fmt: skip
DEFAULT_FRAMEWORK = "mmrf"
