"""Tests of mmrf_cli.scenario.yaml_lines as the loader uses it: YAML syntax, keys, types and
ranges, each finding naming its file, line and key."""

from __future__ import annotations

from pathlib import Path

import pytest
from scenario_text import BASE, PATH, check, findings_of, line_of

from mmrf_cli.errors import ScenarioError
from mmrf_cli.scenario.loader import load_scenario, parse_scenario

# -- errors: YAML ---------------------------------------------------------------------------------


def test_yaml_syntax_error_has_file_and_line() -> None:
    text = BASE.replace("  - on blue green\n", "  - on blue green\n  oops: [1, 2\n")
    (f,) = findings_of(text)
    assert f.code == "yaml-syntax" and f.path == PATH
    assert f.line == line_of(text, "oops") + 1 or f.line == line_of(text, "oops")
    assert str(f).startswith(f"{PATH}:{f.line}:") and "YAML syntax error" in f.message


def test_tab_indentation_says_use_spaces() -> None:
    (f,) = findings_of("blocks:\n\ta: {position: [0.5, 0]}\n")
    assert (f.line, f.code) == (2, "yaml-syntax") and "spaces, not tabs" in f.message


def test_duplicate_key_is_an_error() -> None:
    f = check(
        "  blue:   {",
        "  red: {position: [0.7, 0.0]}\n  blue:   {",
        "blocks.red",
        "duplicate key 'red' (first at line 3)",
    )
    assert f.code == "duplicate-key"


def test_unreadable_file(tmp_path: Path) -> None:
    for path in (tmp_path / "missing.yaml", tmp_path):
        with pytest.raises(ScenarioError) as info:
            load_scenario(path)
        (f,) = info.value.findings
        assert (f.path, f.line, f.code) == (path, 0, "unreadable")
        assert "cannot read" in f.message


def test_empty_file_and_wrong_root() -> None:
    (f,) = findings_of("# nothing\n")
    assert f.code == "empty" and "'blocks' and 'goal'" in f.message
    (f,) = findings_of("- a\n- b\n")
    assert (f.line, f.code) == (1, "type") and "a mapping of scenario keys" in f.message


# -- errors: keys and types -----------------------------------------------------------------------


@pytest.mark.parametrize(
    ("old", "new", "key", "hint", "missing"),
    [
        ("name: base", "nmae: base", "nmae", "'name'", 0),
        ("goal:", "gaol:", "gaol", "'goal'", 1),
        ("color: red,", "colour: red,", "blocks.red.colour", "'color'", 0),
        (
            "size: [0.20, 0.20]}\n  right",
            "sise: [0.20, 0.20]}\n  right",
            "regions.left.sise",
            "'size'",
            1,
        ),
        ("when: {before:", "wen: {before:", "interference[0].wen", "'when'", 1),
        ("{before: pick", "{befor: pick", "interference[0].when.befor", "'before'", 0),
        ("by: [0.04", "bye: [0.04", "interference[0].do.bye", "'by'", 1),
        ("name: base", "name: base\nlimits: {tme: 3}", "limits.tme", "'time'", 0),
        ("name: base", "name: base\nrobot: {mdoel: panda}", "robot.mdoel", "'model'", 0),
        (
            "name: base",
            "name: base\nsensing: {position_nois: 0.1}",
            "sensing.position_nois",
            "'position_noise'",
            0,
        ),
        ("name: base", "name: base\ntable: {centre: [0, 0]}", "table.centre", "'center'", 0),
    ],
)
def test_unknown_key_says_did_you_mean(
    old: str, new: str, key: str, hint: str, missing: int
) -> None:
    text = BASE.replace(old, new)
    findings = findings_of(text)
    (f,) = [f for f in findings if f.code == "unknown-key"]
    assert f.key == key and f"did you mean {hint}?" in f.message and "(valid: " in f.message
    assert f.line == line_of(text, key.rsplit(".", 1)[-1].split("]")[-1] + ":")
    # A misspelt required key also leaves that key missing; nothing else is reported.
    assert [g.code for g in findings if g is not f] == ["missing-key"] * missing


