"""The simulated clock's price of thinking (docs/architecture.md, "Time").

Physics and thinking share one simulated clock. Every planning call (the TAMP Solver's, the
Subtask Scheduler's refines, the Subtask Planner's cycles) is charged in simulated seconds: with
the ``measured`` clock, its wall time on this machine; with the ``model`` clock, a fixed price
per unit of the work it really did, so that a seeded run repeats exactly. Either is multiplied
by ``compute_scale``, which emulates a slower computer (> 1) or a faster one.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from mmrf_cli.errors import MmrfError, UnknownNameError
from mmrf_cli.scenario import Clock
from mmrf_cli.skills.work import Work

if TYPE_CHECKING:
    from mmrf_cli.components.subtask_planner import CycleResult
    from mmrf_cli.components.subtask_scheduler import ScheduleResult
    from mmrf_cli.scenario import Scenario

#: The model clock's prices [s], per unit of work: of a symbolic search and of binding one
#: subtask of a TAMP plan (the TAMP Solver); of each kind of Subtask Planner work
#: (:mod:`mmrf_cli.skills.work`); and of a Subtask Scheduler refine and of each search node it
#: expands, or of a refine that gives its last answer again (its input unchanged).
#: ``benchmarks/bench_clock.py`` measures them on this machine and prints each price beside
#: what it stands for: a Subtask Planner kind's, its mean wall time per unit on the paper's
#: scenarios; ``recall``, the mean of such refines, and ``refine`` and ``node``, a fit of each
#: episode's other refines, both over the paper's scenarios and ``scenarios/scale`` (a
#: refine's own cost also grows with P_n, which the two prices leave out).
MODEL_COSTS: dict[str, float] = {
    "symbolic": 0.15,
    "bind": 0.01,
    "target": 0.0009,
    "search": 0.0078,
    "recheck": 0.0069,
    "straight": 0.002,
    "shorten": 0.006,  # the anytime step's budget, SHORTEN_BUDGET, and its checks
    "sweep": 0.0026,
    # The memo key or the tolerance test, and the pinning: measured 0.06 ms on an idle
    # machine, 0.09-0.11 ms on a busy one (as the search price stands for a busy one).
    "kept": 0.0001,
    "refine": 0.0012,  # fitted 0.8-1.4 ms
    "node": 0.00035,  # fitted 0.32-0.43 ms
    "recall": 0.00005,  # measured 0.03-0.07 ms
}


@dataclass(frozen=True)
class ThinkingClock:
    """Prices planning calls in simulated seconds.

    Attributes:
        mode: measured or model.
        compute_scale: factor on every cost (a slower computer: > 1).
    """

    mode: Clock = Clock.MEASURED
    compute_scale: float = 1.0

    def __post_init__(self) -> None:
        if not self.compute_scale > 0:
            raise MmrfError(f"compute_scale must be > 0, got {self.compute_scale!r}")

    @classmethod
    def of(
        cls,
        scenario: Scenario,
        mode: Clock | str | None = None,
        compute_scale: float | None = None,
    ) -> ThinkingClock:
        """The scenario's clock and compute scale, unless given.

        Args:
            scenario: whose ``clock`` and ``compute_scale`` stand where none is given.
            mode: measured or model (a :class:`Clock` or its value); None: the scenario's.
            compute_scale: factor on every cost, in place of the scenario's (not on top of
                it); None: the scenario's.

        Returns:
            The clock.
        """
        return cls(
            Clock(mode) if mode else scenario.clock,
            scenario.compute_scale if compute_scale is None else compute_scale,
        )

    def cost(self, wall: float, **units: float) -> float:
        """Simulated seconds a call costs.

        Args:
            wall: its measured wall time [s].
            units: the work it did, by kind of :data:`MODEL_COSTS` (``symbolic=2, bind=12``),
                which is what the model clock charges for.
        """
        unknown = set(units) - set(MODEL_COSTS)
        if unknown:
            raise UnknownNameError("cost kind", sorted(unknown)[0], MODEL_COSTS)
        if self.mode is Clock.MEASURED:
            return wall * self.compute_scale
        return self.compute_scale * sum(MODEL_COSTS[k] * n for k, n in units.items())

    def work(self, work: Work) -> float:
        """Simulated seconds of Subtask Planner work done in one process, in order."""
        return self.cost(work.wall, **work.counts())

    def schedule(self, result: ScheduleResult) -> float:
        """Simulated seconds of a Subtask Scheduler refine: a price per refine and one per
        search node it expanded; a remembered answer (the same input again), a lookup's."""
        if result.remembered:
            return self.cost(result.time, recall=1)
        return self.cost(result.time, refine=1, node=result.nodes)

    def cycle(self, result: CycleResult) -> float:
        """Simulated seconds of a Subtask Planner cycle: its critical path, the work done in
        order (targets) and then the longest of the workers' shares done at once."""
        if self.mode is Clock.MEASURED:
            return result.time * self.compute_scale
        return self.work(result.work) + max(map(self.work, result.parallel), default=0.0)
