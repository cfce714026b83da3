"""Escalation when the Robot Controller fails the same subtask again and again (paper, Section
III-D: an execution failure is retried, not replanned; but a retry that keeps failing the
same way is no chance event, and must not loop until the time limit).

After :data:`REPLAN_AFTER` failures of one subtask in a row, the TAMP Solver replans (new
params, new order); after :data:`GIVE_UP_AFTER`, the run fails, naming the subtask and why.
Three: a hand in the way or a slipped grasp rarely repeats three times, and a fourth attempt
after a replan costs a few seconds at most.
"""

from __future__ import annotations

from enum import Enum

from mmrf_cli.core.subtask import SubtaskRef

#: Failures of one subtask in a row before the TAMP Solver replans.
REPLAN_AFTER = 3
#: Failures of one subtask in a row before the run fails.
GIVE_UP_AFTER = 6


class Escalation(str, Enum):
    """What a failure streak calls for."""

    RETRY = "retry"  # try the subtask again, as the paper does
    REPLAN = "replan"  # replan at TAMP level
    GIVE_UP = "give up"  # fail the run, with the reason


class FailureStreak:
    """Counts execution failures of the same subtask in a row."""

    def __init__(self) -> None:
        self.ref: SubtaskRef | None = None
        self.count = 0

    def record(self, ref: SubtaskRef, ok: bool) -> Escalation:
        """Notes how an execution of ``ref`` ended; what to do next."""
        if ok:
            self.ref, self.count = None, 0
            return Escalation.RETRY
        self.count = self.count + 1 if ref == self.ref else 1
        self.ref = ref
        if self.count >= GIVE_UP_AFTER:
            return Escalation.GIVE_UP
        return Escalation.REPLAN if self.count == REPLAN_AFTER else Escalation.RETRY
