"""Hostile scenario files: each gets a finding with its line, never a traceback or a hang."""

from __future__ import annotations

import time

import pytest
from scenario_text import BASE, PATH

from mmrf_cli.errors import ScenarioError
from mmrf_cli.scenario.input_limits import MAX_CHARS, MAX_DEPTH, MAX_VALUES
from mmrf_cli.scenario.loader import parse_scenario


def findings(text: str):
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, PATH)
    return info.value.findings


def test_a_control_character_is_named_with_its_line_and_column():
    text = BASE.replace("goal:", "# a bell\x07 here\ngoal:")
    (f,) = findings(text)
    line = text[: text.index("\x07")].count("\n") + 1
    assert (f.line, f.column, f.code) == (line, 9, "yaml-character")
    assert "U+0007" in f.message


def test_an_unpaired_surrogate_in_a_quoted_string_is_refused():
    text = BASE.replace("name: base", 'name: "\\ud800"')
    assert any(f.code == "yaml-character" and f.key == "name" for f in findings(text))


def test_an_integer_beyond_any_float_is_out_of_range():
    text = BASE.replace("blocks:", "compute_scale: 1" + "0" * 400 + "\nblocks:")
    (f,) = [f for f in findings(text) if f.key == "compute_scale"]
    assert f.code == "range" and "too large" in f.message


def test_deep_nesting_is_refused_at_any_depth():
    for depth in (MAX_DEPTH + 5, 2000):
        text = BASE + "extra: " + "[" * depth + "]" * depth + "\n"
        assert any(f.code == "too-deep" for f in findings(text))


def test_an_alias_bomb_stops_at_the_value_limit_quickly():
    bomb = 'a0: &a0 ["x","x","x","x","x","x","x","x","x"]\n'
    for i in range(1, 9):
        bomb += f"a{i}: &a{i} [" + ",".join([f"*a{i - 1}"] * 9) + "]\n"
    t0 = time.perf_counter()
    (f,) = findings(bomb + BASE)
    assert f.code == "too-large" and f"{MAX_VALUES:,}" in f.message
    assert time.perf_counter() - t0 < 5.0


def test_a_huge_file_is_refused_before_it_is_parsed_at_the_line_that_passes_the_limit():
    (f,) = findings(BASE + "#" * MAX_CHARS)
    assert f.code == "too-large"
    assert f.line == BASE.count("\n") + 1


@pytest.mark.parametrize("hidden", ["\x85", "\u2028", "\u2029"])
def test_a_line_break_no_editor_shows_does_not_shift_the_lines(hidden):
    text = f"# a note{hidden} more\n" + BASE + "no_such_key: 1\n"
    (f,) = findings(text)
    assert f.line == text.count("\n") and "no_such_key" in f.message


@pytest.mark.parametrize(
    ("edit", "key"),
    [
        (("speed: 0.3", "speed: 1e-308"), "robot.speed"),
        (("blocks:", "compute_scale: 1e308\nblocks:"), "compute_scale"),
    ],
)
def test_values_a_run_would_crash_on_are_refused_at_load(edit, key):
    from scenario_text import BASE as base

    text = base if edit[0] in base else base.replace("blocks:", "robot: {speed: 0.3}\nblocks:")
    (f,) = [f for f in findings(text.replace(*edit)) if f.key == key]
    assert f.code == "range"


def test_a_thousand_block_tower_is_refused_by_its_block_count():
    from mmrf_cli.scenario.layout import MAX_BLOCKS

    tower = ["name: tower", "blocks:", "  b0: {position: [0.45, 0.0]}"]
    tower += [f"  b{i}: {{on: b{i - 1}}}" for i in range(1, 1000)]
    text = "\n".join([*tower, "goal: [on b1 b0]"]) + "\n"
    found = [f for f in findings(text) if f.key == "blocks"]
    assert found and f"at most {MAX_BLOCKS}" in found[0].message


# -- the range of every number ---------------------------------------------------------------------

