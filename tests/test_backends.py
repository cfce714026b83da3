"""Where a campaign's episodes run (mmrf_cli.experiments.backends): the choices, and the ray
back-end refused with the install command when Ray is missing."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest
from click.testing import CliRunner
from conftest import REPO_ROOT, SCENARIOS

from mmrf_cli.cli import main
from mmrf_cli.errors import UnknownNameError
from mmrf_cli.experiments.backends import BACKENDS, DEFAULT_BACKEND
from mmrf_cli.experiments.campaign import Campaign, run_campaign

STACK = str(SCENARIOS / "stack_none.yaml")


def test_the_back_ends_are_local_and_ray() -> None:
    assert list(BACKENDS) == ["local", "ray"] and DEFAULT_BACKEND == "local"
    help_text = CliRunner().invoke(main, ["compare", "--help"]).output
    assert "--backend [local|ray]" in help_text and "--address ADDR" in help_text


def test_an_unknown_back_end_names_the_choices(tmp_path) -> None:
    campaign = Campaign(("mmrf",), (SCENARIOS / "stack_none.yaml",), 1, "model")
    with pytest.raises(UnknownNameError, match=r"unknown backend 'slurm'.*local, ray"):
        run_campaign(campaign, tmp_path, backend="slurm")


def test_an_address_without_the_ray_back_end_is_bad_input(tmp_path) -> None:
    run = CliRunner().invoke(
        main, ["compare", "mmrf", "--scenarios", STACK, "--address", "1.2.3.4:6379",
               "--out", str(tmp_path)],
    )  # fmt: skip
    assert run.exit_code == 2 and "--address is for --backend ray" in run.output


def test_without_ray_the_ray_back_end_says_how_to_install_it(tmp_path) -> None:
    # A module named ray that fails to import stands for a machine without the extra.
    (tmp_path / "ray.py").write_text("raise ImportError('no ray here')\n")
    env = {**os.environ, "PYTHONPATH": str(tmp_path)}
    run = subprocess.run(
        [sys.executable, "-m", "mmrf_cli.cli", "compare", "mmrf", "--scenarios", STACK,
         "--trials", "1", "--clock", "model", "--backend", "ray", "--out", str(tmp_path / "o")],
        capture_output=True, text=True, cwd=REPO_ROOT, env=env, timeout=120,
    )  # fmt: skip
    assert run.returncode == 2, run.stdout + run.stderr
    assert "--backend ray needs Ray, which is not installed" in run.stderr
    assert "pip install -e '.[ray]'" in run.stderr
    assert "Traceback" not in run.stderr
