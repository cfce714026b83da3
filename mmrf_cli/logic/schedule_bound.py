"""The optimal scheduler's lower bound: how many subtasks a plan from P_n still needs at least.

Both parts read Algorithm 1's add-only relaxation of the unused subtasks (their L_P and L_E as
fact bits): h_max, the number of relaxed layers until the goal holds, and the landmark count,
the number of subtask groups that every plan must take. The larger of the two is admissible.
"""

from __future__ import annotations

import math
from collections.abc import Sequence


class RelaxedBound:
    """``bound(smask, used)``: subtasks still needed at least from state bits ``smask`` with
    the subtasks ``used`` taken, ``math.inf`` when the goal is out of reach even add-only.

    Args:
        groups: per group of interchangeable subtasks, (L_P bits, L_E bits, member bits).
        goal: the goal's fact bits.
        sound: whether the relaxation bounds the real task (every State Evaluator fact an
            action adds is in its L_E); if not, the bound is 1 until the goal holds.
    """

    def __init__(self, groups: Sequence[tuple[int, int, int]], goal: int, sound: bool) -> None:
        self._groups, self._goal, self._sound = list(groups), goal, sound
        self._adders: dict[int, list[int]] = {}  # fact bit -> the groups whose L_E has it
        for gi, (_, eff, _) in enumerate(self._groups):
            while eff:
                bit = eff & -eff
                eff ^= bit
                self._adders.setdefault(bit, []).append(gi)

    def __call__(self, smask: int, used: int) -> float:
        goal = self._goal
        if smask & goal == goal:
            return 0
        if not self._sound:
            return 1
        # h_max by layers, run on to the fixpoint so that every group a relaxed plan could
        # take is known; a group adding nothing new is left out from the start.
        groups = self._groups
        left = [gi for gi, (_, e, m) in enumerate(groups) if m & ~used and e & ~smask]
        reached, level, at_goal, usable = smask, 0, 0, 0
        while left:
            new, rest = reached, []
            for gi in left:
                p, e, _ = groups[gi]
                if p & reached == p:
                    new |= e
                    usable |= 1 << gi
                else:
                    rest.append(gi)
            if new == reached:
                break
            level += 1
            if not at_goal and new & goal == goal:
                at_goal = level
            reached, left = new, rest
        if not at_goal:
            return math.inf
        return max(at_goal, self._landmarks(goal & ~smask, smask, usable))

    def _landmarks(self, need: int, smask: int, usable: int) -> int:
        """How many groups every plan must take. A fact not yet true that only one usable
        group adds makes that group a landmark, and the group's L_P facts not yet true are
        needed in turn. Each landmark is taken at least once, with delete effects too, so the
        count is admissible. It is not consistent (one step can make a whole chain unneeded);
        the search queues a node again when it is reached in fewer steps."""
        adders, groups = self._adders, self._groups
        marks, done, todo, count = 0, need, need, 0
        while todo:
            bit = todo & -todo
            todo ^= bit
            only = -1
            for gi in adders.get(bit, ()):
                if usable >> gi & 1:
                    if only >= 0:
                        only = -2
                        break
                    only = gi
            if only < 0 or marks >> only & 1:
                continue
            marks |= 1 << only
            count += 1
            more = groups[only][0] & ~smask & ~done
            done |= more
            todo |= more
        return count