#: (where the number goes in BASE, its key path, its range as the finding writes it, its row in
#: the Limits table of docs/scenario-format.md, and its range there).
NUMBERS = [
    (("name: base", "name: base\nseed: {v}"), "seed", "[0, 4294967295]", "`seed`", None),
    (
        ("name: base", "name: base\nrobot: {{base: [{v}, 0]}}"),
        "robot.base[0]",
        "[-10, 10]",
        "`robot.base` x, y",
        None,
    ),
    (("name: base", "name: base\nrobot: {{speed: {v}}}"), "robot.speed", "[0.01, 1]", None, None),
    (
        ("name: base", "name: base\ntable: {{size: [{v}, 1]}}"),
        "table.size[0]",
        "(0, 10]",
        "`table.size` x, y",
        None,
    ),
    (
        ("name: base", "name: base\ntable: {{center: [0, {v}]}}"),
        "table.center[1]",
        "[-10, 10]",
        "`table.center` x, y",
        None,
    ),
    (
        ("size: 0.05, color: red", "size: {v}, color: red"),
        "blocks.red.size",
        "[0.005, 0.5]",
        "`blocks.*.size`",
        None,
    ),
    (
        ("position: [0.50, -0.20]", "position: [{v}, -0.20]"),
        "blocks.red.position[0]",
        "[-10, 10]",
        "`blocks.*.position` x, y",
        None,
    ),
    (
        ("position: [0.50, -0.20]", "position: [0.50, -0.20], yaw: {v}"),
        "blocks.red.yaw",
        "[-6.28319, 6.28319]",
        "`blocks.*.yaw`",
        "[-2π, 2π]",
    ),
    (
        ("position: [0.50, -0.20]", "position: [0.50, -0.20], mass: {v}"),
        "blocks.red.mass",
        "[0.001, 100]",
        "`blocks.*.mass`",
        None,
    ),
    (
        ("position: [0.50, -0.20]", "position: [0.50, -0.20], friction: {v}"),
        "blocks.red.friction",
        "(0, 10]",
        "`blocks.*.friction`",
        None,
    ),
    (
        ("color: red,", "color: [{v}, 0, 0],"),
        "blocks.red.color[0]",
        "[0, 1]",
        "`blocks.*.color`, `regions.*.color` r, g, b, a",
        None,
    ),
    (
        ("center: [0.45,  0.40]", "center: [{v},  0.40]"),
        "regions.left.center[0]",
        "[-10, 10]",
        "`regions.*.center` x, y",
        None,
    ),
    (
        ("size: [0.20, 0.20]}\n  right", "size: [0.20, {v}]}}\n  right"),
        "regions.left.size[1]",
        "(0, 10]",
        "`regions.*.size` x, y",
        None,
    ),
    (
        ("{before: pick blue}", "{{at: {v}}}"),
        "interference[0].when.at",
        "[0, 3600]",
        "`interference[*].when.at`",
        None,
    ),
    (
        ("by: [0.04, 0.03]", "by: [{v}, 0.03]"),
        "interference[0].do.by[0]",
        "[-1, 1]",
        "`interference[*].do.by` dx, dy",
        None,
    ),
    (
        ("by: [0.04, 0.03]", "by: [0.04, 0.03, {v}]"),
        "interference[0].do.by[2]",
        "[-6.28319, 6.28319]",
        "`interference[*].do.by` dyaw",
        "[-2π, 2π]",
    ),
    (
        ("{displace: blue, by: [0.04, 0.03]}", "{{put: blue, at: [0.5, {v}]}}"),
        "interference[0].do.at[1]",
        "[-10, 10]",
        "`interference[*].do.at` x, y",
        None,
    ),
    (
        ("{displace: blue, by: [0.04, 0.03]}", "{{block: blue, for: {v}}}"),
        "interference[0].do.for",
        "(0, 3600]",
        "`interference[*].do.for`",
        None,
    ),
    (("name: base", "name: base\nlayout_jitter: {v}"), "layout_jitter", "[0, 0.05]", None, None),
    (
        ("name: base", "name: base\nsensing: {{position_noise: {v}}}"),
        "sensing.position_noise",
        "[0, 0.05]",
        "`sensing.position_noise`",
        None,
    ),
    *(
        (
            ("name: base", f"name: base\nlimits: {{{{{name}: {{v}}}}}}"),
            f"limits.{name}",
            "(0, 3600]",
            "`limits.time`, `limits.scheduler_patience`, `limits.planner_patience`, "
            "`limits.planning`",
            None,
        )
        for name in ("time", "scheduler_patience", "planner_patience", "planning")
    ),
    (
        ("name: base", "name: base\ncompute_scale: {v}"),
        "compute_scale",
        "[0.001, 10000]",
        None,
        None,
    ),
]
IDS = [number[1] for number in NUMBERS]
HOSTILE = [".nan", ".inf", "-.inf", "1e308", "-1e308", "1" + "0" * 400, "'0.1'", "[1]", "{a: 1}"]
HOSTILE += ["true", "null", "9" * 5000]