def test_position_with_three_numbers() -> None:
    f = check(
        "position: [0.60,  0.15]",
        "position: [0.60, 0.15, 0.1]",
        "blocks.blue.position",
        "expected [x, y], got 3 numbers",
    )
    assert str(f) == "scenarios/x.yaml:5: blocks.blue.position: expected [x, y], got 3 numbers"


def test_number_where_a_text_is() -> None:
    check(
        "position: [0.60,  0.15]",
        "position: [0.60, high]",
        "blocks.blue.position[1]",
        "expected a number, got the text 'high'",
    )


@pytest.mark.parametrize(
    ("old", "new", "key", "valid"),
    [
        ("{size: 0.05, color: blue,", "{size: -0.05, color: blue,", "blocks.blue.size", "> 0"),
        (
            "{size: 0.05, color: blue,",
            "{size: 0.05, mass: 0, color: blue,",
            "blocks.blue.mass",
            "> 0",
        ),
        ("name: base", "name: base\nrobot: {speed: 1.5}", "robot.speed", "in [0.01, 1]"),
        ("name: base", "name: base\nrobot: {speed: 0}", "robot.speed", "in [0.01, 1]"),
        ("name: base", "name: base\nlimits: {time: 0}", "limits.time", "> 0"),
        (
            "name: base",
            "name: base\nlimits: {planner_patience: -1}",
            "limits.planner_patience",
            "> 0",
        ),
        (
            "name: base",
            "name: base\nsensing: {position_noise: -0.1}",
            "sensing.position_noise",
            ">= 0",
        ),
        ("name: base", "name: base\ncompute_scale: 0", "compute_scale", "in [0.001, 10000]"),
        ("name: base", "name: base\nlayout_jitter: -0.01", "layout_jitter", ">= 0"),
        ("name: base", "name: base\nseed: -1", "seed", "whole number >= 0"),
        ("name: base", "name: base\nseed: 1.5", "seed", "whole number >= 0"),
        ("name: base", "name: base\nseed: true", "seed", "whole number >= 0"),
        ("name: base", "name: base\ntable: {size: [1.2, 0]}", "table.size[1]", "> 0"),
        (
            "size: [0.20, 0.20]}\n  right",
            "size: [0.20, -0.2]}\n  right",
            "regions.left.size[1]",
            "> 0",
        ),
        (
            "by: [0.04, 0.03]",
            "by: [0.04, 0.03, 0.1, 2]",
            "interference[0].do.by",
            "[dx, dy] or [dx, dy, dyaw]",
        ),
        ("{before: pick blue}", "{at: -1}", "interference[0].when.at", ">= 0"),
        ("{size: 0.05, color: blue,", "{size: .inf, color: blue,", "blocks.blue.size", "> 0"),
    ],
)
def test_number_out_of_range_says_what_is_valid(old: str, new: str, key: str, valid: str) -> None:
    f = check(old, new, key, valid)
    assert f.message.startswith("expected ")


def test_unknown_colour_and_bad_rgb() -> None:
    check("color: blue,", "color: bleu,", "blocks.blue.color", "did you mean 'blue'?", "magenta")
    check("color: blue,", "color: [0.1, 0.2, 2],", "blocks.blue.color[2]", "in [0, 1]")
    check("color: blue,", "color: [0.1, 0.2],", "blocks.blue.color", "[r, g, b] / [r, g, b, a]")
    s = parse_scenario(BASE.replace("color: blue,", "color: [0.1, 0.2, 0.3],"))
    assert s.block("blue").color == (0.1, 0.2, 0.3, 1.0)


def test_robot_model_must_be_known() -> None:
    check("name: base", "name: base\nrobot: {model: ur5}", "robot.model", "(valid: panda)")


def test_clock_must_be_measured_or_model() -> None:
    check("name: base", "name: base\nclock: wall", "clock", "(valid: measured, model)")


def test_bad_and_reserved_names() -> None:
    check("  yellow: {", "  Yellow: {", "blocks.Yellow", "lower-case letters")
    check("  yellow: {", "  table: {", "blocks.table", "reserved", line=None)


def test_block_and_region_need_different_names() -> None:
    check("  right: {", "  blue: {", "regions.blue", "already the name of a block (line 5)")
