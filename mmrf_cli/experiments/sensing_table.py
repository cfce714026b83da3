"""What the camera saw over a cell's trials (``sensing.mode: camera``), from the records'
``sensing`` (:mod:`mmrf_cli.loop.sensing_audit`): the pose error, and the decisions, replans,
failures and waits that came on a misread."""

from __future__ import annotations

import statistics
from collections.abc import Iterable, Sequence
from typing import Any, NamedTuple, Protocol

#: The camera table's title.
CAMERA_TITLE = "The camera: pose error of the blocks seen (median), and what misreads caused (sums)"

#: The column titles of the camera table, after domain, framework and level.
COLUMNS = (
    "pose error [mm]",
    "decisions misread",
    "subtasks started on a misread",
    "replans on a misread",
    "failures on a misread",
    "waits on a misread (ended by themselves)",
)


class CameraCounts(NamedTuple):
    """A cell's camera figures, summed over its trials (the error: median of the trials')."""

    trials: int
    error_mm: float | None
    decisions: int
    misread: int
    started_misread: int
    replans: int
    replans_misread: int
    failures_misread: int
    waits_misread: int
    waits_ended: int

    def row(self) -> list[str]:
        """The cell's figures under :data:`COLUMNS`."""
        error = "-" if self.error_mm is None else f"{self.error_mm:.1f}"
        share = 100 * self.misread / self.decisions if self.decisions else 0.0
        return [
            error,
            f"{self.misread} of {self.decisions} ({share:.0f} %)",
            str(self.started_misread),
            f"{self.replans_misread} of {self.replans}",
            str(self.failures_misread),
            f"{self.waits_misread} ({self.waits_ended})",
        ]


def camera_counts(records: Sequence[dict[str, Any]]) -> CameraCounts | None:
    """The camera figures of a cell's records; None if none was seen by a camera."""
    seen = [r["sensing"] for r in records if (r.get("sensing") or {}).get("mode") == "camera"]
    if not seen:
        return None
    errors = [s["position_error_median_mm"] for s in seen if "position_error_median_mm" in s]

    def total(key: str) -> int:
        return sum(int(s.get(key) or 0) for s in seen)

    return CameraCounts(
        len(seen),
        statistics.median(errors) if errors else None,
        total("decisions"),
        total("misread_decisions"),
        total("subtasks_started_on_misread"),
        total("replans"),
        total("replans_on_misread"),
        total("failures_on_misread"),
        total("waits_on_misread"),
        total("waits_on_misread_ended_by_themselves"),
    )


class _CameraCell(Protocol):
    domain: str
    framework: str
    level: str
    camera: CameraCounts | None


def camera_rows(cells: Iterable[_CameraCell]) -> tuple[list[str], list[list[str]]]:
    """The camera table: a row per cell seen by a camera (none without one), in the cells'
    order (:meth:`mmrf_cli.experiments.results_table.Summary.ordered`)."""
    header = ["domain", "framework", "level", *COLUMNS]
    rows = [
        [c.domain, c.framework, c.level or "-", *c.camera.row()]
        for c in cells
        if c.camera is not None
    ]
    return header, rows
