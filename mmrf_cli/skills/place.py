"""``place b s``: straight down to b's placement on s, open the gripper, straight back up; b
stays there (paper, Section III-A). Its logic precondition leaves out "nothing is on s": the
geometry finds a block in the way, as the paper's heavy interference needs."""

from __future__ import annotations

import math
from collections.abc import Collection, Iterator
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from mmrf_cli.core.geometry import cube_upright, relative_pose
from mmrf_cli.core.subtask import Grasp, GripperCommand, Motion, PlanState, Subtask, SubtaskType
from mmrf_cli.skills.execution import (
    ExecutionFailure,
    check_held,
    measured_poses,
    off_placement,
)
from mmrf_cli.skills.primitives import Carry, gripper_pose
from mmrf_cli.skills.samplers import PLACE_GAP, obstructions
from mmrf_cli.skills.skill import Skill, down_and_up_problem
from mmrf_cli.skills.skill_result import SkillResult, SkillStatus, Target, obstructed
from mmrf_cli.skills.surfaces import placement_pose

if TYPE_CHECKING:
    from mmrf_cli.skills.execution import Executor
    from mmrf_cli.skills.primitives import Carry, Primitives

#: A placed block rests within these of its placement, horizontally and vertically [m].
PLACE_XY_TOLERANCE = 0.015
PLACE_Z_TOLERANCE = 0.01


class Place(Skill):
    """Put the held block down at its placement: descend, open, lift.

    Executed on the surface's live pose: the descent is re-aimed at the placement on the
    surface where it is measured now, with the grasp as it is now (a block that shifted in the
    fingers still lands right). Fails when the block is not in the gripper or does not come to
    rest at its placement.
    """

    type = SubtaskType.PLACE
    holding = True

    def target(self, tools: Primitives, st: Subtask, start: PlanState) -> Target | SkillResult:
        block, grasp, placement = st.args[0], st.params.grasp, st.params.placement
        assert grasp is not None and placement is not None
        q0 = tuple(map(float, start.q))
        pose = placement_pose(tools.scenario, placement, start.poses)
        in_way = obstructions(tools.scenario, block, placement, start.poses)
        if in_way:
            return obstructed(st, in_way, "its placement")
        q, why = tools.ik_at(gripper_pose(pose, grasp, 0.0), start.q)
        if q is None:
            return SkillResult(SkillStatus.NO_TARGET, reason=f"{st}: placement pose {why}")
        # Released a hair above its support, the block drops onto it.
        (x, y, z), orn = pose
        rest = ((x, y, z - PLACE_GAP), orn)
        return Target(q, replace(start, poses={**start.poses, block: rest}, q=q0, held=None), pose)

    def motion(
        self, tools: Primitives, st: Subtask, start: PlanState, target: Target, prior: Motion | None
    ) -> SkillResult:
        block, grasp = st.args[0], st.params.grasp
        # The released block stays put: the retreating fingers may touch it, nothing else.
        down, up = Carry(grasp, ()), Carry(None, (block,))
        return tools.down_and_up(st, start, target, down, up, GripperCommand.OPEN)

    def check_executable(self, st: Subtask) -> str:
        if st.params.grasp is None:
            return f"{st}: no grasp bound; a {st.type.value} needs one"
        if st.params.placement is None:
            return f"{st}: no placement bound; a place needs one"
        return down_and_up_problem(st)

    def execute(self, ctl: Executor, st: Subtask) -> Iterator[None]:
        assert st.motion is not None and st.params.placement is not None
        down, up = st.motion.segments
        safe = ctl.world.q
        check_held(ctl, st, "is not in the gripper", open_gripper=True)
        path = np.array(down.path, dtype=float)
        ctl.check_start(path[0])
        yield from ctl.look()
        block, placement = st.args[0], st.params.placement
        state = ctl.sense()
        i = state.index(block)
        held = relative_pose(
            state.gripper_position,
            state.gripper_orientation,
            state.positions[i],
            cube_upright(state.orientations[i]),  # as the placement was planned
        )
        target = placement_pose(ctl.world.scenario, placement, measured_poses(state))
        path = ctl.aim(path, held, target, f"the placement on {placement.surface}")
        carried = Grasp(block, tuple(map(float, held[0])), tuple(map(float, held[1])))
        yield from ctl.follow(path, down.kind, "on the way down", back=safe, held=carried)
        ctl.check_reach(safe, open_gripper=False)
        yield from ctl.open_gripper()
        path = ctl.retreat(np.array(up.path, dtype=float))
        yield from ctl.follow(path, up.kind, "on the way up")
        self._check_placed(ctl, st)

    def may_touch(self, st: Subtask, blocks: Collection[str]) -> frozenset[str]:
        return frozenset(a for a in st.args if a in blocks)

    @staticmethod
    def _check_placed(ctl: Executor, st: Subtask) -> None:
        block, placement = st.args[0], st.params.placement
        assert placement is not None
        dx, dy, dz = off_placement(ctl, st)
        dxy = math.hypot(dx, dy)
        dz = float(dz + PLACE_GAP)  # released a hair above its support
        if dxy > PLACE_XY_TOLERANCE or abs(dz) > PLACE_Z_TOLERANCE:
            raise ExecutionFailure(
                f"{block} came to rest {math.hypot(dxy, dz) * 100:.1f} cm from its placement "
                f"on {placement.surface}",
                None,
                False,
                doubt=block,
            )
