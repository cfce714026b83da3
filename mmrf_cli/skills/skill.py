"""A skill: everything one subtask type does (paper, Section III-A), in one class per type.

A subtask tau = (type, params, L_P, L_E, f_target, pi_n, u_n, chi_end) is plain data
(:class:`mmrf_cli.core.subtask.Subtask`); what its type *does* is its :class:`Skill`:

- ``target`` (f_target): the configuration the subtask drives to and the state it leaves,
  from its object-centric params and its start state;
- ``motion`` (pi_n): its motion u_n from the start state to that target;
- ``execute``: the Robot Controller's body for it, one physics step per ``yield``;
- its rules: whether it starts and ends holding its block (which decides its start-state
  checks, how it shares params in a chain, and what its end state must show), which blocks its
  approach and retreat may touch, and what its motion must look like to be executed.

The skills live in one module each (:mod:`~mmrf_cli.skills.move_free`,
:mod:`~mmrf_cli.skills.pick`, :mod:`~mmrf_cli.skills.move_hold`,
:mod:`~mmrf_cli.skills.place`, :mod:`~mmrf_cli.skills.push`) and are registered by type in
:data:`mmrf_cli.skills.registry.SKILLS`; a new type is a new module there.
"""

from __future__ import annotations

from collections.abc import Collection, Iterator
from typing import TYPE_CHECKING, ClassVar

from mmrf_cli.core.subtask import Motion, PlanState, Subtask, SubtaskType
from mmrf_cli.skills.skill_result import SkillResult, Target

if TYPE_CHECKING:
    from mmrf_cli.skills.execution import Executor
    from mmrf_cli.skills.primitives import Primitives

#: Height of the approach pose above a grasp or a placement [m].
APPROACH = 0.10


def down_and_up_problem(st: Subtask) -> str:
    """Why the motion of a pick or place is not a descent and an ascent, or ""."""
    if st.motion is not None and len(st.motion.segments) != 2:
        n = len(st.motion.segments)
        return f"{st}: a {st.type.value}'s motion is a descent and an ascent, got {n} segments"
    return ""


class Skill:
    """What a subtask type does; subclasses set the type and its rules and implement the rest.

    Attributes:
        type: the subtask type.
        holding: the block is in the gripper when the subtask starts (it then carries a
            placement: where the block goes).
        holds_after: the block is in the gripper when it ends.
        transit: its motion is one collision-free joint path between two free configurations,
            kept while valid and shortened further every cycle (anytime).
        uses_grasp: its params hold a grasp (every type but push).
        uses_placement: its params hold a placement of its own, though it starts with the
            hand empty (push: where the block goes); a holding type's placement is shared
            as :mod:`mmrf_cli.skills.binding` says.
    """

    type: ClassVar[SubtaskType]
    holding: ClassVar[bool] = False
    holds_after: ClassVar[bool] = False
    transit: ClassVar[bool] = False
    uses_grasp: ClassVar[bool] = True
    uses_placement: ClassVar[bool] = False

    @property
    def grasps(self) -> bool:
        """Whether the subtask closes the gripper on its block (it starts empty, ends holding)."""
        return not self.holding and self.holds_after

    @property
    def releases(self) -> bool:
        """Whether the subtask lets its block go (it starts holding, ends empty)."""
        return self.holding and not self.holds_after

    # -- planning (f_target, pi_n) ---------------------------------------------------------

    def check_start(self, st: Subtask, start: PlanState) -> str:
        """Why ``st`` cannot start from ``start`` (its params or the gripper), or ""."""
        block = st.args[0]
        if block not in start.poses:
            return f"{st}: unknown block {block!r}"
        if self.uses_grasp and st.params.grasp is None:
            return f"{st}: no grasp bound"
        if (self.holding or self.uses_placement) and st.params.placement is None:
            return f"{st}: no placement bound"
        if self.holding:
            if start.held is None or start.held.block != block:
                held = start.held.block if start.held else "nothing"
                return f"{st}: the gripper holds {held}, not {block}"
        elif start.held is not None:
            return f"{st}: the gripper already holds {start.held.block}"
        return ""

    def target(self, tools: Primitives, st: Subtask, start: PlanState) -> Target | SkillResult:
        """f_target: the configuration ``st`` drives to and the state it leaves, from its
        params and ``start`` alone (the planning world's scene is already ``start``'s).

        Returns:
            The target, or a failed result saying why there is none.
        """
        raise NotImplementedError

    def motion(
        self, tools: Primitives, st: Subtask, start: PlanState, target: Target, prior: Motion | None
    ) -> SkillResult:
        """pi_n: the motion from ``start`` to ``target`` (the scene is ``start``'s), reusing
        the subtask's ``prior`` motion where the type can."""
        raise NotImplementedError

    # -- execution (the Robot Controller) --------------------------------------------------

    def check_executable(self, st: Subtask) -> str:
        """Why the controller cannot execute ``st`` (beyond having a motion), or ""."""
        return ""

    def execute(self, ctl: Executor, st: Subtask) -> Iterator[None]:
        """The controller's body for ``st``: one ``yield`` per physics step, the commands of
        that step set before it; an execution failure raises
        :class:`~mmrf_cli.skills.execution.ExecutionFailure`."""
        raise NotImplementedError

    # -- the independent plan check --------------------------------------------------------

    def may_touch(self, st: Subtask, blocks: Collection[str]) -> frozenset[str]:
        """Blocks the approach and retreat segments of ``st`` may touch (``blocks``: the
        scene's blocks)."""
        return frozenset()
