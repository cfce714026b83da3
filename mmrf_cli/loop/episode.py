"""An episode: the MMRF loop on one simulated clock (paper, Section III; docs/architecture.md).

Physics steps at 240 Hz. Thinking costs simulated time (:mod:`mmrf_cli.loop.clock`); while the
robot waits for it, the world, interference included, goes on. The Subtask Planner is an
activity of its own (:mod:`mmrf_cli.loop.planner_activity`); the robot waits only when no
verdict lets it go (``mmrf``: a cycle over all of P_a from a state that still holds;
``mmrf-prefix``: the first subtask's own motion verified). RC and RLDS plan each subtask's
motion when it starts, the robot waiting (``rlds-keep`` re-verifies the one it has). It also
holds while the Subtask Scheduler refines P_a. The TAMP Solver replans when the scheduler
finds no actual plan for ``scheduler_patience`` seconds, or the Subtask Planner finds a
subtask infeasible for ``planner_patience`` seconds. Completion time counts from the start of
execution; the initial TAMP planning is not counted, as in the paper.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import replace

from mmrf_cli.components.robot_controller import RobotController
from mmrf_cli.components.state_evaluator import StateEvaluator, goal_reached, lost_block
from mmrf_cli.components.subtask_planner import CycleResult, SubtaskPlanner
from mmrf_cli.components.subtask_scheduler import SubtaskScheduler
from mmrf_cli.components.tamp_solver import TampResult, TampSolver, start_state
from mmrf_cli.core.predicates import Fact
from mmrf_cli.core.state import NumericState
from mmrf_cli.core.subtask import PlanState, Subtask
from mmrf_cli.errors import UnknownNameError
from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.episode_record import EpisodeResult, Event, PathMeter, View
from mmrf_cli.loop.failure_streak import Escalation, FailureStreak
from mmrf_cli.loop.frameworks import DEFAULT_FRAMEWORK, FRAMEWORKS
from mmrf_cli.loop.in_the_way import known_in_way, still_in_way
from mmrf_cli.loop.pacing import StepWatcher
from mmrf_cli.loop.planner_activity import PlannerActivity
from mmrf_cli.loop.sensing_audit import SensingAudit
from mmrf_cli.loop.subtask_run import SubtaskRun
from mmrf_cli.loop.timeline import Timeline
from mmrf_cli.loop.trace import Trace
from mmrf_cli.loop.trace_scene import scene_boxes, with_ends
from mmrf_cli.motion.control_modes import DEFAULT_CONTROL_MODE
from mmrf_cli.scenario import Scenario
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.sim.start import settled_start
from mmrf_cli.sim.world import World

#: How long the loop holds still between two attempts while it waits [s].
HOLD = 0.25
#: How often an infeasible actual plan is verified again while the planner's patience lasts [s].
RECHECK = 2.0
#: The Subtask Scheduler of the loop: Algorithm 1, repaired where deletes break its plan.
SCHEDULER = "paper-repaired"

__all__ = ["Episode", "EpisodeResult", "Event", "Observer", "View"]

Observer = Callable[[View], None]


class Episode(SubtaskRun):
    """One run of a framework (MMRF by default) on a scenario.

    Args:
        scenario: the scenario.
        seed: seed of the world (layout jitter, sensor noise) and of every sampler.
        clock: how thinking is charged (default: the scenario's clock and compute scale).
        observer: called with the :class:`View` whenever something changes.
        workers: Subtask Planner worker processes.
        control: the Robot Controller's tracking law (impedance or position).
        framework: a key of :data:`mmrf_cli.loop.frameworks.FRAMEWORKS`.
        watcher: sees the world after every physics step of the run (a video recorder, a
            paced viewer); it only observes.
    """

    def __init__(
        self,
        scenario: Scenario,
        *,
        seed: int | None = None,
        clock: ThinkingClock | None = None,
        observer: Observer | None = None,
        workers: int = 0,
        control: str = DEFAULT_CONTROL_MODE,
        framework: str = DEFAULT_FRAMEWORK,
        watcher: StepWatcher | None = None,
    ) -> None:
        if framework not in FRAMEWORKS:
            raise UnknownNameError("framework", framework, FRAMEWORKS)
        self.fw = FRAMEWORKS[framework]
        self.scenario = scenario
        self.seed = scenario.seed if seed is None else seed
        self.clock = clock or ThinkingClock(scenario.clock, scenario.compute_scale)
        self.observer = observer
        self.workers = workers
        self.control = control
        self.view = View()
        self.result = EpisodeResult(
            scenario.name, framework, self.seed, clock=self.clock.mode.value
        )
        self.goal = tuple(scenario.goal)
        self.evaluator = StateEvaluator()
        #: Decisions checked against the ground truth (``sensing.mode: camera``), else None.
        self.audit: SensingAudit | None = None
        self.meter = PathMeter()
        self.trace = Trace()
        self.watcher = watcher

    # -- the run ---------------------------------------------------------------------------

    def run(self) -> EpisodeResult:
        """Runs the episode to the goal, a failure or the time limit; never raises on failure.

        An exception once the loop runs is a fault of this program, not of the input: the run
        fails with it ("internal error after t s: ..."), its result kept like any other.
        """
        wall0 = time.perf_counter()
        sc = self.scenario
        with (
            World(sc, seed=self.seed) as world,
            PlanningWorld(sc, seed=self.seed) as pw,
        ):
            self.world, self.pw = world, pw
            self.audit = SensingAudit(world, self.evaluator) if world.camera is not None else None
            start = settled_start(world)
            self.t0 = world.time
            self.trace.scene = scene_boxes(sc, world)
            self.solver = TampSolver(sc, pw, seed=self.seed)
            self.scheduler = SubtaskScheduler(SCHEDULER, domain=self.solver.domain)
            raw = self.fw.raw_paths
            with SubtaskPlanner(
                sc, pw, seed=self.seed, workers=self.workers, raw_paths=raw
            ) as planner:
                self.planner = planner
                self.activity = PlannerActivity(
                    planner, self.clock, optimize=self.fw.optimize, recheck=RECHECK
                )
                with RobotController(
                    world, mode=self.control, kinematics=pw.kinematics
                ) as controller:
                    self.controller = controller
                    try:
                        self._loop(wall0, start.numeric)
                    except Exception as exc:  # a fault of ours mid-run: a failure, on record
                        self._fail(f"internal error after {self.t:.1f} s: {exc!r}")
                    self.trace.scene = with_ends(self.trace.scene, world)
                activity = self.activity
                self.result.obstacle_contacts = len(world.obstacle_contacts)
                if world.camera is not None and self.audit is not None:
                    self.result.sensing = {**world.camera.stats(), **self.audit.stats()}
                self.result.planner_cycles = activity.cycles
                self.result.planner_busy = activity.busy
                self.result.planner_work = activity.work.counts()
        self.result.path_length = self.meter.joint
        self.result.ee_path_length = self.meter.grasp_point
        self.result.trace = self.trace.to_dict()
        self.result.wall_time = time.perf_counter() - wall0
        return self.result

    @property
    def t(self) -> float:
        """Simulated seconds since execution started."""
        return self.world.time - self.t0

    def _loop(self, wall0: float, measured: NumericState) -> None:
        limits = self.scenario.limits
        current, logic = self._measure(measured)
        initial = self.solver.solve(current, logic, self.goal)
        self.result.initial_planning_time = initial.time
        if not initial:
            self._fail(f"initial TAMP plan: {initial.reason}")
            return
        self._new_nominal(initial, logic, replan=False)
        self.timeline = Timeline(self.scenario.interference)
        for ev in self.timeline.at_start():
            self._interfere(ev.do)
        self.wall0 = wall0
        stuck_since: float | None = None
        infeasible_since: float | None = None
        self._next = 0  # RC: the nominal subtask to run next
        self.streak = FailureStreak()
        while self.t < limits.time:
            numeric = self.world.numeric_state()
            current, logic = self._measure(numeric)
            if self.audit is not None:
                self.audit.check(numeric, logic)
            lost = lost_block(self.scenario.table, current)
            if lost:
                self._fail(f"{lost} (after {self.t:.1f} s)")
                return
            if goal_reached(self.goal, logic):
                self.result.success = True
                self.result.completion_time = self.t
                self._log("logic", "goal reached")
                return
            actual = self._schedule(logic) if self.fw.scheduler else self.nominal[self._next :]
            self._audit_wait("scheduler", actual is None)
            if actual is None:
                stuck_since = self.t if stuck_since is None else stuck_since
                if self.fw.tamp_replanning and self.t - stuck_since >= limits.scheduler_patience:
                    self._log("tamp", "no actual plan from P_n: replanning")
                    if not self._replan(current, logic, ()):
                        return
                    stuck_since = None
                else:
                    self._hold(HOLD, label="no actual plan")
                continue
            stuck_since = None
            if not actual:
                self._hold(HOLD)  # the scheduler sees the goal; the evaluator will too
                continue
            if self.fw.look_ahead:
                cycle = self._verified(actual, current)
                if cycle is None:
                    continue  # the robot waited for the planner; look again
            else:
                cycle = self._plan_first(actual, current)
            self._audit_wait("planner", not cycle)
            if not cycle:
                assert cycle.infeasible is not None
                bad = actual[cycle.infeasible]
                if infeasible_since is None:
                    infeasible_since = self.t
                    self._log("motion", f"{bad} infeasible at motion level: {cycle.reason}")
                self.view.set_motion(bad, "infeasible")
                waited = self.t - infeasible_since
                patience = 0.0 if self.fw.replan_at_once else limits.planner_patience
                if not self.fw.tamp_replanning:
                    self._hold(RECHECK, label="motion infeasible")  # RC: plan, try again
                elif waited >= patience:
                    self._log(
                        "tamp", f"{bad} infeasible at motion level ({cycle.reason}): replanning"
                    )
                    known = tuple(self.activity.memory.get(st.ref, st) for st in actual)
                    if not self._replan(current, logic, known):
                        return
                    infeasible_since = None
                else:
                    # The scene may still change by itself (a person's hand going away): look
                    # again now and then until the patience runs out.
                    wait = min(RECHECK, limits.planner_patience - waited)
                    self._hold(wait, label="motion infeasible")
                continue
            infeasible_since = None
            first = cycle.plan[0]
            due = self.timeline.before(first.ref)
            if due:
                # A person acts the moment the subtask would start: measure and schedule again.
                for ev in due:
                    self._interfere(ev.do)
                continue
            if self.audit is not None:
                self.audit.started()
            outcome = self._execute(first, tuple(actual[1:]) if self.fw.look_ahead else ())
            if outcome.stopped_for:
                # The arm stopped short of an obstacle in its way: no fault of the plan's, so
                # it never escalates; the motion is planned again around it from here, once
                # the robot has held still a moment (what comes at it may go by).
                self.result.guard_stops += 1
                self._hold(HOLD, label="guard stop")
                continue
            if not outcome and self.audit is not None:
                self.audit.failed()
            step = self.streak.record(first.ref, bool(outcome))
            why = f"{first} failed {self.streak.count} times: {outcome.reason}"
            if step is Escalation.GIVE_UP:
                return self._fail(f"{why} (at execution level, after {self.t:.1f} s)")
            if step is Escalation.REPLAN and self.fw.tamp_replanning:
                self._log("tamp", f"{why}: replanning")
                if not self._replan(*self._measure(), actual):
                    return
            if not self.fw.scheduler:
                self._advance(first)
        last = next((e.detail for e in reversed(self.result.events) if e.level != "logic"), "")
        self._fail(f"time limit of {limits.time:g} s reached" + (f"; last: {last}" if last else ""))

    def _verified(self, actual: tuple[Subtask, ...], current: PlanState) -> CycleResult | None:
        """The planner's verdict on P_a from chi_curr, or None after waiting for it."""
        activity = self.activity
        activity.want(actual, current, self.t)
        cycle = activity.usable(actual, current, self.t, prefix=self.fw.prefix)
        if cycle is not None:
            self._show(cycle)
            return cycle
        ready = activity.next_ready
        # The robot holds until the running cycle's verdict is known (at least one step).
        self._pause(max(self.world.time_step, (ready if ready is not None else self.t) - self.t))
        return None

    def _plan_first(self, actual: tuple[Subtask, ...], current: PlanState) -> CycleResult:
        """RC and RLDS: the first subtask's motion planned afresh, the robot waiting (with
        ``keep_motions``, the motion it has re-verified from ``current`` instead)."""
        first = self._memory.get(actual[0].ref, actual[0])
        if not self.fw.keep_motions:
            first = replace(first, motion=None, start=None)
        cycle = self.activity.blocking((first,), current)
        self._pause(self.clock.cycle(cycle))
        if cycle and (self.fw.optimize or self.fw.shorten_once):
            cycle = self.activity.blocking_improve(cycle)
            self._pause(self.clock.cycle(cycle))
        for st in cycle.plan:
            self._memory[st.ref] = st
        self._show(cycle)
        return cycle

    def _show(self, cycle: CycleResult) -> None:
        for st in cycle.plan:
            length = st.motion.length if st.motion else 0.0
            self.view.set_motion(st, f"verified {length:.2f} rad")

    def _advance(self, done: Subtask) -> None:
        """RC's rule: the next nominal subtask when its L_P holds now, else the same again."""
        outcome = self.controller.result
        nxt = self._next + 1
        if outcome and nxt < len(self.nominal):
            _, logic = self._measure()
            if self.nominal[nxt].pre <= logic:
                self._next = nxt
            else:
                self._log("logic", f"{self.nominal[nxt]}: L_P does not hold; {done} again")
        elif outcome:
            self._next = nxt  # the plan is through; the goal check decides

    # -- the components --------------------------------------------------------------------

    def _measure(self, numeric: NumericState | None = None) -> tuple[PlanState, frozenset[Fact]]:
        """chi_curr and L_curr: of ``numeric``, or measured now."""
        if numeric is None:
            numeric = self.world.numeric_state()
        logic = self.evaluator.evaluate(numeric)
        return start_state(numeric, logic), logic

    def _schedule(self, logic: frozenset[Fact]) -> tuple[Subtask, ...] | None:
        self._obstructs = still_in_way(self._obstructs, logic)
        schedule = self.scheduler.refine(logic, self.goal, self.nominal, self._obstructs)
        cost = self.clock.schedule(schedule)
        self.result.scheduler_time += cost
        self._owe(cost)  # the robot holds while the scheduler thinks
        actual = schedule.plan
        if schedule.repaired and not self._repair_logged:
            self._repair_logged = True  # once per nominal plan: it repeats on every cycle
            self._log(
                "logic",
                "Algorithm 1's plan breaks with delete effects: "
                "the shortest valid one from P_n is used",
            )
        if actual is None:
            if self.view.actual:
                self._log("logic", "the scheduler finds no actual plan in P_n")
            self.view.actual = ()
        else:
            order = tuple(str(st) for st in actual)
            if order != self.view.actual and self.view.actual:
                self._log("logic", "actual plan: " + ", ".join(order) if order else "goal")
            self.view.actual = order
        self._notify()
        return actual

    def _replan(
        self, current: PlanState, logic: frozenset[Fact], previous: tuple[Subtask, ...]
    ) -> bool:
        found = self.solver.solve(current, logic, self.goal, previous)
        cost = self.clock.cost(found.time, symbolic=found.searches, bind=len(found.plan))
        self._pause(cost, "replan")
        self.result.tamp_replans += 1
        if self.audit is not None:
            self.audit.replanned()
        if not found:
            self._fail(f"TAMP replanning after {self.t:.1f} s: {found.reason}")
            return False
        self._new_nominal(found, logic, replan=True)
        return True

    # -- bookkeeping -----------------------------------------------------------------------

    def _audit_wait(self, kind: str, waiting: bool) -> None:
        if self.audit is not None:
            self.audit.wait(kind, waiting)

    def _new_nominal(self, found: TampResult, logic: frozenset[Fact], *, replan: bool) -> None:
        cost = self.clock.cost(found.time, symbolic=found.searches, bind=len(found.plan))
        self.view.new_nominal(found.plan, getattr(self, "nominal", ()), replan=replan)
        self.nominal = found.plan
        self._obstructs = known_in_way(logic, found.solver_facts)
        self._memory = {st.ref: st for st in found.plan}
        self.activity.reset(found.plan, self._now)
        self._repair_logged = False
        what = "replanned" if replan else "initial plan"
        searches = f"{found.searches} search{'es' if found.searches != 1 else ''}"
        self._log("tamp", f"{what}: {len(found.plan)} subtasks ({searches}, {cost:.2f} s)")
