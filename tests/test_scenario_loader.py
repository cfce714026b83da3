"""Tests of mmrf_cli.scenario.loader: the scenario files, defaults, lines and paths, every error
of a file at once, empty sections and YAML anchors."""

from __future__ import annotations

import math
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest
from conftest import REPO_ROOT, SCENARIOS
from scenario_text import BASE, PATH, check, findings_of, line_of

from mmrf_cli.core.predicates import Fact
from mmrf_cli.core.subtask import SubtaskRef, SubtaskType
from mmrf_cli.errors import ScenarioError
from mmrf_cli.scenario import (
    COLORS,
    Action,
    ActionKind,
    Block,
    Clock,
    Limits,
    Robot,
    Scenario,
    Sensing,
    Table,
    Trigger,
    TriggerKind,
)
from mmrf_cli.scenario.loader import dump_scenario, load_scenario, parse_scenario
from mmrf_cli.scenario.records import DEFAULT_DOMAIN

SCENARIO_FILES = sorted(SCENARIOS.glob("*.yaml"))
LEVELS = ("none", "slight", "middle", "heavy")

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


#: Scenarios where a block starts in a region on purpose: the crate in the way of green's place.
STARTS_IN_A_REGION = {"push_and_place_none.yaml": "crate"}


@pytest.mark.parametrize("path", SCENARIO_FILES, ids=lambda p: p.name)
def test_layout_is_within_reach_of_the_panda(path: Path) -> None:
    s = load_scenario(path)
    assert s.robot.base == (0.0, 0.0)
    inside = STARTS_IN_A_REGION.get(path.name)
    spots = [b.position for b in s.blocks if b.position is not None and b.name != inside]
    spots += [r.center for r in s.regions]
    for x, y in spots:
        assert 0.30 <= math.hypot(x, y) <= 0.70 and abs(y) <= 0.4 and x >= 0.25, (x, y)
    for i, a in enumerate(spots):
        for b in spots[i + 1 :]:
            assert math.dist(a, b) >= 0.12 - 1e-9, (a, b)
    for b in s.blocks:  # no block starts under a region
        if b.position is not None and b.name != inside:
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
    f = check("name: base", "name: base\ntable: {size: [0.1, -1]}", "table.size[1]", "in (0, 10]")
    assert f.code == "range"
