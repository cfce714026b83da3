"""Tests of mmrf_cli.scenario.timeline_reader: interference triggers and actions."""

from __future__ import annotations

from scenario_text import BASE, check, findings_of, line_of

from mmrf_cli.scenario import (
    Action,
    ActionKind,
    Trigger,
    TriggerKind,
)
from mmrf_cli.scenario.loader import parse_scenario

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
