"""Escalation of repeated execution failures: retry, then TAMP replanning, then a named failure."""

from __future__ import annotations

from mmrf_cli.core.subtask import SubtaskRef, SubtaskType
from mmrf_cli.loop.failure_streak import GIVE_UP_AFTER, REPLAN_AFTER, Escalation, FailureStreak

PICK = SubtaskRef(SubtaskType.PICK, ("green",))
MOVE = SubtaskRef(SubtaskType.MOVE_FREE, ("green",))


def test_the_same_failure_escalates_to_a_replan_then_to_giving_up():
    streak = FailureStreak()
    steps = [streak.record(PICK, False) for _ in range(GIVE_UP_AFTER)]
    assert steps[REPLAN_AFTER - 1] is Escalation.REPLAN
    assert steps.count(Escalation.REPLAN) == 1 and steps[-1] is Escalation.GIVE_UP
    assert all(s is Escalation.RETRY for s in steps[: REPLAN_AFTER - 1])


def test_a_success_starts_the_count_again_and_other_subtasks_do_not():
    streak = FailureStreak()
    for _ in range(REPLAN_AFTER - 1):
        streak.record(PICK, False)
        assert streak.record(MOVE, True) is Escalation.RETRY  # run again in between
    assert streak.record(PICK, False) is Escalation.REPLAN and streak.count == REPLAN_AFTER
    assert streak.record(MOVE, False) is Escalation.RETRY and streak.count == 1
    assert streak.record(PICK, True) is Escalation.RETRY and streak.count == 0
    assert streak.record(PICK, False) is Escalation.RETRY and streak.count == 1
