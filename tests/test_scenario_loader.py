"""Tests of mmrf_cli.scenario.loader: reading, checking and writing scenario files."""

from __future__ import annotations

import itertools
import math
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest
from conftest import REPO_ROOT, SCENARIOS
from hypothesis import given, settings
from hypothesis import strategies as st

from mmrf_cli.core.predicates import Fact
from mmrf_cli.core.subtask import SubtaskRef, SubtaskType
from mmrf_cli.errors import Finding, ScenarioError
from mmrf_cli.scenario import (
    COLORS,
    Action,
    ActionKind,
    Block,
    Clock,
    Interference,
    Limits,
    Region,
    Robot,
    Scenario,
    Sensing,
    Table,
    Trigger,
    TriggerKind,
)
from mmrf_cli.scenario.loader import dump_scenario, load_scenario, parse_scenario
from mmrf_cli.scenario.records import DEFAULT_DOMAIN

PATH = Path("scenarios/x.yaml")
SCENARIO_FILES = sorted(SCENARIOS.glob("*.yaml"))
LEVELS = ("none", "slight", "middle", "heavy")

BASE = """\
name: base
blocks:
  red:    {size: 0.05, color: red,    position: [0.50, -0.20]}
  green:  {size: 0.05, color: green,  position: [0.40,  0.15]}
  blue:   {size: 0.05, color: blue,   position: [0.60,  0.15]}
  yellow: {size: 0.05, color: yellow, position: [0.35, -0.35]}
regions:
  left:  {center: [0.45,  0.40], size: [0.20, 0.20]}
  right: {center: [0.45, -0.60], size: [0.20, 0.20]}
goal:
  - on green red
  - on blue green
interference:
  - when: {before: pick blue}
    do: {displace: blue, by: [0.04, 0.03]}
"""


def line_of(text: str, fragment: str) -> int:
    """1-based line of the only line of ``text`` containing ``fragment``."""
    hits = [i + 1 for i, line in enumerate(text.splitlines()) if fragment in line]
    assert len(hits) == 1, f"{fragment!r} is on lines {hits}"
    return hits[0]


def findings_of(text: str, path: Path | None = PATH) -> tuple[Finding, ...]:
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, path)
    return info.value.findings


def check(
    old: str, new: str, key: str, *says: str, line: int | None = None, base: str = BASE
) -> Finding:
    """Replaces ``old`` by ``new`` in ``base`` and expects exactly one finding.

    The finding must be at ``key``, on ``line`` (default: the first line of ``new`` that is not a
    line of ``old``), and its message must contain every one of ``says``.
    """
    assert base.count(old) == 1, old
    text = base.replace(old, new)
    findings = findings_of(text)
    assert len(findings) == 1, "\n".join(map(str, findings))
    found = findings[0]
    assert found.key == key, found
    if line is None:
        changed = next(x for x in new.splitlines() if x not in old.splitlines())
        line = line_of(text, changed)
    assert found.line == line, found
    assert found.path == PATH
    for part in says:
        assert part in found.message, found
    return found


def without_lines(s: Scenario) -> Scenario:
    """The scenario with the file lines of its events zeroed (they depend on the layout)."""
    return replace(s, interference=tuple(replace(e, line=0) for e in s.interference))


# -- the scenario files ---------------------------------------------------------------------------


def test_base_text_is_valid() -> None:
    s = parse_scenario(BASE, PATH)
    assert [b.name for b in s.blocks] == ["red", "green", "blue", "yellow"]


@pytest.mark.parametrize("path", SCENARIO_FILES, ids=lambda p: p.name)
def test_scenario_file_loads(path: Path) -> None:
    s = load_scenario(path)
    assert s.name == path.stem
    assert s.description and "\n" not in s.description
    assert (s.seed, s.layout_jitter, s.robot.speed) == (0, 0.005, 0.3)
    assert s.source == path


def test_there_are_the_paper_files_and_examples() -> None:
    names = {p.stem for p in SCENARIO_FILES}
    assert {f"{d}_{lv}" for d in ("stack", "rearrange") for lv in LEVELS} <= names
    assert len(names) >= 10


