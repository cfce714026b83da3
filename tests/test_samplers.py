"""Samplers: grasps and relative placements, seeded and collision-aware."""

from __future__ import annotations

import math
from dataclasses import replace
from itertools import islice

import numpy as np
import pytest
from conftest import SCENARIOS

from mmrf_cli.core.geometry import (
    compose_pose,
    footprint,
    overlap,
    quat_conjugate,
    quat_rotate,
    quaternion_yaw,
    top_down_orientation,
    yaw_quaternion,
)
from mmrf_cli.scenario import Obstacle, Shape
from mmrf_cli.scenario.loader import load_scenario, parse_scenario
from mmrf_cli.skills.clearance import OBSTACLE_CLEARANCE, obstacle_footprint
from mmrf_cli.skills.samplers import (
    NEIGHBOUR_CLEARANCE,
    grasps,
    obstructions,
    placements,
)
from mmrf_cli.skills.surfaces import PLACE_GAP, placement_pose

STACK = load_scenario(SCENARIOS / "stack_none.yaml")
REARRANGE = load_scenario(SCENARIOS / "rearrange_none.yaml")


def poses_of(scenario):
    return {
        b.name: (p, yaw_quaternion(b.yaw))
        for b, p in zip(scenario.blocks, scenario.start_positions().values(), strict=True)
    }


def test_grasps_come_face_aligned_nearest_yaw_first():
    pose = ((0.5, 0.0, 0.025), yaw_quaternion(0.3))
    got = list(grasps("red", pose, current_yaw=0.25, rng=np.random.default_rng(0)))
    assert len(got) == 8
    wrist_turns = []
    for g in got[:4]:
        assert np.allclose(g.position, 0.0, atol=1e-9)  # grasped at its centre
        # Gripper yaw that holds the block by g, from T_b = T_g * g.
        for k in range(4):
            yaw = 0.3 + k * math.pi / 2
            _, orn = compose_pose(
                np.zeros(3),
                top_down_orientation(yaw),
                np.array(g.position),
                np.array(g.orientation),
            )
            if abs(quaternion_yaw(orn) - 0.3) < 1e-6 and abs(orn[2] ** 2 + orn[3] ** 2 - 1) < 1e-6:
                wrist_turns.append(abs(math.remainder(yaw - 0.25, 2 * math.pi)))
                break
    assert len(wrist_turns) == 4
    assert wrist_turns == sorted(wrist_turns)  # least wrist rotation first
    assert wrist_turns[0] == pytest.approx(0.05)


def test_grasps_are_seeded():
    pose = ((0.5, 0.0, 0.025), yaw_quaternion(0.0))
    a = list(grasps("red", pose, 0.0, np.random.default_rng(3)))
    b = list(grasps("red", pose, 0.0, np.random.default_rng(3)))
    assert a == b


def test_placement_on_a_block_is_centred_on_top():
    poses = poses_of(STACK)
    first = next(placements(STACK, "green", "red", poses, np.random.default_rng(0)))
    (x, y, z), _ = placement_pose(STACK, first, poses)
    rx, ry, rz = poses["red"][0]
    assert (x, y) == pytest.approx((rx, ry), abs=1e-9)
    assert z == pytest.approx(rz + 0.05 + PLACE_GAP, abs=1e-9)


def test_placement_follows_its_surface():
    """Object-centric: the same relative placement lands on the block wherever it went."""
    poses = poses_of(STACK)
    pl = next(placements(STACK, "green", "red", poses, np.random.default_rng(0)))
    moved = {**poses, "red": ((0.6, -0.1, 0.025), yaw_quaternion(0.5))}
    (x, y, _), orn = placement_pose(STACK, pl, moved)
    assert (x, y) == pytest.approx((0.6, -0.1))
    assert quaternion_yaw(orn) == pytest.approx(0.5)


def test_region_placements_lie_inside_and_clear_of_others():
    poses = poses_of(REARRANGE)
    region = REARRANGE.region("left")
    # Put one block in the middle of the region: the others must keep clear of it.
    poses["purple"] = ((*region.center, 0.025), yaw_quaternion(0.0))
    got = list(islice(placements(REARRANGE, "red", "left", poses, np.random.default_rng(1)), 20))
    assert got, "a 20 cm region with one block in it has room for another"
    for pl in got:
        (x, y, z), _ = placement_pose(REARRANGE, pl, poses)
        assert region.contains(x, y, margin=0.025 - 1e-9)
        assert z == pytest.approx(0.025 + PLACE_GAP)
        assert not obstructions(REARRANGE, "red", pl, poses)
        px, py = region.center
        assert max(abs(x - px), abs(y - py)) >= 0.05 + NEIGHBOUR_CLEARANCE - 1e-9


