"""Running one subtask to its end (paper, Section III-D): the Robot Controller steps it while
the world goes on, interference included, and the Subtask Planner verifies the rest of P_a
from the subtask's expected end state beside it."""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from mmrf_cli.components.execution_result import ControllerStatus
from mmrf_cli.skills.viewpoint import Viewpoint

if TYPE_CHECKING:
    from mmrf_cli.components.execution_result import ExecutionResult
    from mmrf_cli.core.subtask import PlanState, Subtask
    from mmrf_cli.loop.episode_log import EpisodeLog
    from mmrf_cli.loop.pacing import Pacer
    from mmrf_cli.loop.rig import Rig
    from mmrf_cli.skills.detour import Detour
    from mmrf_cli.skills.evasion import Retreat


class SubtaskRunner:
    """Executes subtasks on a rig, one at a time.

    Args:
        rig: the worlds and components.
        pacer: steps the world.
        log: the episode's log.
    """

    def __init__(self, rig: Rig, pacer: Pacer, log: EpisodeLog) -> None:
        self.rig = rig
        self.pacer = pacer
        self.log = log
        self._viewpoints: Viewpoint | None = None  # built on the first look again

    def execute(self, subtask: Subtask, rest: tuple[Subtask, ...]) -> ExecutionResult:
        """Runs one subtask to its end; meanwhile the planner verifies ``rest`` (the rest of
        P_a, or nothing) from its expected end state."""
        rig, pacer, log = self.rig, self.pacer, self.log
        log.mark(subtask, "current")
        began = rig.t
        rig.controller.start(subtask)
        beside = rest and subtask.end is not None
        if beside:
            rig.activity.want(rest, self._expected_end(subtask), rig.t)
        pacer.sample()
        detours = len(rig.controller.detours)
        while True:
            due = pacer.timeline.due(rig.t)
            for ev in due:
                pacer.interfere(ev.do)
            if beside:
                if due:  # the planner takes the scene as measured now
                    rig.activity.want(rest, self._expected_end(subtask), rig.t)
                else:
                    rig.activity.poll(rig.t)
            status = rig.controller.step()
            if len(rig.controller.detours) > detours:
                self._detour(rig.controller.detours[detours])
                detours += 1
            if status is not ControllerStatus.RUNNING:
                break
            pacer.step()
            pacer.sample()
        outcome = rig.controller.result
        assert outcome is not None
        self._record(subtask, outcome, began)
        for ev in pacer.timeline.after(subtask.ref):
            pacer.interfere(ev.do)
        return outcome

    def evade(self, retreat: Retreat) -> None:
        """Moves the still arm along ``retreat`` to its end, the world going on meanwhile."""
        rig, pacer = self.rig, self.pacer
        began = rig.t
        rig.controller.start_retreat(retreat)
        self._until_still()
        self.log.result.retreats += 1
        pacer.trace.span("retreat", began, rig.t, f"from {retreat.obstacle}")

    def look_again(self, block: str) -> None:
        """After a failure that put ``block``'s estimate in doubt, with a camera: the arm moves
        to where it hides nothing of the block and its surroundings
        (:class:`~mmrf_cli.skills.viewpoint.Viewpoint`) and holds for the camera's next frame,
        so that the next try starts from what the camera sees, not from what it saw last."""
        rig, pacer = self.rig, self.pacer
        camera = rig.world.camera
        if camera is None:
            return
        began, since = rig.t, rig.world.time
        numeric = rig.world.numeric_state()
        last = numeric.positions[numeric.index(block)]
        rig.planning_world.set_state(numeric)
        q = np.asarray(numeric.q, dtype=float)
        path = self._viewpoint().find(q, (tuple(last), (0.0, 0.0, 0.0, 1.0)),
                                      rig.scenario.block(block).size)  # fmt: skip
        rig.controller.start_look(path if path is not None else np.array([q, q]))
        self._until_still()
        estimate = camera.sensor.estimates.get(block)
        how = "the arm moves out of the camera's view of it" if path is not None else (
            "the arm hides nothing of it")
        if estimate is not None and estimate.seen >= since:
            moved = float(np.linalg.norm(np.asarray(estimate.position) - last))
            found = f"seen {moved * 100:.1f} cm from where it was last seen"
        else:
            found = (f"not seen: lost, last seen at ({last[0]:.3f}, {last[1]:.3f}, "
                     f"{last[2]:.3f})")  # fmt: skip
        self.log.log("execution", f"look again at {block}: {how}; {found}")
        pacer.trace.span("look", began, rig.t, block)

    def _until_still(self) -> None:
        """Steps the world until the controller's motion of the still arm (a retreat, a
        look) has ended, the person's timed interference going on meanwhile."""
        rig, pacer = self.rig, self.pacer
        pacer.sample()
        while True:
            for ev in pacer.timeline.due(rig.t):
                pacer.interfere(ev.do)
            if rig.controller.step() is not ControllerStatus.RUNNING:
                break
            pacer.step()
            pacer.sample()

    def _viewpoint(self) -> Viewpoint:
        if self._viewpoints is None:
            rig = self.rig
            assert rig.world.camera is not None
            self._viewpoints = Viewpoint(
                rig.planning_world, rig.planner.motion_planner, rig.planning_world.kinematics,
                [sensor.view for sensor in rig.world.camera.sensors],
            )
        return self._viewpoints

    def _detour(self, detour: Detour) -> None:
        """Logs a detour the arm has just taken."""
        self.log.result.detours += 1
        self.log.result.detour_decisions.append(detour.decided_in)
        how = (
            "out of its way first, then on behind it" if detour.horizon <= 0
            else f"around where it goes in {detour.horizon:g} s"
        )
        if detour.quicker:
            how = f"a quicker way, the prediction having changed: {how}"
        self.log.log("execution", f"detour around the obstacle {detour.obstacle} ({how})")
        self.pacer.trace.moment("detour", self.rig.t, f"around {detour.obstacle}")

    def _record(self, subtask: Subtask, outcome: ExecutionResult, began: float) -> None:
        result, log = self.log.result, self.log
        result.subtasks_executed += 1
        result.executed.append(str(subtask))
        self.pacer.trace.span("subtask", began, self.rig.t, str(subtask))
        if outcome:
            log.mark(subtask, "done")
            log.log("execution", f"{subtask} done ({outcome.duration:.1f} s)")
        else:
            log.mark(subtask, "pending")
            self.pacer.trace.moment("failure", self.rig.t, f"{subtask}: {outcome.reason}")
            log.log("execution", f"{subtask} failed: {outcome.reason}; it will be tried again")

    def _expected_end(self, subtask: Subtask) -> PlanState:
        """chi_end of the running subtask as planned, with every other block and every
        obstacle as measured."""
        assert subtask.end is not None
        measured, _ = self.rig.measure()
        own = subtask.args[0]
        poses = {**measured.poses, own: subtask.end.poses[own]}
        return replace(subtask.end, poses=poses, obstacles=measured.obstacles)
