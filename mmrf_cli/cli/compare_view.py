"""What ``mmrf compare`` shows: Table I as measured, the cells behind it, and the paper's beside.

Builds rich renderables and plain lines; nothing here prints (the CLI does).
"""

from __future__ import annotations

from rich.console import Group
from rich.markup import escape
from rich.table import Table
from rich.text import Text

from mmrf_cli.experiments.jobs import Job
from mmrf_cli.experiments.results_table import (
    DETAIL_TITLE,
    Summary,
    detail_rows,
    paper_ratio,
    paper_rows,
    table_rows,
)
from mmrf_cli.experiments.sensing_table import CAMERA_TITLE, camera_rows


def _table(title: str, header: list[str], rows: list[list[str]], text_columns: int) -> Group:
    # Units are written [s]: escaped, or rich would read them as markup. The title goes above,
    # unwrapped: a narrow table would fold it.
    table = Table()
    for i, name in enumerate(header):
        justify = "left" if i < text_columns else "right"
        table.add_column(escape(name), justify=justify, no_wrap=True)
    for row in rows:
        table.add_row(*map(escape, row))
    return Group(Text(title, style="bold"), table)


def tables(summary: Summary, subtitle: str) -> list[Group]:
    """Table I as measured here, the per-cell details, and the paper's Table I beside ours."""
    out = [
        _table(
            f"Completion time [s], mean ± std over successful trials ({subtitle})",
            *table_rows(summary),
            text_columns=2,
        ),
        _table(DETAIL_TITLE, *detail_rows(summary), 3),
    ]
    header, rows = paper_rows(summary)
    if rows:
        out.append(_table("Here against the paper's Table I", header, rows, 3))
    header, rows = camera_rows(summary.ordered())
    if rows:
        out.append(_table(CAMERA_TITLE, header, rows, 3))
    return out


def ratio_lines(summary: Summary) -> list[str]:
    """Per condition, MMRF's mean completion time over RLDS's, with the paper's, and MMRF's
    mean executed path over RLDS's (joint space, all trials)."""
    lines = []
    for domain, level in summary.compared():
        name = f"{domain} {level}".strip()
        ours = summary.ratio(domain, level)
        if ours is not None:
            theirs = paper_ratio(domain, level)
            paper = f" (paper {theirs:.2f})" if theirs is not None else ""
            lines.append(f"MMRF / RLDS completion time, {name}: {ours:.2f}{paper}")
        path = summary.path_ratio(domain, level)
        if path is not None:
            lines.append(f"MMRF / RLDS executed path, {name}: {path:.2f}")
    return lines


def episode_line(job: Job, record: dict) -> str:
    """One finished episode: ``stack_heavy  mmrf  seed 2  goal 33.1 s  (1.6 s wall)``."""
    if record.get("crashed"):
        outcome = record["failure_reason"]
    elif record["success"]:
        outcome = f"goal {record['completion_time']:.1f} s"
    else:
        outcome = "failed: " + str(record.get("failure_reason", ""))[:70]
    return (
        f"{job.scenario:<18} {job.framework:<16} seed {job.seed:<3} {outcome}"
        f"  ({record.get('wall_time', 0):.1f} s wall)"
    )
