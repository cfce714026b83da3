"""The loop's rules for people moving about the robot, between its decisions: out of the way
of an obstacle coming at the still arm (every framework), and for a framework that follows
obstacles (:attr:`~mmrf_cli.loop.frameworks.Framework.follows_obstacles`): verdicts on where
a moving obstacle will be, the verified part of P_a started while a hand is about, and a
motion the guard would stop at once held back.
"""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING, Protocol

from mmrf_cli.loop.pacing import HOLD

if TYPE_CHECKING:
    from mmrf_cli.components.subtask_planner import CycleResult
    from mmrf_cli.core.subtask import PlanState, Subtask
    from mmrf_cli.loop.episode_log import EpisodeLog
    from mmrf_cli.loop.obstacle_watch import ObstacleWatch
    from mmrf_cli.loop.pacing import Pacer
    from mmrf_cli.loop.rig import Rig
    from mmrf_cli.loop.subtask_run import SubtaskRunner

#: How far ahead a moving obstacle is placed for the verdicts [s]: about the time a subtask
#: takes to reach where it works (a transit's 1-2 s, a descent's 0.5-1 s).
PREDICTION = 1.0


class Following(Protocol):
    """What these rules ask of a framework."""

    follows_obstacles: bool
    reroutes: bool


class MovingObstacles:
    """The rules for moving obstacles of one episode's loop.

    Args:
        rig: the worlds and the components.
        log: the episode's log.
        pacer: spends simulated time.
        runner: runs the still arm's motions (a retreat).
        watch: the obstacles as the loop measures them.
        policy: the framework.
    """

    def __init__(
        self,
        rig: Rig,
        log: EpisodeLog,
        pacer: Pacer,
        runner: SubtaskRunner,
        watch: ObstacleWatch,
        policy: Following,
    ) -> None:
        self.rig, self.log, self.pacer, self.runner = rig, log, pacer, runner
        self.watch, self.policy = watch, policy
        self._no_way_out = ""  # the obstacle last found coming with no retreat from it
        self._held_for = ""  # the obstacle a subtask last waited for

    def past(self, actual: tuple[Subtask, ...], cycle: CycleResult, current: PlanState) -> bool:
        """Whether the verified subtasks before P_a's infeasible one may start: for a policy
        that follows obstacles, while one is about (a person's hand, which may be gone by the
        time the arm gets there). A block in the way stays there; a hand seldom does."""
        k = cycle.infeasible
        if not self.policy.follows_obstacles or not k:
            return False
        about = self.watch.about(current.obstacles)
        if not about:
            return False
        self.log.log(
            "motion",
            f"{actual[k]} infeasible at motion level ({cycle.reason}) while {', '.join(about)} "
            f"is about: {actual[0]} starts, verified",
        )
        return True

    def ahead(self, current: PlanState) -> PlanState:
        """``current`` with each obstacle measured moving where it will be
        :data:`PREDICTION` from now: a hand leaving where the next subtask goes does not hold
        the arm until it has gone (the guard still watches it, on its measured velocity, and
        a motion it would stop at once waits: :meth:`held_back`)."""
        moved = self.rig.controller.obstacles_ahead(PREDICTION)
        if not moved:
            return current
        return replace(current, obstacles={**current.obstacles, **moved})

    def look_out(self) -> None:
        """While the robot holds still: out of the way of an obstacle coming at the arm."""
        rig = self.rig
        found = rig.controller.look_out(lambda: rig.measure()[0].held)
        if found is None:
            return
        name, retreat = found
        if retreat is None:
            if self._no_way_out != name:
                self._no_way_out = name
                self.log.log(
                    "execution", f"the obstacle {name} comes at the still arm: no retreat is free"
                )
            return
        self._no_way_out = ""
        d = retreat.direction
        self.log.log(
            "execution",
            f"retreat from the obstacle {name}: the hand moves ({d[0]:+.2f}, {d[1]:+.2f}, "
            f"{d[2]:+.2f}) for {retreat.duration:.1f} s",
        )
        self.runner.evade(retreat)

    def held_back(self, first: Subtask) -> bool:
        """Whether ``first`` waits, the robot holding still, because the guard would stop it
        at once for an obstacle measured coming into its way: started, it would fail, and the
        arm would hold where the guard braked it, nearer the obstacle. A transit with
        re-routing starts all the same: its detour goes around the obstacle."""
        assert first.motion is not None
        if self.policy.reroutes and first.motion.segments[0].kind == "transit":
            return False
        controller = self.rig.controller
        halt = controller.would_stop(first)
        if halt is None:
            self._held_for = ""
            return False
        if self._held_for != halt.obstacle:
            self._held_for = halt.obstacle
            self.log.log(
                "execution",
                f"{first} waits: the obstacle {halt.obstacle} is coming into its way "
                f"({halt.ahead:.2f} s into it)",
            )
        self.pacer.hold(
            HOLD, label="obstacle coming", until=lambda: controller.would_stop(first) is None
        )
        return True
