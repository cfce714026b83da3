"""The simulated clock's price of thinking (docs/architecture.md, "Time").

Physics and thinking share one simulated clock. Every planning call is charged in simulated
seconds: with the ``measured`` clock, its wall time on this machine; with the ``model`` clock, a
fixed cost per unit of work, so that a seeded run repeats exactly. Either is multiplied by
``compute_scale``, which emulates a slower computer (> 1) or a faster one.
"""

from __future__ import annotations

from dataclasses import dataclass

from mmrf_cli.errors import MmrfError
from mmrf_cli.scenario import Clock

#: The model clock's costs [s]: of a symbolic search, of binding one subtask of a TAMP plan, of
#: verifying one subtask in a Subtask Planner cycle (its target and kept path checked), and of
#: each motion planned afresh in a cycle (RC and RLDS plan one whenever a subtask starts). A few
#: times what benchmarks/bench_tamp.py and bench_subtask_planner.py measure here (a few ms per
#: subtask), so that the model errs on the side of a slower computer.
MODEL_COSTS: dict[str, float] = {
    "search": 0.15,
    "bind": 0.01,
    "cycle": 0.008,
    "motion": 0.02,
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

    def cost(self, wall: float, **units: float) -> float:
        """Simulated seconds a call costs.

        Args:
            wall: its measured wall time [s].
            units: the work it did, by kind of :data:`MODEL_COSTS` (``search=2, bind=12``),
                which is what the model clock charges for.
        """
        if self.mode is Clock.MEASURED:
            return wall * self.compute_scale
        unknown = set(units) - set(MODEL_COSTS)
        if unknown:
            from mmrf_cli.errors import UnknownNameError

            raise UnknownNameError("cost kind", sorted(unknown)[0], MODEL_COSTS)
        return self.compute_scale * sum(MODEL_COSTS[k] * n for k, n in units.items())
