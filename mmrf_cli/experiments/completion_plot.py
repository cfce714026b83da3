"""Completion times as bars with error bars, one group per condition (``completion_times.png``)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from mmrf_cli.experiments.results_table import Summary


def framework_colors(frameworks: Sequence[str]) -> dict[str, str]:
    """Each framework's colour, by its place in the comparison: the same in every figure of
    a results folder (matplotlib's default cycle, C0 to C9)."""
    return {name: f"C{i % 10}" for i, name in enumerate(frameworks)}


def plot_completion_times(summary: Summary, path: Path, *, title: str = "") -> Path:
    """Draws mean completion time +- std per framework, grouped by (domain, level).

    A cell where no trial succeeded gets no bar but an ``n/a`` at its place.

    Args:
        summary: the comparison.
        path: the PNG to write.
        title: above the plot.

    Returns:
        ``path``.
    """
    import matplotlib

    matplotlib.use("Agg")  # headless: no display needed
    import matplotlib.pyplot as plt

    groups = [(d, lv) for d in summary.domains for lv in summary.levels]
    groups = [g for g in groups if any(summary.cell(g[0], f, g[1]) for f in summary.frameworks)]
    n = len(summary.frameworks)
    width = 0.8 / max(n, 1)
    fig, ax = plt.subplots(figsize=(max(6.0, 1.6 * len(groups) + 2), 4.2), dpi=120)
    colors = framework_colors(summary.frameworks)
    top = max(
        [(c.completion_mean or 0) + (c.completion_std or 0) for c in summary.cells.values()]
        or [1.0]
    )
    for j, framework in enumerate(summary.frameworks):
        xs, means, stds = [], [], []
        for i, (domain, level) in enumerate(groups):
            x = i + (j - (n - 1) / 2) * width
            cell = summary.cell(domain, framework, level)
            if cell is None:
                continue
            if cell.completion_mean is None:
                ax.text(x, top * 0.02, "n/a", ha="center", va="bottom", fontsize=7, rotation=90)
                continue
            xs.append(x)
            means.append(cell.completion_mean)
            stds.append(cell.completion_std or 0.0)
        ax.bar(xs, means, width, yerr=stds, capsize=3, label=framework, color=colors[framework])
    ax.set_xticks(range(len(groups)))
    ax.set_xticklabels([f"{d}\n{lv}" if lv else d for d, lv in groups])
    ax.set_ylabel("completion time [s] (simulated)")
    ax.set_ylim(0, top * 1.15)
    ax.legend(frameon=False, ncols=min(n, 6))
    if title:
        ax.set_title(title, fontsize=10)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return path
