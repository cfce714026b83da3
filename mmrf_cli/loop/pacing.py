"""How an episode spends simulated time: physics steps while the robot executes, holds still
or waits for thinking, each step shown to a watcher (a video recorder, a paced viewer) and
each hold and pause written to the run's trace."""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol

from mmrf_cli.loop.episode_log import EpisodeLog

if TYPE_CHECKING:
    from mmrf_cli.loop.episode_record import PathMeter, View
    from mmrf_cli.loop.timeline import Timeline
    from mmrf_cli.sim.world import World


class StepWatcher(Protocol):
    """Sees the world after every physics step; it must only observe (no stepping, no
    changes), so a watched run gives the result an unwatched one does."""

    def __call__(self, world: World, view: View, t: float) -> None:
        """``t``: simulated seconds since execution started [s]."""


class Pacing(EpisodeLog):
    """Steps, holds and pauses; :class:`~mmrf_cli.loop.episode.Episode` sets ``meter``,
    ``watcher`` and ``timeline``."""

    meter: PathMeter
    watcher: StepWatcher | None
    timeline: Timeline
    #: Thinking charged but not held for yet, under half a physics step [s] (:meth:`_owe`).
    _owed: float = 0.0

    def _step(self) -> None:
        """One physics step, then the watcher."""
        self.world.step()
        if self.watcher is not None:
            self.view.t = self._now
            self.watcher(self.world, self.view, self._now)

    def _hold(self, duration: float, lane: str = "hold", label: str = "") -> None:
        """The robot holds still for ``duration`` [s] while the world goes on; the trace
        files the time under ``lane``."""
        steps = max(1, round(duration / self.world.time_step))
        start = self._now
        for _ in range(steps):
            for ev in self.timeline.due(self._now):
                self._interfere(ev.do)
            self._step()
        self.trace.span(lane, start, self._now, label)

    def _pause(self, duration: float, lane: str = "planning") -> None:
        """Thinking for ``duration`` [s]: charged to the clock, the robot holding still."""
        if duration <= 0:
            return
        self.result.planning_pause += duration
        self._hold(duration, lane)

    def _owe(self, duration: float, lane: str = "planning") -> None:
        """Thinking for ``duration`` [s] that may be far shorter than a physics step: held
        for in whole steps, the rest owed to the next call, so that many short calls hold
        the robot for what they add up to, not for a step each (as :meth:`_pause` would)."""
        owed = self._owed + duration
        steps = round(owed / self.world.time_step)
        self._owed = owed - steps * self.world.time_step
        if steps:
            self._pause(steps * self.world.time_step, lane)

    def _meter_sample(self) -> None:
        x = self.world.grasp_pose()[0]
        self.meter.add(self.world.q, x)
        self.trace.sample(self._now, x)
