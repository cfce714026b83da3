"""Tests of mmrf_cli.sim.world: resting blocks, measuring, snapshots, friction grasps."""

from __future__ import annotations

import math
import pickle
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import mmrf_cli.components.state_evaluator as state_evaluator
from mmrf_cli.core.geometry import grasp_yaw, gripper_yaw, quaternion_yaw, top_down_orientation
from mmrf_cli.core.panda import FINGER_OPEN, HOME_Q
from mmrf_cli.core.predicates import Fact
from mmrf_cli.errors import MmrfError, UnknownNameError
from mmrf_cli.scenario import COLORS, Block, Region, Scenario, Sensing
from mmrf_cli.sim.client import bullet
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.sim.world import World

STACK = Scenario(
    name="stack",
    domain=Path("blocks.pddl"),
    blocks=(
        Block("red", color=COLORS["red"], position=(0.5, -0.2)),
        Block("green", color=COLORS["green"], position=(0.4, 0.15), yaw=0.4),
        Block("blue", color=COLORS["blue"], position=(0.6, 0.15), yaw=0.3, mass=0.2),
        Block("yellow", color=COLORS["yellow"], on="blue", friction=0.6),
    ),
    regions=(Region("left", center=(0.45, 0.35), size=(0.2, 0.2)),),
    layout_jitter=0.005,
)

_UP = np.array([0.0, 0.0, 1.0])


def _ik(pw: PlanningWorld, pos: np.ndarray, yaw: float, seed: np.ndarray) -> np.ndarray:
    res = pw.kinematics.ik(pos, top_down_orientation(yaw), seed)
    assert res, res
    return res.q


def _pick(world: World, pw: PlanningWorld, name: str) -> tuple[float, float]:
    """Approach above, descend, close and hold, lift 20 cm. Returns the rise of the block and of
    the gripper during the lift [m]."""
    pos, orn = world.block_pose(name)
    pos = np.array(pos)
    yaw = grasp_yaw(quaternion_yaw(orn), gripper_yaw(world.grasp_pose()[1]))
    q_above = _ik(pw, pos + _UP * 0.15, yaw, world.q)
    world.move_to(q_above, 1.5)
    q_at = _ik(pw, pos, yaw, q_above)
    world.move_to(q_at, 1.0)
    world.close_gripper()
    world.step(120)
    block_z, grip_z = world.block_pose(name)[0][2], world.grasp_pose()[0][2]
    world.move_to(_ik(pw, pos + _UP * 0.2, yaw, q_at), 1.0)
    world.step(24)
    return world.block_pose(name)[0][2] - block_z, world.grasp_pose()[0][2] - grip_z


def _place_on(world: World, pw: PlanningWorld, name: str, below: str) -> None:
    """Carry the held block over ``below``, set it down on top, open and retreat."""
    offset = np.array(world.block_pose(name)[0]) - world.grasp_pose()[0]
    yaw = gripper_yaw(world.grasp_pose()[1])
    target = np.array(world.block_pose(below)[0]) - offset
    size = world.scenario.block(below).size / 2 + world.scenario.block(name).size / 2
    q_over = _ik(pw, target + _UP * 0.2, yaw, world.q)
    world.move_to(q_over, 1.5)
    q_down = _ik(pw, target + _UP * (size + 0.002), yaw, q_over)
    world.move_to(q_down, 1.0)
    world.open_gripper()
    world.step(60)
    world.move_to(q_over, 1.0)
    world.step(120)


def test_blocks_and_a_stack_rest_on_the_table_without_drifting() -> None:
    with World(STACK, seed=1) as world:
        before = world.numeric_state(noise=False).positions
        world.run(2.0)
        after = world.numeric_state(noise=False).positions
        assert world.time == pytest.approx(2.0)
    assert np.max(np.linalg.norm(after - before, axis=1)) < 1e-3
    blue, yellow = after[2], after[3]
    assert np.linalg.norm(yellow[:2] - blue[:2]) < 1e-3
    assert yellow[2] - blue[2] == pytest.approx(0.05, abs=1e-3)