@pytest.mark.parametrize("value", HOSTILE)
@pytest.mark.parametrize(("edit", "key", "valid", "row", "documented"), NUMBERS, ids=IDS)
def test_every_number_refuses_hostile_values_naming_its_key_and_range(
    edit, key, valid, row, documented, value
):
    old, new = edit
    assert old in BASE, old
    found = [f for f in findings(BASE.replace(old, new.format(v=value), 1)) if f.key == key]
    assert len(found) == 1, found
    assert found[0].code in ("type", "range")
    assert found[0].message.startswith("expected a ") and f" in {valid}, got " in found[0].message


@pytest.mark.parametrize(("edit", "key", "valid", "row", "documented"), NUMBERS, ids=IDS)
def test_every_range_is_in_the_limits_table_of_the_docs(edit, key, valid, row, documented):
    from conftest import REPO_ROOT

    docs = (REPO_ROOT / "docs" / "scenario-format.md").read_text(encoding="utf-8")
    limits = docs[docs.index("### Limits") : docs.index("## Errors")]
    row = row or f"`{key}`"
    rows = [line for line in limits.splitlines() if line.startswith(f"| {row} |")]
    assert len(rows) == 1, row
    assert (documented or valid) in rows[0]


def test_a_table_away_from_the_default_robot_base_needs_a_base():
    text = BASE.replace("name: base", "name: base\ntable: {center: [3, 0]}")
    text = text.replace("0.50, -0.20", "3.1, -0.2").replace("0.40,  0.15", "3.0, 0.15")
    text = text.replace("0.60,  0.15", "3.2, 0.15").replace("0.35, -0.35", "2.9, -0.35")
    text = text.replace("0.45,  0.40", "3.0, 0.4").replace("0.45, -0.60", "3.0, -0.6")
    (f,) = findings(text)
    assert (f.key, f.code, f.line) == ("table", "off-table", 2)
    assert "the robot base (0, 0) (the default) is not on the table" in f.message
    assert parse_scenario(text.replace("name: base", "name: base\nrobot: {base: [2.5, 0]}"))


def test_regions_are_at_most_64():
    regions = "".join(f"  r{i}: {{center: [0.0, 0.0], size: [0.01, 0.01]}}\n" for i in range(65))
    text = BASE.replace(BASE[BASE.index("regions:") : BASE.index("goal:")], "regions:\n" + regions)
    (f,) = [f for f in findings(text) if f.key == "regions"]
    assert f.code == "range" and "at most 64" in f.message


def test_line_numbers_count_a_lone_carriage_return_as_a_line_break():
    text = BASE.replace("goal:", "# a bell\x07 here\ngoal:")
    line = text[: text.index("\x07")].count("\n") + 1
    (f,) = findings(text.replace("\n", "\r"))
    assert (f.line, f.column) == (line, 9)
    (f,) = findings(
        BASE.replace("size: 0.05, color: blue", "size: 9, color: blue").replace("\n", "\r")
    )
    assert (f.key, f.line) == ("blocks.blue.size", 5)
    assert parse_scenario(BASE.replace("\n", "\r")) == parse_scenario(BASE)