def test_table_placements_stay_out_of_regions():
    poses = poses_of(REARRANGE)
    for pl in islice(placements(REARRANGE, "purple", "table", poses, np.random.default_rng(2)), 30):
        (x, y, _), _ = placement_pose(REARRANGE, pl, poses)
        assert not any(r.contains(x, y, margin=-0.025) for r in REARRANGE.regions)
        assert REARRANGE.table.contains(x, y, margin=0.05)


def test_an_occupied_block_yields_no_placement_and_names_the_obstruction():
    poses = poses_of(STACK)
    rx, ry, rz = poses["red"][0]
    poses["yellow"] = ((rx, ry, rz + 0.05), yaw_quaternion(0.0))  # yellow lies on red
    assert list(placements(STACK, "green", "red", poses, np.random.default_rng(0))) == []
    from mmrf_cli.core.subtask import Placement

    centred = Placement("red", (0.0, 0.0, 0.05 + PLACE_GAP), (0.0, 0.0, 0.0, 1.0))
    assert obstructions(STACK, "green", centred, poses) == ("yellow",)


def test_a_full_region_yields_nothing():
    poses = poses_of(REARRANGE)
    region = REARRANGE.region("left")
    cx, cy = region.center
    names = ["green", "blue", "yellow", "purple"]
    for name, (dx, dy) in zip(
        names, [(-0.05, -0.05), (-0.05, 0.05), (0.05, -0.05), (0.05, 0.05)], strict=True
    ):
        poses[name] = ((cx + dx, cy + dy, 0.025), yaw_quaternion(0.0))
    assert list(placements(REARRANGE, "red", "left", poses, np.random.default_rng(0))) == []


def test_placements_keep_clear_of_obstacles_box_and_cylinder():
    scenario = load_scenario(SCENARIOS / "rearrange_wall_none.yaml")
    wall = scenario.obstacle("right_wall")
    poses = {b.name: ((*b.position, b.size / 2), (0.0, 0.0, 0.0, 1.0)) for b in scenario.blocks}
    obstacles = {"right_wall": (wall.position, (0.0, 0.0, 0.0, 1.0))}
    rng = np.random.default_rng(3)
    found = list(placements(scenario, "blue", "right", poses, rng, 200, obstacles=obstacles))
    assert found
    wall_fp = obstacle_footprint(scenario, "right_wall", obstacles["right_wall"])
    for p in found:
        (x, y, _), orn = placement_pose(scenario, p, poses)
        block = footprint(x, y, quaternion_yaw(orn), 0.05)
        assert not overlap(block, wall_fp, OBSTACLE_CLEARANCE - 1e-9)
    # without the obstacles, the same draws come as close as the region allows
    free = list(placements(scenario, "blue", "right", poses, np.random.default_rng(3), 200))
    assert len(free) > len(found)
    # a cylinder's footprint is a polygon around its circle
    post = Obstacle("post", Shape.CYLINDER, (0.1, 0.1, 0.3), (0.4, 0.3, 0.15))
    round_fp = obstacle_footprint(
        replace(scenario, obstacles=(post,)), "post", (post.position, (0, 0, 0, 1))
    )
    radii = np.hypot(round_fp[:, 0] - 0.4, round_fp[:, 1] - 0.3)
    assert np.all(radii >= 0.05)


