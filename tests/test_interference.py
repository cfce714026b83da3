"""Tests of mmrf_cli.sim.interference: each action changes the physics scene as a person would."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from mmrf_cli.core.geometry import (
    footprint,
    grasp_yaw,
    gripper_yaw,
    overlap,
    quaternion_yaw,
    top_down_orientation,
)
from mmrf_cli.errors import MmrfError, UnknownNameError
from mmrf_cli.scenario import COLORS, Action, ActionKind, Block, Region, Scenario
from mmrf_cli.sim.interference import apply_interference
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.sim.world import World

SCENE = Scenario(
    name="table",
    domain=Path("blocks.pddl"),
    blocks=(
        Block("red", color=COLORS["red"], position=(0.5, -0.2)),
        Block("green", color=COLORS["green"], position=(0.4, 0.1), yaw=0.4),
        Block("blue", color=COLORS["blue"], position=(0.6, 0.1), yaw=0.3),
        Block("yellow", color=COLORS["yellow"], on="blue"),
        Block("orange", color=COLORS["orange"], position=(0.45, 0.35)),
    ),
    regions=(Region("left", center=(0.45, 0.35), size=(0.2, 0.2)),),
    layout_jitter=0.004,
)


@pytest.fixture
def world() -> World:
    with World(SCENE, seed=2) as w:
        w.run(0.2)
        yield w


def _xyz(world: World, name: str) -> np.ndarray:
    return np.array(world.block_pose(name)[0])


def test_displace_pushes_by_the_offset_and_keeps_it_on_the_table(world: World) -> None:
    before, yaw = _xyz(world, "red"), quaternion_yaw(world.block_pose("red")[1])
    action = Action(ActionKind.DISPLACE, "red", offset=(0.04, -0.03, 0.2))
    assert world.apply(action) == str(action) == "displace red by (+0.040, -0.030) m, yaw +0.20 rad"
    after = _xyz(world, "red")
    assert np.linalg.norm(after[:2] - before[:2] - (0.04, -0.03)) < 1e-3
    assert after[2] == pytest.approx(0.025, abs=1e-3)
    assert quaternion_yaw(world.block_pose("red")[1]) == pytest.approx(yaw + 0.2, abs=1e-3)


def test_displace_onto_another_block_rests_on_it(world: World) -> None:
    red, green = _xyz(world, "red"), _xyz(world, "green")
    dx, dy = green[:2] - red[:2]
    world.apply(Action(ActionKind.DISPLACE, "red", offset=(dx + 0.01, dy, 0.0)))
    assert _xyz(world, "red")[2] == pytest.approx(0.075, abs=2e-3)


def test_restore_puts_a_block_back_where_it_started(world: World) -> None:
    start = np.array(world.start_poses["green"][0])
    world.apply(Action(ActionKind.PUT, "green", at=(0.3, -0.3)))
    assert np.linalg.norm(_xyz(world, "green")[:2] - (0.3, -0.3)) < 1e-3
    world.apply(Action(ActionKind.RESTORE, "green"))
    assert np.linalg.norm(_xyz(world, "green") - start) < 1e-3
    assert quaternion_yaw(world.block_pose("green")[1]) == pytest.approx(0.4, abs=1e-3)


def test_put_on_sets_a_block_centred_on_the_other(world: World) -> None:
    world.apply(Action(ActionKind.PUT, "red", on="green"))
    red, green = _xyz(world, "red"), _xyz(world, "green")
    assert np.linalg.norm(red[:2] - green[:2]) < 1e-3
    assert red[2] == pytest.approx(green[2] + 0.05, abs=2e-3)
    world.run(1.0)  # and it stays there
    assert np.linalg.norm(_xyz(world, "red") - red) < 1e-3


def test_put_on_a_stack_lands_on_its_top(world: World) -> None:
    world.apply(Action(ActionKind.PUT, "red", on="blue"))
    assert _xyz(world, "red")[2] == pytest.approx(0.125, abs=2e-3)  # on yellow, on blue


def test_put_in_a_region_finds_a_free_spot_inside(world: World) -> None:
    region = SCENE.region("left")
    for name in ("red", "green"):
        world.apply(Action(ActionKind.PUT, name, region="left"))
        x, y, z = _xyz(world, name)
        assert region.contains(x, y, margin=0.025)
        assert z == pytest.approx(0.025, abs=1e-3)
    prints = {
        n: footprint(*_xyz(world, n)[:2], quaternion_yaw(world.block_pose(n)[1]), 0.05)
        for n in ("red", "green", "orange")
    }
    assert not overlap(prints["red"], prints["orange"])
    assert not overlap(prints["green"], prints["orange"])
    assert not overlap(prints["red"], prints["green"])


def test_block_holds_a_hand_over_the_block_that_foils_a_grasp(world: World) -> None:
    top = world.block_aabb("red")[1][2]
    world.apply(Action(ActionKind.BLOCK, "red", duration=3.0), settle=0.0)
    (hand,) = world.hands
    assert hand.block == "red" and hand.until == pytest.approx(world.time + 3.0)
    assert np.allclose(hand.position[:2], _xyz(world, "red")[:2])
    assert hand.position[2] - hand.half_extents[2] > top
    with PlanningWorld(SCENE) as pw:
        pos, orn = world.block_pose("red")
        yaw = grasp_yaw(quaternion_yaw(orn), gripper_yaw(world.grasp_pose()[1]))
        down = pw.kinematics.ik(np.array(pos), top_down_orientation(yaw), world.q)
        assert down
        world.move_to(down.q, 1.0)
        # the fingertips came down on the hand, not around the block
        assert world.grasp_pose()[0][2] > hand.position[2]
        world.close_gripper()
        world.step(120)
        lifted = np.array(pos) + np.array([0.0, 0.0, 0.2])
        up = pw.kinematics.ik(lifted, top_down_orientation(yaw), down.q)
        world.move_to(up.q, 1.0)
        # nothing was grasped: the fingers closed on air and the block stayed down
        assert world.gripper_width < 0.005
        assert _xyz(world, "red")[2] == pytest.approx(0.025, abs=1e-3)
        world.run(hand.until - world.time)
        assert world.hands == ()
        # with the hand gone the same grasp works
        world.open_gripper()
        world.move_to(down.q, 1.0)
        world.close_gripper()
        world.step(120)
        world.move_to(up.q, 1.0)
        assert world.gripper_width == pytest.approx(0.05, abs=0.003)
        assert _xyz(world, "red")[2] > 0.2


def test_a_hand_over_a_block_with_another_on_it_is_held_over_both(world: World) -> None:
    before = {n: _xyz(world, n) for n in ("blue", "yellow")}
    world.apply(Action(ActionKind.BLOCK, "blue", duration=2.0), settle=0.0)
    (hand,) = world.hands
    assert hand.position[2] - hand.half_extents[2] > world.block_aabb("yellow")[1][2]
    world.run(1.0)  # the tower still stands
    for name, xyz in before.items():
        assert np.allclose(_xyz(world, name), xyz, atol=2e-3)


def test_the_hand_disappears_when_its_time_is_up(world: World) -> None:
    world.apply(Action(ActionKind.BLOCK, "green", duration=0.5), settle=0.0)
    end = world.hands[0].until
    world.run(0.49)
    assert len(world.hands) == 1
    world.run(0.02)
    assert world.hands == () and world.time >= end


def test_unknown_names_raise_with_the_choices(world: World) -> None:
    with pytest.raises(UnknownNameError, match="unknown block 'rde'; did you mean 'red'"):
        world.apply(Action(ActionKind.RESTORE, "rde"))
    with pytest.raises(UnknownNameError, match=r"valid: blue, green, orange, red, yellow"):
        world.apply(Action(ActionKind.PUT, "red", on="purple"))
    with pytest.raises(UnknownNameError, match=r"unknown region 'right'.*valid: left"):
        world.apply(Action(ActionKind.PUT, "red", region="right"))


@pytest.mark.parametrize(
    ("action", "message"),
    [
        (Action(ActionKind.PUT, "red", on="red"), "on itself"),
        (Action(ActionKind.PUT, "red", at=(5.0, 0.0)), "not on the table"),
        (Action(ActionKind.PUT, "red"), "exactly one of"),
        (Action(ActionKind.BLOCK, "red", duration=0.0), "duration > 0"),
        (Action(ActionKind.DISPLACE, "red"), "offset"),
    ],
)
def test_malformed_actions_raise(world: World, action: Action, message: str) -> None:
    before = _xyz(world, "red")
    with pytest.raises(MmrfError, match=message):
        apply_interference(world, action)
    assert np.array_equal(_xyz(world, "red"), before)


def test_overlap_of_footprints() -> None:
    a = footprint(0.0, 0.0, 0.0, 0.05)
    assert overlap(a, footprint(0.04, 0.0, math.pi / 4, 0.05))
    assert not overlap(a, footprint(0.06, 0.0, 0.0, 0.05))
    assert overlap(a, footprint(0.06, 0.0, 0.0, 0.05), clearance=0.02)
    assert not overlap(a, footprint(0.0, 0.07, math.pi / 4, 0.05))
