"""Tests of mmrf_cli.sim.kinematics: limits, FK, IK round trips, top-down grasp frames."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from mmrf_cli.core.geometry import (
    compose_pose,
    cube_upright,
    grasp_orientation,
    grasp_yaw,
    gripper_yaw,
    quat_angle,
    quat_conjugate,
    quat_rotate,
    quaternion_yaw,
    relative_pose,
    top_down_orientation,
    wrap_angle,
    yaw_quaternion,
)
from mmrf_cli.core.panda import HOME_Q, Q_LOWER, Q_UPPER, QDDOT_MAX, QDOT_MAX, within_limits
from mmrf_cli.errors import MmrfError
from mmrf_cli.scenario import Robot
from mmrf_cli.sim.client import bullet, connect
from mmrf_cli.sim.kinematics import IK_TOLERANCE, IKStatus, Kinematics
from mmrf_cli.sim.scene import add_robot

angles = st.floats(-10.0, 10.0, allow_nan=False)
unit = st.floats(-1.0, 1.0, allow_nan=False)


def _down(orientation: np.ndarray) -> float:
    """z component of the grasp frame's z axis: -1 when pointing straight down."""
    return float(quat_rotate(orientation, np.array([0.0, 0.0, 1.0]))[2])


def test_limits_are_the_datasheet_ones_and_home_lies_inside() -> None:
    assert Q_LOWER.shape == Q_UPPER.shape == QDOT_MAX.shape == QDDOT_MAX.shape == (7,)
    assert np.all(Q_LOWER < Q_UPPER)
    assert within_limits(HOME_Q, margin=0.05)
    assert QDOT_MAX.tolist() == [2.175] * 4 + [2.61] * 3
    assert QDDOT_MAX.tolist() == [15, 7.5, 10, 12.5, 15, 20, 20]
    assert not within_limits(Q_UPPER + 0.01)


def test_home_points_the_gripper_down_above_the_table(kin: Kinematics) -> None:
    pos, orn = kin.fk(HOME_Q)
    assert 0.2 < pos[0] < 0.45 and abs(pos[1]) < 1e-6 and pos[2] > 0.3
    assert _down(orn) < -0.9999
    assert abs(gripper_yaw(orn)) < 1e-3


def test_fk_rejects_a_wrong_shape(kin: Kinematics) -> None:
    with pytest.raises(MmrfError, match=r"\(7,\)"):
        kin.fk(np.zeros(6))


def test_ik_reproduces_fk_of_random_reachable_downward_poses(kin: Kinematics) -> None:
    rng = np.random.default_rng(7)
    poses = []
    while len(poses) < 100:
        q = rng.uniform(Q_LOWER, Q_UPPER)
        pos, orn = kin.fk(q)
        # in front of the robot above the table, within 18 deg of pointing straight down
        if pos[0] > 0.3 and pos[2] > 0.03 and _down(orn) < -0.95:
            poses.append((pos, orn))
    misses = 0
    for pos, orn in poses:
        res = kin.ik(pos, orn, HOME_Q)
        reached, reached_orn = kin.fk(res.q)
        # the reported error is the true error, success or not
        assert res.error == pytest.approx(np.linalg.norm(reached - pos), abs=1e-12)
        if res:
            assert np.linalg.norm(reached - pos) < IK_TOLERANCE
            assert quat_angle(reached_orn, orn) < 1e-3
            assert within_limits(res.q)
        else:
            misses += 1
    # reachable by construction; measured: 2 misses in 1000 such poses (wrist at its limit)
    assert misses <= 1


def test_ik_reaches_top_down_grasps_over_the_table_grid(kin: Kinematics) -> None:
    rng = np.random.default_rng(3)
    q = HOME_Q
    for x in np.linspace(0.3, 0.7, 5):
        for y in np.linspace(-0.35, 0.35, 5):
            for z in (0.025, 0.2):
                yaw = grasp_yaw(rng.uniform(-math.pi, math.pi), gripper_yaw(kin.fk(q)[1]))
                target = np.array([x, y, z])
                res = kin.ik(target, top_down_orientation(yaw), q)
                assert res.status is IKStatus.SUCCESS, (x, y, z, yaw, res)
                pos, orn = kin.fk(res.q)
                assert np.linalg.norm(pos - target) < IK_TOLERANCE
                assert _down(orn) < -0.9999
                assert abs(wrap_angle(gripper_yaw(orn) - yaw)) < 2e-3
                assert within_limits(res.q)
                q = res.q


