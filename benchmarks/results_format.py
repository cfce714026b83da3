"""Small pieces the generated blocks of ``docs/results.md`` are written with: Markdown tables,
number formats, campaign summaries of stored episodes."""

from __future__ import annotations

import statistics
from collections.abc import Iterable, Sequence
from typing import Any

from results_sources import load

from mmrf_cli.experiments.results_table import Cell, Summary, summarize

#: How the paper writes the frameworks' names.
LABEL = {"rc": "RC", "rlds": "RLDS", "mmrf": "MMRF"}
LEVELS = ("slight", "middle", "heavy")
DOMAINS = ("stack", "rearrange")


def table(header: Sequence[str], rows: Iterable[Sequence[Any]]) -> str:
    """A Markdown table."""
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(str(v) for v in row) + " |" for row in rows]
    return "\n".join(lines)


def label(framework: str) -> str:
    """``RLDS`` for rlds; an ablation keeps its key in code type."""
    return LABEL.get(framework, f"`{framework}`")


def episodes(name: str) -> list[dict[str, Any]]:
    """The stored episodes of a compare source."""
    return load(name)["episodes"]


def summary(name: str, frameworks: Sequence[str] = ()) -> Summary:
    """The cells of a stored compare source."""
    return summarize(episodes(name), frameworks)


def mean_std(cell: Cell | None, digits: int = 1) -> str:
    """``57.4 ± 7.3``, ``n/a`` when no trial succeeded, empty when the cell is missing."""
    if cell is None:
        return ""
    if cell.completion_mean is None or cell.completion_std is None:
        return "n/a"
    return f"{cell.completion_mean:.{digits}f} ± {cell.completion_std:.{digits}f}"


def ratio(a: float | None, b: float | None, digits: int = 2) -> str:
    """``a / b`` to ``digits``, or n/a."""
    if a is None or not b:
        return "n/a"
    return f"{a / b:.{digits}f}"


def span(values: Iterable[float], digits: int = 2, unit: str = "") -> str:
    """``0.58-1.01`` (the smallest and the largest), or one value when they agree."""
    vals = sorted(values)
    if not vals:
        return "n/a"
    lo, hi = f"{vals[0]:.{digits}f}", f"{vals[-1]:.{digits}f}"
    return (lo if lo == hi else f"{lo}-{hi}") + unit


def median(values: Iterable[float]) -> float:
    """The median (of at least one value)."""
    return statistics.median(list(values))


def condition(domain: str, level: str) -> str:
    """``stack heavy``."""
    return f"{domain} {level}".strip()


def successes(s: Summary, framework: str) -> str:
    """Per condition, ``5/5``: ``stack slight 5/5, ...`` for one framework."""
    parts = []
    for d in s.domains:
        for lv in s.levels:
            c = s.cell(d, framework, lv)
            if c is not None:
                parts.append(f"{condition(d, lv)} {c.successes}/{c.trials}")
    return ", ".join(parts)


def success_total(s: Summary, frameworks: Sequence[str] | None = None) -> tuple[int, int]:
    """Successes and trials over every cell of the frameworks (all by default)."""
    cells = [c for c in s.cells.values() if frameworks is None or c.framework in frameworks]
    return sum(c.successes for c in cells), sum(c.trials for c in cells)
