"""Tests of mmrf_cli.validation.camera_view: a camera that cannot read the markers is a
validate warning at the line of sensing.camera, naming the blocks; the threshold is the stored
detection curve's."""

from __future__ import annotations

import json

from conftest import REPO_ROOT
from scenario_text import BASE, PATH, line_of

from mmrf_cli.scenario.loader import parse_scenario
from mmrf_cli.validation.camera_view import (
    MIN_DETECTION,
    MIN_MARKER_PX,
    camera_findings,
    marker_views,
)

CAMERA = "sensing:\n  mode: camera\n  camera: {CAMERA}\n"


def _findings(camera: str):
    text = BASE + CAMERA.replace("{CAMERA}", camera)
    scenario, lines = parse_scenario(text, PATH, with_lines=True)
    return text, camera_findings(PATH, scenario, lines)


def test_the_default_camera_reads_every_marker():
    text = BASE + "sensing: {mode: camera}\n"
    scenario, lines = parse_scenario(text, PATH, with_lines=True)
    assert camera_findings(PATH, scenario, lines) == []
    assert min(v.pixels for v in marker_views(scenario).values()) >= MIN_MARKER_PX


def test_a_camera_too_far_for_its_resolution_is_a_warning_naming_the_blocks():
    camera = "{eye: [2.2, 0.0, 0.5], target: [0.45, 0.0, 0.0], resolution: [640, 480]}"
    text, found = _findings(camera)
    assert [f.code for f in found] == ["camera-resolution"]
    (warning,) = found
    assert warning.severity == "warning"
    assert warning.line == line_of(text, "camera: {eye")
    for block in ("red", "green", "blue", "yellow"):
        assert block in warning.message
    assert "nearer" in warning.message


def test_a_camera_aimed_away_from_a_block_says_it_does_not_see_it():
    camera = "{eye: [0.9, 0.6, 0.6], target: [0.45, 0.5, 0.0], fov: 30}"
    _, found = _findings(camera)
    outside = [f for f in found if f.code == "camera-view"]
    assert outside and "yellow" in outside[0].message


def test_a_second_camera_that_reads_the_markers_answers_for_a_far_first_one():
    far = "{eye: [2.2, 0.0, 0.5], target: [0.45, 0.0, 0.0], resolution: [640, 480]}"
    text = BASE + f"sensing:\n  mode: camera\n  cameras:\n    - {far}\n    - {{}}\n"
    scenario, lines = parse_scenario(text, PATH, with_lines=True)
    assert camera_findings(PATH, scenario, lines) == []


def test_truth_sensing_is_not_judged():
    scenario, lines = parse_scenario(BASE, PATH, with_lines=True)
    assert camera_findings(PATH, scenario, lines) == []


def test_the_threshold_is_where_the_stored_detection_curve_says():
    stored = json.loads((REPO_ROOT / "docs" / "data" / "marker-pixels.json").read_text())
    curve = stored["results"]
    assert curve["min_detection"] == MIN_DETECTION
    assert curve["threshold_px"] == MIN_MARKER_PX
    below = [b for b in curve["bins"] if b["to_px"] is not None and b["to_px"] <= MIN_MARKER_PX]
    assert below and below[-1]["rate"] < MIN_DETECTION  # the bin under it misses markers
