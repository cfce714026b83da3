"""What every ``mmrf`` command shares: the group's help, one error boundary, ``--json -``."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from click.testing import CliRunner
from conftest import REPO_ROOT, SCENARIOS

from mmrf_cli.cli import main

#: Builds ``mmrf --help`` in a fresh Python and prints the modules it then holds, as JSON.
HELP_IMPORTS = """
import contextlib, io, json, sys
from mmrf_cli.cli import main
with contextlib.redirect_stdout(io.StringIO()) as text:
    main.main(["--help"], prog_name="mmrf", standalone_mode=False)
print(json.dumps({"help": text.getvalue(), "modules": sorted(sys.modules)}))
"""


def _mmrf(*args: str, cwd=REPO_ROOT) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "mmrf_cli.cli", *map(str, args)],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=120,
    )


def _bad_input_line(run: subprocess.CompletedProcess) -> str:
    """The one line a run refused for bad input printed: exit 2, nothing on stdout, no
    traceback."""
    assert run.returncode == 2, run.stdout + run.stderr
    assert "Traceback" not in run.stderr and run.stdout == ""
    (line,) = run.stderr.splitlines()
    return line


def test_the_help_lists_the_five_commands():
    result = CliRunner().invoke(main, ["--help"])
    assert result.exit_code == 0
    commands = result.output.split("Commands:\n", 1)[1].split()
    assert {"validate", "plan", "run", "compare", "view"} <= set(commands)


def test_the_help_is_instant_it_imports_no_numpy_pybullet_or_ompl():
    run = subprocess.run(
        [sys.executable, "-c", HELP_IMPORTS], capture_output=True, text=True, check=True, timeout=60
    )
    found = json.loads(run.stdout)
    assert "Commands:" in found["help"]
    loaded = set(found["modules"])
    assert not loaded & {"numpy", "pybullet", "ompl"}


def test_a_scenario_error_prints_its_findings_and_exits_2(tmp_path):
    scene = tmp_path / "scene.yaml"
    missing = tmp_path / "missing.pddl"
    scene.write_text(
        f"name: s\ndomain: {missing}\n"
        "blocks:\n  red: {size: 0.05, color: red, position: [0.5, -0.2]}\n"
        "goal:\n  - on-table red\n"
    )
    line = _bad_input_line(_mmrf("plan", scene))
    assert line.startswith(f"{scene}:2: domain: domain file not found: {missing}")


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["compare", "--scenarios", "nomatch*"], "error: --scenarios 'nomatch*' matches no file"),
        (
            ["validate", "--plan", "p.txt", "pddl/blocks.pddl"],
            "error: --plan needs --problem: a plan is replayed from a problem's init",
        ),
    ],
)
def test_any_other_mmrf_error_prints_error_and_exits_2(args, message):
    assert _bad_input_line(_mmrf(*args)) == message


def test_a_json_file_that_cannot_be_written_exits_2_without_a_traceback(tmp_path):
    target = tmp_path / "no such folder" / "out.json"
    run = _mmrf("validate", "--json", target, "pddl/blocks.pddl")
    assert run.returncode == 2 and "Traceback" not in run.stderr
    assert (
        run.stderr.splitlines()[-1]
        == f"error: --json {target}: cannot write: No such file or directory"
    )


def test_a_folder_for_json_is_a_usage_error_that_names_the_dash(tmp_path):
    result = CliRunner().invoke(
        main, ["plan", str(SCENARIOS / "stack_none.yaml"), "--json", str(tmp_path)]
    )
    assert result.exit_code == 2
    assert "is a directory" in result.output and "use --json - for standard output" in result.output


def test_plan_json_dash_prints_only_the_json_on_stdout_and_the_table_on_stderr():
    run = _mmrf("plan", SCENARIOS / "stack_none.yaml", "--seed", "0", "--json", "-")
    assert run.returncode == 0, run.stderr
    plan = json.loads(run.stdout)
    assert plan["scenario"] == "stack_none" and plan["success"]
    assert "stack_none: nominal plan" in run.stderr and "status: solved" in run.stderr


def test_a_number_of_worker_processes_beyond_reason_is_a_usage_error():
    result = CliRunner().invoke(
        main, ["run", str(SCENARIOS / "stack_none.yaml"), "--workers", "100000"]
    )
    assert result.exit_code == 2 and "100000 is not in the range 0<=x<=64" in result.output


def test_run_on_a_bad_obstacle_prints_its_finding_and_exits_2(tmp_path):
    scene = tmp_path / "scene.yaml"
    scene.write_text(
        "name: s\n"
        "blocks:\n  red: {size: 0.05, color: red, position: [0.5, -0.2]}\n"
        "obstacles:\n  wall: {size: [0.04, 0.5, 0.3], position: [0.52, -0.2]}\n"
        "goal:\n  - on-table red\n"
    )
    line = _bad_input_line(_mmrf("run", scene))
    assert line.startswith(f"{scene}:5: obstacles.wall.position: wall overlaps block red (line 3)")


def test_a_camera_run_says_what_the_camera_saw_and_what_its_misreads_caused(tmp_path):
    pytest.importorskip("cv2", reason="camera sensing needs opencv-contrib-python-headless")
    scene = SCENARIOS / "camera" / "stack_slight.yaml"
    ran = CliRunner().invoke(main, ["run", str(scene), "--clock", "model"])
    assert ran.exit_code == 0, ran.output
    line = next(x for x in ran.output.splitlines() if x.startswith("camera: "))
    assert "frames, pose error" in line and "decisions misread" in line
