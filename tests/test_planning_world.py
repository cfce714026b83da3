"""Tests of mmrf_cli.sim.planning_world: collision verdicts, held blocks, agreement with
getClosestPoints."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from mmrf_cli.core.geometry import top_down_orientation
from mmrf_cli.core.panda import FINGER_JOINTS, HAND_LINK, HOME_Q, Q_LOWER, Q_UPPER, WRIST_LINK
from mmrf_cli.core.subtask import Grasp
from mmrf_cli.errors import MmrfError, UnknownNameError
from mmrf_cli.scenario import COLORS, Block, Scenario
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.sim.world import World

#: Five cubes near the robot, two of them stacked, one larger and one turned.
SCENE = Scenario(
    name="clutter",
    domain=Path("blocks.pddl"),
    blocks=(
        Block("red", color=COLORS["red"], position=(0.35, 0.0)),
        Block("green", color=COLORS["green"], position=(0.45, 0.2), yaw=0.5),
        Block("blue", color=COLORS["blue"], position=(0.3, -0.25)),
        Block("yellow", color=COLORS["yellow"], on="blue"),
        Block("white", color=COLORS["white"], position=(0.55, -0.1), size=0.06),
    ),
)


@pytest.fixture(scope="module")
def pw() -> PlanningWorld:
    with PlanningWorld(SCENE, seed=0) as world:
        yield world


def _ground_truth(pw: PlanningWorld, held: Grasp | None) -> set[str]:
    """What collides in the configuration the last check left, by getClosestPoints(distance=0),
    with the same ignore rules: robot base vs table, wrist vs hand, parent-child links, the
    held block vs the gripping links, and the held block's touching tolerance."""
    p, cid, robot = pw._p, pw.client, pw.bodies.robot
    parent = {
        j: p.getJointInfo(robot, j, physicsClientId=cid)[16]
        for j in range(p.getNumJoints(robot, physicsClientId=cid))
    }
    found: set[str] = set()
    for c in p.getClosestPoints(robot, pw.bodies.table, 0.0, physicsClientId=cid):
        if c[8] < 0 and c[3] != -1:
            found.add("table")
    for name, body in pw.bodies.blocks.items():
        if held is not None and name == held.block:
            continue  # its body is parked; the proxy stands in
        if any(c[8] < 0 for c in p.getClosestPoints(robot, body, 0.0, physicsClientId=cid)):
            found.add("block")
    for c in p.getClosestPoints(robot, robot, 0.0, physicsClientId=cid):
        a, b = c[3], c[4]
        adjacent = parent.get(a) == b or parent.get(b) == a
        if c[8] < 0 and a != b and not adjacent and {a, b} != {WRIST_LINK, HAND_LINK}:
            found.add("self")
    if held is not None:
        proxy, limit = pw.held_body, -pw.held_tolerance
        assert proxy is not None
        for name, other in [("table", pw.bodies.table), *pw.bodies.blocks.items()]:
            if name != held.block and any(
                c[8] < limit for c in p.getClosestPoints(proxy, other, 0.0, physicsClientId=cid)
            ):
                found.add("held")
        gripping = (HAND_LINK, *FINGER_JOINTS)
        for c in p.getClosestPoints(proxy, robot, 0.0, physicsClientId=cid):
            if c[8] < limit and c[4] not in gripping:
                found.add("held")
    return found


def _near_block_configs(pw: PlanningWorld, n: int, seed: int) -> list[np.ndarray]:
    """Top-down IK solutions around the blocks, jittered: many touch a block."""
    rng = np.random.default_rng(seed)
    names = [b.name for b in SCENE.blocks]
    out = []
    while len(out) < n:
        pos = np.array(pw.block_pose(names[rng.integers(len(names))])[0])
        target = pos + rng.uniform([-0.06, -0.06, -0.03], [0.06, 0.06, 0.12])
        res = pw.kinematics.ik(target, top_down_orientation(rng.uniform(-1.5, 1.5)), HOME_Q)
        if res:
            out.append(res.q + rng.normal(0.0, 0.02, 7))
    return out


def _agreement(pw: PlanningWorld, qs: list[np.ndarray], held: Grasp | None) -> tuple[float, dict]:
    agree, kinds = 0, {"free": 0, "table": 0, "block": 0, "self": 0, "held": 0}
    for q in qs:
        verdict = pw.check(q, held)
        truth = _ground_truth(pw, held)
        agree += verdict == (not truth)
        for k in truth or {"free"}:
            kinds[k] += 1
    return agree / len(qs), kinds


def test_home_is_free_with_and_without_a_held_block(pw: PlanningWorld) -> None:
    assert pw.check(HOME_Q)
    assert pw.collisions(HOME_Q) == ()
    assert pw.check(HOME_Q, Grasp.centered("green"))


def test_a_block_in_the_hand_collides_unless_allowed(pw: PlanningWorld) -> None:
    grip, _ = pw.kinematics.fk(HOME_Q)
    start = pw.block_pose("red")
    pw.set_block_pose("red", grip + np.array([0.0, 0.0, 0.04]), (0, 0, 0, 1))
    try:
        hits = pw.collisions(HOME_Q)
        assert hits and all(h.a == "robot" and h.b == "red" and h.distance < 0 for h in hits)
        assert not pw.check(HOME_Q)
        assert pw.check(HOME_Q, allowed={"red"})
    finally:
        pw.set_block_pose("red", *start)


