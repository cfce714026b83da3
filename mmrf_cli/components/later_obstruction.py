"""Obstructions that appear later: a block the chain would build a stack past, said to the search.

A tower or stack that grows next to a block still to be picked can make that pick impossible:
every grasp of it then meets blocks the chain itself put down (the fingers or the hand hit the
tower). ``obstructs tower-block x`` says nothing useful to the search: the tower's blocks are
picked before x anyway. What holds is that x must be out of the way before the stack is begun:
``obstructs x base``, with ``base`` the surface the stack's first block is put on (a tower in
the way at height 3 was in the way at height 2 already). The next search then moves x first,
to its goal if that is free by then, else to the table; the Subtask Scheduler keeps that move,
since ``base`` is not clear until x has been picked (the domain's ``pick`` frees it).
"""

from __future__ import annotations

from collections.abc import Sequence

from mmrf_cli.core.predicates import Fact
from mmrf_cli.core.subtask import Subtask, SubtaskType


def built_in_the_way(
    skeleton: Sequence[Subtask], index: int, obstructing: Sequence[str]
) -> Fact | None:
    """``obstructs x base`` when subtask ``index`` grasps a block ``x`` that stands where it
    started and ``obstructing`` are blocks the chain stacked before it, ``base`` the surface
    the first of those stacks was begun on; None otherwise (see the module docstring).

    Args:
        skeleton: the subtasks as the search gave them.
        index: the subtask whose grasp every sample found obstructed (a move_free or pick).
        obstructing: the blocks found in the way.
    """
    failing = skeleton[index]
    if failing.type not in (SubtaskType.MOVE_FREE, SubtaskType.PICK):
        return None
    block = failing.args[0]
    if any(st.args[0] == block for st in skeleton[:index] if st.type is SubtaskType.PICK):
        return None  # moved before: it no longer stands where the stack was planned beside
    put = _first_build(skeleton[:index], set(obstructing))
    if put is None:
        return None
    base = skeleton[put].args[1]
    return None if base == block else Fact("obstructs", (block, base))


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
