"""A block moved aside before the chain builds past it: the answer to a later obstruction.

A tower or stack that grows next to a block still to be picked can make that pick impossible:
every grasp of it then meets a block the chain itself put down (the fingers or the hand hit
the tower). ``obstructs`` cannot say so to the search: the tower's blocks are picked before
the block anyway, and taking them away again undoes the goal. The binder knows where and
when it happened, so the skeleton is repaired: the block is carried to the table (move_free,
pick, move_hold, place_on_table) right before the holding episode that began the stacks those
blocks stand in (a tower in the way at height 3 was in the way at height 2 already), and
binding starts again. The repaired skeleton must still be applicable and
reach the goal symbolically (:class:`~mmrf_cli.logic.subtask_logic.SymbolicReplay`), or it
is not used.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from mmrf_cli.core.predicates import Fact
from mmrf_cli.core.subtask import Subtask, SubtaskType
from mmrf_cli.logic.subtask_logic import SymbolicReplay, subtasks_of
from mmrf_cli.logic.symbolic import GroundAction

if TYPE_CHECKING:
    from mmrf_cli.pddl.model import Domain

#: The transfer of a block to the table, as the blocks domain spells it.
ASIDE = (("move_free", False), ("pick", False), ("move_hold", True), ("place_on_table", True))
TABLE = "table"


def move_aside(
    domain: Domain,
    objects: dict[str, tuple[str, ...]],
    skeleton: Sequence[Subtask],
    index: int,
    obstructing: Sequence[str],
    facts: frozenset[Fact],
    goal: Sequence[Fact],
) -> tuple[Subtask, ...] | None:
    """``skeleton`` with the block of subtask ``index`` moved aside before the chain put the
    first of ``obstructing`` down; None when that is not the case or the repair does not
    reach ``goal`` from ``facts`` (see the module docstring).

    Args:
        domain: the parsed domain (it must have the four actions of :data:`ASIDE`).
        objects: object name -> its types, for the symbolic replay.
        skeleton: the subtasks as the search gave them.
        index: the subtask whose grasp every sample found obstructed (a move_free or pick).
        obstructing: the blocks found in the way.
        facts: the logic state the skeleton starts from, solver facts included.
        goal: the goal facts.
    """
    names = {a.name for a in domain.actions}
    if not all(name in names for name, _ in ASIDE):
        return None
    failing = skeleton[index]
    if failing.type not in (SubtaskType.MOVE_FREE, SubtaskType.PICK):
        return None
    block = failing.args[0]
    put = _first_build(skeleton[:index], set(obstructing))
    if put is None:
        return None
    start = max((j for j in range(put) if skeleton[j].type is SubtaskType.MOVE_FREE
                 and skeleton[j].args[0] == skeleton[put].args[0]), default=None)
    if start is None or any(st.args[0] == block for st in skeleton[:start]):
        return None
    aside = [GroundAction(name, (block, TABLE) if on else (block,)) for name, on in ASIDE]
    plan = [GroundAction(st.action, st.args) for st in skeleton]
    repaired = subtasks_of(domain, [*plan[:start], *aside, *plan[start:]])
    replay = SymbolicReplay(domain, objects)
    state = facts
    for st in repaired:
        step = GroundAction(st.action, st.args)
        if not replay.allows(state, step):
            return None
        state = replay.apply(state, step)
    return repaired if all(g in state for g in goal) else None


def _first_build(chain: Sequence[Subtask], blocks: set[str]) -> int | None:
    """The first ``place`` of ``chain`` that builds a stack one of ``blocks`` stands in by
    the end of it: onto a block of it, or of a block of it."""
    stack = set(blocks)
    places = [(j, st.args[0], st.args[1]) for j, st in enumerate(chain) if st.action == "place"]
    grown = True
    while grown:  # the stacks' other blocks: what they stand on, what stands on them
        grown = False
        for _, top, below in places:
            if (top in stack) != (below in stack):
                stack |= {top, below}
                grown = True
    return next((j for j, top, below in places if top in stack or below in stack), None)
