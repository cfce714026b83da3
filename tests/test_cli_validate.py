"""``mmrf validate`` on the command line: output format, exit codes, JSON, garbage input."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys

import pytest
from click.testing import CliRunner
from conftest import DATA, PDDL_DIR, REPO_ROOT

from mmrf_cli.cli import main

BLOCKS = DATA / "pddl" / "mmrf_blocks.pddl"
STACK = DATA / "pddl" / "mmrf_blocks_stack.pddl"


def _line_of(text: str, needle: str) -> int:
    return 1 + next(i for i, line in enumerate(text.splitlines()) if needle in line)


def _run(*args: str):
    return CliRunner().invoke(main, ["validate", *map(str, args)])


def test_a_valid_domain_exits_0_with_summary_and_readiness():
    result = _run(BLOCKS)
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert lines[-1] == f"{BLOCKS}: valid"
    assert f"{BLOCKS}: MMRF readiness:" in lines and "  MMRF-ready" in lines


def test_an_invalid_domain_exits_1_with_path_line_column_severity(tmp_path):
    bad = tmp_path / "bad.pddl"
    bad.write_text(BLOCKS.read_text().replace("(holding ?b) (not (hand-empty))", "(holdin ?b)"))
    result = _run(bad)
    assert result.exit_code == 1
    first = result.output.splitlines()[0]
    assert (
        first.startswith(f"{bad}:{_line_of(bad.read_text(), '(holdin ?b)')}:")
        and ": error: action pick: undefined predicate" in first
    )
    assert result.output.splitlines()[-1] == f"{bad}: invalid (1 error)"


def test_warnings_keep_a_file_valid(tmp_path):
    lax = tmp_path / "lax.pddl"
    lax.write_text(BLOCKS.read_text().replace(":equality", ""))
    result = _run(lax)
    assert result.exit_code == 0
    assert (
        f"{lax}:{_line_of(lax.read_text(), '(= ?b ?to)')}:" in result.output
        and ": warning: uses equality" in result.output
    )
    assert result.output.splitlines()[-1] == f"{lax}: valid (1 warning)"


def test_folder_input_pairs_problems_and_counts_files(tmp_path):
    shutil.copy(BLOCKS, tmp_path / "domain.pddl")
    shutil.copy(STACK, tmp_path / "instance-1.pddl")
    (tmp_path / "sub").mkdir()
    (tmp_path / "sub" / "x.yml").write_text("name: [unclosed\n")
    result = _run(tmp_path)
    assert result.exit_code == 1
    lines = result.output.splitlines()
    assert f"{tmp_path / 'instance-1.pddl'}: valid" in lines
    assert lines[-1] == "3 files: 2 valid, 1 invalid"


def test_json_lists_every_file_with_its_findings(tmp_path):
    bad = tmp_path / "bad.pddl"
    bad.write_text("(define (domain d)\n  (:action a :effect (p)))\n")
    result = _run("--json", "-", BLOCKS, bad)
    assert result.exit_code == 1
    data = json.loads(result.output)
    assert data["valid"] is False
    good, broken = data["files"]
    assert (good["kind"], good["valid"], broken["valid"]) == ("domain", True, False)
    (finding,) = [f for f in broken["findings"] if f["severity"] == "error"]
    assert finding == {
        "path": str(bad),
        "line": 2,
        "column": 22,
        "key": "action a",
        "severity": "error",
        "code": "undefined-predicate",
        "message": "undefined predicate 'p'",
    }


def test_json_to_a_file_is_what_json_dash_prints(tmp_path):
    bad = tmp_path / "bad.pddl"
    bad.write_text("(define (domain d)\n  (:action a :effect (p)))\n")
    printed = _run("--json", "-", BLOCKS, bad)
    out = tmp_path / "out.json"
    written = _run("--json", out, BLOCKS, bad)
    assert written.exit_code == printed.exit_code == 1
    assert out.read_text() == printed.stdout.rstrip("\n")
    assert json.loads(out.read_text()) == json.loads(printed.stdout)
    assert written.stdout.splitlines()[-1] == "2 files: 1 valid, 1 invalid"  # the text report


@pytest.mark.parametrize("which", ["an input", "another pddl file"])
def test_json_never_overwrites_a_domain(tmp_path, which):
    domain = tmp_path / "domain.pddl"
    shutil.copy(BLOCKS, domain)
    other = tmp_path / "other.pddl"
    shutil.copy(STACK, other)
    target, inputs = (domain, [domain]) if which == "an input" else (other, [domain])
    before = target.read_bytes()
    result = _run("--json", target, *inputs)
    assert result.exit_code == 2
    assert "use --json - for standard output" in result.output
    assert result.exception is None or isinstance(result.exception, SystemExit)
    assert target.read_bytes() == before


def test_problem_and_plan_replay(tmp_path):
    plan = tmp_path / "sas_plan"
    plan.write_text("(move_free green)\n(pick green)\n(move_hold green red)\n")
    result = _run(BLOCKS, "--problem", STACK, "--plan", plan)
    assert result.exit_code == 1
    assert (
        f"{plan}:3: error: the plan ends after 3 steps without reaching the goal" in result.output
    )
    plan.write_text(plan.read_text() + "(place green red)\n")
    assert _run(BLOCKS, "--problem", STACK, "--plan", plan).exit_code == 0


def test_strict_mmrf_readiness_turns_notes_into_errors(ipc_corpus):
    domain = ipc_corpus / "ipc-2000" / "blocks-strips-typed" / "domain.pddl"
    relaxed = _run(domain)
    assert relaxed.exit_code == 0
    assert "note:" not in relaxed.output and "not MMRF-ready" in relaxed.output
    strict = _run("--mmrf", domain)
    assert strict.exit_code == 1
    assert ": error: action stack: maps to no MMRF subtask type" in strict.output


def test_scenario_files(tmp_path):
    scene = tmp_path / "scene.yaml"
    body = (
        f"name: s\ndomain: {BLOCKS}\n"
        "blocks:\n  red: {size: 0.05, color: red, position: [0.5, -0.2]}\n"
        "  green: {size: 0.05, color: green, position: [0.4, 0.15]}\n"
        "goal:\n  - on green red\n"
    )
    scene.write_text(body)
    assert _run(scene).exit_code == 0
    scene.write_text(body.replace("on green red", "on green purple"))
    result = _run(scene)
    assert result.exit_code == 1 and f"{scene}:7:" in result.output


@pytest.mark.parametrize(
    ("setup", "message"),
    [
        (lambda p: p / "missing.pddl", "no such file or directory"),
        (lambda p: _write(p / "empty.pddl", b""), "empty file"),
        (lambda p: _write(p / "blob.pddl", bytes(range(256)) * 4), "not a text file"),
        (lambda p: _mkdir(p / "nothing"), "no *.pddl, *.yaml or *.yml files in this folder"),
    ],
)
def test_unreadable_input_exits_2_with_a_clear_message(tmp_path, setup, message):
    target = setup(tmp_path)
    result = _run(target)
    assert result.exit_code == 2
    assert f"{target}: error: {message}" in result.output
    assert result.exception is None or isinstance(result.exception, SystemExit)


def _write(path, data: bytes):
    path.write_bytes(data)
    return path


def _mkdir(path):
    path.mkdir()
    (path / "readme.txt").write_text("no pddl here")
    return path


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--plan", "p.txt", str(BLOCKS)], "--plan needs --problem"),
        (["--problem", str(STACK), str(BLOCKS), str(BLOCKS)], "exactly one domain FILE"),
        ([], "Missing argument"),
    ],
)
def test_usage_errors_exit_2(args, message):
    result = _run(*args)
    assert result.exit_code == 2 and message in result.output


def test_garbage_never_gives_a_traceback(tmp_path):
    (tmp_path / "a.pddl").write_bytes(os.urandom(2000).replace(b"\0", b"x"))
    (tmp_path / "b.pddl").write_text("(define (domain" + ")" * 50 + "(" * 50)
    (tmp_path / "c.yaml").write_bytes(b"\xff\xfe: [")
    run = subprocess.run(
        [sys.executable, "-m", "mmrf_cli.cli", "validate", str(tmp_path)],
        capture_output=True,
        text=True,
        cwd=REPO_ROOT,
        timeout=60,
    )
    assert run.returncode in (1, 2)
    assert "Traceback" not in run.stderr + run.stdout
    assert f"{tmp_path / 'b.pddl'}:1:" in run.stdout


SCENE = (
    "name: s\n"
    "blocks:\n"
    "  red: {size: 0.05, color: red, position: [0.5, -0.2]}\n"
    "  green: {size: 0.05, color: green, position: [0.4, 0.15]}\n"
    "goal:\n"
    "  - on green red\n"
)


@pytest.mark.parametrize(
    ("tagged", "tag"),
    [
        ("name: !!python/object/apply:os.system ['true']", "!!python/object/apply:os.system"),
        ("name: s\ndescription: !!set {a, b}", "!!set"),
        ("name: !!binary aGVsbG8=", "!!binary"),
        ("name: !foo s", "!foo"),
    ],
)
def test_a_tagged_scenario_is_refused_by_validate_and_run(tmp_path, tagged, tag):
    scene = tmp_path / "scene.yaml"
    scene.write_text(SCENE.replace("name: s", tagged))
    line, text = _line_of(scene.read_text(), tag), scene.read_text()
    column = text.splitlines()[line - 1].index(tag) + 1
    where = f"{scene}:{line}:{column}:"

    checked = _run(scene)
    assert checked.exit_code == 1, checked.output
    assert (
        f"{where} error:" in checked.output and f"YAML tag {tag} is not allowed" in checked.output
    )
    assert "delete the tag and write the plain value" in checked.output

    ran = CliRunner().invoke(main, ["run", str(scene)])
    assert ran.exit_code == 2, ran.output
    assert ran.exception is None or isinstance(ran.exception, SystemExit)
    assert "Traceback" not in ran.output
    assert any(ln.startswith(where) and tag in ln for ln in ran.stderr.splitlines())


def test_an_event_after_the_time_limit_is_refused_by_validate_and_run(tmp_path):
    scene = tmp_path / "scene.yaml"
    scene.write_text(
        SCENE
        + "interference:\n  - when: {at: 301.06}\n    do: {restore: red}\nlimits: {time: 300}\n"
    )
    where = f"{scene}:{_line_of(scene.read_text(), 'at: 301.06')}:"
    checked = _run(scene)
    assert checked.exit_code == 1 and f"{where} error: interference[0].when.at:" in checked.output
    assert "301.06 s can never happen" in checked.output and "limits.time = 300 s" in checked.output
    ran = CliRunner().invoke(main, ["run", str(scene)])
    assert ran.exit_code == 2 and ran.stderr.startswith(where)


@pytest.mark.parametrize(
    ("value", "says"),
    [
        (".nan", "got nan (not a number)"),
        (".inf", "got a number too large to use"),
        ("1e308", "got 1e+308"),
        ("1" + "0" * 5000, "too large"),
        ("'0.05'", "got the text '0.05'"),
        ("[0.05]", "got 1 number"),
        ("{a: 1}", "got a mapping"),
    ],
)
def test_hostile_numbers_are_findings_of_validate_and_run(tmp_path, value, says):
    scene = tmp_path / "scene.yaml"
    scene.write_text(SCENE.replace("size: 0.05, color: red", f"size: {value}, color: red"))
    checked = _run(scene)
    assert checked.exit_code == 1, checked.output
    first = checked.output.splitlines()[0]
    assert first.startswith(f"{scene}:3: error: blocks.red.size: expected a number in [0.005, 0.5]")
    assert says in first
    ran = CliRunner().invoke(main, ["run", str(scene)])
    assert ran.exit_code == 2 and "Traceback" not in ran.output


def test_cr_only_line_endings_are_line_breaks(tmp_path):
    # old Mac files: a lone carriage return ends a line, comments included
    domain = tmp_path / "mac.pddl"
    domain.write_bytes(BLOCKS.read_bytes().replace(b"\r\n", b"\n").replace(b"\n", b"\r"))
    assert b"\n" not in domain.read_bytes() and b";" in domain.read_bytes()
    result = _run(domain)
    assert result.exit_code == 0, result.output
    assert result.output.splitlines()[-1] == f"{domain}: valid"

    text = BLOCKS.read_text().replace("(holding ?b) (not (hand-empty))", "(holdin ?b)")
    domain.write_bytes(text.replace("\n", "\r").encode())
    result = _run(domain)
    assert result.exit_code == 1
    assert result.output.startswith(f"{domain}:{_line_of(text, '(holdin ?b)')}:")
    assert "undefined predicate" in result.output.splitlines()[0]


def test_a_custom_domain_with_an_action_of_no_known_type_is_reported_at_its_line(tmp_path):
    text = (PDDL_DIR / "push_blocks.pddl").read_text().replace("(:action push", "(:action shove")
    domain = tmp_path / "shove.pddl"
    domain.write_text(text)
    line = text[: text.index("(:action shove")].count("\n") + 1
    result = _run("--mmrf", domain)
    assert result.exit_code == 1
    assert f"{domain}:{line}:3: error: action shove: maps to no MMRF subtask type" in result.output
    assert "move_free, pick, move_hold, place, push" in result.output
    assert "subtask types without an action: push" in result.output
    ready = _run("--mmrf", PDDL_DIR / "push_blocks.pddl")
    assert ready.exit_code == 0 and "actions mapped to subtask types: 7/7" in ready.output


BEYOND = """\
name: beyond
blocks:
  red:   {size: 0.05, color: red,   position: [0.45, -0.20]}
  green: {size: 0.05, color: green, position: [0.45, 0.10]}
  blue:  {size: 0.05, color: blue,  position: [0.93, 0.30]}
