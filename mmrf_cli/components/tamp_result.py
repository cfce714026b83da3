"""What a TAMP solve returns (:class:`TampResult`, with a :class:`TampStatus`), and what one
solve has done so far (:class:`SolveStats`), for its result and its reasons."""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from enum import Enum

from mmrf_cli.core.predicates import Fact
from mmrf_cli.core.subtask import Subtask
from mmrf_cli.skills.binding import BindFailure
from mmrf_cli.skills.plan_check import PlanCheck


class TampStatus(str, Enum):
    """Outcome of a TAMP solve."""

    SOLVED = "solved"
    UNREACHABLE = "unreachable"  # no symbolic plan reaches the goal
    INFEASIBLE = "infeasible"  # proved: the arm cannot do what the goal asks (reason: the proof)
    NO_PLAN = "no plan found"  # the search gave up before the budget: not a proof
    TIMEOUT = "timeout"
    ERROR = "error"  # the symbolic planner failed (Fast Downward's reason in ``reason``)


@dataclass(frozen=True, eq=False)
class TampResult:
    """What a TAMP solve returned.

    Attributes:
        status: the outcome.
        plan: the nominal plan P_n, every subtask with params, motion and end state (SOLVED).
        reason: for a failure, why, naming the subtask and the level.
        time: wall time of the solve [s].
        search_time: of it, time in symbolic search [s].
        searches: symbolic searches run (0 when the previous skeleton was reused).
        solver_facts: the facts the geometry added (``obstructs x s``).
        reused_params: subtasks whose params came from the previous plan.
        reused_motions: subtasks whose motion came from the previous plan.
        check: the independent check of the returned plan.
        left_hover: the ``gripper-on`` facts of the start the plan does not use: the descent
            from where the gripper hovered failed, and the plan approaches afresh.
    """

    status: TampStatus
    plan: tuple[Subtask, ...] = ()
    reason: str = ""
    time: float = 0.0
    search_time: float = 0.0
    searches: int = 0
    solver_facts: frozenset[Fact] = frozenset()
    reused_params: int = 0
    reused_motions: int = 0
    check: PlanCheck | None = None
    left_hover: frozenset[Fact] = frozenset()

    def __bool__(self) -> bool:
        """Whether a plan was found."""
        return self.status is TampStatus.SOLVED


@dataclass(eq=False)
class SolveStats:
    """What one solve has done so far, for its result.

    Attributes:
        t0: ``time.perf_counter()`` when it began [s].
        search_time: time in symbolic search so far [s].
        searches: symbolic searches run so far.
        solver_facts: the facts the geometry added so far (``obstructs x s``).
        later: stacks found in the way of a block still to be picked, said to the search
            (:mod:`~mmrf_cli.components.later_obstruction`).
        left_hover: the ``gripper-on`` facts of the start the searches no longer see, since
            the descent from where the gripper hovered failed.
    """

    t0: float
    search_time: float = 0.0
    searches: int = 0
    solver_facts: set[Fact] = field(default_factory=set)
    later: int = 0
    left_hover: frozenset[Fact] = frozenset()
    bindings: int = 0
    backtracks: int = 0
    closest: tuple[float, str] = (-1.0, "no plan")

    def failed(self, skeleton: Sequence[Subtask], bound: BindFailure) -> str:
        """Counts a failed binding of ``skeleton``; what it says."""
        self.bindings += bound.bindings
        self.backtracks += bound.backtracks
        st = skeleton[bound.index] if bound.index < len(skeleton) else None
        said = f"subtask {bound.index + 1} ({st}) infeasible at motion level: {bound.reason}"
        share = bound.index / max(1, len(skeleton))
        if share >= self.closest[0]:
            self.closest = (share, f"subtask {bound.index + 1} of {len(skeleton)} ({st}) "
                            f"infeasible at motion level: {bound.reason}")
        return said

    def tried(self) -> str:
        """What the solve tried, for a failure's reason."""
        parts = [f"{self.searches} symbolic search{'es' if self.searches != 1 else ''}",
                 f"{self.bindings} subtask bindings", f"{self.backtracks} steps back"]
        if self.later:
            parts.append(f"{self.later} stack{'s' if self.later != 1 else ''} found in the way "
                         "of a block still to pick")
        if self.left_hover:
            parts.append("a fresh approach instead of the descent from where the gripper was")
        return ", ".join(parts)

    def gave_up(self) -> str:
        """The reason of a solve that found no plan: what it tried, the closest failure."""
        return f"gave up after {self.tried()}; closest: {self.closest[1]}"

    def result(
        self,
        status: TampStatus,
        reason: str = "",
        *,
        plan: tuple[Subtask, ...] = (),
        reused_params: int = 0,
        reused_motions: int = 0,
        check: PlanCheck | None = None,
    ) -> TampResult:
        """The solve's result now: ``status`` with these counts and the time taken so far."""
        return TampResult(
            status,
            plan,
            reason,
            time.perf_counter() - self.t0,
            self.search_time,
            self.searches,
            frozenset(self.solver_facts),
            reused_params,
            reused_motions,
            check,
            frozenset(self.left_hover),
        )
