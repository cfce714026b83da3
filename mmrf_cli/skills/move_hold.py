"""``move_hold b s``: carrying b to the approach pose above its placement on s (paper,
Section III-A)."""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

from mmrf_cli.core.subtask import PlanState, Subtask, SubtaskType
from mmrf_cli.skills.primitives import held_block_pose
from mmrf_cli.skills.skill_result import SkillResult, SkillStatus, Target
from mmrf_cli.skills.surfaces import placement_pose
from mmrf_cli.skills.transit import TransitSkill

if TYPE_CHECKING:
    from mmrf_cli.skills.primitives import Primitives


class MoveHold(TransitSkill):
    """A collision-free motion carrying the block to :data:`APPROACH` above its placement; the
    block travels with the gripper and must still be in it at the end."""

    type = SubtaskType.MOVE_HOLD
    holding = True
    holds_after = True

    def target(self, tools: Primitives, st: Subtask, start: PlanState) -> Target | SkillResult:
        block, grasp, placement = st.args[0], st.params.grasp, st.params.placement
        assert grasp is not None and placement is not None
        pose = placement_pose(tools.scenario, placement, start.poses)
        # Only the approach pose matters here: a block lying on the placement makes the
        # place infeasible, not the move above it (as in the paper's heavy interference).
        q, why = self.approach(tools, st, start, pose, grasp, grasp)
        if q is None:
            return SkillResult(SkillStatus.NO_TARGET, reason=f"{st}: approach pose {why}")
        blocked = tools.blocking(q, grasp, ())
        if blocked is not None:
            return blocked
        carried = held_block_pose(tools.world, q, grasp)
        return Target(
            q,
            replace(
                start, poses={**start.poses, block: carried}, q=tuple(map(float, q)), held=grasp
            ),
        )