def test_placements_beside_a_wall_put_first_those_the_hand_and_wrist_clear():
    """Carried by a grasp, the bin's placements where the arm setting the block down misses
    the 18 cm bin wall come first: checked by IK and collision in the planning world."""
    from mmrf_cli.core.subtask import Grasp
    from mmrf_cli.sim.planning_world import PlanningWorld
    from mmrf_cli.skills.primitives import gripper_pose

    scenario = load_scenario(SCENARIOS / "rearrange_wall_none.yaml")
    poses = {b.name: ((*b.position, b.size / 2), (0.0, 0.0, 0.0, 1.0)) for b in scenario.blocks}
    obstacles = {o.name: (o.position, (0.0, 0.0, 0.0, 1.0)) for o in scenario.obstacles}
    # held with the fingers across x, as a block at yaw 0 is picked from home
    grasp = Grasp(
        "blue", (0.0, 0.0, 0.0), tuple(map(float, quat_conjugate(top_down_orientation(0.0))))
    )

    def free_rate(found):
        ok = 0
        with PlanningWorld(scenario, seed=0) as pw:
            for p in found:
                pos, orn = gripper_pose(placement_pose(scenario, p, poses), grasp, 0.0)
                ik = pw.kinematics.ik(np.array(pos), np.array(orn))
                ok += bool(ik) and pw.check(ik.q)
        return ok / len(found)

    def first(seed, **kw):
        rng = np.random.default_rng(seed)
        found = placements(scenario, "blue", "right", poses, rng, obstacles=obstacles, **kw)
        return list(islice(found, 8))

    # over five seeds: 0.80 of the first eight are free with the grasp, 0.43 without
    aware = np.mean([free_rate(first(seed, grasp=grasp)) for seed in range(5)])
    blind = np.mean([free_rate(first(seed)) for seed in range(5)])
    assert aware >= 0.7
    assert aware >= blind + 0.2


def test_grasps_whose_fingers_would_land_on_a_neighbour_come_after_the_others():
    scenario = parse_scenario("""
name: tight
blocks:
  a: {position: [0.45, 0.0]}
  b: {position: [0.53, 0.0]}
goal: [on a b]
""")
    poses = {"a": ((0.45, 0.0, 0.025), (0.0, 0.0, 0.0, 1.0)),
             "b": ((0.53, 0.0, 0.025), (0.0, 0.0, 0.0, 1.0))}
    from mmrf_cli.skills.clearance import fingers_blocked

    def blocked(axis):
        return fingers_blocked(scenario, "a", poses, {}, axis)

    # b stands 8 cm away along x: 3 cm between the blocks, where the open fingers reach 4.5 cm
    assert blocked(0.0) and not blocked(math.pi / 2)
    first = list(grasps("a", poses["a"], 0.0, np.random.default_rng(0), tries=4,
                        blocked=blocked))
    plain = list(grasps("a", poses["a"], 0.0, np.random.default_rng(0), tries=4))
    assert sorted(first) == sorted(plain) and first != plain
    axes = [_axis_of(g) for g in first]
    assert all(abs(math.sin(a)) > 0.99 for a in axes[:2])  # along y, clear of b, first
    assert all(abs(math.cos(a)) > 0.99 for a in axes[2:])


def _axis_of(grasp):
    """The finger axis [rad, from above] of a grasp of a block standing unturned."""
    from mmrf_cli.core.geometry import quat_conjugate, quat_multiply

    gripper = quat_multiply(np.array([0, 0, 0, 1.0]), quat_conjugate(np.asarray(grasp.orientation)))
    ax, ay, _ = quat_rotate(gripper, np.array([0.0, 1.0, 0.0]))
    return math.atan2(ay, ax)


def test_a_block_set_down_on_the_table_keeps_away_from_stacks_still_to_be_built():
    scenario = parse_scenario("""
name: aside
blocks:
  a: {position: [0.45, 0.0]}
  b: {position: [0.40, 0.20]}
goal: [on a b]
""")
    poses = {"a": ((0.45, 0.0, 0.025), (0.0, 0.0, 0.0, 1.0)),
             "b": ((0.40, 0.20, 0.025), (0.0, 0.0, 0.0, 1.0))}

    def first_near_b(avoid):
        """Where, in the order drawn, the first spot within 25 cm of b comes."""
        spots = list(placements(scenario, "a", "table", poses, np.random.default_rng(3),
                                avoid=avoid))
        near = [math.dist(placement_pose(scenario, c, poses)[0][:2], (0.40, 0.20)) < 0.25
                for c in spots]
        return near.index(True), len(spots)

    plain, n_plain = first_near_b(())
    away, n_away = first_near_b([(0.40, 0.20, 4)])
    assert n_plain == n_away  # the same spots, in another order
    assert away > plain  # b's stack grows by 4: it counts 10 cm nearer, spots beside it later
