"""``mmrf run --record/--plot/--gui`` and ``mmrf view`` (mmrf_cli.cli.run_media): what a user
gets from the command line, bad values included."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import time

import pytest
from conftest import REPO_ROOT, SCENARIOS
from PIL import Image

STACK = str(SCENARIOS / "stack_none.yaml")


def _mmrf(*args: str, env: dict | None = None, timeout: float = 300) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "mmrf_cli.cli", *args],
        capture_output=True,
        text=True,
        cwd=REPO_ROOT,
        timeout=timeout,
        env=env,
    )


def _refused(run: subprocess.CompletedProcess) -> str:
    assert run.returncode == 2, run.stdout + run.stderr
    assert "Traceback" not in run.stderr and run.stdout == ""
    return run.stderr


def test_record_and_plot_write_a_video_and_a_figure(tmp_path) -> None:
    video, figure = tmp_path / "run.gif", tmp_path / "run.png"
    run = _mmrf(
        "run", STACK, "--clock", "model", "--record", str(video), "--fps", "2",
        "--size", "160x120", "--camera", "top", "--plot", str(figure),
    )  # fmt: skip
    assert run.returncode == 0, run.stderr
    assert f"video: {video} (" in run.stdout and "at 2 fps" in run.stdout
    assert f"figure: {figure}" in run.stdout
    with Image.open(video) as gif:
        assert gif.size == (160, 120) and gif.n_frames > 20
    with Image.open(figure) as png:
        assert png.size[0] > 800


@pytest.mark.parametrize(
    ("args", "says"),
    [
        (["--record", "run.avi"], "a video is .mp4 or .gif, not '.avi'"),
        (["--record", "run.mp4", "--size", "161x120"], "use even numbers"),
        (["--record", "run.mp4", "--size", "big"], "is not WIDTHxHEIGHT"),
        (["--record", "run.mp4", "--camera", "isometric"], "unknown camera 'isometric'"),
        (["--record", "run.mp4", "--camera", "1,2"], "3 numbers (distance,yaw,pitch)"),
    ],
)
def test_bad_media_options_are_refused_before_the_run(tmp_path, args, says) -> None:
    args = [str(tmp_path / a) if a.startswith("run.") else a for a in args]
    err = _refused(_mmrf("run", STACK, *args, timeout=60))
    assert says in err
    assert not list(tmp_path.iterdir())  # nothing was written


def test_view_without_a_display_says_how_to_get_one() -> None:
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    err = _refused(_mmrf("view", STACK, env=env, timeout=60))
    assert "no display for the pybullet window" in err and "xvfb-run" in err


@pytest.mark.skipif(shutil.which("xvfb-run") is None, reason="xvfb-run (Debian's xvfb) missing")
def test_view_runs_in_a_window_on_a_virtual_display_at_the_pace_asked() -> None:
    t0 = time.perf_counter()
    run = subprocess.run(
        ["xvfb-run", "-a", "-s", "-screen 0 1024x768x24",
         sys.executable, "-m", "mmrf_cli.cli", "view", STACK, "--pace", "4"],
        capture_output=True, text=True, cwd=REPO_ROOT, timeout=300,
    )  # fmt: skip
    wall = time.perf_counter() - t0
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    assert "stack_none (mmrf, seed 0): goal reached" in run.stdout
    simulated = float(run.stdout.split("completion time ")[1].split()[0])
    assert wall >= simulated / 4  # paced: never faster than asked
