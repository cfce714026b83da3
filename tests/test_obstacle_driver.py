"""Obstacles in the physics world: scripted motions, pushed blocks, contacts, snapshots."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from mmrf_cli.errors import MmrfError
from mmrf_cli.scenario import Action, ActionKind, Obstacle, Shape
from mmrf_cli.scenario.loader import parse_scenario
from mmrf_cli.sim.obstacle_driver import scripted_motion
from mmrf_cli.sim.world import World

BASE = """
blocks:
  red: {position: [0.50, -0.25]}
goal: [on-table red]
"""
WALL = Obstacle("wall", Shape.BOX, (0.04, 0.20, 0.10), (0.30, -0.25, 0.05))
POST = Obstacle("post", Shape.CYLINDER, (0.06, 0.06, 0.30), (0.40, 0.30, 0.15))


def scene(*obstacles: Obstacle, noise: float = 0.0):
    sc = parse_scenario(BASE + (f"sensing: {{position_noise: {noise}}}\n" if noise else ""))
    return replace(sc, obstacles=obstacles)


def move(target: str, *path: tuple[float, float, float], speed: float) -> Action:
    return Action(ActionKind.MOVE, target, path=path, speed=speed)


def test_a_move_goes_through_its_waypoints_at_its_speed_and_stays():
    m = scripted_motion(
        move("wall", (0.3, 0.0, 0.05), (0.5, 0.0, 0.05), speed=0.5), (0.3, -0.25, 0.05), 2.0
    )
    assert m.times == pytest.approx((2.0, 2.5, 2.9))
    pos, vel = m.at(2.25)
    assert pos == pytest.approx((0.3, -0.125, 0.05)) and vel == pytest.approx((0.0, 0.5, 0.0))
    assert m.at(10.0) == ((0.5, 0.0, 0.05), (0.0, 0.0, 0.0))


def test_a_reach_holds_and_comes_back_the_same_way():
    action = Action(
        ActionKind.REACH, "post", path=((0.4, 0.1, 0.15), (0.5, 0.1, 0.15)), speed=0.2, duration=1.5
    )
    m = scripted_motion(action, (0.4, 0.3, 0.15), 0.0)
    assert m.points == (
        (0.4, 0.3, 0.15),
        (0.4, 0.1, 0.15),
        (0.5, 0.1, 0.15),
        (0.5, 0.1, 0.15),
        (0.4, 0.1, 0.15),
        (0.4, 0.3, 0.15),
    )
    assert m.times == pytest.approx((0.0, 1.0, 1.5, 3.0, 3.5, 4.5))
    assert m.at(2.0)[1] == (0.0, 0.0, 0.0)  # holding


def test_only_move_and_reach_move_an_obstacle():
    with pytest.raises(MmrfError, match="only move and reach"):
        scripted_motion(Action(ActionKind.RESTORE, "red"), (0, 0, 0), 0.0)


def test_a_moving_obstacle_pushes_a_block_by_physics_and_stops_where_its_script_ends():
    with World(scene(WALL)) as world:
        world.step(24)
        world.apply(move("wall", (0.45, -0.25, 0.05), speed=0.3))
        world.run(1.0)
        (x, _, z), _ = world.block_pose("red")
        assert world.obstacle_pose("wall")[0] == pytest.approx((0.45, -0.25, 0.05), abs=1e-9)
        # pushed ahead of the wall's face (x 0.47), not through it, and left on the table
        assert 0.49 < x < 0.53 and z == pytest.approx(0.025, abs=2e-3)
        assert world.obstacle_contacts == ()


def test_the_state_measures_obstacles_with_the_sensor_noise():
    with World(scene(WALL, POST, noise=0.004), seed=5) as world:
        state = world.numeric_state()
        exact = world.numeric_state(noise=False)
    assert state.obstacles == ("wall", "post")
    assert np.allclose(exact.obstacle_positions, [WALL.position, POST.position])
    err = state.obstacle_positions - exact.obstacle_positions
    assert 0 < np.abs(err).max() < 0.02


def test_the_robot_touching_an_obstacle_counts_one_contact_however_long():
    low = Obstacle("shelf", Shape.BOX, (0.30, 0.30, 0.02), (0.30, 0.0, 0.55))
    with World(scene(low)) as world:
        world.step(480)  # the arm at home stands in the shelf
        contacts = world.obstacle_contacts
    assert len(contacts) == 1 and contacts[0][1] == "shelf"


def test_a_snapshot_keeps_the_obstacles_and_their_motion():
    with World(scene(WALL)) as world:
        world.apply(move("wall", (0.30, 0.25, 0.05), speed=0.5))
        world.run(0.2)
        snap = world.snapshot()
        world.run(0.4)
        later = world.obstacle_pose("wall")[0]
        world.restore(snap)
        assert world.obstacle_pose("wall")[0] == pytest.approx(snap.obstacle_pose("wall")[0])
        world.run(0.4)
        assert world.obstacle_pose("wall")[0] == pytest.approx(later, abs=1e-9)
