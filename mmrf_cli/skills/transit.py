"""Transit skills: one collision-free joint path between two free configurations (move_free,
move_hold), kept while it stays valid and shortened further every cycle (anytime)."""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING

import numpy as np

from mmrf_cli.core.geometry import Pose
from mmrf_cli.core.subtask import Grasp, Motion, PlanState, Subtask
from mmrf_cli.skills.clear_ik import approach_above
from mmrf_cli.skills.execution import check_held
from mmrf_cli.skills.skill import APPROACH, Skill
from mmrf_cli.skills.skill_result import SkillResult, Target

if TYPE_CHECKING:
    from mmrf_cli.skills.execution import Executor
    from mmrf_cli.skills.primitives import Primitives


#: An approach within this of the prior version's end is on the same elbow [rad, per joint].
SAME_ELBOW = 0.5


class TransitSkill(Skill):
    """A transit: OMPL motion (straight line first), reused while valid; executed as planned."""

    transit = True

    @staticmethod
    def approach(
        tools: Primitives,
        st: Subtask,
        start: PlanState,
        pose: Pose,
        grasp: Grasp,
        held: Grasp | None,
    ) -> tuple[np.ndarray | None, str]:
        """(7,) configuration :data:`APPROACH` above ``grasp`` of a block at ``pose``
        (:func:`approach_above`), on the elbow the subtask's prior version ended at when IK
        from the start lands on another: the binder may have chosen that elbow because the
        next subtask's descent is clear only from there, and a subtask verified again alone
        (RLDS) must not lose it."""
        q, why = approach_above(tools, pose, grasp, APPROACH, start.q, held)
        if q is None or st.end is None:
            return q, why
        prior = np.asarray(st.end.q, dtype=float)
        if np.max(np.abs(q - prior)) <= SAME_ELBOW:
            return q, why
        kept, _ = approach_above(tools, pose, grasp, APPROACH, st.end.q, held)
        if kept is not None and np.max(np.abs(kept - prior)) <= SAME_ELBOW:
            return kept, ""
        return q, why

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
