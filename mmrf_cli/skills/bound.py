"""What binding a chain gives: one :class:`BoundStep` per subtask as it is bound, the
:class:`Binding` of a whole chain, or the :class:`BindFailure` of the first subtask that could
not be bound (:mod:`mmrf_cli.skills.binding`)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import NamedTuple

from mmrf_cli.core.subtask import PlanState, Subtask
from mmrf_cli.skills.skill_result import SkillStatus, Target
from mmrf_cli.skills.work import Work


class BoundStep(NamedTuple):
    """One subtask of a chain as bound; a chain being bound is a list of them, cut back to
    where a resampled param restarts it.

    Attributes:
        subtask: with its params, start, end state and (when planned) motion.
        target: its target, as f_target gave it; None when its prior's verdict was kept.
        reused: its motion was kept from its prior.
        kept: its prior's verdict was kept whole (same params, start within tolerance: no
            geometry computed).
        progress: the planning world's total work (its meter's) once it was bound.
    """

    subtask: Subtask
    target: Target | None
    reused: bool
    kept: bool
    progress: Work

    @property
    def end(self) -> PlanState:
        """chi_end, where the next subtask starts."""
        assert self.subtask.end is not None
        return self.subtask.end


@dataclass(frozen=True, eq=False)
class Binding:
    """A chain bound to geometry.

    Attributes:
        plan: the subtasks with params, end states and (when motions were planned) motions.
        targets: each subtask's target, as f_target gave it.
        reused_params: params kept from the priors.
        reused_motions: motions kept from the priors.
        kept: for each subtask, whether its prior's verdict was kept whole (same params,
            start within tolerance: no geometry computed; its target is then None).
        progress: the planning world's total work (its meter's) when each subtask was bound.
    """

    plan: tuple[Subtask, ...]
    targets: tuple[Target | None, ...]
    reused_params: int = 0
    reused_motions: int = 0
    kept: tuple[bool, ...] = ()
    progress: tuple[Work, ...] = ()

    @classmethod
    def of(cls, steps: Sequence[BoundStep], reused_params: int) -> Binding:
        """The binding of a whole chain, bound as ``steps``, ``reused_params`` of its params
        kept from the priors."""
        return cls(
            tuple(s.subtask for s in steps),
            tuple(s.target for s in steps),
            reused_params,
            sum(s.reused for s in steps),
            tuple(s.kept for s in steps),
            tuple(s.progress for s in steps),
        )


@dataclass(frozen=True, eq=False)
class BindFailure:
    """Why a chain could not be bound.

    Attributes:
        index: the first subtask that failed (0-based).
        reason: what went wrong there.
        obstructing: blocks found in the way of every sample tried.
        surface: what they are in the way of (a block, region or ``table``).
        status: the failing subtask's last skill status.
        prefix: the subtasks before it, bound (params, motions when planned, end states).
        bindings: subtask bindings tried in all (each a set of params planned or refused).
        backtracks: steps back to an earlier choice (:mod:`mmrf_cli.skills.draws`).
    """

    index: int
    reason: str
    obstructing: tuple[str, ...] = ()
    surface: str = ""
    status: SkillStatus = SkillStatus.NO_TARGET
    prefix: tuple[Subtask, ...] = ()
    bindings: int = 0
    backtracks: int = 0
