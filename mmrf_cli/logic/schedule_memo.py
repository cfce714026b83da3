"""The Subtask Scheduler's memory of its last search: while the loop follows a searched plan,
the plan's rest is the answer, without searching again.

A shortest plan's rest is a shortest plan from where its first steps lead (Bellman). At 64
subtasks, the delete-aware search over P_n takes about 85 ms, most of it proving that no shorter
order exists. Following a searched plan, a refine is a comparison of states instead. The state
must be exactly the one the plan predicts, with the same goal, P_n and obstructions. Where the
State Evaluator sees the gripper elsewhere than the domain's effects put it (above the table
after a place, say), the search runs again.

The obstructions still standing are part of the state compared: a plan that takes a tower down
to pick the block in another's way and builds it up again passes twice through the same State
Evaluator facts, before and after that pick, and only the first of them has the obstruction
ahead of it. Matched on the facts alone, the rest from the second would skip the pick.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from mmrf_cli.core.predicates import SOLVER_PREDICATES, Fact
from mmrf_cli.logic.subtask_logic import apply_symbolic
from mmrf_cli.logic.symbolic import GroundAction

if TYPE_CHECKING:
    from mmrf_cli.core.subtask import Subtask
    from mmrf_cli.logic.schedule_search import DeleteSearch, Schedule
    from mmrf_cli.pddl.model import Domain


class SearchMemo:
    """The last plan the delete-aware search made, and the logic state after each step."""

    def __init__(self) -> None:
        self._key: object = None
        self._found: Schedule | None = None
        self._states: list[frozenset[Fact]] = []

    def shortest(
        self,
        search: DeleteSearch,
        paper: tuple[Subtask, ...] | None,
        max_nodes: int,
        key: object,
        current: frozenset[Fact],
        obstructs: frozenset[Fact],
        domain: Domain,
    ) -> Schedule:
        """``search.shortest(paper, max_nodes)``, or the rest of the last searched plan when
        ``current`` (State Evaluator facts) with ``obstructs`` (those still in the way) is
        where its first steps were to lead and ``key`` (goal, P_n) is the same."""
        found = self._found
        now = current | obstructs
        if key == self._key and found is not None and found.plan:
            for k, state in enumerate(self._states, start=1):
                if state == now:
                    return found._replace(plan=found.plan[k:], nodes=0)
        found = search.shortest(paper, max_nodes)
        self._key, self._found, self._states = key, found, []
        state = now
        for st in found.plan or ():
            state = apply_symbolic(domain, state, GroundAction(st.action, st.args))
            self._states.append(frozenset(f for f in state if _compared(f)))
        return found


def _compared(fact: Fact) -> bool:
    """Whether a fact of a predicted state is compared with the measured one: the State
    Evaluator's, and the obstructions (a pick's effect removes them, as the loop does)."""
    return fact.predicate == "obstructs" or fact.predicate not in SOLVER_PREDICATES
