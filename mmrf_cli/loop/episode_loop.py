"""The loop of one episode (paper, Algorithm 2 and Section III), a template over a framework's
policy (:mod:`mmrf_cli.loop.frameworks`).

Each turn measures the world (chi_curr, L_curr), stops at the goal or a lost block, asks the
policy for the actual plan P_a and for the motion-level verdict its first subtask may start on,
and runs that subtask. A turn that cannot start a subtask holds the robot still a moment (the
world goes on) or, once the policy says so, replans at TAMP level. The TAMP Solver replans when
the Subtask Scheduler finds no actual plan, or the Subtask Planner finds P_a infeasible, for as
long as the policy's patience; execution failures of one subtask escalate
(:mod:`mmrf_cli.loop.failure_streak`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol

from mmrf_cli.components.state_evaluator import goal_reached, lost_block
from mmrf_cli.core.predicates import Fact
from mmrf_cli.loop.failure_streak import Escalation, FailureStreak
from mmrf_cli.loop.in_the_way import known_in_way, still_in_way
from mmrf_cli.loop.moving_obstacles import MovingObstacles
from mmrf_cli.loop.obstacle_watch import ObstacleWatch
from mmrf_cli.loop.pacing import HOLD
from mmrf_cli.loop.plan_memory import PlanMemory
from mmrf_cli.loop.subtask_run import SubtaskRunner
from mmrf_cli.skills.surfaces import table_spots

if TYPE_CHECKING:
    from mmrf_cli.components.execution_result import ExecutionResult
    from mmrf_cli.components.subtask_planner import CycleResult
    from mmrf_cli.components.tamp_solver import TampResult
    from mmrf_cli.core.subtask import PlanState, Subtask
    from mmrf_cli.loop.episode_log import EpisodeLog
    from mmrf_cli.loop.pacing import Pacer
    from mmrf_cli.loop.rig import Rig



#: A verdict that fell is verified again at most this often while an obstacle moves [s]: each
#: time is a planner cycle, and a hand at 0.3 m/s moves 7.5 cm meanwhile.
FOLLOW_PERIOD = 0.25


class Policy(Protocol):
    """The decisions the loop asks of a framework (:class:`~mmrf_cli.loop.frameworks.Framework`
    documents each)."""

    follows_obstacles: bool
    reroutes: bool

    def actual(self, loop: EpisodeLoop, logic: frozenset[Fact]) -> tuple[Subtask, ...] | None:
        """P_a from L_curr, or None."""

    def verdict(
        self, loop: EpisodeLoop, actual: tuple[Subtask, ...], current: PlanState
    ) -> CycleResult | None:
        """The verdict P_a's first subtask starts on, or None to look again."""

    def beside(self, actual: tuple[Subtask, ...]) -> tuple[Subtask, ...]:
        """What is verified while P_a's first subtask runs."""

    def stuck(self, loop: EpisodeLoop, waited: float) -> bool:
        """Whether to replan when no actual plan was found for ``waited`` [s]."""

    def infeasible(self, loop: EpisodeLoop, waited: float) -> float | None:
        """How long to hold with P_a infeasible for ``waited`` [s]; None: replan now."""

    def after(
        self, loop: EpisodeLoop, done: Subtask, actual: tuple[Subtask, ...], step: Escalation
    ) -> bool:
        """After a run of ``done``; False if the episode ended."""


@dataclass
class Waiting:
    """Since when the loop has been stuck [s, simulated], or None.

    Attributes:
        no_plan: the Subtask Scheduler has found no actual plan since.
        infeasible: the Subtask Planner has found P_a infeasible since.
    """

    no_plan: float | None = None
    infeasible: float | None = None