def test_a_remembered_ik_answer_is_the_one_solving_again_gives() -> None:
    """The memo returns what solving again would, and leaves the random restarts where
    solving again would have them: a solver with it and one without, asked the same queries
    (each twice), agree on every answer."""
    cid = connect()
    try:
        robot = add_robot(cid, Robot(), self_collision=True)
        memo, plain = Kinematics(cid, robot, seed=5), Kinematics(cid, robot, seed=5, memo=0)
        rng = np.random.default_rng(11)
        restarts = 0
        for _ in range(25):
            # Reachable and unreachable ones, so that some need random restarts.
            target = np.array([rng.uniform(0.2, 0.9), rng.uniform(-0.6, 0.6),
                               rng.uniform(0.0, 0.5)])
            orn = top_down_orientation(rng.uniform(-math.pi, math.pi))
            seed = rng.uniform(Q_LOWER, Q_UPPER)
            for _ in range(2):
                a, b = memo.ik(target, orn, seed), plain.ik(target, orn, seed)
                assert a.status is b.status and a.rounds == b.rounds
                np.testing.assert_array_equal(a.q, b.q)
                a.q[:] = 0.0  # a caller's edit must not reach the memo
                restarts += b.rounds > 2
        assert restarts > 0
    finally:
        bullet().disconnect(cid)


@pytest.mark.parametrize(
    "target",
    [(2.0, 0.0, 0.3), (0.0, 0.0, 1.5), (0.05, 0.0, 0.1)],
    ids=["2 m away", "far above", "inside the base"],
)
def test_ik_of_an_unreachable_pose_is_a_failure_result(
    kin: Kinematics, target: tuple[float, ...]
) -> None:
    res = kin.ik(np.array(target), top_down_orientation(0.0), HOME_Q)
    assert res.status is IKStatus.UNREACHABLE and not res
    assert res.error > 0.01
    assert within_limits(res.q)


@given(angles, angles)
def test_grasp_yaw_is_the_block_yaw_modulo_90_degrees_and_nearest(block: float, cur: float) -> None:
    y = grasp_yaw(block, cur)
    assert -math.pi < y <= math.pi
    k = (y - block) / (math.pi / 2)
    assert abs(k - round(k)) < 1e-6
    assert abs(wrap_angle(y - cur)) <= math.pi / 4 + 1e-9


@given(angles)
def test_top_down_orientation_points_down_with_its_yaw(yaw: float) -> None:
    orn = top_down_orientation(yaw)
    assert _down(orn) == pytest.approx(-1.0, abs=1e-12)
    assert abs(wrap_angle(gripper_yaw(orn) - yaw)) < 1e-9


@given(st.tuples(unit, unit, unit), st.tuples(unit, unit, unit, unit), st.tuples(unit, unit, unit))
def test_relative_pose_inverts_compose_pose(
    frame_pos: tuple[float, ...], frame_q: tuple[float, ...], pos: tuple[float, ...]
) -> None:
    fq = np.array(frame_q)
    if np.linalg.norm(fq) < 0.1:
        fq = np.array([0.0, 0.0, 0.0, 1.0])
    fq /= np.linalg.norm(fq)
    orn = top_down_orientation(0.3)
    wp, wq = compose_pose(frame_pos, fq, np.array(pos), orn)
    rp, rq = relative_pose(frame_pos, fq, wp, wq)
    assert np.allclose(rp, pos, atol=1e-9)
    assert quat_angle(rq, orn) < 1e-6


@pytest.mark.parametrize("yaw", [-3.0, -0.5, 0.0, 1.2, math.pi])
def test_yaw_quaternion_round_trips(yaw: float) -> None:
    assert math.cos(quaternion_yaw(yaw_quaternion(yaw)) - yaw) == pytest.approx(1.0)


def test_grasp_orientation_aligns_with_the_block_nearest_the_gripper() -> None:
    block = yaw_quaternion(0.4 + math.pi / 2)
    orn = grasp_orientation(np.array(block), top_down_orientation(0.1))
    assert _down(orn) == pytest.approx(-1.0)
    assert gripper_yaw(orn) == pytest.approx(0.4)


@given(st.tuples(unit, unit, unit, unit))
def test_a_tipped_cube_is_the_same_cube_upright(q: tuple[float, ...]) -> None:
    orn = np.array(q)
    if np.linalg.norm(orn) < 0.1:
        orn = np.array([0.3, -0.2, 0.1, 0.9])
    orn /= np.linalg.norm(orn)
    up = cube_upright(orn)
    axes = np.array([quat_rotate(orn, e) for e in np.eye(3)])
    # its z axis lies on the face that points most up...
    assert quat_rotate(up, np.array([0.0, 0.0, 1.0]))[2] == pytest.approx(np.abs(axes[:, 2]).max())
    # ...and it differs from the measured orientation by one of the cube's 24 symmetries.
    relative = np.array([quat_rotate(quat_conjugate(orn), quat_rotate(up, e)) for e in np.eye(3)])
    assert np.allclose(np.abs(relative).sum(axis=0), 1.0)
    assert np.allclose(relative, np.round(relative), atol=1e-9)


def test_an_upright_cube_keeps_its_orientation() -> None:
    orn = np.array(yaw_quaternion(0.7))
    assert np.array_equal(cube_upright(orn), orn)