@pytest.mark.parametrize("level", LEVELS)
def test_stack_files_are_the_papers_experiment(level: str) -> None:
    s = load_scenario(SCENARIOS / f"stack_{level}.yaml")
    assert [b.name for b in s.blocks] == ["red", "green", "blue", "yellow"]
    assert all((b.size, b.mass, b.on) == (0.05, 0.1, None) for b in s.blocks)
    assert s.goal == (Fact("on", ("green", "red")), Fact("on", ("blue", "green")))
    assert s.limits == Limits() and s.sensing == Sensing() and s.regions == ()
    events = [(e.when, e.do) for e in s.interference]
    if level == "none":
        assert events == []
    elif level == "slight":  # push the block just before it is grasped
        ((when, do),) = events
        assert when == Trigger(TriggerKind.BEFORE, subtask=SubtaskRef(SubtaskType.PICK, ("blue",)))
        assert do.kind is ActionKind.DISPLACE and do.target == "blue"
        assert 0.02 <= math.hypot(*do.offset[:2]) <= 0.06
    elif level == "middle":  # green, already on red, goes back when blue is about to be grasped
        assert events == [
            (
                Trigger(TriggerKind.BEFORE, subtask=SubtaskRef(SubtaskType.PICK, ("blue",))),
                Action(ActionKind.RESTORE, "green"),
            )
        ]
    else:  # the unrelated block onto a target block, at the start
        assert events == [(Trigger(TriggerKind.START), Action(ActionKind.PUT, "yellow", on="red"))]


@pytest.mark.parametrize("level", LEVELS)
def test_rearrange_files_are_the_papers_experiment(level: str) -> None:
    s = load_scenario(SCENARIOS / f"rearrange_{level}.yaml")
    assert len(s.blocks) == 5 and len(s.regions) == 2
    assert all((b.size, b.mass, b.on) == (0.05, 0.1, None) for b in s.blocks)
    assert all(f.predicate == "in" for f in s.goal) and len(s.goal) == 4
    per_region = {r.name: [f.args[0] for f in s.goal if f.args[1] == r.name] for r in s.regions}
    assert sorted(len(v) for v in per_region.values()) == [2, 2]
    for r in s.regions:  # two blocks with room to spare
        assert r.size[0] * r.size[1] >= 4 * 2 * 0.05**2
    goal_blocks = {f.args[0] for f in s.goal}
    (unrelated,) = {b.name for b in s.blocks} - goal_blocks
    events = [(e.when, e.do) for e in s.interference]
    if level == "none":
        assert events == []
    elif level == "slight":
        ((when, do),) = events
        assert when.kind is TriggerKind.BEFORE and when.subtask.type is SubtaskType.PICK
        assert do.kind is ActionKind.DISPLACE and (do.target,) == when.subtask.args
        assert 0.02 <= math.hypot(*do.offset[:2]) <= 0.06
    elif level == "middle":  # a placed block goes back where it started
        ((when, do),) = events
        assert do.kind is ActionKind.RESTORE and do.target in goal_blocks
        assert when.subtask is not None
        if when.kind is TriggerKind.AFTER:
            assert when.subtask.type is SubtaskType.PLACE and when.subtask.args[0] == do.target
    else:
        ((when, do),) = events
        assert when.kind is TriggerKind.START
        assert (do.kind, do.target) == (ActionKind.PUT, unrelated) and do.on in goal_blocks


@pytest.mark.parametrize("path", SCENARIO_FILES, ids=lambda p: p.name)
def test_layout_is_within_reach_of_the_panda(path: Path) -> None:
    s = load_scenario(path)
    assert s.robot.base == (0.0, 0.0)
    spots = [b.position for b in s.blocks if b.position is not None]
    spots += [r.center for r in s.regions]
    for x, y in spots:
        assert 0.30 <= math.hypot(x, y) <= 0.70 and abs(y) <= 0.4 and x >= 0.25, (x, y)
    for i, a in enumerate(spots):
        for b in spots[i + 1 :]:
            assert math.dist(a, b) >= 0.12 - 1e-9, (a, b)
    for b in s.blocks:  # no block starts under a region
        if b.position is not None:
            assert not any(r.contains(*b.position, margin=-b.size / 2) for r in s.regions)


# -- defaults, lines, paths -----------------------------------------------------------------------

MINIMAL = "blocks:\n  a: {position: [0.5, 0.0]}\ngoal:\n  - on-table a\n"