class EpisodeLoop:
    """One episode's loop over its rig, deciding as ``policy`` says.

    Args:
        rig: the worlds and the components.
        policy: the framework.
        log: the episode's log (its record, its live view).
        pacer: spends simulated time.
    """

    def __init__(self, rig: Rig, policy: Policy, log: EpisodeLog, pacer: Pacer) -> None:
        self.rig = rig
        self.policy = policy
        self.log = log
        self.pacer = pacer
        self.runner = SubtaskRunner(rig, pacer, log)
        self.result = log.result
        self.limits = rig.scenario.limits
        self.goal = tuple(rig.scenario.goal)
        self.nominal: tuple[Subtask, ...] = ()  # P_n
        self.memory = PlanMemory()  # each subtask's last planned record
        self.obstructs: frozenset[Fact] = frozenset()  # what the solver knew to be in the way
        # where the gripper hovers, if P_n approaches afresh: the scheduler must not skip that
        # approach as done until the arm has moved
        self.hover_left: frozenset[Fact] = frozenset()
        self.repair_logged = False  # the scheduler's repair is said once per P_n
        self.streak = FailureStreak()
        self.waiting = Waiting()
        self.watch = ObstacleWatch(rig.world, rig.activity.same_pose)
        self.people = MovingObstacles(rig, log, pacer, self.runner, self.watch, policy)
        self.pacer.still = self.people.look_out
        self.outcome: ExecutionResult | None = None  # of the last subtask run

    def run(self) -> None:
        """Plans P_n, then turns until the goal, a failure or the time limit."""
        current, logic = self.rig.measure(self.rig.start)
        initial = self.rig.solver.solve(
            current, _for_solver(logic), self.goal, budget=self.limits.planning
        )
        self.result.initial_planning_time = initial.time
        if not initial:
            return self.log.fail(f"initial TAMP plan: {initial.reason}")
        self._new_nominal(initial, logic, replan=False)
        for ev in self.pacer.timeline.at_start():
            self.pacer.interfere(ev.do)
        while self.rig.t < self.limits.time:
            if self._turn():
                return None
        last = next((e.detail for e in reversed(self.result.events) if e.level != "logic"), "")
        end = f"time limit of {self.limits.time:g} s reached" + (f"; last: {last}" if last else "")
        return self.log.fail(end)

    def _turn(self) -> bool:
        """One decision: measure, then start a subtask, hold, or replan. True: the run ended."""
        rig, policy = self.rig, self.policy
        numeric = rig.world.numeric_state()
        current, logic = rig.measure(numeric)
        if policy.follows_obstacles:
            current = self.people.ahead(current)
        if rig.audit is not None:
            rig.audit.check(numeric, logic)
        lost = lost_block(rig.scenario.table, current)
        if lost:
            self.log.fail(f"{lost} (after {rig.t:.1f} s)")
            return True
        if goal_reached(self.goal, logic):
            self.result.success = True
            self.result.completion_time = rig.t
            self.log.log("logic", "goal reached")
            return True
        actual = policy.actual(self, logic)
        self._audit_wait("scheduler", actual is None)
        if actual is None:
            return self._no_plan(current, logic)
        self.waiting.no_plan = None
        if not actual:
            self.pacer.hold(HOLD)  # the scheduler sees the goal; the evaluator will too
            return False
        cycle = policy.verdict(self, actual, current)
        if cycle is None:
            return False  # the robot waited for the planner; look again
        self._audit_wait("planner", not cycle)
        if not cycle and not self.people.past(actual, cycle, current):
            return self._infeasible(actual, cycle, current, logic)
        self.waiting.infeasible = None
        return self._start(actual, cycle)

    def _no_plan(self, current: PlanState, logic: frozenset[Fact]) -> bool:
        w = self.waiting
        w.no_plan = self.rig.t if w.no_plan is None else w.no_plan
        if not self.policy.stuck(self, self.rig.t - w.no_plan):
            self.pacer.hold(HOLD, label="no actual plan")
            return False
        self.log.log("tamp", "no actual plan from P_n: replanning")
        if not self.replan(current, logic, ()):
            return True
        w.no_plan = None
        return False

    def _infeasible(
        self,
        actual: tuple[Subtask, ...],
        cycle: CycleResult,
        current: PlanState,
        logic: frozenset[Fact],
    ) -> bool:
        assert cycle.infeasible is not None
        bad, w = actual[cycle.infeasible], self.waiting
        if w.infeasible is None:
            w.infeasible = self.rig.t
            self.log.log("motion", f"{bad} infeasible at motion level: {cycle.reason}")
        self.log.view.set_motion(bad, "infeasible")
        hold = self.policy.infeasible(self, self.rig.t - w.infeasible)
        if hold is not None:
            until = None
            if self.policy.follows_obstacles:  # verified again once an obstacle has moved
                since = self.rig.t

                def until() -> bool:
                    return self.rig.t - since >= FOLLOW_PERIOD and bool(
                        self.watch.moved_from(current.obstacles)
                    )

            self.pacer.hold(hold, label="motion infeasible", until=until)
            return False
        self.log.log("tamp", f"{bad} infeasible at motion level ({cycle.reason}): replanning")
        known = self.rig.activity.memory.chain(actual)
        if not self.replan(current, logic, known):
            return True
        w.infeasible = None
        return False

    def _start(self, actual: tuple[Subtask, ...], cycle: CycleResult) -> bool:
        """Runs P_a's first subtask, unless a person acts the moment it would start."""
        rig, first = self.rig, cycle.plan[0]
        due = self.pacer.timeline.before(first.ref)
        if due:  # measure and schedule again
            for ev in due:
                self.pacer.interfere(ev.do)
            return False
        if self.policy.follows_obstacles and self.people.held_back(first):
            return False
        if rig.audit is not None:
            rig.audit.started()
        outcome = self.runner.execute(first, self.policy.beside(actual))
        self.outcome = outcome
        self.hover_left = frozenset()
        if outcome.stopped_for:
            # The arm stopped short of an obstacle in its way: no fault of the plan's, so it
            # never escalates; the motion is planned again around it from here, once the robot
            # has held still a moment (what comes at it may go by).
            self.result.guard_stops += 1
            self.pacer.hold(HOLD, label="guard stop")
            return False
        if not outcome and rig.audit is not None:
            rig.audit.failed()
        if not outcome and outcome.doubt:  # a miss is evidence: look before trying again
            self.runner.look_again(outcome.doubt)
        step = self.streak.record(first.ref, bool(outcome))
        if step is Escalation.GIVE_UP:
            self.log.fail(f"{self.failure(first)} (at execution level, after {rig.t:.1f} s)")
            return True
        return not self.policy.after(self, first, actual, step)

    def failure(self, subtask: Subtask) -> str:
        """How ``subtask`` failed, in its streak: ``pick blue failed 3 times: ...``."""
        reason = self.outcome.reason if self.outcome is not None else ""
        return f"{subtask} failed {self.streak.count} times: {reason}"

    # -- what the policies use ---------------------------------------------------------------

    def schedule(self, logic: frozenset[Fact]) -> tuple[Subtask, ...] | None:
        """The Subtask Scheduler's P_a from L_curr (the robot holds while it thinks)."""
        rig, view = self.rig, self.log.view
        self.obstructs = still_in_way(self.obstructs, logic)
        schedule = rig.scheduler.refine(
            logic - self.hover_left, self.goal, self.nominal, self.obstructs
        )
        cost = rig.clock.schedule(schedule)
        self.result.scheduler_time += cost
        self.pacer.owe(cost)
        actual = schedule.plan
        if schedule.repaired and not self.repair_logged:
            self.repair_logged = True  # once per nominal plan: it repeats on every cycle
            self.log.log(
                "logic",
                "Algorithm 1's plan breaks with delete effects: "
                "the shortest valid one from P_n is used",
            )
        if actual is None:
            if view.actual:
                self.log.log("logic", "the scheduler finds no actual plan in P_n")
            view.actual = ()
        else:
            order = tuple(str(st) for st in actual)
            if order != view.actual and view.actual:
                self.log.log("logic", "actual plan: " + ", ".join(order) if order else "goal")
            view.actual = order
        self.log.notify()
        return actual

    def replan(
        self, current: PlanState, logic: frozenset[Fact], previous: tuple[Subtask, ...]
    ) -> bool:
        """The TAMP Solver's new P_n from here (the robot holds while it thinks); False if
        there is none, the run then failed."""
        rig = self.rig
        found = rig.solver.solve(
            current, _for_solver(logic), self.goal, previous, budget=self.limits.planning
        )
        cost = rig.clock.cost(found.time, symbolic=found.searches, bind=len(found.plan))
        self.pacer.pause(cost, "replan")
        self.result.tamp_replans += 1
        if rig.audit is not None:
            rig.audit.replanned()
        if not found:
            self.log.fail(f"TAMP replanning after {rig.t:.1f} s: {found.reason}")
            return False
        self._new_nominal(found, logic, replan=True)
        return True

    def show(self, cycle: CycleResult) -> None:
        """The live view's motion column for a verdict's subtasks."""
        for st in cycle.plan:
            length = st.motion.length if st.motion else 0.0
            self.log.view.set_motion(st, f"verified {length:.2f} rad")

    def _audit_wait(self, kind: str, waiting: bool) -> None:
        if self.rig.audit is not None:
            self.rig.audit.wait(kind, waiting)

    def _new_nominal(self, found: TampResult, logic: frozenset[Fact], *, replan: bool) -> None:
        cost = self.rig.clock.cost(found.time, symbolic=found.searches, bind=len(found.plan))
        self.log.view.new_nominal(found.plan, self.nominal, replan=replan)
        self.nominal = found.plan
        self.rig.evaluator.put_down_at(table_spots(self.rig.scenario, found.plan))
        self.obstructs = known_in_way(logic, found.solver_facts)
        self.hover_left = found.left_hover
        self.memory = PlanMemory(found.plan)
        self.rig.activity.reset(found.plan, self.rig.t)
        self.repair_logged = False
        what = "replanned" if replan else "initial plan"
        searches = f"{found.searches} search{'es' if found.searches != 1 else ''}"
        self.log.log("tamp", f"{what}: {len(found.plan)} subtasks ({searches}, {cost:.2f} s)")


def _for_solver(logic: frozenset[Fact]) -> frozenset[Fact]:
    """L_curr as the TAMP Solver plans from it: the gripper on no table spot, since a new
    plan chooses its own (a ``place b table`` it starts with would otherwise descend wherever
    the gripper happens to be, often onto the spot b was just moved away from)."""
    return logic - {Fact("gripper-on", ("table",))}
