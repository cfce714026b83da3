"""An episode: the MMRF loop on one simulated clock (paper, Section III; docs/architecture.md).

Physics steps at 240 Hz. Thinking costs simulated time (:mod:`mmrf_cli.loop.clock`): while the
loop blocks on planning, the robot holds still and the world, interference included, goes
on. The Subtask Planner runs beside execution: while the controller executes a subtask, a cycle
verifies the rest of the actual plan from that subtask's end state, and its result is usable
once its cost has elapsed; a result made from a state that has changed since is planned again
from the new state before use. The TAMP Solver replans when the Subtask Scheduler finds no
actual plan for ``scheduler_patience`` seconds, or the Subtask Planner finds a subtask
infeasible for ``planner_patience`` seconds. Completion time counts from the start of
execution; the initial TAMP planning is not counted, as in the paper.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import replace
from typing import Any

from mmrf_cli.components.robot_controller import ControllerStatus, RobotController
from mmrf_cli.components.state_evaluator import StateEvaluator, goal_reached
from mmrf_cli.components.subtask_planner import CycleResult, SubtaskPlanner
from mmrf_cli.components.subtask_scheduler import SubtaskScheduler
from mmrf_cli.components.tamp_solver import TampResult, TampSolver, start_state
from mmrf_cli.core.predicates import Fact
from mmrf_cli.core.state import NumericState
from mmrf_cli.core.subtask import PlanState, Subtask
from mmrf_cli.errors import UnknownNameError
from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.episode_record import EpisodeResult, Event, PathMeter, View
from mmrf_cli.loop.frameworks import DEFAULT_FRAMEWORK, FRAMEWORKS
from mmrf_cli.loop.timeline import Timeline
from mmrf_cli.motion.control_modes import DEFAULT_CONTROL_MODE
from mmrf_cli.scenario import Scenario
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.sim.start import settled_start
from mmrf_cli.sim.world import World

#: Blocks that moved less than this since a cycle's start state leave its result usable [m].
SAME_POSE = 0.003
#: How long the loop holds still between two attempts while it waits [s].
HOLD = 0.25
#: How often an infeasible actual plan is verified again while the planner's patience lasts [s].
RECHECK = 2.0
#: The Subtask Scheduler of the loop: Algorithm 1, repaired where deletes break its plan.
SCHEDULER = "paper-repaired"


__all__ = ["Episode", "EpisodeResult", "Event", "Observer", "View"]

Observer = Callable[[View], None]


class Episode:
    """One run of a framework (MMRF by default) on a scenario.

    Args:
        scenario: the scenario.
        seed: seed of the world (layout jitter, sensor noise) and of every sampler.
        clock: how thinking is charged (default: the scenario's clock and compute scale).
        observer: called with the :class:`View` whenever something changes.
        workers: Subtask Planner worker processes.
        control: the Robot Controller's tracking law (impedance or position).
        framework: a key of :data:`mmrf_cli.loop.frameworks.FRAMEWORKS`.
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
        self.meter = PathMeter()

    # -- the run ---------------------------------------------------------------------------

    def run(self) -> EpisodeResult:
        """Runs the episode to the goal, a failure or the time limit; never raises on failure."""
        wall0 = time.perf_counter()
        sc = self.scenario
        with World(sc, seed=self.seed) as world, PlanningWorld(sc, seed=self.seed) as pw:
            self.world, self.pw = world, pw
            start = settled_start(world)
            self.t0 = world.time
            self.solver = TampSolver(sc, pw, seed=self.seed)
            self.scheduler = SubtaskScheduler(SCHEDULER, domain=self.solver.domain)
            optimize = self.fw.optimize or self.fw.shorten_once
            with SubtaskPlanner(
                sc, pw, seed=self.seed, workers=self.workers, optimize=optimize
            ) as planner:
                self.planner = planner
                with RobotController(
                    world, mode=self.control, kinematics=pw.kinematics
                ) as controller:
                    self.controller = controller
                    self._loop(wall0, start.numeric)
        self.result.path_length = self.meter.joint
        self.result.ee_path_length = self.meter.grasp_point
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
        self._new_nominal(initial, replan=False)
        self.timeline = Timeline(self.scenario.interference)
        for ev in self.timeline.at_start():
            self._interfere(ev.do)
        self.wall0 = wall0
        beside: CycleResult | None = None  # the cycle run beside the current subtask
        beside_from: PlanState | None = None
        stuck_since: float | None = None
        infeasible_since: float | None = None
        memory: tuple[Subtask, ...] = self.nominal  # P_a with the planner's kept params, paths
        self._next = 0  # RC: the nominal subtask to run next
        while self.t < limits.time:
            current, logic = self._measure()
            if goal_reached(self.goal, logic):
                self.result.success = True
                self.result.completion_time = self.t
                self._log("logic", "goal reached")
                return
            actual = self._schedule(logic) if self.fw.scheduler else self.nominal[self._next :]
            if actual is None:
                stuck_since = self.t if stuck_since is None else stuck_since
                if self.fw.tamp_replanning and self.t - stuck_since >= limits.scheduler_patience:
                    self._log("tamp", "no actual plan from P_n: replanning")
                    if not self._replan(current, logic, ()):
                        return
                    stuck_since, memory = None, self.nominal
                else:
                    self._hold(HOLD)
                continue
            stuck_since = None
            if not actual:
                self._hold(HOLD)  # the scheduler sees the goal; the evaluator will too
                continue
            chain = _remember(actual, memory)
            if not self.fw.look_ahead:
                # Only the subtask about to start is planned, afresh, while the robot waits.
                chain = (replace(chain[0], motion=None),)
            if (
                beside is not None
                and beside_from is not None
                and [st.ref for st in beside.plan] == [st.ref for st in chain]
                and beside_from.close_to(current, SAME_POSE)
            ):
                cycle = beside  # verified beside the last subtask, from this very state
            else:
                cycle = self._cycle(chain, current, blocking=True)
            beside = beside_from = None
            if not cycle:
                assert cycle.infeasible is not None
                bad = chain[cycle.infeasible]
                if infeasible_since is None:
                    infeasible_since = self.t
                    self._log("motion", f"{bad} infeasible at motion level: {cycle.reason}")
                self.view.set_motion(bad, "infeasible")
                waited = self.t - infeasible_since
                patience = 0.0 if self.fw.replan_at_once else limits.planner_patience
                if not self.fw.tamp_replanning:
                    self._hold(RECHECK)  # RC: plan and try the same subtask again
                elif waited >= patience:
                    self._log(
                        "tamp", f"{bad} infeasible at motion level ({cycle.reason}): replanning"
                    )
                    if not self._replan(current, logic, chain):
                        return
                    infeasible_since, memory = None, self.nominal
                else:
                    # The scene may still change by itself (a person's hand going away): look
                    # again now and then until the patience runs out.
                    self._hold(min(RECHECK, limits.planner_patience - waited))
                continue
            infeasible_since = None
            memory = cycle.plan
            first = cycle.plan[0]
            due = self.timeline.before(first.ref)
            if due:
                # A person acts the moment the subtask would start: measure and schedule again.
                for ev in due:
                    self._interfere(ev.do)
                continue
            rest = cycle.plan[1:] if self.fw.look_ahead else ()
            beside, beside_from = self._execute(first, rest)
            if not self.fw.scheduler:
                self._advance(first)
        last = next((e.detail for e in reversed(self.result.events) if e.level != "logic"), "")
        self._fail(f"time limit of {limits.time:g} s reached" + (f"; last: {last}" if last else ""))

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
        schedule = self.scheduler.refine(logic, self.goal, self.nominal)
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

    def _cycle(
        self, chain: tuple[Subtask, ...], current: PlanState, *, blocking: bool
    ) -> CycleResult:
        result = self.planner.cycle(chain, current)
        cost = self._cycle_cost(result, len(chain))
        if blocking:
            self._pause(cost)
        for st in result.plan:
            length = st.motion.length if st.motion else 0.0
            self.view.set_motion(st, f"verified {length:.2f} rad")
        return result

    def _execute(
        self, subtask: Subtask, rest: tuple[Subtask, ...]
    ) -> tuple[CycleResult | None, PlanState | None]:
        """Runs one subtask to its end; meanwhile a cycle verifies the rest from its end state."""
        self._mark(subtask, "current")
        self.controller.start(subtask)
        beside: CycleResult | None = None
        ready_at = None
        if rest and subtask.end is not None:
            beside = self.planner.cycle(rest, subtask.end)
            ready_at = self.t + self._cycle_cost(beside, len(rest))
        self._meter_sample()
        while True:
            for ev in self.timeline.due(self.t):
                self._interfere(ev.do)
            status = self.controller.step()
            if status is not ControllerStatus.RUNNING:
                break
            self.world.step()
            self._meter_sample()
        outcome = self.controller.result
        assert outcome is not None
        self.result.subtasks_executed += 1
        self.result.executed.append(str(subtask))
        if outcome:
            self._mark(subtask, "done")
            self._log("execution", f"{subtask} done ({outcome.duration:.1f} s)")
        else:
            self._mark(subtask, "pending")
            self._log("execution", f"{subtask} failed: {outcome.reason}; it will be tried again")
        for ev in self.timeline.after(subtask.ref):
            self._interfere(ev.do)
        if not outcome or beside is None or ready_at is None:
            return None, None
        if self.t < ready_at:
            self._pause(ready_at - self.t)  # the cycle beside has not finished yet
        return beside, subtask.end

    def _cycle_cost(self, result: CycleResult, verified: int) -> float:
        """A cycle's price: per subtask verified, and per motion planned afresh in it.

        An infeasible cycle is charged one motion: the search that failed.
        """
        fresh = len(result.plan) - result.reused_motions if result else 1
        return self.clock.cost(result.time, cycle=verified, motion=max(0, fresh))

    def _meter_sample(self) -> None:
        self.meter.add(self.world.q, self.world.grasp_pose()[0])

    def _replan(
        self, current: PlanState, logic: frozenset[Fact], previous: tuple[Subtask, ...]
    ) -> bool:
        found = self.solver.solve(current, logic, self.goal, previous)
        self._pause(self.clock.cost(found.time, search=found.searches, bind=len(found.plan)))
        self.result.tamp_replans += 1
        if not found:
            self._fail(f"TAMP replanning after {self.t:.1f} s: {found.reason}")
            return False
        self._new_nominal(found, replan=True)
        return True

    # -- bookkeeping -----------------------------------------------------------------------

    def _new_nominal(self, found: TampResult, *, replan: bool) -> None:
        cost = self.clock.cost(found.time, search=found.searches, bind=len(found.plan))
        self.view.new_nominal(found.plan, getattr(self, "nominal", ()), replan=replan)
        self.nominal = found.plan
        self._repair_logged = False
        what = "replanned" if replan else "initial plan"
        searches = f"{found.searches} search{'es' if found.searches != 1 else ''}"
        self._log("tamp", f"{what}: {len(found.plan)} subtasks ({searches}, {cost:.2f} s)")

    def _mark(self, subtask: Subtask, state: str) -> None:
        self.view.mark(subtask, state)
        self._notify()

    def _interfere(self, action: Any) -> None:
        detail = self.world.apply(action, settle=0.0)
        self._log("interference", detail)

    def _hold(self, duration: float) -> None:
        """The robot holds still while the world goes on."""
        steps = max(1, round(duration / self.world.time_step))
        for _ in range(steps):
            for ev in self.timeline.due(self.t):
                self._interfere(ev.do)
            self.world.step()

    def _pause(self, duration: float) -> None:
        """Thinking: charged to the clock, the robot holding still."""
        if duration <= 0:
            return
        self.result.planning_pause += duration
        self._hold(duration)

    def _log(self, level: str, detail: str) -> None:
        event = Event(self.t if hasattr(self, "t0") else 0.0, level, detail)
        self.result.events.append(event)
        self.view.events.append(event)
        self._notify()

    def _fail(self, reason: str) -> None:
        self.result.failure_reason = reason
        self._log("tamp", f"failed: {reason}")

    def _notify(self) -> None:
        if self.observer is not None:
            self.view.t = self.t if hasattr(self, "t0") else 0.0
            self.view.wall = time.perf_counter() - getattr(self, "wall0", time.perf_counter())
            self.observer(self.view)


def _remember(actual: tuple[Subtask, ...], memory: tuple[Subtask, ...]) -> tuple[Subtask, ...]:
    """The actual plan with each subtask's last verified version (params, path) where known."""
    known = {(st.type, st.args): st for st in memory}
    return tuple(known.get((st.type, st.args), st) for st in actual)
