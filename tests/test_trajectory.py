"""Tests of mmrf_cli.motion.trajectory: quintic time parameterization within the joint limits."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from mmrf_cli.core.panda import HOME_Q, QDDOT_MAX, QDOT_MAX
from mmrf_cli.core.subtask import GripperCommand, Motion, Segment
from mmrf_cli.errors import MmrfError
from mmrf_cli.motion.trajectory import (
    GRIPPER_TIME,
    Trajectory,
    for_motion,
    segment_durations,
    time_parameterize,
)

speeds = st.floats(0.05, 1.0)
#: Paths of 1 to 6 waypoints, joint steps up to 1 rad; a False in ``moves`` repeats a waypoint.
paths = st.integers(1, 6).flatmap(
    lambda k: st.tuples(
        arrays(np.float64, (k, 7), elements=st.floats(-1.0, 1.0)),
        arrays(np.bool_, (k, 1)),
    ).map(lambda sm: HOME_Q + np.cumsum(sm[0] * sm[1], axis=0))
)


def _dense(tr: Trajectory, n: int = 4001) -> tuple[np.ndarray, ...]:
    return tr.sample_many(np.linspace(0.0, tr.duration, n))


@settings(max_examples=60, deadline=None)
@given(paths, speeds)
def test_limits_hold_everywhere(path: np.ndarray, speed: float) -> None:
    tr = time_parameterize(path, speed)
    # Densely, plus the quintic's own extremes: mid-segment (peak velocity) and
    # tau = 1/2 -+ sqrt(3)/6 (peak acceleration), where a coarse grid could miss the peak.
    taus = np.array([0.5, 0.5 - math.sqrt(3) / 6, 0.5 + math.sqrt(3) / 6])
    extra = (tr.times[:-1, None] + tr.durations[:, None] * taus).ravel()
    ts = np.concatenate([np.linspace(0.0, tr.duration, 3001), extra])
    _, qd, qdd = tr.sample_many(ts)
    tol = 1 + 1e-6
    assert np.all(np.abs(qd) <= speed * QDOT_MAX * tol + 1e-12)
    assert np.all(np.abs(qdd) <= speed * QDDOT_MAX * tol + 1e-12)


def test_a_vanishing_segment_keeps_finite_limits():
    """A segment of 1e-311 rad (subnormal) once gave inf and nan accelerations."""
    path = np.array([HOME_Q, HOME_Q + 2.2e-311])
    tr = time_parameterize(path, 1.0)
    assert 0 < tr.duration < 1e-150
    _, qd, qdd = tr.sample_many(np.linspace(0.0, tr.duration, 11))
    assert np.all(np.isfinite(qd)) and np.all(np.isfinite(qdd))
    assert np.all(np.abs(qdd) <= QDDOT_MAX * (1 + 1e-6))


@settings(max_examples=60, deadline=None)
@given(paths, speeds)
def test_passes_every_waypoint_at_rest(path: np.ndarray, speed: float) -> None:
    tr = time_parameterize(path, speed)
    q, qd, qdd = tr.sample_many(tr.times)
    np.testing.assert_allclose(q, path, atol=1e-12)
    np.testing.assert_allclose(qd, 0.0, atol=1e-12)
    np.testing.assert_allclose(qdd, 0.0, atol=1e-9)


@settings(max_examples=60, deadline=None)
@given(paths, speeds, st.floats(0.05, 1.0))
def test_duration_scales_with_speed(path: np.ndarray, s1: float, s2: float) -> None:
    """Velocity-bound segments scale as 1/speed, acceleration-bound ones as 1/sqrt(speed):
    the duration ratio lies between the two, and slower never finishes sooner."""
    lo, hi = sorted((s1, s2))
    t_fast = time_parameterize(path, hi).duration
    t_slow = time_parameterize(path, lo).duration
    assert t_slow >= t_fast - 1e-12
    assert t_slow <= t_fast * hi / lo * (1 + 1e-9) + 1e-12
    assert t_slow >= t_fast * math.sqrt(hi / lo) * (1 - 1e-9) - 1e-12


def test_a_velocity_bound_segment_takes_the_textbook_time() -> None:
    """2 rad on joint 1 at full speed: 15/8 * 2 / 2.175 s, since the acceleration bound,
    sqrt(10/sqrt(3) * 2 / 15), is shorter."""
    path = np.vstack([HOME_Q, HOME_Q + np.array([2.0, 0, 0, 0, 0, 0, 0])])
    tr = time_parameterize(path, 1.0)
    assert tr.duration == pytest.approx(15 / 8 * 2 / 2.175)
    _, qd, _ = tr.sample(tr.duration / 2)
    assert qd[0] == pytest.approx(2.175)  # the velocity limit is reached, not just respected


def test_an_acceleration_bound_segment_reaches_the_acceleration_limit() -> None:
    path = np.vstack([HOME_Q, HOME_Q + np.array([0, 0.01, 0, 0, 0, 0, 0])])
    tr = time_parameterize(path, 0.5)
    assert tr.duration == pytest.approx(math.sqrt(10 / math.sqrt(3) * 0.01 / (0.5 * 7.5)))
    _, _, qdd = _dense(tr, 20001)
    assert np.abs(qdd[:, 1]).max() == pytest.approx(0.5 * 7.5, rel=1e-4)


def test_zero_length_segments_take_no_time_and_keep_the_arm_still() -> None:
    a, b = HOME_Q, HOME_Q + 0.3
    tr = time_parameterize(np.vstack([a, a, b, b, b]), 0.3)
    assert tr.durations[0] == 0 and tr.durations[2] == 0 and tr.durations[3] == 0
    assert tr.duration == pytest.approx(segment_durations(np.vstack([a, b]), 0.3)[0])
    q, qd, _ = tr.sample(0.0)
    np.testing.assert_allclose(q, a)
    q, qd, _ = tr.sample(tr.duration)
    np.testing.assert_allclose(q, b)
    np.testing.assert_allclose(qd, 0.0)
    still = time_parameterize(np.vstack([a, a]), 1.0)
    assert still.duration == 0
    q, qd, qdd = still.sample_many([0.0, 1.0])
    np.testing.assert_allclose(q, [a, a])
    assert not qd.any() and not qdd.any()


def test_a_single_waypoint_is_a_trajectory_at_rest() -> None:
    tr = time_parameterize(HOME_Q[None, :], 0.5)
    assert tr.duration == 0 and tr.durations.shape == (0,)
    q, qd, qdd = tr.sample(3.0)
    np.testing.assert_allclose(q, HOME_Q)
    assert not qd.any() and not qdd.any()


def test_sampling_outside_the_time_span_rests_at_the_ends() -> None:
    path = np.vstack([HOME_Q, HOME_Q + 0.2, HOME_Q - 0.1])
    tr = time_parameterize(path, 0.4)
    q, qd, qdd = tr.sample_many([-1.0, tr.duration + 5.0])
    np.testing.assert_allclose(q, path[[0, -1]])
    assert not qd.any() and not qdd.any()


def test_sample_agrees_with_sample_many_and_velocity_is_the_derivative() -> None:
    path = np.vstack([HOME_Q, HOME_Q + np.array([0.4, -0.2, 0.1, 0.3, 0, 0.5, -0.6]), HOME_Q])
    tr = time_parameterize(path, 0.7)
    ts = np.linspace(0.0, tr.duration, 2001)
    q, qd, qdd = tr.sample_many(ts)
    for k in (0, 333, 1000, 1999):
        qk, qdk, qddk = tr.sample(ts[k])
        np.testing.assert_allclose(qk, q[k])
        np.testing.assert_allclose(qdk, qd[k])
        np.testing.assert_allclose(qddk, qdd[k])
    dt = ts[1] - ts[0]
    np.testing.assert_allclose(np.gradient(q, dt, axis=0)[1:-1], qd[1:-1], atol=2e-3)
    np.testing.assert_allclose(np.gradient(qd, dt, axis=0)[1:-1], qdd[1:-1], atol=5e-2)


def test_the_arm_stays_on_each_straight_segment() -> None:
    a, b = HOME_Q, HOME_Q + np.array([0.5, -0.3, 0.2, 0.1, -0.4, 0.3, 0.9])
    tr = time_parameterize(np.vstack([a, b]), 1.0)
    q, _, _ = _dense(tr)
    s = (q - a) @ (b - a) / ((b - a) @ (b - a))
    np.testing.assert_allclose(a + s[:, None] * (b - a), q, atol=1e-12)
    assert np.all(np.diff(s) >= -1e-12) and s[0] == 0 and s[-1] == pytest.approx(1)


def test_for_motion_adds_segments_and_gripper_commands() -> None:
    a, b, c = HOME_Q, HOME_Q + 0.2, HOME_Q - 0.3
    motion = Motion(
        (
            Segment(np.vstack([a, b]), gripper=GripperCommand.CLOSE, kind="approach"),
            Segment(np.vstack([b, c, a]), kind="retreat"),
        )
    )
    expected = (
        time_parameterize(np.vstack([a, b]), 0.3).duration
        + time_parameterize(np.vstack([b, c, a]), 0.3).duration
    )
    assert for_motion(motion, 0.3) == pytest.approx(expected + GRIPPER_TIME)
    assert for_motion(motion, 0.3, gripper_time=0.0) == pytest.approx(expected)


@pytest.mark.parametrize("speed", [0.0, -0.5, 1.5, math.nan])
def test_a_speed_outside_0_1_is_refused(speed: float) -> None:
    with pytest.raises(MmrfError, match=r"speed must be in \(0, 1\]"):
        time_parameterize(np.vstack([HOME_Q, HOME_Q]), speed)


def test_bad_paths_and_durations_are_refused() -> None:
    with pytest.raises(MmrfError, match="path must be a"):
        time_parameterize(np.zeros((3, 6)), 0.5)
    with pytest.raises(MmrfError, match="finite"):
        time_parameterize(np.vstack([HOME_Q, np.full(7, np.nan)]), 0.5)
    with pytest.raises(MmrfError, match="durations must be 1 finite"):
        Trajectory(np.vstack([HOME_Q, HOME_Q]), np.array([-1.0]))
    with pytest.raises(MmrfError, match="gripper_time"):
        for_motion(Motion((Segment(np.vstack([HOME_Q, HOME_Q])),)), 0.5, gripper_time=-1)


def test_a_trajectory_is_read_only() -> None:
    tr = time_parameterize(np.vstack([HOME_Q, HOME_Q + 0.1]), 0.5)
    with pytest.raises(ValueError):
        tr.waypoints[0, 0] = 1.0
    with pytest.raises(AttributeError):
        tr.durations = np.zeros(1)  # type: ignore[misc]
