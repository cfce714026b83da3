"""The paper's Table I, and what lies behind it, from episode records.

Rows are domain x framework and columns interference levels, as in the paper. Completion time
is the mean +- sample standard deviation over a cell's successful trials (``n/a`` where none
succeeded). A second table gives, per cell, the success rate; the means over all its trials
of subtasks executed, TAMP replans, planning pause and the executed path's length (joint space,
with its sample standard deviation; and at the grasp point); and the robot-obstacle contacts,
summed over all its trials. Records written before a field existed count it as 0.
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

from mmrf_cli.experiments.campaign import PAPER_FRAMEWORKS
from mmrf_cli.experiments.jobs import condition_of
from mmrf_cli.experiments.sensing_table import (
    CAMERA_TITLE,
    CameraCounts,
    camera_counts,
    camera_rows,
)
from mmrf_cli.experiments.suites import LEVELS, PAPER_CONDITIONS

#: The paper's Table I [s]: (domain, framework, level) -> (mean, std); RC's n/a cells left out.
PAPER_TABLE_I: dict[tuple[str, str, str], tuple[float, float]] = {
    ("rearrange", "rc", "slight"): (112.1, 12.3),
    ("rearrange", "rlds", "slight"): (115.4, 12.6),
    ("rearrange", "rlds", "middle"): (119.3, 15.6),
    ("rearrange", "rlds", "heavy"): (159.5, 21.8),
    ("rearrange", "mmrf", "slight"): (103.1, 9.6),
    ("rearrange", "mmrf", "middle"): (105.5, 10.8),
    ("rearrange", "mmrf", "heavy"): (136.8, 15.3),
    ("stack", "rc", "slight"): (69.3, 9.8),
    ("stack", "rlds", "slight"): (65.4, 9.1),
    ("stack", "rlds", "middle"): (81.2, 11.8),
    ("stack", "rlds", "heavy"): (138.1, 17.8),
    ("stack", "mmrf", "slight"): (57.4, 7.3),
    ("stack", "mmrf", "middle"): (70.7, 8.4),
    ("stack", "mmrf", "heavy"): (95.2, 12.5),
}

#: Every cell of the paper's Table I, the n/a ones included.
PAPER_CELLS = frozenset(
    (d, f, lv) for d, lv in map(condition_of, PAPER_CONDITIONS) for f in PAPER_FRAMEWORKS
)

CSV_COLUMNS = (
    "domain",
    "framework",
    "level",
    "trials",
    "successes",
    "success_rate",
    "completion_mean",
    "completion_std",
    "subtasks_executed",
    "tamp_replans",
    "planning_pause",
    "path_length",
    "path_std",
    "ee_path_length",
    "obstacle_contacts",
)

#: The second table's title: what its numbers are over.
DETAIL_TITLE = "Per cell: success; means over all trials (path ± std); contacts: total"


@dataclass(frozen=True)
class Cell:
    """One (domain, framework, level) of the comparison.

    Attributes:
        domain: e.g. stack.
        framework: the framework's key.
        level: slight, middle, heavy, none, or "" for a scenario without one.
        trials: episodes in the cell.
        successes: episodes that reached the goal.
        completion_mean: mean completion time of the successful ones [s], or None.
        completion_std: their sample standard deviation [s] (0 for one), or None.
        subtasks_executed: mean over all trials.
        tamp_replans: mean over all trials.
        planning_pause: mean over all trials [s].
        path_length: mean joint-space length of the executed motion [rad].
        ee_path_length: mean length of the grasp point's executed path [m].
        completion_times: the successful trials' completion times [s], in trial order.
        path_std: sample standard deviation of the executed motion's joint-space length over
            all trials [rad] (0 for one).
        obstacle_contacts: times a robot link began touching an obstacle, summed over all
            trials.
        camera: what the camera saw and its misreads caused, if the trials used one.
    """

    domain: str
    framework: str
    level: str
    trials: int
    successes: int
    completion_mean: float | None
    completion_std: float | None
    subtasks_executed: float
    tamp_replans: float
    planning_pause: float
    path_length: float
    ee_path_length: float
    completion_times: tuple[float, ...]
    path_std: float = 0.0
    obstacle_contacts: int = 0
    camera: CameraCounts | None = None

    @property
    def success_rate(self) -> float:
        """Successes over trials, in [0, 1]."""
        return self.successes / self.trials

    @property
    def completion(self) -> str:
        """The Table I entry: ``57.4 ± 7.3`` or ``n/a``."""
        if self.completion_mean is None or self.completion_std is None:
            return "n/a"
        return f"{self.completion_mean:.1f} ± {self.completion_std:.1f}"

    @property
    def path(self) -> str:
        """The executed joint-space path over all trials: ``7.22 ± 0.03`` [rad]."""
        return f"{self.path_length:.2f} ± {self.path_std:.2f}"

    def row(self) -> dict[str, Any]:
        """The cell as a CSV row (:data:`CSV_COLUMNS`), numbers rounded as printed."""
        return {
            "domain": self.domain,
            "framework": self.framework,
            "level": self.level,
            "trials": self.trials,
            "successes": self.successes,
            "success_rate": round(self.success_rate, 3),
            "completion_mean": _round(self.completion_mean, 1),
            "completion_std": _round(self.completion_std, 1),
            "subtasks_executed": round(self.subtasks_executed, 1),
            "tamp_replans": round(self.tamp_replans, 1),
            "planning_pause": round(self.planning_pause, 2),
            "path_length": round(self.path_length, 2),
            "path_std": round(self.path_std, 2),
            "ee_path_length": round(self.ee_path_length, 2),
            "obstacle_contacts": self.obstacle_contacts,
        }


@dataclass(frozen=True)
class Summary:
    """Every cell of a comparison, with the row and column order of its tables.

    Attributes:
        cells: by (domain, framework, level).
        domains: in order of first appearance.
        frameworks: in the campaign's order.
        levels: columns: slight, middle, heavy (and none, "") as present.
    """

    cells: dict[tuple[str, str, str], Cell]
    domains: tuple[str, ...]
    frameworks: tuple[str, ...]
    levels: tuple[str, ...]

    def cell(self, domain: str, framework: str, level: str) -> Cell | None:
        """The cell, or None if no episode fell in it."""
        return self.cells.get((domain, framework, level))

    def compared(self, a: str = "mmrf", b: str = "rlds") -> list[tuple[str, str]]:
        """The (domain, level) conditions in which both frameworks ran, in table order."""
        return [
            (d, lv)
            for d in self.domains
            for lv in self.levels
            if self.cell(d, a, lv) is not None and self.cell(d, b, lv) is not None
        ]

    def ratio(self, domain: str, level: str, a: str = "mmrf", b: str = "rlds") -> float | None:
        """Mean completion time of framework ``a`` over that of ``b`` in one condition."""
        ca, cb = self.cell(domain, a, level), self.cell(domain, b, level)
        if ca is None or cb is None or ca.completion_mean is None or not cb.completion_mean:
            return None
        return ca.completion_mean / cb.completion_mean

    def path_ratio(self, domain: str, level: str, a: str = "mmrf", b: str = "rlds") -> float | None:
        """Mean executed joint-space path of framework ``a`` over that of ``b`` (all trials)."""
        ca, cb = self.cell(domain, a, level), self.cell(domain, b, level)
        if ca is None or cb is None or not cb.path_length:
            return None
        return ca.path_length / cb.path_length

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready: every cell (with its completion times) and the MMRF/RLDS ratios of
        completion time and of executed path."""
        conditions = [(f"{d}_{lv}" if lv else d, d, lv) for d, lv in self.compared()]
        ratios = {name: _round(self.ratio(d, lv), 3) for name, d, lv in conditions}
        path_ratios = {name: _round(self.path_ratio(d, lv), 3) for name, d, lv in conditions}
        return {
            "domains": list(self.domains),
            "frameworks": list(self.frameworks),
            "levels": list(self.levels),
            "cells": [
                {
                    **c.row(),
                    "completion": c.completion,
                    "times": list(c.completion_times),
                    **({"camera": c.camera._asdict()} if c.camera is not None else {}),
                }
                for c in self.ordered()
            ],
            "mmrf_over_rlds": ratios,
            "mmrf_over_rlds_path": path_ratios,
        }

    def ordered(self) -> list[Cell]:
        """The cells in table order: domain, framework, level."""
        return [
            c
            for d in self.domains
            for f in self.frameworks
            for lv in self.levels
            if (c := self.cell(d, f, lv)) is not None
        ]

    def to_csv(self) -> str:
        """One row per cell (:data:`CSV_COLUMNS`)."""
        buffer = io.StringIO()
        writer = csv.DictWriter(buffer, CSV_COLUMNS, lineterminator="\n")
        writer.writeheader()
        for c in self.ordered():
            writer.writerow({k: "" if v is None else v for k, v in c.row().items()})
        return buffer.getvalue()