def test_start_layout_is_jittered_by_seed_and_stacks_stay_stacked() -> None:
    starts = {}
    for seed in (0, 0, 1):
        with World(STACK, seed=seed) as world:
            starts.setdefault(seed, []).append(world.numeric_state(noise=False).positions)
    assert np.array_equal(starts[0][0], starts[0][1])
    shift = starts[1][0] - starts[0][0]
    assert np.all(np.abs(shift[:, :2]) > 0) and np.max(np.abs(shift)) < 0.03
    nominal = np.array(list(STACK.start_positions().values()))
    assert np.allclose(starts[0][0][:, 2], nominal[:, 2])
    assert np.allclose(starts[0][0][3, :2], starts[0][0][2, :2])  # yellow stays on blue


def test_bodies_carry_the_scenario_mass_friction_and_regions_do_not_collide() -> None:
    p = bullet()
    with World(STACK) as world:
        cid = world.client
        blue = p.getDynamicsInfo(world.block_id("blue"), -1, physicsClientId=cid)
        yellow = p.getDynamicsInfo(world.block_id("yellow"), -1, physicsClientId=cid)
        assert blue[0] == pytest.approx(0.2) and yellow[1] == pytest.approx(0.6)
        marker = world.bodies.regions["left"]
        assert p.getCollisionShapeData(marker, -1, physicsClientId=cid) == ()
        # a block dropped onto the marker lands on the table top
        world.set_block_pose("red", (0.45, 0.35, 0.1), (0, 0, 0, 1))
        world.run(1.0)
        assert world.block_pose("red")[0][2] == pytest.approx(0.025, abs=5e-4)


def test_numeric_state_measures_the_robot_and_the_blocks() -> None:
    with World(STACK, seed=2) as world:
        state = world.numeric_state()
        assert state.blocks == ("red", "green", "blue", "yellow")
        assert state.positions.shape == (4, 3) and state.orientations.shape == (4, 4)
        assert np.allclose(state.q, HOME_Q, atol=1e-6)
        assert state.gripper_width == pytest.approx(2 * FINGER_OPEN, abs=1e-6)
        assert state.gripper_position[2] > 0.3
        assert state.regions == ("left",) and state.region_sizes.tolist() == [[0.2, 0.2]]
        world.step(10)
        assert world.numeric_state().time == pytest.approx(10 / 240)
        assert quaternion_yaw(state.orientations[1]) == pytest.approx(0.4)


def test_sensor_noise_moves_measured_positions_only_and_is_seeded() -> None:
    noisy = replace(STACK, sensing=Sensing(position_noise=0.01))
    measured = []
    for _ in range(2):
        with World(noisy, seed=4) as world:
            truth = world.numeric_state(noise=False)
            samples = [world.numeric_state() for _ in range(50)]
            measured.append(samples[0].positions)
    errors = np.stack([s.positions - truth.positions for s in samples])
    assert 0.007 < errors.std() < 0.013
    assert np.array_equal(samples[0].q, truth.q)
    assert np.array_equal(samples[0].gripper_position, truth.gripper_position)
    assert np.array_equal(measured[0], measured[1])


def _commands(world: World) -> None:
    """A second of motion: the arm sweeps down, the gripper closes, a block falls."""
    world.move_to(HOME_Q + np.array([0.4, 0.3, 0.0, 0.2, 0.0, 0.0, 0.0]), 0.5)
    world.close_gripper()
    world.move_to(HOME_Q, 0.5)


def _everything(world: World) -> np.ndarray:
    s = world.numeric_state()
    jp, jv = world.joint_state()
    p = bullet()
    vel = [p.getBaseVelocity(b, physicsClientId=world.client) for b in world.bodies.blocks.values()]
    return np.concatenate(
        [s.positions.ravel(), s.orientations.ravel(), jp, jv, np.ravel(vel), [s.time]]
    )


def _falling_block_run() -> np.ndarray:
    with World(STACK, seed=3) as world:
        world.set_block_pose("green", (0.4, 0.15, 0.2), (0.1, 0.2, 0.0, 0.97))
        _commands(world)
        return _everything(world)


def test_a_collision_check_leaves_the_simulation_of_the_process_as_it_was() -> None:
    """Bullet's contact breaking threshold is one value per process: a planning world's check
    sets its own for the check only, so a block falls and the arm moves as they did."""
    before = _falling_block_run()
    with PlanningWorld(STACK) as pw:
        pw.check(HOME_Q)
        assert np.array_equal(_falling_block_run(), before)
        pw.check(HOME_Q)
    assert np.array_equal(_falling_block_run(), before)


