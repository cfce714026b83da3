"""Transit skills: one collision-free joint path between two free configurations (move_free,
move_hold), kept while it stays valid and shortened further every cycle (anytime)."""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING

import numpy as np

from mmrf_cli.core.subtask import Motion, PlanState, Subtask
from mmrf_cli.skills.execution import check_held
from mmrf_cli.skills.skill import Skill
from mmrf_cli.skills.skill_result import SkillResult, Target

if TYPE_CHECKING:
    from mmrf_cli.skills.execution import Executor
    from mmrf_cli.skills.primitives import Primitives


class TransitSkill(Skill):
    """A transit: OMPL motion (straight line first), reused while valid; executed as planned."""

    transit = True

    @staticmethod
    def seed(st: Subtask, start: PlanState) -> tuple[float, ...]:
        """(7,) IK seed of the approach pose [rad]: where the subtask's prior version ended
        (the target its next subtask's descent was checked from: an elbow chosen for it stays
        chosen), else the start."""
        return st.end.q if st.end is not None else start.q

    def motion(
        self, tools: Primitives, st: Subtask, start: PlanState, target: Target, prior: Motion | None
    ) -> SkillResult:
        return tools.transit(st, start, target, prior)

    def execute(self, ctl: Executor, st: Subtask) -> Iterator[None]:
        assert st.motion is not None
        for i, seg in enumerate(st.motion.segments):
            path = np.array(seg.path, dtype=float)
            if i == 0:
                ctl.check_start(path[0])
            yield from ctl.follow(path, seg.kind, "on its way", held=seg.held)
            if seg.held is not None and seg.kind == "transit":
                check_held(ctl, st, "slipped out of the gripper", open_gripper=True)
