"""The interference timeline: which events are due, each fired once, in the order they come."""

from __future__ import annotations

from collections.abc import Callable, Sequence

from mmrf_cli.core.subtask import SubtaskRef
from mmrf_cli.scenario import Interference, TriggerKind


class Timeline:
    """The scenario's interference events, waiting for their triggers.

    Args:
        events: the scenario's timeline, in file order.
    """

    def __init__(self, events: Sequence[Interference]) -> None:
        self._pending = list(events)

    @property
    def pending(self) -> tuple[Interference, ...]:
        """Events that have not fired yet."""
        return tuple(self._pending)

    def at_start(self) -> list[Interference]:
        """Events triggered by the initial plan being made."""
        return self._take(lambda e: e.when.kind is TriggerKind.START)

    def due(self, t: float) -> list[Interference]:
        """Timed events whose time has come by ``t`` [s since execution started]."""
        return self._take(
            lambda e: e.when.kind is TriggerKind.AT and e.when.time is not None and e.when.time <= t
        )

    def before(self, subtask: SubtaskRef) -> list[Interference]:
        """Events triggered by ``subtask`` starting."""
        return self._take(lambda e: e.when.kind is TriggerKind.BEFORE and e.when.subtask == subtask)

    def after(self, subtask: SubtaskRef) -> list[Interference]:
        """Events triggered by ``subtask`` ending."""
        return self._take(lambda e: e.when.kind is TriggerKind.AFTER and e.when.subtask == subtask)

    def _take(self, hit: Callable[[Interference], bool]) -> list[Interference]:
        fired = [e for e in self._pending if hit(e)]
        self._pending = [e for e in self._pending if not hit(e)]
        return fired
