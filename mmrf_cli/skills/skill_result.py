"""What planning one subtask gives: its target (f_target) and its result (pi_n's verdict)."""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum
from typing import TYPE_CHECKING

import numpy as np

from mmrf_cli.core.subtask import Motion, PlanState, Subtask

if TYPE_CHECKING:
    from mmrf_cli.core.geometry import Pose


class SkillStatus(str, Enum):
    """Outcome of planning one subtask."""

    OK = "ok"
    NO_TARGET = "no-target"  # f_target found nothing: IK failed or the target collides
    OBSTRUCTED = "obstructed"  # another block is in the way (named in ``obstructing``)
    NO_MOTION = "no-motion"  # pi_n found no collision-free motion within its budget
    INVALID = "invalid"  # the subtask does not fit its start state (e.g. nothing held)


@dataclass(frozen=True, eq=False)
class Target:
    """chi_target of a subtask, as f_target gives it.

    Attributes:
        q: (7,) the configuration the subtask drives to (approach, grasp or placement) [rad].
        end: chi_end, the state the subtask leaves.
        placed: for place: the pose the block is released at.
    """

    q: np.ndarray
    end: PlanState
    placed: Pose | None = None


@dataclass(frozen=True, eq=False)
class SkillResult:
    """What planning one subtask gave.

    Attributes:
        status: the outcome.
        motion: u_n when OK.
        end: chi_end when OK.
        reason: for a failure, what went wrong, in words.
        obstructing: blocks found in the way (OBSTRUCTED).
        reused: the previous motion was still valid and was kept.
        time: wall time [s].
    """

    status: SkillStatus
    motion: Motion | None = None
    end: PlanState | None = None
    reason: str = ""
    obstructing: tuple[str, ...] = ()
    reused: bool = False
    time: float = 0.0

    def __bool__(self) -> bool:
        """Whether the subtask is feasible at motion level."""
        return self.status is SkillStatus.OK


def obstructed(st: Subtask, blocks: tuple[str, ...], where: str) -> SkillResult:
    """The result of a subtask that finds ``blocks`` in the way of ``where``."""
    return SkillResult(
        SkillStatus.OBSTRUCTED,
        reason=f"{st}: {', '.join(blocks)} in the way of {where}",
        obstructing=tuple(blocks),
    )