def summarize(records: Iterable[dict[str, Any]], frameworks: Sequence[str] = ()) -> Summary:
    """Groups episode records into cells.

    Args:
        records: episode records (:meth:`EpisodeResult.to_dict` plus the campaign's keys).
        frameworks: row order; frameworks not named come after, in order of appearance.
    """
    groups: dict[tuple[str, str, str], list[dict[str, Any]]] = {}
    records = list(records)
    # Domains in the order the records come (a campaign's: scenario by scenario), not by seed:
    # scenarios with different seeds would interleave.
    domains = list(dict.fromkeys(condition_of(r["scenario"])[0] for r in records))
    seen: list[str] = list(frameworks)
    for r in sorted(records, key=lambda r: (r.get("trial", 0), r["seed"])):
        domain, level = condition_of(r["scenario"])
        groups.setdefault((domain, r["framework"], level), []).append(r)
        if r["framework"] not in seen:
            seen.append(r["framework"])
    present = {level for _, _, level in groups}
    levels = tuple(lv for lv in (*LEVELS, "") if lv in present)
    cells = {key: _cell(*key, rs) for key, rs in groups.items()}
    used = tuple(f for f in seen if any(k[1] == f for k in cells))
    return Summary(cells, tuple(domains), used, levels)


def _cell(domain: str, framework: str, level: str, records: list[dict[str, Any]]) -> Cell:
    times = tuple(float(r["completion_time"]) for r in records if r.get("success"))
    mean = sum(times) / len(times) if times else None
    std = None
    if mean is not None:
        std = (
            math.sqrt(sum((t - mean) ** 2 for t in times) / (len(times) - 1))
            if len(times) > 1
            else 0.0
        )
    n = len(records)

    def avg(key: str) -> float:
        return sum(float(r.get(key) or 0.0) for r in records) / n

    paths = [float(r.get("path_length") or 0.0) for r in records]
    mean_path = sum(paths) / n
    path_std = math.sqrt(sum((p - mean_path) ** 2 for p in paths) / (n - 1)) if n > 1 else 0.0
    contacts = sum(int(r.get("obstacle_contacts") or 0) for r in records)
    return Cell(
        domain,
        framework,
        level,
        n,
        len(times),
        mean,
        std,
        avg("subtasks_executed"),
        avg("tamp_replans"),
        avg("planning_pause"),
        avg("path_length"),
        avg("ee_path_length"),
        times,
        path_std,
        contacts,
        camera_counts(records),
    )


