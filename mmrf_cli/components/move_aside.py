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
    neighbours: bool = False,
) -> tuple[Subtask, ...] | None:
    """``skeleton`` with the block of subtask ``index`` moved aside before the chain put the
    first of ``obstructing`` down; None when that is not the case or the repair does not
    reach ``goal`` from ``facts`` (see the module docstring).

    A block ``facts`` say is in the way of the one moved aside (``obstructs``) is moved
    aside before it. With ``neighbours``, for blocks in the way that stand where they
    started: the first of them that the chain moves later is moved aside right before the
    failing block's holding episode (its later move then starts from the table; ``obstructs``
    only had it moved earlier, straight to where it goes, which may be beside the block
    again).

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
    if neighbours:
        moved_before = {st.args[0] for st in skeleton[:index]}
        later = {st.args[0] for st in skeleton[index + 1 :]}
        block = next((b for b in obstructing if b in later and b not in moved_before), "")
        start = _episode_start(skeleton, index, failing.args[0])
        if not block or start is None:
            return None
    else:
        put = _first_build(skeleton[:index], set(obstructing))
        if put is None:
            return None
        start = _episode_start(skeleton, put, skeleton[put].args[0])
        if start is None or any(st.args[0] == block for st in skeleton[:start]):
            return None
    # a block known to be in the block's way (obstructs) goes aside first, if still there
    moved = {st.args[0] for st in skeleton[:start]}
    first = sorted(f.args[0] for f in facts if f.predicate == "obstructs"
                   and f.args[1] == block and f.args[0] not in moved)
    aside = [GroundAction(name, (b, TABLE) if on else (b,))
             for b in (*first, block) for name, on in ASIDE]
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


def _episode_start(chain: Sequence[Subtask], at: int, block: str) -> int | None:
    """The move_free that begins the holding episode of ``block`` subtask ``at`` is in."""
    return max((j for j in range(at + 1) if chain[j].type is SubtaskType.MOVE_FREE
                and chain[j].args[0] == block), default=None)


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
