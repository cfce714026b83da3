"""Obstacle motion as measured: which obstacles move, how fast, and where they will be.

Everything here comes from measured centres (with the scenario's sensor noise), never from a
scenario's script. An obstacle moves when its measured centre is farther than the noise allows
from where it was a look ago, or else from where it was up to :data:`BASELINE` ago (with noise,
a slow motion shows only over a longer baseline: at 5 mm of noise, 0.13 m/s over 0.25 s); its
velocity is that displacement over that time (off by about sqrt(2) noise / time per axis:
0.14 m/s at 5 mm over one 50 ms look). A still obstacle's velocity is exactly zero; noise alone
passes the test about once in 6,600 comparisons (chi-square with 3 degrees of freedom).

The prediction (:meth:`ObstacleTrack.swept`) is the box each obstacle sweeps if it keeps its
velocity for a horizon: its own box grown along its motion by what it covers in that time
(in its own frame, so that a turned box grows along its own axes) and centred halfway, and
grown further by what the velocity's noise could add over the horizon
(:data:`VELOCITY_DEVIATIONS` of sqrt(2) noise / baseline per axis). It contains the obstacle
over the whole horizon when the velocity holds; what a person does otherwise is left to the
margin the caller adds and to the next look.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from mmrf_cli.core.geometry import quat_conjugate, quat_rotate
from mmrf_cli.errors import MmrfError

#: Measured displacement below this many noise deviations is noise, not motion: two
#: measurements of a still obstacle differ by more once in 4000 times.
NOISE_DEVIATIONS = 4.5 * 2**0.5
#: How far back measurements are compared to see an obstacle move [s].
BASELINE = 0.25
#: Measured displacement below this is no motion, without noise [m].
STILL = 1e-4
#: Deviations of the velocity's noise the swept box allows for, per axis.
VELOCITY_DEVIATIONS = 3.0


class SweptBox(NamedTuple):
    """An oriented box: where an obstacle may be over a horizon.

    Attributes:
        center: (3,) centre [m].
        orientation: (4,) quaternion (x, y, z, w), the obstacle's.
        half_extents: (3,) half sizes along the obstacle's own axes [m].
    """

    center: np.ndarray
    orientation: np.ndarray
    half_extents: np.ndarray


def motion_tolerance(noise: float) -> float:
    """The displacement [m] two measurements of a still obstacle stay within (sensor noise
    ``noise`` [m], one deviation per axis)."""
    if not noise >= 0:
        raise MmrfError(f"sensor noise must be >= 0 m, got {noise}")
    return max(STILL, NOISE_DEVIATIONS * noise)


class ObstacleTrack:
    """The measured motion of a scene's obstacles.

    Args:
        names: obstacle names; index k of every per-obstacle array.
        noise: sensor noise of a measured centre [m] (one deviation per axis).
        baseline: how far back measurements are compared [s], > 0.
    """

    def __init__(self, names: tuple[str, ...], noise: float, baseline: float = BASELINE) -> None:
        if not baseline > 0:
            raise MmrfError(f"baseline must be > 0 s, got {baseline}")
        self.names = tuple(names)
        self.tolerance = motion_tolerance(noise)
        self.baseline = float(baseline)
        self._history: list[tuple[float, np.ndarray]] = []  # (time [s], (M, 3) centres [m])
        self.noise = float(noise)
        self.velocity = np.zeros((len(self.names), 3))
        self.positions = np.zeros((len(self.names), 3))
        self._span = np.full(len(self.names), np.inf)  # each velocity's baseline [s]
        self.time: float | None = None

    @property
    def moving(self) -> np.ndarray:
        """(M,) whether each obstacle was last measured moving."""
        return np.linalg.norm(self.velocity, axis=1) > 0

    def update(self, t: float, positions: np.ndarray) -> np.ndarray:
        """Takes the centres measured at ``t`` [s] ((M, 3) [m]); returns the (M, 3) velocity
        estimates [m/s]. Measurements must come in time order; one at the time of the last
        is ignored."""
        pos = np.asarray(positions, dtype=float).reshape(-1, 3)
        if pos.shape[0] != len(self.names):
            raise MmrfError(
                f"{pos.shape[0]} obstacle centres measured, the track has {len(self.names)} "
                f"obstacles ({', '.join(self.names) or 'none'})"
            )
        if self.time is not None and t < self.time:
            raise MmrfError(f"a measurement at {t} s comes after one at {self.time} s")
        if self.time is not None and t == self.time:
            return self.velocity
        history = [(s, p) for s, p in self._history if t - s <= self.baseline]
        velocity = np.zeros_like(pos)
        span = np.full(len(pos), np.inf)
        found = np.zeros(len(pos), dtype=bool)
        for then, before in reversed(history):  # the shortest baseline first
            moved = pos - before
            far = ~found & (np.linalg.norm(moved, axis=1) > self.tolerance)
            velocity[far] = moved[far] / (t - then)
            span[far] = t - then
            found |= far
        self.velocity, self.positions, self.time, self._span = velocity, pos, float(t), span
        self._history = [*history, (float(t), pos)]
        return velocity

    def moved_from(self, positions: np.ndarray) -> np.ndarray:
        """(M,) whether each obstacle was last measured farther from ``positions`` ((M, 3)
        [m]) than the noise allows."""
        then = np.asarray(positions, dtype=float).reshape(-1, 3)
        return np.linalg.norm(self.positions - then, axis=1) > self.tolerance

    def ahead(self, dt: float) -> np.ndarray:
        """(M, 3) centres [m] ``dt`` [s] after the last measurement, each velocity kept."""
        return self.positions + self.velocity * float(dt)

    def swept(
        self,
        k: int,
        orientation: np.ndarray,
        half_extents: np.ndarray,
        horizon: float,
        start: float = 0.0,
    ) -> SweptBox:
        """The box obstacle ``k`` sweeps over ``horizon`` [s] from ``start`` [s] after its
        last measurement.

        Args:
            k: the obstacle's index.
            orientation: (4,) its quaternion (x, y, z, w).
            half_extents: (3,) its half sizes along its own axes [m].
            horizon: [s], >= 0.
            start: [s], >= 0.
        """
        if not horizon >= 0 or not start >= 0:
            raise MmrfError(f"horizon and start must be >= 0 s, got {horizon} and {start}")
        travel = self.velocity[k] * float(horizon)
        orn = np.asarray(orientation, dtype=float)
        own = quat_rotate(quat_conjugate(orn), travel)  # the travel along the box's own axes
        doubt = 0.0  # a still obstacle's velocity is zero, not noisy
        if np.isfinite(self._span[k]):
            doubt = (
                VELOCITY_DEVIATIONS * 2**0.5 * self.noise / self._span[k]
                * float(start + horizon)
            )
        return SweptBox(
            self.positions[k] + self.velocity[k] * float(start) + travel / 2,
            orn,
            np.asarray(half_extents, dtype=float) + np.abs(own) / 2 + doubt,
        )
