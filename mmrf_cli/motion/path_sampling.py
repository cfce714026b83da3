"""Configurations along a joint path, for collision checks: the dense interpolation every
check uses, the coarse-to-fine order it checks them in, and the boxes around all a path sweeps.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from mmrf_cli.errors import MmrfError

if TYPE_CHECKING:
    from mmrf_cli.core.subtask import Grasp
    from mmrf_cli.sim.planning_world import PlanningWorld

    PathLike = np.ndarray | Sequence[Sequence[float]]

#: No point of the arm or of a held block is farther than this from a joint axis [m]: a turn
#: of t rad in all moves any point by at most t times it.
SWEEP_REACH = 1.2


def interpolate(path: PathLike, resolution: float) -> np.ndarray:
    """(N, 7) configurations [rad] along a (K, 7) path's straight segments, for collision
    checks: every waypoint, and segment (a, b) cut into n = ceil(max|b - a| / resolution)
    equal steps (at least one), as :meth:`PlanningWorld.check_motion` cuts it."""
    if not resolution > 0:
        raise MmrfError(f"resolution must be > 0 rad, got {resolution}")
    p = np.asarray(path, dtype=float)
    if p.ndim != 2 or len(p) == 0:
        raise MmrfError(f"a path must be a (K, 7) array with K >= 1, got shape {p.shape}")
    d = np.diff(p, axis=0)
    steps = np.maximum(1, np.ceil(np.abs(d).max(axis=1, initial=0.0) / resolution)).astype(int)
    seg = np.repeat(np.arange(len(d)), steps)
    i = np.arange(int(steps.sum())) - np.repeat(np.cumsum(steps) - steps, steps)
    return np.vstack([p[seg] + d[seg] * (i / steps[seg])[:, None], p[-1:]])


def refinement_order(n: int) -> np.ndarray:
    """Indices 0..n-1 coarse to fine (0, then multiples of the largest power of two, ...):
    checked so, dense configurations show an obstacle across a path after a few checks."""
    i = np.arange(n)
    low = i & -i  # largest power of two dividing i
    if n:
        low[0] = 1 << 62
    return i[np.argsort(-low, kind="stable")]


def swept_boxes(
    world: PlanningWorld, path: PathLike, held: Grasp | None, resolution: float
) -> np.ndarray:
    """Boxes that hold everything the arm (and ``held``) sweeps along a (K, 7) path [rad]:
    (L, 2, 3) [m], one per link, each the union of that link's boxes at every configuration
    :func:`interpolate` gives at ``resolution``, grown by how far any point of the arm can move
    between two of them (SWEEP_REACH per radian turned in all). A coarser resolution grows the
    boxes so much that they swallow the neighbouring blocks: use the checks' own."""
    rows = interpolate(path, resolution)
    boxes = np.stack([world.boxes(q, held) for q in rows])  # (N, L, 2, 3)
    step = float(np.abs(np.diff(rows, axis=0)).sum(axis=1).max(initial=0.0))
    grow = step * SWEEP_REACH
    return np.stack([boxes[:, :, 0].min(axis=0) - grow, boxes[:, :, 1].max(axis=0) + grow], 1)
