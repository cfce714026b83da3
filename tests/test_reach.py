"""The arm's reach from above, bounded, and what it proves (mmrf_cli.validation.reach)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mmrf_cli.core.geometry import quat_rotate
from mmrf_cli.core.panda import Q_LOWER, Q_UPPER, SHOULDER_HEIGHT
from mmrf_cli.core.predicates import Fact
from mmrf_cli.scenario import Robot
from mmrf_cli.scenario.loader import parse_scenario
from mmrf_cli.scenario.records import Region
from mmrf_cli.sim.client import bullet, connect
from mmrf_cli.sim.kinematics import Kinematics
from mmrf_cli.sim.scene import add_robot
from mmrf_cli.validation.reach import (
    ARM_REACH,
    TOOL_LENGTH,
    WRIST_OFFSET,
    infeasibility,
    reach_radius,
    region_reach,
)


@pytest.fixture(scope="module")
def kin() -> Kinematics:
    cid = connect()
    robot = add_robot(cid, Robot(), self_collision=False)
    yield Kinematics(cid, robot, seed=0)
    bullet().disconnect(cid)


def test_no_configuration_puts_the_wrist_beyond_the_bound(kin):
    # The law the proofs rest on: joint 7's origin (TOOL_LENGTH behind the grasp point along
    # the hand's axis) is never farther from the shoulder than the links and the wrist offset.
    rng = np.random.default_rng(0)
    shoulder = np.array([0.0, 0.0, SHOULDER_HEIGHT])
    worst = 0.0
    for q in rng.uniform(Q_LOWER, Q_UPPER, (3000, 7)):
        kin.set_q(q)
        pos, orn = kin.fk(q)
        wrist = np.asarray(pos) - quat_rotate(np.asarray(orn), np.array([0, 0, TOOL_LENGTH]))
        worst = max(worst, float(np.linalg.norm(wrist - shoulder)))
    assert worst <= ARM_REACH + WRIST_OFFSET + 1e-6
    assert worst > 0.97 * (ARM_REACH + WRIST_OFFSET)  # and the bound is nearly reached


def test_what_ik_reaches_from_above_lies_within_the_radius_and_beyond_it_nothing(kin):
    from mmrf_cli.core.geometry import top_down_orientation
    from mmrf_cli.sim.kinematics import IKStatus

    rng = np.random.default_rng(1)
    reached = []
    for _ in range(60):
        r, a, z = rng.uniform(0.55, 0.95), rng.uniform(-1.2, 1.2), rng.uniform(0.02, 0.2)
        target = np.array([r * math.cos(a), r * math.sin(a), z])
        found = kin.ik(target, top_down_orientation(float(a)), rounds=6)
        if found.status is IKStatus.SUCCESS:
            reached.append(r)
            assert r <= reach_radius(z) + 1e-3
        if r > reach_radius(z):
            assert found.status is not IKStatus.SUCCESS
    assert len(reached) >= 5  # the band near the bound is sampled, and reached in part


def test_the_radius_at_table_height_and_a_region_beyond_it():
    assert reach_radius(0.025) == pytest.approx(0.80, abs=0.005)
    assert reach_radius(10.0) == 0.0
    beyond = region_reach(Region("r", (0.95, 0.0), (0.1, 0.1)), (0.0, 0.0), 0.05)
    assert beyond.area == 0 and beyond.capacity == 0
    near = region_reach(Region("r", (0.45, 0.0), (0.2, 0.2)), (0.0, 0.0), 0.05)
    assert near.area == pytest.approx(0.04) and near.capacity == 16


def test_proofs_name_what_is_out_of_reach_and_nothing_in_a_reachable_scene():
    scene = parse_scenario("""
name: reach
blocks:
  a: {position: [0.45, 0.0]}
  b: {position: [0.90, 0.30]}
regions:
  r: {center: [0.40, 0.30], size: [0.2, 0.2]}
goal: [in a r]
""")
    at = {"a": (0.45, 0.0, 0.025), "b": (0.90, 0.30, 0.025)}
    assert infeasibility(scene, scene.goal, at) is None
    proof = infeasibility(scene, [Fact("in", ("b", "r"))], at)
    assert proof is not None and proof.startswith("block b stands 0.95 m")
    proof = infeasibility(scene, [Fact("on", ("a", "b"))], at)
    assert proof is not None and "a block can be set onto it" in proof
