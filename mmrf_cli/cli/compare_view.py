"""What ``mmrf compare`` shows: Table I as measured, the cells behind it, and the paper's beside.

Builds rich renderables and plain lines; nothing here prints (the CLI does).
"""

from __future__ import annotations

from rich.console import Group
from rich.markup import escape
from rich.table import Table
from rich.text import Text

from mmrf_cli.experiments.campaign import Job
from mmrf_cli.experiments.results_table import (
    Summary,
    detail_rows,
    paper_ratio,
    paper_rows,
    table_rows,
)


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
        _table("Per cell: success and means over all trials", *detail_rows(summary), 3),
    ]
    header, rows = paper_rows(summary)
    if rows:
        out.append(_table("Here against the paper's Table I", header, rows, 3))
    return out


def ratio_lines(summary: Summary) -> list[str]:
    """MMRF's mean completion time over RLDS's, per condition, with the paper's."""
    lines = []
    for domain, level in summary.compared():
        ours = summary.ratio(domain, level)
        if ours is None:
            continue
        theirs = paper_ratio(domain, level)
        paper = f" (paper {theirs:.2f})" if theirs is not None else ""
        name = f"{domain} {level}".strip()
        lines.append(f"MMRF / RLDS completion time, {name}: {ours:.2f}{paper}")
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
