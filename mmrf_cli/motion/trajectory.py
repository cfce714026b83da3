"""Time parameterization of joint paths: a rest-to-rest quintic along every straight segment.

Each segment (a, b) of a path runs s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 of its normalized
time tau = t / T, q = a + (b - a) s. All joints move together and stop at every waypoint,
so the arm stays on the checked straight segments and never overshoots. The quintic's peak
velocity is 15/8 d/T and its peak acceleration 10/sqrt(3) d/T^2 for a joint moving d, so the
shortest duration within speed * QDOT_MAX and speed * QDDOT_MAX is

    T = max_j max(15/8 |d_j| / (speed vmax_j), sqrt(10/sqrt(3) |d_j| / (speed amax_j))).

``speed`` is the scenario's ``robot.speed``, a fraction in (0, 1] of the Panda's limits.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from mmrf_cli.core.panda import QDDOT_MAX, QDOT_MAX
from mmrf_cli.errors import MmrfError

if TYPE_CHECKING:
    from mmrf_cli.core.subtask import Motion

#: Peak of ds/dtau of the quintic, at tau = 1/2.
PEAK_VELOCITY = 15.0 / 8.0
#: Peak of |d2s/dtau2| of the quintic, at tau = 1/2 -+ sqrt(3)/6.
PEAK_ACCELERATION = 10.0 / math.sqrt(3.0)
#: Time a gripper command takes at the end of a segment [s] (120 steps at 240 Hz: the hold
#: before lifting that a friction grasp needs).
GRIPPER_TIME = 0.5


@dataclass(frozen=True, eq=False)
class Trajectory:
    """A joint path in time: waypoints joined by rest-to-rest quintics.

    Attributes:
        waypoints: (K, 7) configurations [rad], K >= 1; the arm rests at each.
        durations: (K-1,) time of each segment [s], >= 0 (0 for a zero-length segment).
    """

    waypoints: np.ndarray
    durations: np.ndarray

    def __post_init__(self) -> None:
        w = np.array(self.waypoints, dtype=float)
        d = np.array(self.durations, dtype=float).reshape(-1)
        if w.ndim != 2 or w.shape[1] != 7 or len(w) < 1:
            raise MmrfError(f"waypoints must be a (K, 7) array, K >= 1; got shape {w.shape}")
        if d.shape != (len(w) - 1,) or not np.all(d >= 0) or not np.all(np.isfinite(d)):
            raise MmrfError(f"durations must be {len(w) - 1} finite values >= 0 s, got {d}")
        w.flags.writeable = False
        d.flags.writeable = False
        object.__setattr__(self, "waypoints", w)
        object.__setattr__(self, "durations", d)
        object.__setattr__(self, "_starts", np.concatenate([[0.0], np.cumsum(d)]))

    @property
    def duration(self) -> float:
        """Total time [s]."""
        return float(self._starts[-1])

    @property
    def times(self) -> np.ndarray:
        """(K,) time the arm is at each waypoint [s]."""
        return self._starts.copy()

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Configuration, velocity and acceleration at time ``t`` [s] (clamped to the ends).

        Returns:
            (7,) q [rad], (7,) qdot [rad/s], (7,) qddot [rad/s^2].
        """
        q, qd, qdd = self.sample_many(np.array([float(t)]))
        return q[0], qd[0], qdd[0]

    def sample_many(self, ts: Sequence[float] | np.ndarray) -> tuple[np.ndarray, ...]:
        """:meth:`sample` at many times at once.

        Args:
            ts: (N,) times [s]; before 0 the arm rests at the start, after the end at the end.

        Returns:
            (N, 7) q [rad], (N, 7) qdot [rad/s], (N, 7) qddot [rad/s^2].
        """
        t = np.clip(np.asarray(ts, dtype=float).reshape(-1), 0.0, self.duration)
        n = len(self.durations)
        if n == 0:
            rest = np.repeat(self.waypoints[:1], len(t), axis=0)
            return rest, np.zeros_like(rest), np.zeros_like(rest)
        # The segment a time falls in; zero-duration segments are never chosen, except as
        # the last one, where tau = 1 puts the arm at its end, at rest.
        i = np.clip(np.searchsorted(self._starts, t, side="right") - 1, 0, n - 1)
        big = self.durations[i]
        safe = np.where(big > 0, big, 1.0)
        # At a segment's end tau is 1 exactly: (start + T) - start need not give T back, and
        # a tiny T would turn that rounding into a visible acceleration at rest.
        at_end = (big <= 0) | (t >= self._starts[i + 1])
        tau = np.where(at_end, 1.0, (t - self._starts[i]) / safe)[:, None]
        s = tau**3 * (10.0 + tau * (-15.0 + 6.0 * tau))
        ds = 30.0 * tau**2 * (1.0 - tau) ** 2
        dds = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau)
        d = self.waypoints[i + 1] - self.waypoints[i]
        # d / T, then / T again: a tiny segment has T ~ sqrt(d), and T**2 alone underflows.
        rate = d / safe[:, None]
        return self.waypoints[i] + d * s, rate * ds, (rate / safe[:, None]) * dds


def segment_durations(path: np.ndarray, speed: float) -> np.ndarray:
    """Shortest rest-to-rest quintic time of each segment within the scaled limits.

    Args:
        path: (K, 7) waypoints [rad].
        speed: fraction of the velocity and acceleration limits, in (0, 1].

    Returns:
        (K-1,) durations [s]; 0 for a segment of no length.
    """
    d = np.abs(np.diff(np.asarray(path, dtype=float), axis=0))
    by_velocity = PEAK_VELOCITY * d / (speed * QDOT_MAX)
    by_acceleration = np.sqrt(PEAK_ACCELERATION * d / (speed * QDDOT_MAX))
    return np.maximum(by_velocity, by_acceleration).max(axis=1, initial=0.0)


def time_parameterize(path: np.ndarray | Sequence[Sequence[float]], speed: float) -> Trajectory:
    """The fastest rest-to-rest quintic trajectory through a path's waypoints.

    Args:
        path: (K, 7) waypoints [rad], K >= 1.
        speed: fraction of the Panda's velocity and acceleration limits, in (0, 1].

    Returns:
        The Trajectory; every joint keeps |qdot| <= speed QDOT_MAX, |qddot| <= speed QDDOT_MAX.
    """
    _check_speed(speed)
    w = np.asarray(path, dtype=float)
    if w.ndim != 2 or w.shape[1] != 7 or len(w) < 1:
        raise MmrfError(f"a path must be a (K, 7) array, K >= 1; got shape {w.shape}")
    if not np.all(np.isfinite(w)):
        raise MmrfError("a path must hold finite joint angles")
    return Trajectory(w, segment_durations(w, speed))


def for_motion(motion: Motion, speed: float, gripper_time: float = GRIPPER_TIME) -> float:
    """Execution time of a subtask's motion: its segments' trajectories and gripper commands.

    Args:
        motion: the motion's segments.
        speed: fraction of the limits, in (0, 1].
        gripper_time: time of each gripper command [s], >= 0.

    Returns:
        Total duration [s].
    """
    _check_speed(speed)
    if not gripper_time >= 0:
        raise MmrfError(f"gripper_time must be >= 0 s, got {gripper_time}")
    total = 0.0
    for seg in motion.segments:
        total += time_parameterize(seg.path, speed).duration
        if seg.gripper is not None:
            total += gripper_time
    return total


def _check_speed(speed: float) -> None:
    if not 0.0 < speed <= 1.0:
        raise MmrfError(f"speed must be in (0, 1] (a fraction of the joint limits), got {speed}")
