"""Following joint paths with a tracking law (:mod:`mmrf_cli.motion.control_laws`), one physics
step at a time.

A :class:`Tracker` follows joint paths with a law: rest-to-rest quintics from the measured
configuration (a small offset between plan and arm never jerks), then a hold of the end until
the arm settles; it keeps the tracking figures. A :class:`Watch` may look at the coming stretch
of the reference every few steps; when it sees something in the way, the tracker stops the arm
on its planned path within the speed-scaled acceleration limits (:func:`stop_profile`)
and ends the motion with the watch's :class:`Halt`, unless a :class:`Reroute` gives it a detour
to follow from there (:mod:`mmrf_cli.skills.detour`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Generator, Sequence
from typing import TYPE_CHECKING, NamedTuple, Protocol

import numpy as np

from mmrf_cli.core.panda import QDDOT_MAX
from mmrf_cli.motion.trajectory import Trajectory, time_parameterize

if TYPE_CHECKING:
    from mmrf_cli.motion.control_laws import TrackingLaw
    from mmrf_cli.sim.world import World

#: A motion is over once the arm is this close to its end [rad] ...
SETTLE_TOLERANCE = 1e-3
#: ... or this many steps after its reference ended.
SETTLE_STEPS = 60


#: The stop profile's peak deceleration per unit of v0 / T: v(t) = v0 (1 - 3 s^2 + 2 s^3).
STOP_PEAK = 1.5
#: Lengthenings of a stop at most until it is within the acceleration limits (each by 10 %
#: more than the worst excess).
STOP_TRIES = 30


class Halt(NamedTuple):
    """Why a :class:`Watch` stopped a motion.

    Attributes:
        obstacle: what is in the way.
        ahead: how far ahead on the reference it was seen [s].
        distance: its distance from the arm there [m] (negative: penetration).
    """

    obstacle: str
    ahead: float
    distance: float


class Watch(Protocol):
    """Looks at the coming stretch of a motion's reference while the tracker follows it."""

    #: Physics steps between two looks.
    period: int

    def look(self, refs: np.ndarray, k: int, dt: float) -> Halt | None:
        """Whether to stop: ``refs`` is the (n + 1, 7) reference [rad], one row per step of
        ``dt`` [s]; the arm is at row ``k`` now."""
        ...


class Reroute(Protocol):
    """Plans detours for a motion a :class:`Watch` would stop, and quicker ones while a
    detour runs."""

    def __call__(
        self, start: np.ndarray, lead: float, goal: np.ndarray, halt: Halt
    ) -> Sequence[tuple[np.ndarray, float]] | None:
        """Legs ((K, 7) path [rad], fraction of the limits) from ``start`` (where the arm
        comes to rest on its path, ``lead`` [s] from now) to ``goal``, the end of the motion,
        or None to stop there."""
        ...

    def shorter(
        self, start: np.ndarray, lead: float, goal: np.ndarray, remaining: float
    ) -> Sequence[tuple[np.ndarray, float]] | None:
        """While a detour runs: legs as :meth:`__call__`'s that reach ``goal`` sooner than
        the detour's ``remaining`` [s] from now, or None to keep to it."""
        ...


