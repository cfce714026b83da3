"""What the figure tests read off a drawn figure: its text as drawn, and patches by gid."""

from __future__ import annotations

import itertools
from typing import Any

from matplotlib.figure import Figure
from matplotlib.text import Text


def drawn_texts(fig: Figure) -> list[tuple[str, Any]]:
    """Every non-empty text the figure draws, with its extent [px]: titles, axis and tick
    labels in view, labels in the plots, legends' entries and titles."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    texts: list[Text] = list(fig.texts)
    if fig._suptitle is not None:
        texts.append(fig._suptitle)
    for ax in fig.axes:
        texts += [ax.title, ax._left_title, ax._right_title, ax.xaxis.label, ax.yaxis.label]
        texts += ax.texts
        for axis, (lo, hi) in ((ax.xaxis, ax.get_xlim()), (ax.yaxis, ax.get_ylim())):
            lo, hi = min(lo, hi), max(lo, hi)
            # Ticks outside the view keep a label that is not drawn.
            ticks = [t for t in axis.get_major_ticks() if lo - 1e-9 <= t.get_loc() <= hi + 1e-9]
            texts += [t.label1 for t in ticks if t.label1.get_visible()]
        for legend in [ax.get_legend(), *(a for a in ax.artists if hasattr(a, "get_texts"))]:
            if legend is not None:
                texts += [*legend.get_texts(), legend.get_title()]
    return [
        (t.get_text(), t.get_window_extent(renderer))
        for t in dict.fromkeys(texts)
        if t.get_visible() and t.get_text().strip()
    ]


def overlapping(fig: Figure) -> list[tuple[str, str]]:
    """Pairs of drawn texts whose extents overlap."""
    boxes = drawn_texts(fig)
    return [(a, b) for (a, p), (b, q) in itertools.combinations(boxes, 2) if p.overlaps(q)]


def patches(ax: Any, gid: str) -> list[Any]:
    """The patches of ``ax`` with that gid."""
    return [p for p in ax.patches if p.get_gid() == gid]
