"""A comparison's results folder: ``table.csv``, ``table.md``, ``summary.json``,
``completion_times.png`` and a ``figure_<scenario>.png`` per condition beside the
``episodes.jsonl`` the campaign appends to."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from mmrf_cli.experiments.campaign import Campaign, CampaignRun, available_cores
from mmrf_cli.experiments.results_table import Summary, markdown

TABLE_FILE = "table.csv"
MARKDOWN_FILE = "table.md"
SUMMARY_FILE = "summary.json"
PLOT_FILE = "completion_times.png"


def _clocks(records: list[dict[str, Any]]) -> tuple[list[str], list[float]]:
    """The clocks and the compute scales the records were made with, each sorted."""
    return sorted({r["clock"] for r in records}), sorted({r["compute_scale"] for r in records})


def settings(records: list[dict[str, Any]]) -> str:
    """The clocks and compute scales the records were made with, in a few words."""
    clocks, scales = _clocks(records)
    return f"clock {', '.join(clocks)}, compute scale {', '.join(f'{s:g}' for s in scales)}"


def _shown(path: Path) -> str:
    """A path relative to the working folder when it lies inside it, else as given."""
    try:
        return str(Path(path).resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


def write_results(out: Path, campaign: Campaign, run: CampaignRun, summary: Summary) -> list[Path]:
    """Writes the table (CSV and Markdown), the summary (campaign, machine, every cell), the
    plot and each condition's figure (:mod:`mmrf_cli.experiments.compare_figures`; none for a
    condition whose records hold no trace).

    Returns:
        The files written.
    """
    from mmrf_cli.experiments.compare_figures import write_compare_figures
    from mmrf_cli.experiments.completion_plot import plot_completion_times

    records = run.records
    clocks, scales = _clocks(records)
    table = out / TABLE_FILE
    table.write_text(summary.to_csv())
    md = out / MARKDOWN_FILE
    md.write_text(markdown(summary, settings(records)))
    report = {
        "campaign": {
            "frameworks": list(campaign.frameworks),
            "scenarios": [_shown(p) for p in campaign.scenarios],
            "trials": campaign.trials,
            "clock": clocks,
            "compute_scale": scales,
            "seeds": sorted({r["seed"] for r in records}),
        },
        "machine": machine(),
        "episodes": len(records),
        "run_now": run.ran,
        "wall_time": round(run.wall_time, 1),
        **summary.to_dict(),
    }
    summary_file = out / SUMMARY_FILE
    summary_file.write_text(json.dumps(report, indent=1))
    plot = plot_completion_times(summary, out / PLOT_FILE, title=settings(records))
    figures = write_compare_figures(records, out, summary.frameworks)
    return [table, md, summary_file, plot, *figures]


def machine() -> dict[str, Any]:
    """The computer the episodes ran on, for the report."""
    import platform

    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    from importlib import metadata

    versions = {}
    for package in ("mmrf", "pybullet", "ompl", "up-fast-downward", "numpy"):
        try:
            versions[package] = metadata.version(package)
        except metadata.PackageNotFoundError:
            versions[package] = None
    return {
        "cpu": cpu,
        "cores": available_cores(),
        "platform": platform.platform(),
        "python": platform.python_version(),
        "packages": versions,
    }
