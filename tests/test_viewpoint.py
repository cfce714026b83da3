"""Looking again (mmrf_cli.skills.viewpoint, SubtaskRunner.look_again): after a grasp closed
on nothing, the arm moves to where it hides nothing of the block and waits for a frame, so the
next try starts from what the camera sees."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from conftest import REPO_ROOT, SCENARIOS

from mmrf_cli.core.camera_model import Pinhole
from mmrf_cli.core.geometry import top_down_orientation
from mmrf_cli.core.panda import HOME_Q
from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.episode import Episode
from mmrf_cli.motion.motion_planner import MotionPlanner
from mmrf_cli.scenario import Clock
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.skills.viewpoint import Viewpoint, targets

pytest.importorskip("cv2", reason="camera sensing needs opencv-contrib-python-headless")

TOP_NUDGE = REPO_ROOT / "tests" / "data" / "camera" / "top_nudge.yaml"
TOP_SIDE_NUDGE = REPO_ROOT / "tests" / "data" / "camera" / "top_side_nudge.yaml"
ABOVE = Pinhole.looking((0.45, 0.0, 1.35), (0.45, 0.0, 0.0), 55.0, (960, 720))


@pytest.fixture(scope="module")
def viewpoint():
    scenario = load_scenario(SCENARIOS / "stack_none.yaml")
    with PlanningWorld(scenario) as world:
        yield Viewpoint(world, MotionPlanner(world), world.kinematics, [ABOVE]), scenario


def _hovering(vp: Viewpoint, position) -> np.ndarray:
    above = np.asarray(position, dtype=float) + np.array([0.0, 0.0, 0.12])
    found = vp.kinematics.ik(above, top_down_orientation(0.0), np.asarray(HOME_Q))
    assert found, found
    return np.asarray(found.q)


def test_a_hand_over_a_block_hides_it_from_a_camera_above_and_the_arm_aside_does_not(viewpoint):
    vp, scenario = viewpoint
    blue = np.array(scenario.start_positions()["blue"])
    q = _hovering(vp, blue)
    points = targets(blue, 0.05)
    assert vp.hides(q, points)
    path = vp.find(q, (tuple(blue), (0.0, 0.0, 0.0, 1.0)), 0.05)
    assert path is not None
    assert not vp.hides(path[-1], points)
    for a, b in itertools.pairwise(path):  # checked independently of the finder
        assert vp.world.check_motion(a, b)


def test_a_hand_that_hides_nothing_stays_where_it_is(viewpoint):
    vp, scenario = viewpoint
    blue = np.array(scenario.start_positions()["blue"])
    assert vp.find(np.asarray(HOME_Q), (tuple(blue), (0.0, 0.0, 0.0, 1.0)), 0.05) is None


@pytest.mark.parametrize("seed", [0, 1])
def test_a_block_nudged_under_the_hovering_hand_is_looked_at_again_and_picked(seed):
    # The camera above sees the back of the hand over blue when blue is nudged: without a
    # look, pick blue closed on nothing six times at the stale estimate and the run failed.
    scenario = load_scenario(TOP_NUDGE)
    result = Episode(scenario, seed=seed, framework="mmrf",
                     clock=ThinkingClock(Clock.MODEL, 1.0)).run()  # fmt: skip
    assert result.success, result.failure_reason
    missed = [e for e in result.events if "closed on nothing" in e.detail]
    assert len(missed) <= 1
    looks = [e.detail for e in result.events if e.detail.startswith("look again at blue")]
    assert looks and "seen" in looks[0] and "not seen" not in looks[0]


def test_with_a_camera_from_the_side_too_the_nudge_is_seen_and_no_pick_is_blind():
    # The side camera sees under the hand: the pick's frame already has blue where it went.
    scenario = load_scenario(TOP_SIDE_NUDGE)
    assert len(scenario.sensing.cameras) == 2
    result = Episode(scenario, seed=0, framework="mmrf",
                     clock=ThinkingClock(Clock.MODEL, 1.0)).run()  # fmt: skip
    assert result.success, result.failure_reason
    assert not [e for e in result.events if "failed:" in e.detail]
    assert not [e for e in result.events if e.detail.startswith("look again")]
