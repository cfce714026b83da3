"""How an episode spends simulated time: physics steps while the robot executes, holds still
or waits for thinking, each step shown to a watcher (a video recorder, a paced viewer) and
each hold and pause written to the run's trace."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING, Protocol

from mmrf_cli.skills.guard import LOOK_PERIOD

if TYPE_CHECKING:
    from mmrf_cli.loop.episode_log import EpisodeLog
    from mmrf_cli.loop.episode_record import EpisodeResult, PathMeter, View
    from mmrf_cli.loop.timeline import Timeline
    from mmrf_cli.loop.trace import Trace
    from mmrf_cli.scenario import Action
    from mmrf_cli.sim.world import World


#: How long the loop holds still between two attempts while it waits [s].
HOLD = 0.25
#: How often a hold that may end early looks [s]: as often as the Robot Controller's guard.
LOOK = LOOK_PERIOD


class StepWatcher(Protocol):
    """Sees the world after every physics step; it must only observe (no stepping, no
    changes), so a watched run gives the result an unwatched one does."""

    def __call__(self, world: World, view: View, t: float) -> None:
        """``t``: simulated seconds since execution started [s]."""


class Pacer:
    """Steps, holds and pauses of one episode, with the person's timed interference.

    Args:
        world: the physics world.
        timeline: the scenario's interference events still to come.
        log: the episode's log (interference is logged, the view is shown to the watcher).
        trace: the run's trace.
        meter: sums the executed path.
        result: the record (planning pauses are added to it).
        watcher: sees the world after every step, or None.
    """

    def __init__(
        self,
        world: World,
        timeline: Timeline,
        log: EpisodeLog,
        trace: Trace,
        meter: PathMeter,
        result: EpisodeResult,
        watcher: StepWatcher | None,
    ) -> None:
        self.world = world
        self.timeline = timeline
        self.log = log
        self.trace = trace
        self.meter = meter
        self.result = result
        self.watcher = watcher
        #: Thinking charged but not held for yet, under half a physics step [s] (:meth:`owe`).
        self.owed = 0.0
        #: Asked every :data:`LOOK` while the robot holds still (the loop's look-out for
        #: obstacles coming at the arm); it may move the arm and step the world.
        self.still: Callable[[], None] | None = None
        self._looked = -math.inf  # world step of the look-out's last look
        self._contacts = 0  # robot-obstacle contacts logged so far
        self._obstacles = tuple(o.name for o in world.scenario.obstacles)

    def step(self) -> None:
        """One physics step, a robot-obstacle contact it began logged, the obstacles' paths
        sampled for the trace, then the watcher."""
        self.world.step()
        if self._obstacles and self.trace.obstacles_due(now := self.log.now()):
            pose = self.world.obstacle_pose
            self.trace.sample_obstacles(now, {n: pose(n)[0] for n in self._obstacles})
        contacts = self.world.obstacle_contacts
        for _, obstacle, link in contacts[self._contacts :]:
            self.log.log("execution", f"contact: robot link {link} touched the obstacle {obstacle}")
        self._contacts = len(contacts)
        if self.watcher is not None:
            now = self.log.now()
            self.log.view.t = now
            self.watcher(self.world, self.log.view, now)

    def hold(
        self,
        duration: float,
        lane: str = "hold",
        label: str = "",
        until: Callable[[], bool] | None = None,
    ) -> None:
        """The robot holds still for ``duration`` [s] while the world goes on; the trace
        files the time under ``lane``. ``until``, asked every :data:`LOOK` [s], ends the hold
        early when it says True. The look-out (:attr:`still`) looks every :data:`LOOK` of
        holding still, counted across holds: a run of short pauses (planner cycles a few
        milliseconds each) must not leave the still arm blind to what comes at it."""
        steps = max(1, round(duration / self.world.time_step))
        every = max(1, round(LOOK / self.world.time_step))
        start = self.log.now()
        end = self.world.steps + steps
        i = 0
        while self.world.steps < end:
            for ev in self.timeline.due(self.log.now()):
                self.interfere(ev.do)
            self.step()
            i += 1
            if self.still is not None and self.world.steps - self._looked >= every:
                self._looked = self.world.steps
                self.still()  # a retreat steps the world: the hold ends on time all the same
            if i % every or self.world.steps >= end:
                continue
            if until is not None and until():
                break
        self.trace.span(lane, start, self.log.now(), label)

    def pause(self, duration: float, lane: str = "planning") -> None:
        """Thinking for ``duration`` [s]: charged to the clock, the robot holding still."""
        if duration <= 0:
            return
        self.result.planning_pause += duration
        self.hold(duration, lane)

    def owe(self, duration: float, lane: str = "planning") -> None:
        """Thinking for ``duration`` [s] that may be far shorter than a physics step: held
        for in whole steps, the rest owed to the next call, so that many short calls hold
        the robot for what they add up to, not for a step each (as :meth:`pause` would)."""
        owed = self.owed + duration
        steps = round(owed / self.world.time_step)
        self.owed = owed - steps * self.world.time_step
        if steps:
            self.pause(steps * self.world.time_step, lane)

    def sample(self) -> None:
        """The executed path's sample of now, for the meter and the trace."""
        x = self.world.grasp_pose()[0]
        self.meter.add(self.world.q, x)
        self.trace.sample(self.log.now(), x)

    def interfere(self, action: Action) -> None:
        """A person acts on the world, now; the log says what was done."""
        detail = self.world.apply(action, settle=0.0)
        self.log.log("interference", detail)
        self.trace.moment("interference", self.log.now(), detail)