def test_defaults(tmp_path: Path) -> None:
    path = tmp_path / "my_scene.yaml"
    path.write_text(MINIMAL)
    s = load_scenario(path)
    assert s == Scenario(
        name="my_scene",
        domain=DEFAULT_DOMAIN,
        blocks=(Block("a", position=(0.5, 0.0)),),
        goal=(Fact("on-table", ("a",)),),
        source=path,
    )
    assert (s.description, s.seed, s.layout_jitter, s.compute_scale) == ("", 0, 0.0, 1.0)
    assert (s.robot, s.table, s.limits, s.sensing, s.clock) == (
        Robot(),
        Table(),
        Limits(),
        Sensing(),
        Clock.MEASURED,
    )
    b = s.blocks[0]
    assert (b.size, b.color, b.yaw, b.mass, b.friction) == (0.05, COLORS["gray"], 0.0, 0.1, 0.8)
    assert parse_scenario(MINIMAL).name == "scenario"


def test_default_domain_is_the_projects_blocks_domain() -> None:
    assert DEFAULT_DOMAIN == REPO_ROOT / "pddl" / "blocks.pddl"


def test_domain_is_resolved_relative_to_the_file(tmp_path: Path) -> None:
    (tmp_path / "pddl").mkdir()
    (tmp_path / "pddl" / "mine.pddl").write_text("(define (domain mine))\n")
    (tmp_path / "sc").mkdir()
    path = tmp_path / "sc" / "s.yaml"
    path.write_text("domain: ../pddl/mine.pddl\n" + MINIMAL)
    s = load_scenario(path)
    assert s.domain == (tmp_path / "pddl" / "mine.pddl").resolve()
    assert "domain: ../pddl/mine.pddl\n" in dump_scenario(s)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    (elsewhere / "s.yaml").write_text(dump_scenario(s, base=elsewhere))
    assert load_scenario(elsewhere / "s.yaml").domain == s.domain


def test_missing_domain_is_an_error_with_its_line(tmp_path: Path) -> None:
    path = tmp_path / "s.yaml"
    path.write_text("name: s\ndomain: nothere.pddl\n" + MINIMAL)
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    (f,) = info.value.findings
    assert (f.line, f.key, f.code) == (2, "domain", "not-found")
    assert str(tmp_path / "nothere.pddl") in f.message and "leave 'domain' out" in f.message


def test_with_lines_gives_the_line_of_every_key_and_item() -> None:
    path = SCENARIOS / "stack_heavy.yaml"
    text = path.read_text()
    s, lines = load_scenario(path, with_lines=True)
    assert lines["blocks.blue.position"] == line_of(text, "blue:   {")
    assert lines["goal[1]"] == line_of(text, "- on blue green")
    assert lines["interference[0].when"] == line_of(text, "- when: start")
    assert lines["interference[0].do"] == line_of(text, "do: {put: yellow")
    assert lines["limits.planner_patience"] == line_of(text, "planner_patience")
    assert s.interference[0].line == lines["interference[0]"]
    assert parse_scenario(text, path, with_lines=True) == (s, lines)


