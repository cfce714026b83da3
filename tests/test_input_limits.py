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


def test_a_huge_file_is_refused_before_it_is_parsed():
    (f,) = findings(BASE + "#" * MAX_CHARS)
    assert f.code == "too-large"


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
