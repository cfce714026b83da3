"""``move_free b``: to the approach pose above b's grasp, the hand empty (paper, Section III-A)."""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

from mmrf_cli.core.subtask import PlanState, Subtask, SubtaskType
from mmrf_cli.skills.skill_result import SkillResult, SkillStatus, Target
from mmrf_cli.skills.transit import TransitSkill

if TYPE_CHECKING:
    from mmrf_cli.skills.primitives import Primitives


class MoveFree(TransitSkill):
    """A collision-free motion with the gripper empty to :data:`APPROACH` above the grasp its
    pick will use; its end state moves the arm only."""

    type = SubtaskType.MOVE_FREE

    def target(self, tools: Primitives, st: Subtask, start: PlanState) -> Target | SkillResult:
        block, grasp = st.args[0], st.params.grasp
        assert grasp is not None
        q, why = self.approach(tools, st, start, start.poses[block], grasp, None)
        if q is None:
            return SkillResult(SkillStatus.NO_TARGET, reason=f"{st}: approach pose {why}")
        blocked = tools.blocking(q, None, ())
        if blocked is not None:
            return blocked
        return Target(q, replace(start, q=tuple(map(float, q)), held=None))
