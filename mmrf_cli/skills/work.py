"""The work a planning world does, counted by kind, so that thinking can be priced by what it
really did (:mod:`mmrf_cli.loop.clock`) and the price calibrated against the wall clock
(``benchmarks/bench_clock.py``).

The kinds:

- ``target``: one f_target (IK at the grasp or placement, its configuration checked);
- ``search``: one motion search (OMPL, the straight line tried first);
- ``recheck``: one kept transit path checked again against a new scene;
- ``straight``: one pick's or place's straight descent and ascent checked;
- ``shorten``: one kept transit path shortened a little more (the anytime step);
- ``sweep``: the boxes around all one motion sweeps computed (the anytime step), so that a
  block that moves clear of them later leaves its verdict standing;
- ``kept``: one verdict kept because nothing it depends on changed (no geometry computed; the
  lookup or the tolerance test that decides so is timed like any other unit).
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, fields

#: The kinds of work, in the order they are reported.
WORK_KINDS: tuple[str, ...] = (
    "target",
    "search",
    "recheck",
    "straight",
    "shorten",
    "sweep",
    "kept",
)


@dataclass(frozen=True)
class Work:
    """Units of work by kind (see the module docstring), and the wall time they took.

    Attributes:
        target, search, recheck, straight, shorten, sweep, kept: counts.
        wall: wall time of that work [s].
    """

    target: int = 0
    search: int = 0
    recheck: int = 0
    straight: int = 0
    shorten: int = 0
    sweep: int = 0
    kept: int = 0
    wall: float = 0.0

    def __add__(self, other: Work) -> Work:
        return Work(*(getattr(self, f.name) + getattr(other, f.name) for f in fields(self)))

    def __sub__(self, other: Work) -> Work:
        return Work(*(getattr(self, f.name) - getattr(other, f.name) for f in fields(self)))

    def counts(self) -> dict[str, int]:
        """The counts by kind, every kind included."""
        return {k: getattr(self, k) for k in WORK_KINDS}

    @property
    def geometric(self) -> int:
        """Units that computed geometry (all but kept verdicts)."""
        return sum(v for k, v in self.counts().items() if k != "kept")


class WorkMeter:
    """Counts and times the work of one planning world, by kind."""

    def __init__(self) -> None:
        self.total = Work()
        self.seconds: dict[str, float] = dict.fromkeys(WORK_KINDS, 0.0)

    @contextmanager
    def measure(self, kind: str) -> Iterator[None]:
        """Counts one unit of ``kind`` and times the block it wraps."""
        t0 = time.perf_counter()
        try:
            yield
        finally:
            self.add(kind, time.perf_counter() - t0)

    def add(self, kind: str, seconds: float = 0.0) -> None:
        """Counts one unit of ``kind`` that took ``seconds`` [s]."""
        self.total = self.total + Work(**{kind: 1}, wall=seconds)  # type: ignore[arg-type]
        self.seconds[kind] += seconds
