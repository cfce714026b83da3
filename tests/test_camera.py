"""The camera (mmrf_cli.sim.camera): named and custom views, headless frames of the world."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import SCENARIOS

from mmrf_cli.errors import MmrfError, UnknownNameError
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.sim.camera import CAMERAS, SENSOR, Camera, looking, parse_camera, render
from mmrf_cli.sim.client import bullet
from mmrf_cli.sim.world import World


def test_views_are_named_or_given_as_numbers() -> None:
    assert parse_camera("top") is CAMERAS["top"]
    custom = parse_camera("1.2,45,-30")
    assert custom == Camera(1.2, 45.0, -30.0) and custom.target is None
    assert parse_camera("1,0,-90,0.4,0,0").target == (0.4, 0.0, 0.0)
    with pytest.raises(UnknownNameError, match=r"unknown camera 'isometric'.*iso"):
        parse_camera("isometric")
    with pytest.raises(MmrfError, match=r"3 numbers .* or 6 .* got 2"):
        parse_camera("1,2")
    with pytest.raises(MmrfError, match="distance must be > 0 m"):
        parse_camera("0,0,-30")
    with pytest.raises(MmrfError, match="numbers"):
        parse_camera("1,a,3")


def test_an_unaimed_view_looks_between_the_robot_and_the_table() -> None:
    aimed = CAMERAS["iso"].aimed((0.0, 0.0), (0.4, 0.2))
    assert aimed.target == pytest.approx((0.2, 0.1, 0.2))
    fixed = parse_camera("1,0,-90,1,2,3")
    assert fixed.aimed((0.0, 0.0), (0.4, 0.0)) is fixed


def test_frames_show_the_scene_and_change_with_the_view_and_the_arm() -> None:
    scenario = load_scenario(SCENARIOS / "stack_none.yaml")
    with World(scenario, seed=0) as world:
        iso = CAMERAS["iso"].aimed(scenario.robot.base, scenario.table.center)
        top = CAMERAS["top"].aimed(scenario.robot.base, scenario.table.center)
        a = render(world.client, iso, 160, 120)
        assert a.shape == (120, 160, 3) and a.dtype == np.uint8
        assert a.std() > 20  # not a blank frame: table, blocks and arm
        b = render(world.client, top, 160, 120)
        assert np.abs(a.astype(int) - b).mean() > 10
        world.move_to([0.8, -0.3, 0.0, -2.0, 0.0, 1.8, 0.8], 1.0)
        c = render(world.client, iso, 160, 120)
        assert np.abs(a.astype(int) - c).mean() > 1
    with pytest.raises(MmrfError, match="no target"):
        render(0, CAMERAS["iso"], 160, 120)


def test_a_view_from_an_eye_to_a_target_is_the_view_matrix_pybullet_builds_from_them() -> None:
    rng = np.random.default_rng(0)
    p = bullet()
    for _ in range(50):
        eye = rng.uniform([-1.5, -1.5, 0.2], [1.5, 1.5, 1.5])
        target = rng.uniform([0.2, -0.4, 0.0], [0.7, 0.4, 0.2])
        view = looking(eye, target)
        built = p.computeViewMatrixFromYawPitchRoll(
            view.target, view.distance, view.yaw, view.pitch, 0.0, 2
        )
        assert np.allclose(built, p.computeViewMatrix(eye, target, (0, 0, 1)), atol=1e-5)


def test_the_sensor_view_is_what_the_state_evaluators_camera_sees() -> None:
    pytest.importorskip("cv2", reason="camera sensing needs opencv-contrib-python-headless")
    assert parse_camera(SENSOR).sensor
    with pytest.raises(UnknownNameError, match="sensor"):
        parse_camera("sensr")
    scenario = load_scenario(SCENARIOS / "camera" / "stack_heavy.yaml")
    spec = scenario.sensing.camera
    with World(scenario, seed=0) as world:
        seen, _ = world.camera.sensor.frame()
        width, height = spec.resolution
        shown = render(world.client, looking(spec.eye, spec.target, spec.fov), width, height)
    same = np.all(np.abs(seen.astype(int) - shown.astype(int)) <= 2, axis=2)
    assert same.mean() > 0.99
