"""Tests of mmrf_cli.core.camera_model: the pinhole camera and a marker's apparent size."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from mmrf_cli.core.camera_model import MARKER_FRACTION, Pinhole, marker_view

TARGET = (0.45, 0.0, 0.0)


def test_the_target_is_the_image_centre_and_up_is_up():
    cam = Pinhole.looking((1.2, 0.3, 0.8), TARGET, 50.0, (640, 480))
    uv, depth = cam.project(np.array([TARGET, (0.45, 0.0, 0.1)]))
    assert uv[0] == pytest.approx([320, 240])
    assert depth[0] == pytest.approx(math.dist((1.2, 0.3, 0.8), TARGET))
    assert uv[1][1] < 240  # higher in the world, higher in the image


def test_a_camera_looking_straight_down_has_an_image():
    cam = Pinhole.looking((0.45, 0.0, 1.35), TARGET, 55.0, (640, 480))
    uv, depth = cam.project(np.array([TARGET]))
    assert uv[0] == pytest.approx([320, 240]) and depth[0] == pytest.approx(1.35)


@given(st.floats(0.4, 3.0), st.floats(0.0, 2 * math.pi))
def test_a_marker_seen_head_on_is_its_side_times_focal_over_distance(d, yaw):
    # Straight above a block, its top marker faces the camera: side * f / depth.
    cam = Pinhole.looking((0.45, 0.0, 0.025 + d), (0.45, 0.0, 0.0), 50.0, (960, 720))
    view = marker_view(cam, (0.45, 0.0, 0.025), yaw, 0.05)
    side = 0.05 * MARKER_FRACTION * cam.focal / (d - 0.025)
    assert view.pixels == pytest.approx(side, rel=0.03)
    assert view.inside


def test_a_covered_top_or_a_block_behind_the_camera_is_not_seen():
    above = Pinhole.looking((0.45, 0.0, 1.0), (0.45, 0.0, 0.0), 50.0, (640, 480))
    assert marker_view(above, (0.45, 0.0, 0.025), 0.0, 0.05, top=False).pixels < 1.0
    behind = Pinhole.looking((1.0, 0.0, 0.5), (2.0, 0.0, 0.5), 50.0, (640, 480))
    assert not marker_view(behind, (0.45, 0.0, 0.025), 0.0, 0.05).inside
