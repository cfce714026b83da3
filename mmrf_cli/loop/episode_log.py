"""What an episode tells as it runs: its events, its failure reason, the live view."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import TYPE_CHECKING

from mmrf_cli.loop.episode_record import EpisodeResult, Event, View

if TYPE_CHECKING:
    from mmrf_cli.core.subtask import Subtask

#: Called with the live view whenever something changes.
Observer = Callable[[View], None]


class EpisodeLog:
    """The event log, the record's failure reason and the live view of one episode.

    Args:
        result: the record the events go into.
        view: what a live display shows.
        observer: called with ``view`` whenever something changes (None: nobody watches).
        now: simulated seconds since execution started, as of now [s].
        wall0: ``time.perf_counter()`` when the run began [s].
    """

    def __init__(
        self,
        result: EpisodeResult,
        view: View,
        observer: Observer | None,
        now: Callable[[], float],
        wall0: float,
    ) -> None:
        self.result = result
        self.view = view
        self.observer = observer
        self.now = now
        self.wall0 = wall0

    def mark(self, subtask: Subtask, state: str) -> None:
        """Shows ``subtask``'s row of the plan as pending, current or done."""
        self.view.mark(subtask, state)
        self.notify()

    def log(self, level: str, detail: str) -> None:
        """One event, now."""
        event = Event(self.now(), level, detail)
        self.result.events.append(event)
        self.view.events.append(event)
        self.notify()

    def fail(self, reason: str) -> None:
        """The run fails: ``reason`` says which subtask, which level, after how long."""
        self.result.failure_reason = reason
        self.log("tamp", f"failed: {reason}")

    def notify(self) -> None:
        """Hands the view, brought up to now, to the observer."""
        if self.observer is not None:
            self.view.t = self.now()
            self.view.wall = time.perf_counter() - self.wall0
            self.observer(self.view)
