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

An :class:`Episode` builds its rig (:mod:`mmrf_cli.loop.rig`: the worlds, the five components,
the clock), then hands it to the loop (:class:`~mmrf_cli.loop.episode_loop.EpisodeLoop`) with
the framework's policy (:mod:`mmrf_cli.loop.frameworks`).
"""

from __future__ import annotations

import time
from typing import TYPE_CHECKING

from mmrf_cli.components.state_evaluator import StateEvaluator
from mmrf_cli.errors import UnknownNameError
from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.episode_log import EpisodeLog, Observer
from mmrf_cli.loop.episode_loop import EpisodeLoop
from mmrf_cli.loop.episode_record import EpisodeResult, Event, PathMeter, View
from mmrf_cli.loop.frameworks import DEFAULT_FRAMEWORK, FRAMEWORKS, RECHECK
from mmrf_cli.loop.pacing import Pacer, StepWatcher
from mmrf_cli.loop.rig import Rig, RigOptions, build_rig
from mmrf_cli.loop.timeline import Timeline
from mmrf_cli.loop.trace import Trace
from mmrf_cli.loop.trace_scene import scene_boxes, with_ends
from mmrf_cli.motion.control_modes import DEFAULT_CONTROL_MODE
from mmrf_cli.scenario import Scenario

if TYPE_CHECKING:
    from mmrf_cli.sim.world import World

__all__ = ["Episode", "EpisodeResult", "Event", "Observer", "View"]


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
        watcher: sees the world after every physics step of the run (a video recorder, a
            paced viewer); it only observes.

    Attributes:
        rig: the worlds and components of the run, once :meth:`run` has built them.
        sim_time: simulated seconds from the start of execution to the end of the run [s].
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
        self.policy = FRAMEWORKS[framework]()
        self.scenario = scenario
        self.seed = scenario.seed if seed is None else seed
        self.clock = clock or ThinkingClock.of(scenario)
        self.observer = observer
        self.workers = workers
        self.control = control
        self.watcher = watcher
        self.view = View()
        self.result = EpisodeResult(
            scenario.name, framework, self.seed, clock=self.clock.mode.value
        )
        self.evaluator = StateEvaluator()
        self.meter = PathMeter()
        self.trace = Trace()
        self.rig: Rig | None = None
        self.sim_time = 0.0

    def run(self) -> EpisodeResult:
        """Runs the episode to the goal, a failure or the time limit; never raises on failure.

        An exception once the loop runs is a fault of this program, not of the input: the run
        fails with it ("internal error after t s: ..."), its result kept like any other.
        """
        wall0 = time.perf_counter()
        options = RigOptions(
            self.seed, self.clock, self.workers, self.control,
            optimize=self.policy.optimize, raw_paths=self.policy.raw_paths, recheck=RECHECK,
            reroute=self.policy.reroutes,
        )  # fmt: skip
        with build_rig(self.scenario, options, self.evaluator) as rig:
            self.rig = rig
            self.trace.scene = scene_boxes(self.scenario, rig.world)
            log = EpisodeLog(self.result, self.view, self.observer, lambda: rig.t, wall0)
            timeline = Timeline(self.scenario.interference)
            pacer = Pacer(
                rig.world, timeline, log, self.trace, self.meter, self.result,
                _with_busy(self.watcher, rig),
            )
            try:
                EpisodeLoop(rig, self.policy, log, pacer).run()
            except Exception as exc:  # a fault of ours mid-run: a failure, on record
                log.fail(f"internal error after {rig.t:.1f} s: {exc!r}")
            self.trace.scene = with_ends(self.trace.scene, rig.world)
            self._finish(rig)
        self.result.path_length = self.meter.joint
        self.result.ee_path_length = self.meter.grasp_point
        self.result.trace = self.trace.to_dict()
        self.result.wall_time = time.perf_counter() - wall0
        return self.result

    def _finish(self, rig: Rig) -> None:
        """What the record keeps of the rig before it closes."""
        world, activity = rig.world, rig.activity
        self.sim_time = rig.t
        self.result.obstacle_contacts = len(world.obstacle_contacts)
        if world.camera is not None and rig.audit is not None:
            self.result.sensing = {**world.camera.stats(), **rig.audit.stats()}
        self.result.planner_cycles = activity.cycles
        self.result.planner_busy = activity.busy
        self.result.planner_work = activity.work.counts()


def _with_busy(watcher: StepWatcher | None, rig: Rig) -> StepWatcher | None:
    """``watcher``, shown the Subtask Planner's work so far in ``View.planner_busy``."""
    if watcher is None:
        return None
    activity = rig.activity

    def watch(world: World, view: View, t: float) -> None:
        view.planner_busy = activity.busy
        watcher(world, view, t)

    return watch