def stop_profile(
    traj: Trajectory, t0: float, speed: float, dt: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The reference that brings the arm to rest on ``traj``'s own path from its time ``t0``.

    The trajectory's clock is slowed from its rate to 0 as r(t) = 1 - 3 s^2 + 2 s^3, s = t / T
    (smooth at both ends), so the arm stays on the planned path and stops T / 2 of trajectory
    time further on. T starts as the shortest that keeps the deceleration of the present
    velocity within ``speed`` times the acceleration limits, and grows until every sample of
    the profile is within them.

    Args:
        traj: the trajectory being tracked.
        t0: its time now [s].
        speed: fraction of the acceleration limits, in (0, 1].
        dt: step [s].

    Returns:
        (m + 1, 7) positions [rad], velocities [rad/s] and accelerations [rad/s^2], one row per
        step from now to rest (one row when already at rest).
    """
    q0, v0, _ = traj.sample(t0)
    limit = speed * QDDOT_MAX
    T = STOP_PEAK * float(np.max(np.abs(v0) / limit))
    if dt > T:
        return q0[None, :], np.zeros((1, 7)), np.zeros((1, 7))
    for _ in range(STOP_TRIES):
        s = np.minimum(np.arange(math.ceil(T / dt) + 1) * dt / T, 1.0)[:, None]
        rate, rate_dot = 1 - 3 * s**2 + 2 * s**3, (6 * s**2 - 6 * s) / T
        q, v, a = traj.sample_many(t0 + T * (s - s**3 + s**4 / 2)[:, 0])
        qd, qdd = v * rate, a * rate**2 + v * rate_dot  # the chain rule through the slowed clock
        worst = float(np.max(np.abs(qdd) / limit))
        if worst <= 1.0 + 1e-6:
            break
        T *= 1.1 * worst
    return q, qd, qdd


class Tracker:
    """Follows joint paths with a tracking law, one physics step per ``yield``.

    Each of its generators sets the commands of one physics step before each ``yield``; one
    that returns without a last ``yield`` leaves the present step's commands to whatever runs
    next (another motion, or :meth:`release`).

    Args:
        world: the physics world.
        law: the tracking law.
        speed: fraction of the Panda's velocity and acceleration limits, in (0, 1].
    """

    def __init__(self, world: World, law: TrackingLaw, speed: float) -> None:
        self.world = world
        self.law = law
        self.speed = speed
        self.reset()

    def reset(self) -> None:
        """Zeroes the figures; the reference becomes the arm's present configuration."""
        self.hold_q = self.world.q
        self._last_q = self.hold_q
        self.max_error = 0.0
        self._error_sum = 0.0
        self._ticks = 0
        self.path_length = 0.0

    @property
    def mean_error(self) -> float:
        """Mean over steps of the largest joint error since :meth:`reset` [rad]."""
        return self._error_sum / max(self._ticks, 1)

    def stop(self) -> None:
        """Makes the present configuration the reference to hold (e.g. when blocked)."""
        self.hold_q = self.world.q

    def release(self) -> None:
        """Hands the arm to the world's position motors, holding the last reference."""
        self.law.release(self.hold_q)

    def follow(
        self,
        path: np.ndarray,
        *,
        stall: float | None = None,
        watch: Watch | None = None,
        speed: float | None = None,
        reroute: Reroute | None = None,
    ) -> Generator[None, None, float | Halt | None]:
        """Tracks the quintic trajectory through ``path`` from the measured configuration,
        then holds its end until the arm is within SETTLE_TOLERANCE or SETTLE_STEPS passed.

        Args:
            path: (K, 7) waypoints [rad]; the first is replaced by the measured q.
            stall: a tracking error above this [rad] means the arm is blocked: the motion
                stops there, leaving the present step's commands unset; None: never.
            watch: looks ahead every ``watch.period`` steps while the reference moves; when
                it halts, the arm is stopped on its path (:func:`stop_profile`) and held.
            speed: fraction of the limits for this motion (default the tracker's).
            reroute: asked for a detour when the watch halts: the arm brakes onto its path
                as for a stop and, at rest there, goes on along the detour to the same end
                (it is then watched as the motion was); None, or no detour: it stops. While
                a detour runs, it is asked at every look for a quicker one
                (:meth:`Reroute.shorter`), taken the same way.

        Returns (as the generator's value): the tracking error [rad] that stopped the motion,
        the watch's Halt, or None when it ran to its end.
        """
        legs: list[tuple[np.ndarray, float | None]] = [(path, speed)]
        goal = np.array(path, dtype=float)[-1]
        detour = False  # whether the legs are a detour's
        while legs:
            leg, leg_speed = legs.pop(0)
            later = sum(
                time_parameterize(p, self.speed if s is None else s).duration for p, s in legs
            )
            out = yield from self._leg(
                np.array(leg, dtype=float), stall, watch, leg_speed, reroute, goal,
                later if detour else None,
            )
            if isinstance(out, list):
                legs, detour = out, True  # a detour, from where the arm came to rest
            elif out is not None:
                return out
        return None

    def _leg(
        self,
        path: np.ndarray,
        stall: float | None,
        watch: Watch | None,
        speed: float | None,
        reroute: Reroute | None,
        goal: np.ndarray,
        later: float | None,
    ) -> Generator[None, None, float | Halt | list[tuple[np.ndarray, float | None]] | None]:
        """:meth:`follow` along one path toward the motion's ``goal``; a detour (its legs)
        when one was taken. ``later``: on a detour, the time its legs after this one take
        [s] (a quicker way is then looked for at every look), else None."""
        positions, velocities = self.world.joint_state()
        path[0] = positions[:7]
        dt = self.world.time_step
        speed = self.speed if speed is None else speed
        traj = time_parameterize(path, speed)
        n = math.ceil(traj.duration / dt - 1e-9)
        refs_q, refs_qd, refs_qdd = traj.sample_many(np.arange(n + 1) * dt)
        for k in range(n + SETTLE_STEPS + 1):
            if k > 0:
                positions, velocities = self.world.joint_state()
            j = min(k, n)
            error = self._record(positions[:7], refs_q[j])
            if stall is not None and error > stall:
                return error
            if k >= n and error < SETTLE_TOLERANCE:
                return None
            if watch is not None and k < n and k % watch.period == 0:
                halt = watch.look(refs_q, k, dt)
                if halt is not None or (reroute is not None and later is not None):
                    # within this motion's limits: a retreat's leg goes faster than the task
                    profile = stop_profile(traj, k * dt, speed, dt)
                    lead = len(profile[0]) * dt
                detour = None
                if halt is not None and reroute is not None:
                    detour = reroute(profile[0][-1], lead, goal, halt)
                elif halt is None and reroute is not None and later is not None:
                    remaining = traj.duration - k * dt + later
                    detour = reroute.shorter(profile[0][-1], lead, goal, remaining)
                if halt is not None or detour is not None:
                    stalled = yield from self._stop(profile, stall, settle=detour is None)
                    if stalled is not None:
                        return halt if halt is not None else stalled
                    return list(detour) if detour is not None else halt
            self.law.command(positions, velocities, refs_q[j], refs_qd[j], refs_qdd[j])
            self.hold_q = refs_q[j]
            yield
        return None

    def _stop(
        self,
        profile: tuple[np.ndarray, np.ndarray, np.ndarray],
        stall: float | None,
        settle: bool = True,
    ) -> Generator[None, None, float | None]:
        """Follows a :func:`stop_profile` to rest, then (``settle``) holds until the arm
        settles there. Returns (as the generator's value): the tracking error [rad] when the
        arm stalled, else None."""
        qs, qds, qdds = profile
        for i in range(len(qs) + (SETTLE_STEPS if settle else 0)):
            positions, velocities = self.world.joint_state()
            j = min(i, len(qs) - 1)
            error = self._record(positions[:7], qs[j])
            if stall is not None and error > stall:
                return error
            if i >= len(qs) and error < SETTLE_TOLERANCE:
                break
            # the profile's last row is at rest: held until the arm settles on it
            self.law.command(positions, velocities, qs[j], qds[j], qdds[j])
            self.hold_q = qs[j]
            yield
        return None

    def hold(
        self, steps: int, until: Callable[[np.ndarray], bool] | None = None
    ) -> Generator[None, None, bool]:
        """Holds the last reference for up to ``steps`` steps, or until ``until(positions)``
        ((9,) joint positions) is true.

        Returns (as the generator's value): whether ``until`` was met (True without one).
        """
        q_ref, zero = self.hold_q, np.zeros(7)
        for _ in range(steps):
            positions, velocities = self.world.joint_state()
            self._record(positions[:7], q_ref)
            if until is not None and until(positions):
                return True
            self.law.command(positions, velocities, q_ref, zero, zero)
            yield
        return until is None or until(self.world.joint_state()[0])

    def _record(self, q: np.ndarray, q_ref: np.ndarray) -> float:
        error = float(np.abs(q_ref - q).max())
        self.max_error = max(self.max_error, error)
        self._error_sum += error
        self._ticks += 1
        moved = q - self._last_q
        self.path_length += math.sqrt(float(moved @ moved))
        self._last_q = q
        return error