def test_arm_into_the_table_collides_and_the_segment_check_finds_it(pw: PlanningWorld) -> None:
    res = pw.kinematics.ik((0.45, -0.35, -0.02), top_down_orientation(0.0), HOME_Q)
    assert res
    assert any(h.b == "table" for h in pw.collisions(res.q))
    assert not pw.check_motion(HOME_Q, res.q)
    assert pw.check_motion(HOME_Q, HOME_Q + 0.1)


def test_a_held_block_swept_through_the_table_collides(pw: PlanningWorld) -> None:
    above = pw.kinematics.ik((0.45, -0.35, 0.1), top_down_orientation(0.0), HOME_Q)
    low = pw.kinematics.ik((0.45, -0.35, 0.02), top_down_orientation(0.0), HOME_Q)
    held = Grasp.centered("red")
    assert above and low
    assert pw.check(above.q, held) and pw.check(low.q)  # free without the block
    assert {(h.a, h.b) for h in pw.collisions(low.q, held)} == {("red", "table")}
    # resting exactly on the table (touching) is allowed: that is how a block is placed
    rest = pw.kinematics.ik((0.45, -0.35, 0.025), top_down_orientation(0.0), HOME_Q)
    assert rest and pw.check(rest.q, held)


def test_held_block_follows_the_grasp_transform(pw: PlanningWorld) -> None:
    held = Grasp("red", (0.0, 0.0, 0.01), (1.0, 0.0, 0.0, 0.0))
    pw.check(HOME_Q, held)
    grip, _ = pw.kinematics.fk(HOME_Q)
    proxy_pos, _ = pw._p.getBasePositionAndOrientation(pw.held_body, physicsClientId=pw.client)
    # grasp frame z points down: +1 cm along it is 1 cm lower in the world
    assert np.allclose(proxy_pos, grip + np.array([0.0, 0.0, -0.01]), atol=1e-9)
    pw.check(HOME_Q)
    assert pw.held_body is None
    assert pw.block_pose("red")[0] == pytest.approx((0.35, 0.0, 0.025))


def test_unknown_held_block_raises_with_choices(pw: PlanningWorld) -> None:
    with pytest.raises(UnknownNameError, match="valid: blue, green, red, white, yellow"):
        pw.check(HOME_Q, Grasp.centered("purple"))
    with pytest.raises(UnknownNameError):
        pw.set_block_pose("purple", (0, 0, 0), (0, 0, 0, 1))


def test_set_state_copies_the_physics_world(pw: PlanningWorld) -> None:
    jittered = Scenario(name="j", domain=SCENE.domain, blocks=SCENE.blocks, layout_jitter=0.01)
    with World(jittered, seed=5) as world, PlanningWorld(jittered) as mirror:
        state = world.numeric_state()
        mirror.set_state(state)
        for i, name in enumerate(state.blocks):
            assert mirror.block_pose(name)[0] == pytest.approx(tuple(state.positions[i]))
        mirror.set_snapshot(world.snapshot(exact=False))
        assert mirror.block_pose("green")[0] == pytest.approx(tuple(state.position("green")))


def test_grasp_from_state_is_the_block_pose_in_the_gripper_frame() -> None:
    with World(SCENE) as world:
        state = world.numeric_state()
        grasp = Grasp.from_state(state, "white")
    with PlanningWorld(SCENE) as mirror:
        mirror.check(state.q, grasp)
        pos, orn = mirror._p.getBasePositionAndOrientation(
            mirror.held_body, physicsClientId=mirror.client
        )
        assert np.allclose(pos, state.position("white"), atol=1e-9)
        assert abs(abs(np.dot(orn, state.orientations[4])) - 1) < 1e-9


def test_verdict_agrees_with_closest_points_on_random_configurations(pw: PlanningWorld) -> None:
    rng = np.random.default_rng(11)
    qs = list(rng.uniform(Q_LOWER, Q_UPPER, (3000, 7)))
    rate, kinds = _agreement(pw, qs, None)
    assert rate >= 0.999, kinds
    assert kinds["free"] > 300 and kinds["table"] > 100 and kinds["self"] > 100, kinds


def test_verdict_agrees_with_closest_points_next_to_the_blocks(pw: PlanningWorld) -> None:
    qs = _near_block_configs(pw, 1000, seed=12)
    rate, kinds = _agreement(pw, qs, None)
    assert rate >= 0.999, kinds
    assert kinds["block"] > 100 and kinds["free"] > 100, kinds


def test_verdict_agrees_with_closest_points_holding_a_block(pw: PlanningWorld) -> None:
    rng = np.random.default_rng(13)
    qs = list(rng.uniform(Q_LOWER, Q_UPPER, (2000, 7))) + _near_block_configs(pw, 1000, seed=14)
    rate, kinds = _agreement(pw, qs, Grasp.centered("green"))
    assert rate >= 0.999, kinds
    assert kinds["held"] > 100 and kinds["free"] > 300, kinds


def test_a_wrong_configuration_length_raises(pw: PlanningWorld) -> None:
    with pytest.raises(MmrfError, match="7 joint angles"):
        pw.check([0.0] * 6)
