"""Escalation when the Robot Controller fails the same subtask again and again (paper, Section
III-D: an execution failure is retried, not replanned; but a retry that keeps failing the
same way is no chance event, and must not loop until the time limit).

Failures are counted per subtask until it succeeds once, whatever runs in between: a place
that fails, its move_hold run again and the place failing again is the same loop. After
:data:`REPLAN_AFTER` failures of one subtask, the TAMP Solver replans (new params, new order);
after :data:`GIVE_UP_AFTER`, the run fails, naming the subtask and why. Three: a hand in the
way or a slipped grasp rarely repeats three times, and a fourth attempt after a replan costs a
few seconds at most.
"""

from __future__ import annotations

from enum import Enum
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from mmrf_cli.core.subtask import SubtaskRef

#: Failures of one subtask before the TAMP Solver replans.
REPLAN_AFTER = 3
#: Failures of one subtask before the run fails.
GIVE_UP_AFTER = 6


class Escalation(str, Enum):
    """What a failure streak calls for."""

    RETRY = "retry"  # try the subtask again, as the paper does
    REPLAN = "replan"  # replan at TAMP level
    GIVE_UP = "give up"  # fail the run, with the reason


class FailureStreak:
    """Counts execution failures of each subtask since it last succeeded."""

    def __init__(self) -> None:
        self._failures: dict[SubtaskRef, int] = {}
        self.count = 0  # of the subtask recorded last

    def record(self, ref: SubtaskRef, ok: bool) -> Escalation:
        """Notes how an execution of ``ref`` ended; what to do next."""
        if ok:
            self._failures.pop(ref, None)
            self.count = 0
            return Escalation.RETRY
        self.count = self._failures[ref] = self._failures.get(ref, 0) + 1
        if self.count >= GIVE_UP_AFTER:
            return Escalation.GIVE_UP
        return Escalation.REPLAN if self.count == REPLAN_AFTER else Escalation.RETRY
