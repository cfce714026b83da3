"""Running one subtask to its end (paper, Section III-D): the Robot Controller steps it while
the world goes on, interference included, and the Subtask Planner verifies the rest of P_a
from the subtask's expected end state beside it."""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

from mmrf_cli.components.robot_controller import ControllerStatus
from mmrf_cli.loop.pacing import Pacing

if TYPE_CHECKING:
    from mmrf_cli.components.robot_controller import ExecutionResult, RobotController
    from mmrf_cli.core.subtask import PlanState, Subtask
    from mmrf_cli.loop.planner_activity import PlannerActivity


class SubtaskRun(Pacing):
    """:class:`~mmrf_cli.loop.episode.Episode` sets ``controller`` and ``activity`` and
    provides ``t`` and ``_measure`` (chi_curr and L_curr measured now)."""

    controller: RobotController
    activity: PlannerActivity
    t: float

    def _execute(self, subtask: Subtask, rest: tuple[Subtask, ...]) -> ExecutionResult:
        """Runs one subtask to its end; meanwhile the planner verifies the rest of P_a from
        its expected end state."""
        self._mark(subtask, "current")
        began = self.t
        self.controller.start(subtask)
        beside = rest and subtask.end is not None
        if beside:
            self.activity.want(rest, self._expected_end(subtask), self.t)
        self._meter_sample()
        while True:
            due = self.timeline.due(self.t)
            for ev in due:
                self._interfere(ev.do)
            if beside:
                if due:  # the planner takes the scene as measured now
                    self.activity.want(rest, self._expected_end(subtask), self.t)
                else:
                    self.activity.poll(self.t)
            status = self.controller.step()
            if status is not ControllerStatus.RUNNING:
                break
            self._step()
            self._meter_sample()
        outcome = self.controller.result
        assert outcome is not None
        self.result.subtasks_executed += 1
        self.result.executed.append(str(subtask))
        self.trace.span("subtask", began, self.t, str(subtask))
        if outcome:
            self._mark(subtask, "done")
            self._log("execution", f"{subtask} done ({outcome.duration:.1f} s)")
        else:
            self._mark(subtask, "pending")
            self.trace.moment("failure", self.t, f"{subtask}: {outcome.reason}")
            self._log("execution", f"{subtask} failed: {outcome.reason}; it will be tried again")
        for ev in self.timeline.after(subtask.ref):
            self._interfere(ev.do)
        return outcome

    def _expected_end(self, subtask: Subtask) -> PlanState:
        """chi_end of the running subtask as planned, with every other block and every
        obstacle as measured."""
        assert subtask.end is not None
        measured, _ = self._measure()
        own = subtask.args[0]
        poses = {**measured.poses, own: subtask.end.poses[own]}
        return replace(subtask.end, poses=poses, obstacles=measured.obstacles)