def test_loading_does_not_import_pybullet() -> None:
    code = (
        "import sys; from mmrf_cli.scenario.loader import load_scenario; "
        f"load_scenario({str(SCENARIOS / 'stack_heavy.yaml')!r}); "
        "assert 'pybullet' not in sys.modules, 'pybullet imported'"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_yaml_12_words_are_names_not_booleans() -> None:
    text = MINIMAL.replace("a:", "on:").replace("on-table a", "on-table on")
    assert parse_scenario(text).blocks[0].name == "on"
    s = parse_scenario("limits: {time: 1e3}\n" + MINIMAL)
    assert s.limits.time == 1000.0


def test_predicate_spellings_are_normalized() -> None:
    s = parse_scenario(MINIMAL.replace("on-table a", "On_Table a") + "  - HandEmpty\n")
    assert s.goal == (Fact("on-table", ("a",)), Fact("hand-empty"))


def test_stacked_blocks_come_after_the_block_they_stand_on() -> None:
    text = """\
blocks:
  top: {on: mid}
  mid: {on: low}
  low: {position: [0.5, 0.0]}
  side: {position: [0.5, 0.3]}
goal: [on-table top]
"""
    s = parse_scenario(text)
    assert [b.name for b in s.blocks] == ["low", "mid", "top", "side"]
    z = s.start_positions()
    assert z["top"][2] == pytest.approx(0.125)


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
        ("name: base", "name: base\nrobot: {speed: 1.5}", "robot.speed", "in (0, 1]"),
        ("name: base", "name: base\nrobot: {speed: 0}", "robot.speed", "in (0, 1]"),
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
        ("name: base", "name: base\ncompute_scale: 0", "compute_scale", "> 0"),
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


# -- errors: blocks -------------------------------------------------------------------------------


def test_block_needs_exactly_one_of_position_and_on() -> None:
    both = "{size: 0.05, color: yellow, position: [0.35, -0.35], on: red}"
    check(
        "{size: 0.05, color: yellow, position: [0.35, -0.35]}",
        both,
        "blocks.yellow",
        "exactly one of 'position: [x, y]'",
        "got both",
    )
    check(
        "{size: 0.05, color: yellow, position: [0.35, -0.35]}",
        "{size: 0.05}",
        "blocks.yellow",
        "got neither",
    )


def test_block_on_unknown_block() -> None:
    check("position: [0.35, -0.35]}", "on: bleu}", "blocks.yellow.on", "did you mean 'blue'?")


def test_block_on_itself_and_circles() -> None:
    check("position: [0.35, -0.35]}", "on: yellow}", "blocks.yellow.on", "itself")
    text = BASE.replace("position: [0.35, -0.35]}", "on: blue}").replace(
        "position: [0.60,  0.15]}", "on: yellow}"
    )
    (f,) = findings_of(text)
    assert (f.key, f.code, f.line) == ("blocks.blue.on", "cycle", 5)
    assert "blue on yellow on blue" in f.message and "on the table" in f.message


def test_only_one_block_fits_on_another() -> None:
    text = BASE.replace("position: [0.35, -0.35]}", "on: red}").replace(
        "position: [0.60,  0.15]}", "on: red}"
    )
    (f,) = findings_of(text)
    assert (f.key, f.line, f.code) == ("blocks.yellow.on", 6, "stack")
    assert "stand yellow on blue" in f.message


def test_block_off_the_table() -> None:
    check(
        "position: [0.35, -0.35]",
        "position: [1.2, -0.35]",
        "blocks.yellow.position",
        "off the table",
        "x in [-0.175, 0.975], y in [-0.775, 0.775]",
    )
    # 2 cm inside the edge: an upright 5 cm block fits, one turned by 45 degrees does not.
    edge = "position: [0.35, -0.77]"
    parse_scenario(BASE.replace("position: [0.35, -0.35]", edge))
    check(
        "position: [0.35, -0.35]",
        edge + ", yaw: 0.785",
        "blocks.yellow.position",
        "turned by 0.785 rad",
    )


def test_overlapping_blocks() -> None:
    f = check(
        "position: [0.60,  0.15]",
        "position: [0.43, 0.16]",
        "blocks.blue.position",
        "overlaps green (line 4)",
        "stand blue on green",
    )
    assert f.code == "overlap"


def test_touching_and_close_turned_blocks_are_fine() -> None:
    parse_scenario(BASE.replace("position: [0.60,  0.15]", "position: [0.45, 0.15]"))  # touching
    # Diamonds whose bounding boxes overlap but which do not: the check is exact.
    turned = BASE.replace("position: [0.40,  0.15]", "position: [0.40, 0.15], yaw: 0.7853981634")
    turned = turned.replace("position: [0.60,  0.15]", "position: [0.44, 0.19], yaw: 0.7853981634")
    parse_scenario(turned)


def test_stacks_are_checked_at_their_height() -> None:
    text = """\
blocks:
  a: {position: [0.5, 0.0]}
  b: {position: [0.56, 0.0]}
  c: {size: 0.1, on: a}
  d: {on: b}
goal: [on-table a]
"""
    (f,) = findings_of(text)
    assert (f.key, f.line, f.code) == ("blocks.d.on", 5, "overlap") and "overlaps c" in f.message
    parse_scenario(text.replace("  d: {on: b}\n", ""))  # c overhangs b, but above it


# -- errors: regions and robot --------------------------------------------------------------------


def test_region_off_the_table() -> None:
    check(
        "{center: [0.45, -0.60]",
        "{center: [0.45, -0.75]",
        "regions.right.center",
        "beyond the table",
        "y in [-0.7, 0.7]",
    )


def test_regions_may_not_overlap() -> None:
    check(
        "{center: [0.45, -0.60]",
        "{center: [0.55, 0.45]",
        "regions.right",
        "overlaps region left (line 8)",
        "may touch",
    )
    parse_scenario(BASE.replace("{center: [0.45, -0.60]", "{center: [0.65, 0.40]"))  # touching


def test_robot_base_must_be_on_the_table() -> None:
    check(
        "name: base",
        "name: base\nrobot: {base: [-0.5, 0.0]}",
        "robot.base",
        "not on the table",
        "x in [-0.2, 1]",
    )


# -- errors: goal ---------------------------------------------------------------------------------


def test_goal_names_an_unknown_block() -> None:
    f = check(
        "- on blue green",
        "- on bleu green",
        "goal[1]",
        "unknown block 'bleu'",
        "did you mean 'blue'?",
    )
    assert f.code == "unknown-name"


def test_goal_argument_of_the_wrong_kind() -> None:
    check(
        "- on blue green",
        "- in blue green",
        "goal[1]",
        "'green' is a block",
        "needs a region",
        "left, right",
    )
    check("- on blue green", "- on blue left", "goal[1]", "'left' is a region", "needs a block")


def test_goal_arity_and_unknown_predicate() -> None:
    check("- on blue green", "- on blue", "goal[1]", "on takes 2 arguments", "'on <block> <block>'")
    check("- on blue green", "- hand-empty blue", "goal[1]", "takes 0 arguments")
    check("- on blue green", "- onn blue green", "goal[1]", "did you mean 'on'?", "on-table")
    check("- on blue green", "- 3", "goal[1]", "expected a predicate", "'in <block> <region>'")


@pytest.mark.parametrize(
    ("new", "says"),
    [
        ("- on green blue", "green can stand on one thing only"),
        ("- on-table green", "green can stand on one thing only"),
        ("- on yellow red", "only one block fits on red"),
        ("- on green red", "already goal[0]"),
        ("- on red blue", "the 'on' goals form a circle (red on blue on green on red)"),
        ("- holding blue", "blue is held"),
    ],
)
def test_contradictory_goals(new: str, says: str) -> None:
    text = BASE.replace("  - on blue green\n", f"  - on blue green\n  {new}\n")
    (f,) = findings_of(text)
    assert f.code in ("contradiction", "duplicate-goal") and says in f.message, f
    assert (f.key, f.line) == ("goal[2]", 13), f  # the later of the goals that clash
    check("- on blue green", "- on blue blue", "goal[1]", "cannot be on itself")


def test_regions_in_goals() -> None:
    text = BASE.replace("  - on blue green\n", "  - in blue left\n  - in blue right\n")
    (f,) = findings_of(text)
    assert (f.key, f.line) == ("goal[2]", 13) and "one region only" in f.message


# -- errors: interference -------------------------------------------------------------------------


def test_trigger_with_unknown_subtask_type() -> None:
    f = check(
        "{before: pick blue}",
        "{before: pik blue}",
        "interference[0].when.before",
        "unknown subtask type 'pik'",
        "did you mean 'pick'?",
        "move_free, move_hold",
    )
    assert f.code == "unknown-name"


def test_trigger_subtask_arity_and_arguments() -> None:
    key = "interference[0].when.before"
    check("{before: pick blue}", "{before: place blue}", key, "'place <block> <surface>'", "got 1")
    check("{before: pick blue}", "{before: pick bleu}", key, "did you mean 'blue'?")
    check("{before: pick blue}", "{before: pick left}", key, "'left' is a region")
    check("{before: pick blue}", "{before: place blue blue}", key, "onto itself")
    for fine in ("place blue left", "place blue table", "move_hold blue green"):
        parse_scenario(BASE.replace("pick blue", fine))


def test_trigger_forms() -> None:
    check("{before: pick blue}", "begin", "interference[0].when", "expected start, {at: <seconds>}")
    check(
        "{before: pick blue}",
        "{at: 1, before: pick blue}",
        "interference[0].when",
        "expected start",
    )
    s = parse_scenario(BASE.replace("{before: pick blue}", "{at: 12.5}"))
    assert s.interference[0].when == Trigger(TriggerKind.AT, time=12.5)


def test_action_needs_exactly_one_kind() -> None:
    key = "interference[0].do"
    check(
        "{displace: blue, by: [0.04, 0.03]}",
        "{displace: blue, restore: red}",
        key,
        "exactly one action, got displace, restore",
    )
    check(
        "{displace: blue, by: [0.04, 0.03]}",
        "{displce: blue, by: [0.04, 0.03]}",
        f"{key}.displce",
        "did you mean 'displace'?",
    )
    check("{displace: blue, by: [0.04, 0.03]}", "{by: [0.04, 0.03]}", key, "no action given")
    check("{displace: blue, by: [0.04, 0.03]}", "{displace: blue}", key, "missing key 'by'")
    check(
        "{displace: blue, by: [0.04, 0.03]}",
        "{restore: blue, by: [1, 1]}",
        f"{key}.by",
        "(valid: restore)",
    )


def test_action_targets_must_be_known_blocks() -> None:
    check(
        "{displace: blue,",
        "{displace: purple,",
        "interference[0].do.displace",
        "unknown block 'purple'",
        "(valid: blue, green, red, yellow)",
    )
    check(
        "{displace: blue, by: [0.04, 0.03]}",
        "{restore: left}",
        "interference[0].do.restore",
        "'left' is a region",
    )


def test_put_forms() -> None:
    old, key = "{displace: blue, by: [0.04, 0.03]}", "interference[0].do"
    check(old, "{put: yellow, on: yellow}", f"{key}.on", "cannot put yellow on itself")
    check(
        old, "{put: yellow, on: red, in: left}", key, "exactly one of 'on: <block>'", "in, at"[:2]
    )
    check(old, "{put: yellow}", key, "got none")
    check(old, "{put: yellow, in: middle}", f"{key}.in", "unknown region 'middle'")
    check(old, "{put: yellow, on: left}", f"{key}.on", "'left' is a region")
    check(old, "{put: yellow, at: [2.0, 0]}", f"{key}.at", "off the table", "x in [-0.175, 0.975]")
    s = parse_scenario(BASE.replace(old, "{put: yellow, at: [0.3, 0.1]}"))
    assert s.interference[0].do == Action(ActionKind.PUT, "yellow", at=(0.3, 0.1))


def test_block_action_needs_a_positive_duration() -> None:
    old = "{displace: blue, by: [0.04, 0.03]}"
    check(old, "{block: blue, for: 0}", "interference[0].do.for", "> 0")
    check(old, "{block: blue}", "interference[0].do", "missing key 'for'")
    s = parse_scenario(BASE.replace(old, "{block: blue, for: 2}"))
    assert s.interference[0].do == Action(ActionKind.BLOCK, "blue", duration=2.0)


def test_event_needs_when_and_do() -> None:
    text = BASE.replace("    do: {displace: blue, by: [0.04, 0.03]}\n", "")
    (f,) = findings_of(text)
    assert (f.key, f.line) == ("interference[0]", line_of(text, "- when")) and "'do'" in f.message


# -- several errors at once -----------------------------------------------------------------------


def test_every_error_is_reported_sorted_by_line() -> None:
    text = (
        BASE.replace("name: base", "name: base\nclock: wall")
        .replace("position: [0.60,  0.15]", "position: [0.6]")
        .replace("- on blue green", "- on blue grene")
        .replace("{before: pick blue}", "{before: pick}")
        .replace("color: red,", "colour: red,")
    )
    findings = findings_of(text)
    assert [(f.line, f.key) for f in findings] == [
        (2, "clock"),
        (4, "blocks.red.colour"),
        (6, "blocks.blue.position"),
        (line_of(text, "grene"), "goal[1]"),
        (line_of(text, "{before: pick}"), "interference[0].when.before"),
    ]
    message = str(ScenarioError(findings))
    assert message.splitlines()[0].startswith("scenarios/x.yaml:2: clock: unknown clock 'wall'")
    assert len(message.splitlines()) == 5


# -- round trips ----------------------------------------------------------------------------------


@pytest.mark.parametrize("path", SCENARIO_FILES, ids=lambda p: p.name)
def test_round_trip_of_the_scenario_files(path: Path) -> None:
    s = load_scenario(path)
    text = dump_scenario(s)
    again = parse_scenario(text, s.source)
    assert without_lines(again) == without_lines(s)
    assert dump_scenario(again) == text  # the dump is a fixed point
    assert parse_scenario(dump_scenario(again), s.source) == again


@st.composite
def _scenario_strategy(draw: st.DrawFn) -> Scenario:
    finite = {"allow_nan": False, "allow_infinity": False}
    table = Table(
        size=(draw(st.floats(1.0, 2.0)), draw(st.floats(1.0, 2.0))),
        center=(draw(st.floats(-0.3, 0.3)), draw(st.floats(-0.3, 0.3))),
    )
    x0, y0 = table.center[0] - table.size[0] / 2, table.center[1] - table.size[1] / 2
    names = draw(
        st.lists(
            st.from_regex(r"[a-z][a-z0-9_-]{0,6}", fullmatch=True).filter(
                lambda n: n not in ("table", "true", "false", "null")
            ),
            min_size=2,
            max_size=9,
            unique=True,
        )
    )
    n_regions = draw(st.integers(0, min(2, len(names) - 1)))
    region_names, block_names = names[:n_regions], names[n_regions:]
    color = st.one_of(
        st.sampled_from(list(COLORS.values())),
        st.tuples(*[st.floats(0, 1)] * 3).map(lambda c: (*c, 1.0)),
        st.tuples(*[st.floats(0, 1)] * 4),
    )
    # Table-standing blocks on a 0.15 m grid (cells 0..4 in x and y) so they never overlap.
    cells = draw(st.permutations([(i, j) for i in range(5) for j in range(5)]))
    blocks: list[Block] = []
    tops: list[str] = []  # blocks nothing stands on yet
    for k, name in enumerate(block_names):
        common = {
            "size": draw(st.floats(0.02, 0.06)),
            "color": draw(color),
            "yaw": draw(st.floats(-math.pi, math.pi)),
            "mass": draw(st.floats(0.01, 2.0)),
            "friction": draw(st.floats(0.1, 2.0)),
        }
        if tops and draw(st.booleans()):
            below = draw(st.sampled_from(tops))
            tops.remove(below)
            blocks.append(Block(name, on=below, **common))
        else:
            i, j = cells[k]
            jitter = st.floats(-0.02, 0.02)
            position = (x0 + 0.12 + 0.15 * i + draw(jitter), y0 + 0.12 + 0.15 * j + draw(jitter))
            blocks.append(Block(name, position=position, **common))
        tops.append(name)
    regions = tuple(
        Region(
            name,
            center=(x0 + 0.16 + 0.3 * k, table.center[1] + table.size[1] / 2 - 0.16),
            size=(draw(st.floats(0.05, 0.3)), draw(st.floats(0.05, 0.3))),
            color=draw(color),
        )
        for k, name in enumerate(region_names)
    )
    # A consistent goal: a tower of some blocks, the others on the table or in a region.
    order = draw(st.permutations(block_names))
    height = draw(st.integers(1, len(order)))
    goal = [Fact("on", pair) for pair in itertools.pairwise(order[:height])]
    for name in order[height - 1 :]:
        where = draw(st.sampled_from(["none", "table", *region_names]))
        if where == "table":
            goal.append(Fact("on-table", (name,)))
        elif where != "none":
            goal.append(Fact("in", (name, where)))
    if draw(st.booleans()) or not goal:
        goal.append(Fact("hand-empty"))
    surfaces = [*block_names, *region_names, "table"]
    subtask = st.one_of(
        st.builds(
            lambda t, b: SubtaskRef(t, (b,)),
            st.sampled_from([SubtaskType.PICK, SubtaskType.MOVE_FREE]),
            st.sampled_from(block_names),
        ),
        st.builds(
            lambda t, b, s: SubtaskRef(t, (b, s)),
            st.sampled_from([SubtaskType.PLACE, SubtaskType.MOVE_HOLD]),
            st.sampled_from(block_names),
            st.sampled_from(surfaces),
        ).filter(lambda r: r.args[0] != r.args[1]),
    )
    trigger = st.one_of(
        st.just(Trigger(TriggerKind.START)),
        st.builds(lambda t: Trigger(TriggerKind.AT, time=t), st.floats(0, 1000)),
        st.builds(
            lambda k, r: Trigger(k, subtask=r),
            st.sampled_from([TriggerKind.BEFORE, TriggerKind.AFTER]),
            subtask,
        ),
    )
    target = st.sampled_from(block_names)
    small = st.floats(-0.2, 0.2)
    actions = [
        st.builds(
            lambda b, o: Action(ActionKind.DISPLACE, b, offset=o),
            target,
            st.tuples(small, small, st.one_of(st.just(0.0), small)),
        ),
        st.builds(lambda b: Action(ActionKind.RESTORE, b), target),
        st.builds(
            lambda b, t: Action(ActionKind.BLOCK, b, duration=t), target, st.floats(0.01, 60)
        ),
        st.builds(
            lambda b, p: Action(ActionKind.PUT, b, at=p),
            target,
            st.tuples(
                st.floats(table.center[0] - 0.4, table.center[0] + 0.4),
                st.floats(table.center[1] - 0.4, table.center[1] + 0.4),
            ),
        ),
    ]
    if len(block_names) > 1:
        actions.append(
            st.builds(
                lambda p: Action(ActionKind.PUT, p[0], on=p[1]),
                st.permutations(block_names).map(lambda p: p[:2]),
            )
        )
    if region_names:
        actions.append(
            st.builds(
                lambda b, r: Action(ActionKind.PUT, b, region=r),
                target,
                st.sampled_from(region_names),
            )
        )
    events = draw(st.lists(st.builds(Interference, trigger, st.one_of(actions)), max_size=4))
    source = draw(st.sampled_from([None, SCENARIOS / "generated.yaml"]))
    return Scenario(
        name=draw(st.text(min_size=1).filter(str.strip)),
        domain=draw(st.sampled_from([DEFAULT_DOMAIN, Path(__file__).resolve()])),
        description=draw(st.text()),
        seed=draw(st.integers(0, 2**40)),
        robot=Robot(base=table.center, speed=draw(st.floats(0.01, 1.0))),
        table=table,
        blocks=tuple(blocks),
        regions=regions,
        goal=tuple(goal),
        interference=tuple(events),
        layout_jitter=draw(st.floats(0, 0.05, **finite)),
        limits=Limits(*(draw(st.floats(0.1, 1e4)) for _ in range(3))),
        sensing=Sensing(draw(st.floats(0, 0.1))),
        clock=draw(st.sampled_from(Clock)),
        compute_scale=draw(st.floats(0.01, 100)),
        source=source,
    )


@settings(max_examples=150, deadline=None)
@given(_scenario_strategy())
def test_round_trip_property(s: Scenario) -> None:
    again = parse_scenario(dump_scenario(s), s.source)
    assert without_lines(again) == without_lines(s)


@settings(max_examples=300, deadline=None)
@given(
    st.integers(0, len(BASE)),
    st.integers(0, 8),
    st.text(alphabet="[]{}:,-'\" \nab0.1\t", max_size=6),
)
def test_any_edit_gives_a_scenario_or_findings(start: int, cut: int, insert: str) -> None:
    text = BASE[:start] + insert + BASE[start + cut :]
    try:
        parse_scenario(text, PATH)
    except ScenarioError as exc:  # never another exception: bad input gets findings
        assert exc.findings and all(f.message and f.path == PATH for f in exc.findings)


def test_empty_sections_mean_their_defaults() -> None:
    text = MINIMAL + "robot:\ntable:\nregions:\ninterference:\nlimits:\nsensing:\n"
    assert parse_scenario(text) == parse_scenario(MINIMAL)


def test_anchors_and_merge_keys() -> None:
    text = """\
blocks:
  a: &cube {size: 0.04, color: red, position: [0.5, 0.0]}
  b: {<<: *cube, position: [0.5, 0.2]}
goal: [on-table a]
"""
    s, lines = parse_scenario(text, with_lines=True)
    assert s.block("b") == replace(s.block("a"), name="b", position=(0.5, 0.2))
    assert lines["blocks.b.position"] == 3


def test_a_bad_table_is_reported_once() -> None:
    # With no table to measure against, blocks and regions are not also called off the table.
    f = check("name: base", "name: base\ntable: {size: [0.1, -1]}", "table.size[1]", "> 0")
    assert f.code == "range"
