"""Obstacle motion from noisy measured centres: still is still, motion is seen and measured,
and the swept box holds where the obstacle goes."""

from __future__ import annotations

import numpy as np
import pytest

from mmrf_cli.core.geometry import quat_conjugate, quat_rotate, yaw_quaternion
from mmrf_cli.core.obstacle_track import ObstacleTrack, motion_tolerance
from mmrf_cli.errors import MmrfError

DT = 0.05  # a look period [s]


@pytest.mark.parametrize("seed", range(5))
def test_noise_alone_is_seldom_motion(seed):
    """Two measurements of a still obstacle differ by more than the tolerance about once in
    6,600 (chi-square, 3 degrees of freedom, past 20.25); each look compares up to five."""
    rng = np.random.default_rng(seed)
    track = ObstacleTrack(("a", "b"), noise=0.005)
    centres = np.array([[0.5, 0.0, 0.1], [0.3, 0.4, 0.2]])
    moving = 0
    for i in range(1000):
        track.update(i * DT, centres + rng.normal(0, 0.005, centres.shape))
        moving += int(track.moving.sum())
    assert moving <= 10  # of 2,000 obstacle looks
    exact = ObstacleTrack(("a",), noise=0.0)
    for i in range(100):
        assert not exact.update(i * DT, centres[:1]).any()


@pytest.mark.parametrize("seed", range(5))
def test_a_moving_obstacle_is_seen_within_the_baseline_and_its_velocity_measured(seed):
    rng = np.random.default_rng(seed)
    track = ObstacleTrack(("arm", "wall"), noise=0.002)
    velocity = np.array([0.0, -0.4, 0.0])
    start = np.array([[0.4, 0.6, 0.2], [0.8, 0.0, 0.1]])
    seen_at = None
    for i in range(40):
        t = i * DT
        true = start.copy()
        if t >= 0.5:
            true[0] += velocity * (t - 0.5)
        track.update(t, true + rng.normal(0, 0.002, true.shape))
        if t >= 0.5 and track.moving[0] and seen_at is None:
            seen_at = t
    assert seen_at is not None and seen_at - 0.5 <= track.baseline
    # a difference of two noisy centres over at least one look: sqrt(2) 2 mm / 50 ms
    assert track.velocity[0] == pytest.approx(velocity, abs=0.2)
    assert not track.moving[1]


@pytest.mark.parametrize("start", [0.0, 0.5])
def test_the_swept_box_holds_the_obstacle_over_the_horizon(start):
    """A turned box moving across the table: its swept box, taken from its measured motion,
    contains every corner of it at every moment of the horizon (from now, or from 0.5 s on:
    where a detour's second leg meets it)."""
    half = np.array([0.15, 0.04, 0.04])
    orn = np.array(yaw_quaternion(0.7))
    velocity = np.array([0.25, -0.3, 0.05])
    track = ObstacleTrack(("arm",), noise=0.0)
    for i in range(6):
        track.update(i * DT, (np.array([0.4, 0.3, 0.2]) + velocity * i * DT)[None])
    horizon = 0.8
    box = track.swept(0, orn, half, horizon, start)
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    for t in np.linspace(start, start + horizon, 17):
        centre = track.positions[0] + velocity * t
        for c in corners:
            point = centre + quat_rotate(orn, c * half)
            local = quat_rotate(quat_conjugate(box.orientation), point - box.center)
            assert np.all(np.abs(local) <= box.half_extents + 1e-9)
    # and it grows by no more than the travel
    assert np.all(box.half_extents - half <= np.linalg.norm(velocity) * horizon / 2 + 1e-9)


def test_a_still_obstacle_sweeps_its_own_box():
    track = ObstacleTrack(("hand",), noise=0.002)
    track.update(0.0, np.array([[0.5, 0.1, 0.1]]))
    box = track.swept(0, np.array([0, 0, 0, 1.0]), np.array([0.1, 0.05, 0.02]), 1.0)
    assert np.allclose(box.center, [0.5, 0.1, 0.1])
    assert np.allclose(box.half_extents, [0.1, 0.05, 0.02])


def test_moved_from_and_bad_input():
    track = ObstacleTrack(("hand",), noise=0.002)
    track.update(0.0, np.array([[0.5, 0.1, 0.1]]))
    then = track.positions.copy()
    track.update(0.05, np.array([[0.5, 0.1 + 0.5 * motion_tolerance(0.002), 0.1]]))
    assert not track.moved_from(then).any()
    track.update(0.10, np.array([[0.5, 0.1 + 2 * motion_tolerance(0.002), 0.1]]))
    assert track.moved_from(then).all()
    with pytest.raises(MmrfError, match="2 obstacle centres measured, the track has 1"):
        track.update(0.2, np.zeros((2, 3)))
    with pytest.raises(MmrfError, match="comes after"):
        track.update(0.0, np.zeros((1, 3)))
    with pytest.raises(MmrfError, match="baseline"):
        ObstacleTrack(("hand",), 0.0, baseline=0)
    with pytest.raises(MmrfError, match="start must be >= 0 s"):
        track.swept(0, np.array([0, 0, 0, 1.0]), np.ones(3), 1.0, start=-0.1)


def test_the_prediction_covers_where_a_scripted_obstacle_went():
    """A forearm's scripted sweep (the scenario's ``move``), measured every look with 2 mm
    of noise: from each look on its straight stretch, the box swept over the next 0.6 s
    holds the whole forearm, where it truly is, at every moment of it."""
    from mmrf_cli.scenario import Action, ActionKind
    from mmrf_cli.sim.obstacle_driver import scripted_motion

    start, half = (0.55, 0.62, 0.20), np.array([0.15, 0.04, 0.04])
    motion = scripted_motion(
        Action(ActionKind.MOVE, "arm", path=((0.55, -0.62, 0.20),), speed=0.5), start, 1.0
    )
    rng = np.random.default_rng(0)
    track = ObstacleTrack(("arm",), noise=0.002)
    orn, horizon = np.array([0.0, 0.0, 0.0, 1.0]), 0.6
    checked = 0
    for t in np.arange(0.0, motion.until, DT):
        true, _ = motion.at(t)
        track.update(t, np.asarray(true)[None] + rng.normal(0, 0.002, (1, 3)))
        if t < 1.0 + track.baseline or t + horizon > motion.until:
            continue  # not yet seen moving, or its stretch ends within the horizon
        box = track.swept(0, orn, half, horizon)
        for s in np.linspace(t, t + horizon, 7):
            later, _ = motion.at(s)
            assert np.all(np.abs(np.asarray(later) - box.center) + half <= box.half_extents)
        checked += 1
    assert checked >= 20
