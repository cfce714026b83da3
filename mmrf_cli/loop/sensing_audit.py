"""What the camera's errors did to a run (``sensing.mode: camera``): each decision of the loop
is checked against the ground truth, which the loop itself never reads.

A decision is *misread* when the State Evaluator's L_curr from the camera differs from the one
the true poses give, or a block's estimate is more than :data:`STALE` from the truth (hidden
after it moved, or mislocated). The audit counts the decisions, the misread ones, the
subtasks started, TAMP replans made and execution failures that came on a misread, and the
waits (the Subtask Scheduler
finding no actual plan, the Subtask Planner finding P_a infeasible) that began on a misread:
how many of those ended by themselves, before the patience (paper, Section IV-B: 20 s and
10 s) ran out and a replan was made.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from mmrf_cli.components.state_evaluator import StateEvaluator
    from mmrf_cli.core.predicates import Fact
    from mmrf_cli.core.state import NumericState
    from mmrf_cli.sim.world import World

#: An estimate this far from the truth is misread [m] (the error of a block seen is 2-3 mm).
STALE = 0.01


class SensingAudit:
    """Counts what the camera's misreads caused in one episode.

    Args:
        world: the physics world (its ground truth is read here only).
        evaluator: the loop's State Evaluator.
    """

    def __init__(self, world: World, evaluator: StateEvaluator) -> None:
        self.world, self.evaluator = world, evaluator
        self.decisions = self.misread = 0
        self.replans = self.replans_misread = 0
        self.failures_misread = self.started_misread = 0
        self.now = False  # the last decision was misread
        self._waits: dict[str, bool] = {}  # open wait -> it began on a misread
        self.waits_misread = self.waits_misread_ended = 0

    def check(self, measured: NumericState, logic: frozenset[Fact]) -> bool:
        """Notes a decision made on ``measured`` and its L_curr ``logic``; whether misread."""
        truth = self.world.numeric_state(noise=False)
        error = np.linalg.norm(measured.positions - truth.positions, axis=1)
        self.now = bool(self.evaluator.evaluate(truth) != logic or np.any(error > STALE))
        self.decisions += 1
        self.misread += self.now
        return self.now

    def replanned(self) -> None:
        """A TAMP replan, on the last decision; every open wait ends with it."""
        self.replans += 1
        self.replans_misread += self.now
        self._waits.clear()

    def started(self) -> None:
        """A subtask starts on the last decision."""
        self.started_misread += self.now

    def failed(self) -> None:
        """An execution failure of a subtask started on the last decision."""
        self.failures_misread += self.now

    def wait(self, kind: str, waiting: bool) -> None:
        """Whether a wait of ``kind`` (``scheduler`` or ``planner``) goes on at this decision:
        its start is noted, and its end without a replan."""
        if waiting and kind not in self._waits:
            self._waits[kind] = self.now
            self.waits_misread += self.now
        elif not waiting and kind in self._waits:
            self.waits_misread_ended += self._waits.pop(kind)

    def stats(self) -> dict[str, Any]:
        """For the episode record's ``sensing``."""
        return {
            "decisions": self.decisions,
            "misread_decisions": self.misread,
            "replans": self.replans,
            "subtasks_started_on_misread": self.started_misread,
            "replans_on_misread": self.replans_misread,
            "failures_on_misread": self.failures_misread,
            "waits_on_misread": self.waits_misread,
            "waits_on_misread_ended_by_themselves": self.waits_misread_ended,
        }