def _round(x: float | None, digits: int) -> float | None:
    return None if x is None else round(x, digits)


def table_rows(summary: Summary) -> tuple[list[str], list[list[str]]]:
    """Table I as text: (header, rows), one row per domain x framework."""
    header = ["domain", "framework", *(lv or "-" for lv in summary.levels)]
    rows = []
    for d in summary.domains:
        for f in summary.frameworks:
            cells = [summary.cell(d, f, lv) for lv in summary.levels]
            if any(cells):
                rows.append([d, f, *(c.completion if c else "" for c in cells)])
    return header, rows


def detail_rows(summary: Summary) -> tuple[list[str], list[list[str]]]:
    """The second table as text: per cell, success and the means behind the completion time."""
    header = [
        "domain",
        "framework",
        "level",
        "success",
        "subtasks",
        "TAMP replans",
        "pause [s]",
        "path [rad]",
        "grasp path [m]",
        "contacts",
    ]
    rows = []
    for c in summary.ordered():
        rows.append(
            [
                c.domain,
                c.framework,
                c.level or "-",
                f"{c.successes}/{c.trials} ({c.success_rate:.0%})",
                f"{c.subtasks_executed:.1f}",
                f"{c.tamp_replans:.1f}",
                f"{c.planning_pause:.2f}",
                c.path,
                f"{c.ee_path_length:.2f}",
                str(c.obstacle_contacts),
            ]
        )
    return header, rows


def paper_rows(summary: Summary) -> tuple[list[str], list[list[str]]]:
    """Ours beside the paper's, per cell of the paper's Table I present here."""
    header = ["domain", "framework", "level", "here [s]", "paper [s]"]
    rows = []
    for c in summary.ordered():
        if (c.domain, c.framework, c.level) not in PAPER_CELLS:
            continue
        paper = PAPER_TABLE_I.get((c.domain, c.framework, c.level))
        theirs = "n/a" if paper is None else f"{paper[0]:.1f} ± {paper[1]:.1f}"
        rows.append([c.domain, c.framework, c.level, c.completion, theirs])
    return header, rows


def paper_ratio(domain: str, level: str) -> float | None:
    """MMRF's mean completion time over RLDS's in the paper's Table I."""
    a = PAPER_TABLE_I.get((domain, "mmrf", level))
    b = PAPER_TABLE_I.get((domain, "rlds", level))
    return None if a is None or b is None else a[0] / b[0]


def markdown(summary: Summary, subtitle: str) -> str:
    """The printed tables as Markdown (``table.md``), for a report or a paper's draft."""

    def table(header: list[str], rows: list[list[str]]) -> list[str]:
        lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
        return lines + ["| " + " | ".join(row) + " |" for row in rows]

    out = [f"Completion time [s], mean ± std over successful trials ({subtitle})", ""]
    out += table(*table_rows(summary))
    out += ["", DETAIL_TITLE, ""]
    out += table(*detail_rows(summary))
    header, rows = paper_rows(summary)
    if rows:
        out += ["", "Here against the paper's Table I", ""]
        out += table(header, rows)
    header, rows = camera_rows(summary.ordered())
    if rows:
        out += ["", CAMERA_TITLE, ""]
        out += table(header, rows)
    return "\n".join(out) + "\n"
