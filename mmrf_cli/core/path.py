"""Joint-space paths: their length."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

#: A (K, 7) joint path [rad]: an array or nested sequences.
PathLike = np.ndarray | Sequence[Sequence[float]]


def path_length(path: PathLike) -> float:
    """Joint-space length of a (K, 7) path: sum of its waypoints' Euclidean distances [rad]."""
    p = np.asarray(path, dtype=float)
    return float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum()) if len(p) > 1 else 0.0
