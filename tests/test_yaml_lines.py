"""Tests of mmrf_cli.scenario.yaml_lines as the loader uses it: YAML syntax, keys, types and
ranges, each finding naming its file, line and key."""

from __future__ import annotations

import math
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


def test_a_byte_that_is_not_utf8_is_named_at_its_line_and_column(tmp_path: Path) -> None:
    path = tmp_path / "latin1.yaml"
    path.write_bytes(
        BASE.replace("name: base", "name: base\ndescription: caf\xe9").encode("latin-1")
    )
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    (f,) = info.value.findings
    assert (f.path, f.line, f.column, f.code) == (path, 2, 17, "encoding")
    assert "byte 0xE9 is not UTF-8" in f.message and "save the file as UTF-8" in f.message


def test_a_file_with_cr_only_line_endings_loads_as_written(tmp_path: Path) -> None:
    path = tmp_path / "mac.yaml"
    path.write_bytes(BASE.replace("\n", "\r").encode())
    scenario, lines = load_scenario(path, with_lines=True)
    assert scenario == parse_scenario(BASE, path)
    assert lines["goal[1]"] == line_of(BASE, "on blue green")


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
        "expected a number in [-10, 10], got the text 'high'",
    )


@pytest.mark.parametrize(
    ("old", "new", "key", "valid"),
    [
        (
            "{size: 0.05, color: blue,",
            "{size: -0.05, color: blue,",
            "blocks.blue.size",
            "in [0.005, 0.5]",
        ),
        (
            "{size: 0.05, color: blue,",
            "{size: 0.05, mass: 0, color: blue,",
            "blocks.blue.mass",
            "in [0.001, 100]",
        ),
        ("name: base", "name: base\nrobot: {speed: 1.5}", "robot.speed", "in [0.01, 1]"),
        ("name: base", "name: base\nrobot: {speed: 0}", "robot.speed", "in [0.01, 1]"),
        ("name: base", "name: base\nlimits: {time: 0}", "limits.time", "in (0, 3600]"),
        (
            "name: base",
            "name: base\nlimits: {planner_patience: -1}",
            "limits.planner_patience",
            "in (0, 3600]",
        ),
        (
            "name: base",
            "name: base\nsensing: {position_noise: -0.1}",
            "sensing.position_noise",
            "in [0, 0.05]",
        ),
        ("name: base", "name: base\ncompute_scale: 0", "compute_scale", "in [0.001, 10000]"),
        ("name: base", "name: base\nlayout_jitter: -0.01", "layout_jitter", "in [0, 0.05]"),
        ("name: base", "name: base\nseed: -1", "seed", "whole number in [0, 4294967295]"),
        ("name: base", "name: base\nseed: 1.5", "seed", "whole number in [0, 4294967295]"),
        ("name: base", "name: base\nseed: true", "seed", "whole number in [0, 4294967295]"),
        ("name: base", "name: base\ntable: {size: [1.2, 0]}", "table.size[1]", "in (0, 10]"),
        (
            "size: [0.20, 0.20]}\n  right",
            "size: [0.20, -0.2]}\n  right",
            "regions.left.size[1]",
            "in (0, 10]",
        ),
        (
            "by: [0.04, 0.03]",
            "by: [0.04, 0.03, 0.1, 2]",
            "interference[0].do.by",
            "[dx, dy] or [dx, dy, dyaw]",
        ),
        ("{before: pick blue}", "{at: -1}", "interference[0].when.at", "in [0, 3600]"),
        ("{size: 0.05, color: blue,", "{size: .inf, color: blue,", "blocks.blue.size", "too large"),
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


# -- tags and the YAML 1.2 scalars ----------------------------------------------------------------


@pytest.mark.parametrize(
    ("old", "new", "tag", "key"),
    [
        ("name: base", "name: !!python/object:os.system {}", "!!python/object:os.system", "name"),
        (
            "name: base",
            "name: !!python/object/apply:os.system [ls]",
            "!!python/object/apply",
            "name",
        ),
        ("name: base", "name: base\ndescription: !!set {a, b}", "!!set", "description"),
        ("name: base", "name: !!binary YmFzZQ==", "!!binary", "name"),
        ("name: base", "name: !foo base", "!foo", "name"),
        ("name: base", "name: !!str base", "!!str", "name"),
        ("name: base", "name: ! base", "!", "name"),
        ("goal:\n", "goal: !!seq\n", "!!seq", "goal"),
        ("  - on green red", "  - !!str on green red", "!!str", "goal[0]"),
        ("name: base", "!!str name: base", "!!str", "name"),
    ],
)
def test_every_tag_is_refused_where_it_is_written(old: str, new: str, tag: str, key: str) -> None:
    text = BASE.replace(old, new)
    tagged = [f for f in findings_of(text) if f.code == "yaml-tag"]
    assert len(tagged) == 1, tagged
    (f,) = tagged
    line = line_of(text, new.splitlines()[-1])
    assert (f.key, f.line, f.column) == (key, line, text.splitlines()[line - 1].index(tag) + 1)
    assert str(f).startswith(f"{PATH}:{line}:{f.column}: {key}: YAML tag {tag}")
    assert "delete the tag and write the plain value" in f.message


def test_a_tagged_value_is_read_as_written_without_its_tag() -> None:
    # the tag is the only problem: the plain value is a good name, a good block
    (f,) = findings_of(BASE.replace("name: base", "name: !!binary YmFzZQ=="))
    assert f.code == "yaml-tag"
    text = BASE.replace("  red:    {", "  red:    !!python/object:x {")
    (f,) = findings_of(text)
    assert (f.key, f.code) == ("blocks.red", "yaml-tag")


def test_an_alias_of_a_tagged_anchor_repeats_no_finding() -> None:
    text = BASE.replace("name: base", "name: &n !!str base\ndescription: *n")
    assert [f.code for f in findings_of(text)] == ["yaml-tag"]


def test_a_tag_on_a_merge_source_is_refused_too() -> None:
    text = BASE.replace(
        "  red:    {size: 0.05, color: red,    position: [0.50, -0.20]}",
        "  red:\n    <<: !!map {size: 0.05, color: red}\n    position: [0.50, -0.20]",
    )
    (f,) = findings_of(text)
    assert (f.code, f.line) == ("yaml-tag", line_of(text, "!!map"))


@pytest.mark.parametrize(
    ("written", "read"),
    [
        ("010", 10),
        ("0o17", 15),
        ("0x1F", 31),
        ("+7", 7),
        ("-0", 0),
        ("1:20", "1:20"),
        ("0b1", "0b1"),
        ("1_000", "1_000"),
        ("2001-13-45", "2001-13-45"),
        ("2001-12-14", "2001-12-14"),
        ("0x_", "0x_"),
        ("=", "="),
        ("1e3", 1000.0),
        (".5", 0.5),
    ],
)
def test_scalars_follow_yaml_12_and_never_raise(written: str, read: object) -> None:
    from mmrf_cli.scenario.yaml_lines import read_yaml

    doc = read_yaml(f"v: {written}\n")
    assert doc.findings == () and doc.data == {"v": read}
    assert type(doc.data["v"]) is type(read)  # type: ignore[index]


def test_an_integer_of_thousands_of_digits_is_out_of_range_not_a_crash() -> None:
    f = check("name: base", "name: base\nseed: " + "7" * 5000, "seed", "got a number too large")
    assert f.code == "range"
    f = check("name: base", "name: base\nlimits: {time: " + "7" * 5000 + "}", "limits.time")
    assert "too large" in f.message


def test_minus_zero_is_zero() -> None:
    s = parse_scenario(BASE.replace("{before: pick blue}", "{at: -0.0}"))
    assert str(s.interference[0].when) == "at 0 s"
    assert math.copysign(1, s.interference[0].when.time) == 1  # type: ignore[arg-type]
