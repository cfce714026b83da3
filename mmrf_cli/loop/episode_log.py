"""What an episode tells as it runs: its events, its failure reason, the live view."""

from __future__ import annotations

import time
from typing import TYPE_CHECKING

from mmrf_cli.loop.episode_record import EpisodeResult, Event, View

if TYPE_CHECKING:
    from collections.abc import Callable

    from mmrf_cli.core.subtask import Subtask
    from mmrf_cli.loop.trace import Trace
    from mmrf_cli.scenario import Action
    from mmrf_cli.sim.world import World


class EpisodeLog:
    """The record and live view of an episode; :class:`~mmrf_cli.loop.episode.Episode` sets
    ``result``, ``view``, ``trace``, ``observer`` and ``world``, and ``t`` once execution
    starts."""

    result: EpisodeResult
    trace: Trace
    view: View
    observer: Callable[[View], None] | None
    world: World

    @property
    def _now(self) -> float:
        return self.t if hasattr(self, "t0") else 0.0  # type: ignore[attr-defined]

    def _mark(self, subtask: Subtask, state: str) -> None:
        self.view.mark(subtask, state)
        self._notify()

    def _log(self, level: str, detail: str) -> None:
        event = Event(self._now, level, detail)
        self.result.events.append(event)
        self.view.events.append(event)
        self._notify()

    def _interfere(self, action: Action) -> None:
        """A person acts on the world, now; the log says what was done."""
        detail = self.world.apply(action, settle=0.0)
        self._log("interference", detail)
        self.trace.moment("interference", self._now, detail)

    def _fail(self, reason: str) -> None:
        self.result.failure_reason = reason
        self._log("tamp", f"failed: {reason}")

    def _notify(self) -> None:
        if self.observer is not None:
            self.view.t = self._now
            self.view.wall = time.perf_counter() - getattr(self, "wall0", time.perf_counter())
            self.observer(self.view)
