"""The paper's Algorithm 1 (Section III-B): the actual plan P_a from the nominal plan P_n.

Only ``L_P`` and ``L_E`` count (an add-only look-ahead): the Subtask Scheduler
(:mod:`mmrf_cli.components.subtask_scheduler`) checks and repairs what it gives.
"""

from __future__ import annotations

import heapq

from mmrf_cli.core.predicates import Fact
from mmrf_cli.core.subtask import Subtask


def algorithm1(
    current: frozenset[Fact], goal: frozenset[Fact], nominal: tuple[Subtask, ...]
) -> tuple[tuple[Subtask, ...] | None, set[Fact]]:
    """Algorithm 1 and its last L_cumu.

    Args:
        current: L_curr, checked State Evaluator facts.
        goal: L_goal, checked.
        nominal: P_n, in order.

    Returns:
        (P_a, L_cumu): P_a is empty when the goal holds already, None when no subtask's L_P
        holds before the goal does.

    A scan of P_temp (P_n reversed, taken subtasks removed) stops at the untaken subtask of
    highest index whose L_P holds. Each subtask counts its L_P facts not yet in L_cumu, and a
    max-heap holds the indices whose count is 0; L_cumu only grows, so a subtask once ready
    stays ready, and popping the heap is the scan. O((n + sum |L_P|) log n) instead of O(n^2).
    """
    cumu = set(current)
    need = set(goal - cumu)
    if not need:
        return (), cumu
    missing = [0] * len(nominal)
    waiting: dict[Fact, list[int]] = {}
    ready = []
    for i, st in enumerate(nominal):
        m = 0
        for f in st.pre:
            if f not in cumu:
                m += 1
                waiting.setdefault(f, []).append(i)
        missing[i] = m
        if not m:
            ready.append(-i)
    heapq.heapify(ready)
    plan = []
    while ready:
        st = nominal[-heapq.heappop(ready)]
        plan.append(st)
        for f in st.eff:
            if f in cumu:
                continue
            cumu.add(f)
            need.discard(f)
            for j in waiting.pop(f, ()):
                missing[j] -= 1
                if not missing[j]:
                    heapq.heappush(ready, -j)
        if not need:
            return tuple(plan), cumu
    return None, cumu
