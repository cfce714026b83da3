"""The camera State Evaluator's eye (mmrf_cli.sim.camera_sensor, mmrf_cli.sim.sensed_poses):
markers rendered at known poses and estimated from RGB-D, hidden blocks kept with their age, a
camera that sees nothing refused, and a camera run to the goal."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from conftest import SCENARIOS

from mmrf_cli.core.panda import HOME_Q
from mmrf_cli.errors import MmrfError
from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.episode import Episode
from mmrf_cli.scenario import Clock
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.scenario.sensing import CameraSpec, Sensing, SensingMode
from mmrf_cli.sim.client import bullet
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.sim.scene import add_box
from mmrf_cli.sim.world import World

pytest.importorskip("cv2", reason="camera sensing needs opencv-contrib-python-headless")


def _camera_scenario(**camera):
    base = load_scenario(SCENARIOS / "stack_none.yaml")
    sensing = Sensing(mode=SensingMode.CAMERA, camera=CameraSpec(**camera))
    return replace(base, sensing=sensing)


def _put(world: World, name: str, x: float, y: float, yaw: float) -> tuple[float, ...]:
    p = bullet()
    size = world.scenario.block(name).size
    q = p.getQuaternionFromEuler([0, 0, yaw])
    world.set_block_pose(name, (x, y, size / 2), q)
    return (x, y, size / 2)


def test_visible_blocks_are_estimated_within_5_mm_and_3_degrees_over_many_poses() -> None:
    scenario = _camera_scenario()
    rng = np.random.default_rng(0)
    errors, turns, seen, shown = [], [], 0, 0
    with World(scenario, seed=0) as world:
        for k in range(20):
            truth = {}
            for b in scenario.blocks:
                yaw = rng.uniform(-math.pi, math.pi)
                truth[b.name] = (_put(world, b.name, rng.uniform(0.35, 0.6),
                                      rng.uniform(-0.3, 0.25), yaw), yaw)  # fmt: skip
            found = world.camera.sensor.observe(k * 0.2, whole=True)  # blocks jumped
            shown += len(truth)
            seen += len(found)
            for name in found:
                estimate = world.camera.sensor.estimates[name]
                errors.append(math.dist(estimate.position, truth[name][0]))
                yaw = 2 * math.atan2(estimate.orientation[2], estimate.orientation[3])
                d = (yaw - truth[name][1] + math.pi / 4) % (math.pi / 2) - math.pi / 4
                turns.append(abs(math.degrees(d)))
    assert seen >= 0.9 * shown  # blocks may hide behind each other now and then
    assert np.median(errors) <= 0.005 and np.median(turns) <= 3.0


def test_a_hidden_block_keeps_its_last_estimate_and_grows_stale() -> None:
    scenario = _camera_scenario()
    with World(scenario, seed=0) as world:
        world.numeric_state()  # the first frame sees every block
        before = world.camera.sensor.estimates["green"]
        # A screen between the camera and green (a person's hand, the arm).
        x, y, z = world.block_pose("green")[0]
        eye = np.asarray(scenario.sensing.camera.eye)
        middle = (np.asarray((x, y, z)) + eye) / 2
        screen = add_box(world.client, (0.06, 0.06, 0.06))
        bullet().resetBasePositionAndOrientation(
            screen, middle.tolist(), (0, 0, 0, 1), physicsClientId=world.client
        )
        world.step(60)  # 0.25 s: the next frame is due
        state = world.numeric_state()
        assert "green" not in world.camera.sensor.observe(world.time, whole=True)
        after = world.camera.sensor.estimates["green"]
        assert after == before  # kept as last seen
        assert world.camera.ages(world.time)["green"] >= 0.25
        i = state.blocks.index("green")
        assert np.allclose(state.positions[i][:2], before.position[:2])  # its height: at rest
        assert world.camera.missed >= 1


def test_a_block_moved_while_hidden_is_seen_where_it_went_in_the_first_frame_it_shows() -> None:
    scenario = _camera_scenario()
    with World(scenario, seed=0) as world:
        world.numeric_state()
        x, y, z = world.block_pose("green")[0]
        eye = np.asarray(scenario.sensing.camera.eye)
        screen = add_box(world.client, (0.1, 0.1, 0.1))
        p = bullet()
        middle = ((np.asarray((x, y, z)) + eye) / 2).tolist()
        p.resetBasePositionAndOrientation(screen, middle, (0, 0, 0, 1),
                                          physicsClientId=world.client)  # fmt: skip
        world.step(60)
        moved = _put(world, "green", x + 0.03, y + 0.03, 0.2)  # a nudge, behind the screen
        world.step(60)
        assert math.dist(world.camera.sensor.estimates["green"].position, moved) > 0.03
        p.resetBasePositionAndOrientation(screen, (3.0, 3.0, 0.05), (0, 0, 0, 1),
                                          physicsClientId=world.client)  # fmt: skip
        shown = world.time
        world.step(round(1.05 / (scenario.sensing.camera.rate * world.time_step)))
        estimate = world.camera.sensor.estimates["green"]
        assert estimate.seen > shown
        assert math.dist(estimate.position, moved) < 0.005


def test_a_camera_that_sees_no_block_is_refused_with_the_reason() -> None:
    scenario = _camera_scenario(eye=(0.4, 0.0, 0.5), target=(-1.0, 0.0, 0.8))  # away, upwards
    with World(scenario, seed=0) as world, pytest.raises(MmrfError, match="has not seen red"):
        world.numeric_state()
    # The truth stays available to whoever asks for it.
    with World(scenario, seed=0) as world:
        assert world.numeric_state(noise=False).blocks


def test_a_camera_run_reaches_the_goal_and_records_what_the_camera_saw() -> None:
    scenario = load_scenario(SCENARIOS / "camera" / "stack_heavy.yaml")
    assert scenario.sensing.mode is SensingMode.CAMERA
    result = Episode(scenario, seed=0, clock=ThinkingClock(Clock.MODEL, 1.0)).run()
    assert result.success, result.failure_reason
    sensing = result.sensing
    assert sensing["mode"] == "camera" and sensing["frames"] > 5
    assert sensing["position_error_median_mm"] <= 5.0
    # Every decision was checked against the truth; the record says what misreads caused.
    assert 0 <= sensing["misread_decisions"] <= sensing["decisions"] and sensing["decisions"] > 5
    assert sensing["replans"] == result.tamp_replans
    truth = Episode(load_scenario(SCENARIOS / "stack_heavy.yaml"), seed=0).result
    assert truth.sensing == {"mode": "truth"}


def test_a_block_in_the_closed_fingers_moves_with_the_grasp_point_until_they_open() -> None:
    scenario = _camera_scenario()
    with World(scenario, seed=0) as world:
        world.numeric_state()  # every block seen
        seen = np.asarray(world.camera.sensor.estimates["green"].position)
        size = scenario.block("green").size
        i = [b.name for b in scenario.blocks].index("green")
        # The fingers close on green (gap = its size, at its estimate): it is carried.
        positions, _ = world.camera.poses(0.0, seen, size)
        assert np.allclose(positions[i], seen)
        # Hidden from the camera, the hand lifts it 10 cm: the estimate follows the hand.
        world.set_block_pose("green", (2.0, 2.0, 0.025), (0, 0, 0, 1))  # out of view
        lifted = seen + np.array([0.0, 0.0, 0.10])
        positions, _ = world.camera.poses(1.0, lifted, size)
        assert np.allclose(positions[i], lifted, atol=1e-9)
        # The fingers open there: it stays where the hand let it go.
        positions, _ = world.camera.poses(2.0, lifted + 0.2, 0.08)
        assert np.allclose(positions[i], lifted, atol=1e-9)


def test_the_camera_takes_a_frame_every_fifth_of_a_second_whether_read_or_not() -> None:
    scenario = _camera_scenario()
    with World(scenario, seed=0) as world:
        world.numeric_state()  # the first frame
        world.run(2.0)
        assert world.camera.frames == 1 + 10


def test_the_windows_around_the_blocks_see_what_the_whole_image_sees() -> None:
    scenario = _camera_scenario(depth_noise=0.0)
    with World(scenario, seed=0) as world:
        world.numeric_state()  # the first frame searches the whole image
        world.run(0.2)  # the next looks in the windows only
        sensor = world.camera.sensor
        assert sensor.whole_frames == 1 and world.camera.frames == 2
        windowed = dict(sensor.estimates)
        assert {e.seen for e in windowed.values()} == {world.time}
        sensor.observe(world.time, whole=True)
        for name, estimate in sensor.estimates.items():
            # The same pixels; the detector's corners may differ in the last digits.
            assert math.dist(estimate.position, windowed[name].position) < 1e-4, name
            assert np.allclose(estimate.orientation, windowed[name].orientation, atol=1e-4)
        whole = np.prod(scenario.sensing.camera.resolution)
        window_pixels = sensor.pixels - 2 * whole
        assert window_pixels < 0.25 * whole  # the point of the windows: a fraction of the cost


def test_a_block_moved_out_of_its_window_is_found_by_a_whole_image_search_within_a_second() -> None:
    scenario = _camera_scenario()
    with World(scenario, seed=0) as world:
        world.numeric_state()
        moved = _put(world, "green", 0.40, -0.05, 0.0)  # 20 cm: far out of its window
        world.run(1.2)
        estimate = world.camera.sensor.estimates["green"]
        assert math.dist(estimate.position, moved) < 0.005
        assert world.camera.sensor.whole_frames == 2


@pytest.mark.slow
@pytest.mark.parametrize("framework", ["rlds", "mmrf"])
@pytest.mark.parametrize("seed", [2, 3])
def test_a_block_nudged_as_its_pick_starts_is_picked_where_the_next_frame_sees_it(
    framework: str, seed: int
) -> None:
    # The nudge comes after the last frame: aimed at that frame, the fingers would land on
    # blue's edge and shove it out of sight (RLDS's seed 2 and MMRF's seed 3 did, before a
    # pick waited for a frame).
    scenario = load_scenario(SCENARIOS / "camera" / "stack_slight.yaml")
    clock = ThinkingClock(Clock.MODEL, 1.0)
    result = Episode(scenario, seed=seed, clock=clock, framework=framework).run()
    assert result.success, result.failure_reason
    assert result.executed.count("pick blue") == 1


def test_blocks_at_rest_are_reported_on_their_support_not_millimetres_into_it() -> None:
    scenario = _camera_scenario()
    with World(scenario, seed=0) as world:
        size = scenario.block("red").size
        x, y, _ = world.block_pose("red")[0]
        world.set_block_pose("green", (x, y, 1.5 * size), (0, 0, 0, 1))  # green on red
        state = world.numeric_state()
        raw = world.camera.sensor.estimates
        z = {n: state.positions[state.blocks.index(n)][2] for n in state.blocks}
        assert z["red"] == pytest.approx(size / 2, abs=1e-12)
        assert z["green"] == pytest.approx(z["red"] + size, abs=1e-12)
        assert any(abs(raw[n].position[2] - z[n]) > 1e-4 for n in ("red", "green"))
        # A block far from any rest (held up high) keeps the camera's height.
        world.set_block_pose("blue", (0.5, 0.1, 0.2), (0, 0, 0, 1))
        world.camera.sensor.observe(world.time, whole=True)
        state = world.numeric_state()
        assert state.positions[state.blocks.index("blue")][2] == pytest.approx(0.2, abs=0.01)


def test_a_block_the_arm_hides_keeps_its_last_estimate_while_the_others_stay_fresh() -> None:
    scenario = _camera_scenario()
    with World(scenario, seed=0) as world, PlanningWorld(scenario, seed=0) as pw:
        world.numeric_state()
        # The closed hand a quarter of the way from green to the camera, palm on the sight line.
        _, down = pw.kinematics.fk(np.asarray(HOME_Q, dtype=float))
        green = np.asarray(world.block_pose("green")[0])
        eye = np.asarray(scenario.sensing.camera.eye)
        hand = green + 0.25 * (eye - green) - np.array([0.0, 0.0, 0.06])
        ik = pw.kinematics.ik(hand, down, np.asarray(HOME_Q, dtype=float))
        assert ik
        world.close_gripper()
        world.move_to(ik.q, 2.0)  # the real arm, driven there by its motors
        world.step(120)
        ages = world.camera.ages(world.time)
        assert ages["green"] >= 0.5  # hidden since the arm came between
        assert all(age < 0.25 for name, age in ages.items() if name != "green")
        state = world.numeric_state()
        last = world.camera.sensor.estimates["green"]  # seen on the arm's way there
        i = state.blocks.index("green")
        assert np.allclose(state.positions[i][:2], last.position[:2])
        assert math.dist(last.position, world.block_pose("green")[0]) < 0.005
