"""One campaign per results folder (mmrf_cli.experiments.folder_lock)."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest
from conftest import REPO_ROOT, SCENARIOS

from mmrf_cli.errors import MmrfError
from mmrf_cli.experiments.folder_lock import LOCK_FILE, folder_lock


def test_a_second_campaign_on_a_folder_in_use_is_refused(tmp_path) -> None:
    with folder_lock(tmp_path):
        assert (tmp_path / LOCK_FILE).read_text() == str(os.getpid())
        run = subprocess.run(
            [sys.executable, "-m", "mmrf_cli.cli", "compare", "mmrf", "--scenarios",
             str(SCENARIOS / "stack_none.yaml"), "--trials", "1", "--out", str(tmp_path)],
            capture_output=True, text=True, cwd=REPO_ROOT, timeout=120,
        )  # fmt: skip
        assert run.returncode == 2, run.stdout + run.stderr
        assert f"is in use: a campaign (pid {os.getpid()})" in run.stderr
        assert "Traceback" not in run.stderr
        assert not (tmp_path / "episodes.jsonl").exists()  # nothing interleaved
    with folder_lock(tmp_path):  # released at the end of the block
        pass


def test_the_lock_is_held_within_one_process_too(tmp_path) -> None:
    with folder_lock(tmp_path), pytest.raises(MmrfError, match="is in use"), folder_lock(tmp_path):
        pass