@pytest.mark.parametrize("exact", [True, False], ids=["exact", "plain"])
def test_snapshot_restore_is_exact(exact: bool) -> None:
    noisy = replace(STACK, sensing=Sensing(position_noise=0.002))
    with World(noisy, seed=3) as world:
        world.set_block_pose("green", (0.4, 0.15, 0.2), (0.1, 0.2, 0.0, 0.97))
        world.step(30)  # the block is in the air, falling
        world.add_hand("red", (0.6, -0.2, 0.2), duration=0.5)  # gone during the commands
        snap = world.snapshot(exact=exact)
        at_snapshot = _everything(world)
        _commands(world)
        first = _everything(world)
        assert not np.allclose(first, at_snapshot) and world.hands == ()
        for _ in range(2):
            world.restore(snap)
            restored = _everything(world)
            assert [o.until for o in world.hands] == [pytest.approx(30 / 240 + 0.5)]
            _commands(world)
            again = _everything(world)
            if exact:
                assert np.array_equal(restored, at_snapshot)
                assert np.array_equal(again, first)
            else:  # quaternions round-trip through matrices and warm starts are lost
                assert np.allclose(restored, at_snapshot, rtol=0, atol=1e-15)
                assert np.allclose(again, first, rtol=0, atol=1e-9)


def test_snapshot_restores_into_another_world_and_survives_pickling() -> None:
    with World(STACK, seed=3) as a, World(STACK, seed=9) as b:
        a.move_to(HOME_Q + 0.1, 0.3)
        snap = pickle.loads(pickle.dumps(a.snapshot()))
        b.restore(snap)
        sa, sb = a.numeric_state(noise=False), b.numeric_state(noise=False)
        assert np.array_equal(sa.positions, sb.positions) and np.array_equal(sa.q, sb.q)
        assert b.time == a.time and snap.block_pose("red")[0] == a.block_pose("red")[0]
        with pytest.raises(UnknownNameError):
            snap.block_pose("purple")


def test_snapshot_keeps_temporary_obstacles() -> None:
    with World(STACK) as world:
        world.add_hand("red", (0.5, -0.2, 0.1), duration=0.5)
        snap = world.snapshot()
        world.run(1.0)
        assert world.hands == ()
        world.restore(snap)
        assert len(world.hands) == 1 and world.hands[0].until == pytest.approx(0.5)
        world.run(0.6)
        assert world.hands == ()


def test_misuse_raises_clear_errors() -> None:
    with World(STACK) as world:
        with pytest.raises(MmrfError, match="negative"):
            world.step(-1)
        with pytest.raises(MmrfError, match="duration"):
            world.move_to(HOME_Q, 0.0)
        with pytest.raises(UnknownNameError, match="did you mean 'red'"):
            world.block_pose("rde")
        with pytest.raises(MmrfError, match="7 values"):
            world.set_arm_target([0.0] * 6)
        cid = world.client
    assert not bullet().getConnectionInfo(cid)["isConnected"]


def test_closing_on_nothing_closes_and_opening_opens() -> None:
    with World(STACK) as world:
        world.close_gripper()
        world.step(120)
        assert world.gripper_width < 0.002
        world.open_gripper()
        world.step(120)
        assert world.gripper_width == pytest.approx(2 * FINGER_OPEN, abs=1e-3)


def test_friction_grasp_lifts_carries_and_stacks_a_block() -> None:
    with World(STACK, seed=5) as world, PlanningWorld(STACK) as pw:
        block_rise, gripper_rise = _pick(world, pw, "green")
        assert gripper_rise == pytest.approx(0.2, abs=2e-3)
        assert block_rise == pytest.approx(gripper_rise, abs=2e-3)
        assert world.gripper_width == pytest.approx(0.05, abs=0.003)
        _place_on(world, pw, "green", "red")
        green, red = np.array(world.block_pose("green")[0]), np.array(world.block_pose("red")[0])
        assert np.linalg.norm(green[:2] - red[:2]) < 0.01
        assert green[2] == pytest.approx(red[2] + 0.05, abs=2e-3)
        assert world.gripper_width > 0.07
        evaluator = getattr(state_evaluator, "StateEvaluator", None)
        if evaluator is not None:
            facts = evaluator().evaluate(world.numeric_state())
            assert Fact("on", ("green", "red")) in facts
            assert Fact("hand-empty") in facts
        assert math.isfinite(world.time) and world.time < 10
