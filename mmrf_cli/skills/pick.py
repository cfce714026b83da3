"""``pick b``: straight down to b's grasp, close the gripper, straight back up holding b
(paper, Section III-A). The robot returns along its descent, as in the paper, so only b's pose
differs between the start and end states."""

from __future__ import annotations

from collections.abc import Collection, Iterator
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from mmrf_cli.core.state import NumericState
from mmrf_cli.core.subtask import GripperCommand, Motion, PlanState, Subtask, SubtaskType
from mmrf_cli.skills.execution import (
    GRASP_DISTANCE,
    GRIP_TOLERANCE,
    ExecutionFailure,
    is_open,
    measured_poses,
)
from mmrf_cli.skills.primitives import Carry, gripper_pose, held_block_pose
from mmrf_cli.skills.skill import Skill, down_and_up_problem
from mmrf_cli.skills.skill_result import SkillResult, SkillStatus, Target

if TYPE_CHECKING:
    from mmrf_cli.skills.execution import Executor
    from mmrf_cli.skills.primitives import Carry, Primitives

#: The block rises at least this fraction of the gripper's rise when it was lifted.
LIFT_FRACTION = 0.5


class Pick(Skill):
    """Grasp a block from the approach pose above it: descend, close, hold, lift.

    Executed on the block's live pose: the descent is re-aimed at the grasp of the block where
    it is measured now. Fails when the gripper closes on nothing or on something else, or the
    block does not rise with it.
    """

    type = SubtaskType.PICK
    holds_after = True

    def target(self, tools: Primitives, st: Subtask, start: PlanState) -> Target | SkillResult:
        block, grasp = st.args[0], st.params.grasp
        assert grasp is not None
        q0 = tuple(map(float, start.q))
        q, why = tools.ik_at(gripper_pose(start.poses[block], grasp, 0.0), start.q)
        if q is None:
            return SkillResult(SkillStatus.NO_TARGET, reason=f"{st}: grasp pose {why}")
        carried = held_block_pose(tools.world, np.asarray(q0), grasp)
        return Target(q, replace(start, poses={**start.poses, block: carried}, q=q0, held=grasp))

    def motion(
        self, tools: Primitives, st: Subtask, start: PlanState, target: Target, prior: Motion | None
    ) -> SkillResult:
        block, grasp = st.args[0], st.params.grasp
        down, up = Carry(None, (block,)), Carry(grasp, ())
        return tools.down_and_up(st, start, target, down, up, GripperCommand.CLOSE)

    def check_executable(self, st: Subtask) -> str:
        if st.params.grasp is None:
            return f"{st}: no grasp bound; a {st.type.value} needs one"
        return down_and_up_problem(st)

    def execute(self, ctl: Executor, st: Subtask) -> Iterator[None]:
        assert st.motion is not None and st.params.grasp is not None
        down, up = st.motion.segments
        safe = ctl.world.q
        path = np.array(down.path, dtype=float)
        ctl.check_start(path[0])
        if not is_open(ctl.world.joint_state()[0]):
            # Closed on nothing (its block was taken from it): a closed hand would knock the
            # block over on the way down.
            yield from ctl.open_gripper()
        yield from ctl.look()
        block, grasp = st.args[0], st.params.grasp
        live = measured_poses(ctl.sense())[block]
        held = (np.asarray(grasp.position), np.asarray(grasp.orientation))
        path = ctl.aim(path, held, live, block)
        try:
            yield from ctl.follow(path, down.kind, "on the way down", back=safe,
                                  open_gripper=True)  # fmt: skip
            ctl.check_reach(safe, open_gripper=True)
        except ExecutionFailure as failure:
            if not failure.obstacle:  # met on the way down: most likely the block, moved
                failure.doubt = block
            raise
        yield from ctl.close_gripper()
        self._check_grip(ctl, st, safe)
        path = ctl.retreat(np.array(up.path, dtype=float))
        before = ctl.sense()
        yield from ctl.follow(path, up.kind, "on the way up", held=grasp)
        self._check_lifted(ctl, st, before)

    def may_touch(self, st: Subtask, blocks: Collection[str]) -> frozenset[str]:
        return frozenset(st.args[:1])

    @staticmethod
    def _check_grip(ctl: Executor, st: Subtask, safe: np.ndarray) -> None:
        block = st.args[0]
        size = ctl.world.scenario.block(block).size
        state = ctl.sense()
        width = state.gripper_width
        if width < size - GRIP_TOLERANCE:
            raise ExecutionFailure(
                f"gripper closed on nothing (width {width * 1e3:.1f} mm)", safe, True,
                doubt=block,
            )
        if width > size + GRIP_TOLERANCE:
            raise ExecutionFailure(
                f"the fingers stopped at {width * 1e3:.1f} mm, wider than {block} "
                f"({size * 1e3:.0f} mm): something else is between them",
                safe,
                True,
            )
        gap = float(np.linalg.norm(state.position(block) - state.gripper_position))
        if gap > GRASP_DISTANCE:
            raise ExecutionFailure(
                f"the fingers closed on something, but {block} is {gap * 100:.1f} cm away",
                safe,
                True,
            )

    @staticmethod
    def _check_lifted(ctl: Executor, st: Subtask, before: NumericState) -> None:
        block, now = st.args[0], ctl.sense()
        grip_rise = float(now.gripper_position[2] - before.gripper_position[2])
        block_rise = float(now.position(block)[2] - before.position(block)[2])
        gap = float(np.linalg.norm(now.position(block) - now.gripper_position))
        if gap > GRASP_DISTANCE or block_rise < LIFT_FRACTION * grip_rise:
            raise ExecutionFailure(
                f"{block} did not rise with the gripper (rose {block_rise * 100:.1f} cm "
                f"of {grip_rise * 100:.1f} cm)",
                None,
                True,
            )
