"""The video recorder (mmrf_cli.loop.recorder): frames at their rate, a file that decodes, and a
run it does not change."""

from __future__ import annotations

import itertools
import math

import imageio.v2 as imageio
import numpy as np
import pytest
from conftest import SCENARIOS
from PIL import Image

from mmrf_cli.errors import MmrfError
from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.episode import Episode
from mmrf_cli.loop.recorder import VideoRecorder
from mmrf_cli.scenario import Clock
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.sim.camera import CAMERAS

SIZE = (160, 120)


def _run(name: str, recorder: VideoRecorder | None = None):
    scenario = load_scenario(SCENARIOS / f"{name}.yaml")
    clock = ThinkingClock(Clock.MODEL, 1.0)
    return Episode(scenario, seed=0, clock=clock, watcher=recorder).run()


def _recorder(path, name: str = "stack_none", fps: float = 4.0) -> VideoRecorder:
    scenario = load_scenario(SCENARIOS / f"{name}.yaml")
    camera = CAMERAS["iso"].aimed(scenario.robot.base, scenario.table.center)
    return VideoRecorder(path, scenario, 0, camera, "mmrf", fps=fps, size=SIZE)


def test_an_mp4_has_a_frame_per_period_of_the_run_and_they_differ_as_the_arm_moves(
    tmp_path,
) -> None:
    recorder = _recorder(tmp_path / "run.mp4")
    result = _run("stack_none", recorder)
    progress = []
    path = recorder.finish(lambda done, total: progress.append((done, total)))
    assert result.success
    # Frames at 0, 1/fps, 2/fps, ... up to the end of the run.
    expected = math.floor(result.completion_time * recorder.fps) + 1
    assert abs(recorder.frames - expected) <= 1
    assert progress[-1] == (recorder.frames, recorder.frames)
    reader = imageio.get_reader(path)
    frames = [reader.get_data(k) for k in range(reader.count_frames())]
    assert len(frames) == recorder.frames
    assert reader.get_meta_data()["fps"] == pytest.approx(4.0)
    assert frames[0].shape == (SIZE[1], SIZE[0], 3)
    body = slice(20, SIZE[1] - 20)  # below the caption and above the event bar
    diffs = [np.abs(a[body].astype(int) - b[body]).mean() for a, b in itertools.pairwise(frames)]
    assert sum(d > 0.5 for d in diffs) > len(diffs) / 3  # the picture moves most of the time


def test_a_gif_decodes_with_its_frames(tmp_path) -> None:
    recorder = _recorder(tmp_path / "run.gif", fps=2.0)
    _run("stack_none", recorder)
    path = recorder.finish()
    with Image.open(path) as gif:
        assert gif.n_frames == recorder.frames
        assert gif.info["duration"] == 500
        assert gif.size == SIZE


def test_recording_does_not_change_a_model_clock_run(tmp_path) -> None:
    recorder = _recorder(tmp_path / "run.mp4", "stack_heavy", fps=5.0)
    recorded = _run("stack_heavy", recorder)
    recorder.finish()
    plain = _run("stack_heavy")
    assert recorded.success and plain.success
    assert [e.to_dict() for e in recorded.events] == [e.to_dict() for e in plain.events]
    assert recorded.completion_time == plain.completion_time
    assert recorded.trace == plain.trace


def test_bad_settings_are_refused_before_anything_starts(tmp_path) -> None:
    with pytest.raises(MmrfError, match=r"a video is \.mp4 or \.gif, not '\.avi'"):
        _recorder(tmp_path / "run.avi")
    scenario = load_scenario(SCENARIOS / "stack_none.yaml")
    camera = CAMERAS["iso"].aimed(scenario.robot.base, scenario.table.center)
    with pytest.raises(MmrfError, match="use even numbers"):
        VideoRecorder(tmp_path / "a.mp4", scenario, 0, camera, "mmrf", size=(161, 120))
    with pytest.raises(MmrfError, match="must be > 0 frames per second"):
        VideoRecorder(tmp_path / "a.mp4", scenario, 0, camera, "mmrf", fps=0)


def test_a_recording_without_frames_says_so(tmp_path) -> None:
    recorder = _recorder(tmp_path / "run.mp4")
    with pytest.raises(MmrfError, match="no frame was recorded"):
        recorder.finish()
    assert not (tmp_path / "run.mp4").exists()