regions:
  ok: {center: [0.40, 0.35], size: [0.20, 0.20]}
  far: {center: [0.78, -0.33], size: [0.10, 0.10]}
goal: [in red far, in green far, on blue red]
"""


def test_validate_warns_at_their_lines_of_a_region_and_a_block_the_arm_cannot_serve(tmp_path):
    scene = tmp_path / "beyond.yaml"
    scene.write_text(BEYOND)
    out = _run(scene)
    assert out.exit_code == 0, out.output  # valid: a warning, not an error
    far = _line_of(BEYOND, "far:")
    assert f"beyond.yaml:{far}: warning: regions.far: region far holds at most 1 of the 2 " \
           "blocks the goal puts in it" in out.output
    blue = _line_of(BEYOND, "blue:")
    assert f"beyond.yaml:{blue}: warning: blocks.blue: block blue stands 0.98 m from the " \
           "robot base" in out.output
    assert "ok" not in out.output.split("regions.far")[0].split("warning:")[-1]
    # the same scene without what is out of reach: no warning
    fine = BEYOND.replace("[0.93, 0.30]", "[0.60, 0.30]").replace("in green far, ", "")
    scene.write_text(fine)
    again = _run(scene)
    assert again.exit_code == 0 and "warning" not in again.output, again.output
