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
    check(old, "{block: blue, for: 0}", "interference[0].do.for", "in (0, 3600]")
    check(old, "{block: blue}", "interference[0].do", "missing key 'for'")
    s = parse_scenario(BASE.replace(old, "{block: blue, for: 2}"))
    assert s.interference[0].do == Action(ActionKind.BLOCK, "blue", duration=2.0)


def test_event_needs_when_and_do() -> None:
    text = BASE.replace("    do: {displace: blue, by: [0.04, 0.03]}\n", "")
    (f,) = findings_of(text)
    assert (f.key, f.line) == ("interference[0]", line_of(text, "- when")) and "'do'" in f.message


# -- timed events and the time limit --------------------------------------------------------------


def test_an_event_after_the_time_limit_is_refused_with_its_line_time_and_limit() -> None:
    base = BASE + "limits: {time: 300}\n"
    f = check(
        "{before: pick blue}",
        "{at: 301.06}",
        "interference[0].when.at",
        "an event at 301.06 s can never happen",
        "after the run has stopped",
        f"limits.time = 300 s (line {line_of(base, 'limits')})",
        "give a time before 300 s, or raise limits.time",
        base=base,
    )
    assert f.code == "range"


def test_the_default_time_limit_counts_and_an_event_at_the_limit_is_too_late() -> None:
    check(
        "{before: pick blue}",
        "{at: 300}",
        "interference[0].when.at",
        "as the run stops",
        "limits.time = 300 s (the default)",
    )
    s = parse_scenario(BASE.replace("{before: pick blue}", "{at: 299.9}"))
    assert s.interference[0].when == Trigger(TriggerKind.AT, time=299.9)
    s = parse_scenario(BASE.replace("{before: pick blue}", "{at: 500}") + "limits: {time: 600}\n")
    assert s.interference[0].when.time == 500


def test_only_a_well_read_time_limit_is_compared() -> None:
    # a bad limits.time gets its own finding, not one per timed event
    text = BASE.replace("{before: pick blue}", "{at: 5}") + "limits: {time: -1}\n"
    assert [f.key for f in findings_of(text)] == ["limits.time"]


def test_subtask_triggers_are_not_compared_with_the_time_limit() -> None:
    text = BASE + "limits: {time: 1}\n"
    s = parse_scenario(text.replace("{before: pick blue}", "{after: pick blue}"))
    assert s.interference[0].when.kind is TriggerKind.AFTER


def test_offsets_have_a_range_each() -> None:
    old = "by: [0.04, 0.03]"
    check(old, "by: [1.5, 0.03]", "interference[0].do.by[0]", "in [-1, 1]", "got 1.5")
    check(old, "by: [0.04, 0.03, 7]", "interference[0].do.by[2]", "in [-6.28319, 6.28319]")
    check(old, "by: [0.04, .nan]", "interference[0].do.by[1]", "got nan (not a number)")
    check(old, "by: {dx: 1}", "interference[0].do.by", "expected [dx, dy] or [dx, dy, dyaw]")
    s = parse_scenario(BASE.replace(old, "by: [-1, 1, 6.28]"))
    assert s.interference[0].do.offset == (-1.0, 1.0, 6.28)


def test_durations_and_put_points_have_ranges() -> None:
    old = "{displace: blue, by: [0.04, 0.03]}"
    check(old, "{block: blue, for: 3601}", "interference[0].do.for", "in (0, 3600]")
    check(old, "{put: blue, at: [1e308, 0]}", "interference[0].do.at[0]", "in [-10, 10]")
    check("{before: pick blue}", "{at: 1e308}", "interference[0].when.at", "in [0, 3600]")


def test_a_thousand_and_one_events_are_refused() -> None:
    events = "".join("  - when: start\n    do: {restore: red}\n" for _ in range(1001))
    text = BASE.replace(BASE[BASE.index("  - when:") :], events)
    (f,) = findings_of(text)
    assert (f.key, f.code) == ("interference", "range") and "at most 1000" in f.message
