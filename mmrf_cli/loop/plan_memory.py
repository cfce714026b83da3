"""What the loop remembers of each subtask of the nominal plan: its last planned record.

A nominal plan may hold one subtask twice: ``move_free b3 ... pick b3`` to put b3 aside, and the
same two later, to take it to its goal. The two are planned for different scenes (the second
after a tower has grown beside b3), so their params and motions must not stand in for each
other. The Subtask Scheduler hands out P_n's own subtasks, so each is known by its place in
P_n, not by its written form.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from mmrf_cli.core.subtask import Subtask, SubtaskRef

#: What a subtask of P_a is known by: its index in P_n (its written form if not from P_n).
Slot = int | SubtaskRef


class PlanMemory:
    """Each subtask of P_n's last planned record, by its place in P_n.

    Args:
        nominal: P_n, its subtasks as planned by the TAMP Solver.
    """

    def __init__(self, nominal: Sequence[Subtask] = ()) -> None:
        self._nominal = tuple(nominal)  # held, so that the ids below stay theirs
        self._slots = {id(st): i for i, st in enumerate(self._nominal)}
        self._records = list(self._nominal)

    def slots(self, actual: Iterable[Subtask]) -> tuple[Slot, ...]:
        """The places in P_n of ``actual``'s subtasks (the written form of one not from P_n)."""
        return tuple(self._slots.get(id(st), st.ref) for st in actual)

    def get(self, st: Subtask) -> Subtask:
        """The last planned record of P_n's subtask ``st`` (``st`` itself if not from P_n)."""
        i = self._slots.get(id(st))
        return st if i is None else self._records[i]

    def chain(self, actual: Iterable[Subtask]) -> tuple[Subtask, ...]:
        """The last planned records of ``actual``'s subtasks, in order."""
        return tuple(self.get(st) for st in actual)

    def put(self, sources: Iterable[Subtask], records: Iterable[Subtask]) -> None:
        """Remembers ``records`` as the newest of the P_n subtasks ``sources``, pairwise (a
        cycle's plan is its input's feasible prefix, so the shorter one decides)."""
        for st, record in zip(sources, records, strict=False):
            i = self._slots.get(id(st))
            if i is not None:
                self._records[i] = record
