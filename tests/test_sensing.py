"""The ``sensing:`` section (mmrf_cli.scenario.sensing): truth by default, the camera opt-in,
every bad value named with its line."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest
from conftest import REPO_ROOT, SCENARIOS

from mmrf_cli.errors import ScenarioError
from mmrf_cli.scenario.dump import dump_scenario
from mmrf_cli.scenario.loader import load_scenario, parse_scenario
from mmrf_cli.scenario.sensing import CameraSpec, SensingMode

BASE = (SCENARIOS / "stack_none.yaml").read_text()


def _with(sensing: str):
    text = "\n".join(line for line in BASE.splitlines() if not line.startswith("sensing"))
    return parse_scenario(text + "\n" + sensing + "\n", "s.yaml")


def test_truth_is_the_default_and_the_camera_is_opt_in() -> None:
    assert load_scenario(SCENARIOS / "stack_none.yaml").sensing.mode is SensingMode.TRUTH
    s = _with("sensing: {mode: camera, camera: {rate: 2, resolution: [640, 480]}}").sensing
    assert s.mode is SensingMode.CAMERA
    assert s.camera == CameraSpec(rate=2.0, resolution=(640, 480))
    assert load_scenario(SCENARIOS / "camera" / "stack_heavy.yaml").sensing.mode.value == "camera"


@pytest.mark.parametrize(
    ("sensing", "says"),
    [
        ("sensing: {mode: cameras}", "unknown mode 'cameras'; did you mean 'camera'?"),
        ("sensing: {mode: camera, camera: {fps: 5}}", "unknown key 'fps'"),
        ("sensing: {camera: {resolution: [10, 10]}}", "sensing.camera.resolution[0]"),
        (
            "sensing: {camera: {rate: 0}}",
            "sensing.camera.rate: expected a number in (0, 60], got 0",
        ),
        ("sensing: {camera: {eye: [1, 0, 1], target: [1, 0, 1]}}", "looks at its own eye"),
        ("sensing: {cameras: []}", "sensing.cameras: expected a list of 1 to 4 cameras"),
        ("sensing: {cameras: [{rate: 2}], camera: {rate: 2}}", "not both"),
        ("sensing: {cameras: [{}, {fov: 0}]}", "sensing.cameras[1].fov"),
    ],
)
def test_bad_sensing_values_are_named_with_their_line(sensing: str, says: str) -> None:
    with pytest.raises(ScenarioError) as error:
        _with(sensing)
    text = str(error.value)
    assert says in text and "s.yaml:" in text


@pytest.mark.parametrize("sensing", [
    "sensing: {mode: camera, camera: {eye: [1.1, 0.1, 0.8], depth_noise: 0.002}}",
    "sensing: {mode: camera, cameras: [{eye: [0.45, 0, 1.3], target: [0.45, 0, 0]}, {rate: 2}]}",
])
def test_the_sensing_section_round_trips_through_yaml(sensing: str) -> None:
    s = _with(sensing)
    again = parse_scenario(dump_scenario(s), "again.yaml")
    assert again.sensing == s.sensing


def test_several_cameras_are_listed_the_first_first() -> None:
    s = _with("sensing: {mode: camera, cameras: [{eye: [0.45, 0, 1.3], target: [0.45, 0, 0]}, "
              "{fov: 60}]}").sensing  # fmt: skip
    assert [c.eye for c in s.cameras] == [(0.45, 0.0, 1.3), CameraSpec.eye]
    assert s.camera == s.cameras[0] and s.cameras[1].fov == 60.0


def test_without_opencv_a_camera_scenario_says_how_to_install_it(tmp_path) -> None:
    (tmp_path / "cv2.py").write_text("raise ImportError('no OpenCV here')\n")
    scenario = str(SCENARIOS / "camera" / "stack_heavy.yaml")
    run = subprocess.run(
        [sys.executable, "-m", "mmrf_cli.cli", "run", scenario, "--clock", "model"],
        capture_output=True, text=True, cwd=REPO_ROOT, timeout=120,
        env={**os.environ, "PYTHONPATH": str(tmp_path)},
    )  # fmt: skip
    assert run.returncode == 2, run.stdout + run.stderr
    assert "sensing.mode camera needs OpenCV" in run.stderr
    assert "pip install -e '.[camera]'" in run.stderr and "Traceback" not in run.stderr


def test_a_camera_that_sees_no_block_stops_the_run_at_the_sensing_line(tmp_path) -> None:
    pytest.importorskip("cv2", reason="camera sensing needs opencv-contrib-python-headless")
    text = (SCENARIOS / "camera" / "stack_heavy.yaml").read_text()
    blind = "sensing:\n  mode: camera\n  camera: {eye: [0.4, 0.0, 0.5], target: [-1.0, 0.0, 0.8]}\n"
    scene = tmp_path / "blind.yaml"
    scene.write_text(text.replace("sensing: {mode: camera}\n", blind))
    line = (
        scene.read_text()
        .splitlines()
        .index("  camera: {eye: [0.4, 0.0, 0.5], target: [-1.0, 0.0, 0.8]}")
        + 1
    )
    run = subprocess.run(
        [sys.executable, "-m", "mmrf_cli.cli", "run", str(scene), "--clock", "model"],
        capture_output=True, text=True, cwd=REPO_ROOT, timeout=120,
    )  # fmt: skip
    assert run.returncode == 2, run.stdout + run.stderr
    assert f"blind.yaml:{line}: sensing.camera: the camera at [0.4, 0.0, 0.5]" in run.stderr
    assert "has not seen red" in run.stderr and "Traceback" not in run.stderr
