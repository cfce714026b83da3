"""What the TAMP Solver knew to be in the way when it made P_n, for the Subtask Scheduler.

No L_P says "nothing stands on the target": the paper leaves that to geometry. But a plan made
while b stood on a, or after the samplers found b in the way of a grasp of a, moves b first;
Algorithm 1 would skip that (moving b adds nothing a later L_P needs) and the Subtask Planner
would find b in the way again, for ever. So the loop hands these ``obstructs b a`` facts to the
scheduler, which keeps a unpicked and unbuilt-on until b has been picked.
"""

from __future__ import annotations

from collections.abc import Iterable

from mmrf_cli.core.predicates import Fact


def known_in_way(logic: Iterable[Fact], solver_facts: Iterable[Fact]) -> frozenset[Fact]:
    """``obstructs x s`` for each block x standing on s in ``logic`` (the state P_n was planned
    from) and each the solver's samplers found in the way (``solver_facts``)."""
    on = {Fact("obstructs", f.args) for f in logic if f.predicate == "on"}
    return frozenset(on | {f for f in solver_facts if f.predicate == "obstructs"})


def still_in_way(obstructs: frozenset[Fact], logic: frozenset[Fact]) -> frozenset[Fact]:
    """Those of ``obstructs`` whose block is not held in ``logic``: one picked is out of the way
    (the facts of a block once held do not come back)."""
    return frozenset(f for f in obstructs if Fact("holding", f.args[:1]) not in logic)
