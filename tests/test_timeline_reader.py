"""Tests of mmrf_cli.scenario.timeline_reader: interference triggers and actions."""

from __future__ import annotations

from scenario_text import BASE, WITH_OBSTACLES, check, findings_of, line_of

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


# -- move and reach: obstacles along waypoints ----------------------------------------------------

OLD = "{displace: blue, by: [0.04, 0.03]}"
DO = "interference[0].do"


def _check(new: str, key: str, *says: str) -> None:
    check(OLD, new, key, *says, base=WITH_OBSTACLES)


def test_move_and_reach_load_with_their_paths() -> None:
    events = (
        "  - when: {at: 2.0}\n"
        "    do: {move: arm, to: [0.45, 0.10], speed: 0.3}\n"
        "  - when: {before: place green red}\n"
        "    do: {reach: arm, through: [[0.45, 0.40], [0.45, 0.05, 0.18]], speed: 0.5, "
        "hold: 1.5}\n"
        "  - when: start\n"
        "    do: {reach: post, to: [0.25, 0.45], speed: 1}\n"
    )
    s = parse_scenario(WITH_OBSTACLES + events)
    move, reach, default = (e.do for e in s.interference[1:])
    # a waypoint [x, y] keeps the obstacle's start z
    assert move == Action(ActionKind.MOVE, "arm", path=((0.45, 0.1, 0.2),), speed=0.3)
    assert reach == Action(
        ActionKind.REACH,
        "arm",
        path=((0.45, 0.4, 0.2), (0.45, 0.05, 0.18)),
        speed=0.5,
        duration=1.5,
    )
    assert default.duration == 1.0 and default.path == ((0.25, 0.45, 0.2),)


def test_move_needs_a_known_obstacle() -> None:
    f = check(
        OLD,
        "{move: arms, to: [0.45, 0.1], speed: 1}",
        f"{DO}.move",
        "unknown obstacle 'arms' in 'move arms'",
        "did you mean 'arm'?",
        base=WITH_OBSTACLES,
    )
    assert f.code == "unknown-name"
    f = check(
        OLD,
        "{move: red, to: [0.45, 0.1], speed: 1}",
        f"{DO}.move",
        "'red' is a block, but 'move red' needs an obstacle there (obstacles: wall, post, arm)",
        base=WITH_OBSTACLES,
    )
    assert f.code == "wrong-kind"
    _check("{reach: 3, to: [0.45, 0.1], speed: 1}", f"{DO}.reach", "the name of an obstacle")
    _check("{displace: wall, by: [0.04, 0.03]}", f"{DO}.displace", "needs a block there")
    _check(
        "{restore: arm}", f"{DO}.restore", "'arm' is an obstacle, but 'restore arm' needs a block"
    )


def test_a_path_leaving_the_tables_space() -> None:
    f = check(
        OLD,
        "{move: arm, through: [[0.45, 0.40], [0.4, 0.95]], speed: 1}",
        f"{DO}.through[1]",
        "a path leaving the table's space: waypoint 2 (0.4, 0.95) puts arm off the table",
        "valid: a 0.5 x 0.08 m box needs its centre within x in [0.05, 0.75], y in [-0.76, 0.76]",
        base=WITH_OBSTACLES,
    )
    assert f.code == "off-table"
    f = check(
        OLD,
        "{move: arm, to: [0.45, 0.40, 0.01], speed: 1}",
        f"{DO}.to",
        "waypoint 1 (0.45, 0.4, 0.01) puts arm's bottom at z = -0.03 m, below the table top",
        base=WITH_OBSTACLES,
    )
    assert f.code == "range"


def test_a_path_through_the_robots_column() -> None:
    f = check(
        OLD,
        "{reach: post, to: [-0.15, -0.2], speed: 1}",
        f"{DO}.to",
        "a path through the robot's column: going from its start (0.2, 0.4, 0.2) to waypoint 1 "
        "(-0.15, -0.2, 0.2), post passes",
        "keep it at least 0.15 m from the base (0, 0) below z = 1 m",
        base=WITH_OBSTACLES,
    )
    assert f.code == "overlap"
    _check(
        "{move: post, through: [[0.1, -0.3], [0.5, -0.3]], speed: 1}",
        f"{DO}.through[0]",
        "from its start (0.2, 0.4, 0.2) to waypoint 1",
    )
    # lifted over the arm's column first, it may cross it
    s = parse_scenario(
        WITH_OBSTACLES.replace(
            OLD, "{move: post, through: [[0.2, 0.4, 1.3], [-0.15, -0.2, 1.3]], speed: 1}"
        )
    )
    assert s.interference[0].do.path[-1] == (-0.15, -0.2, 1.3)


def test_move_needs_a_speed_and_one_way_to_give_the_path() -> None:
    f = check(OLD, "{move: arm, to: [0.45, 0.1]}", DO, "missing key 'speed'", base=WITH_OBSTACLES)
    assert f.code == "missing-key"
    f = check(
        OLD,
        "{move: arm, to: [0.45, 0.1], through: [[0.45, 0.1]], speed: 1}",
        DO,
        "move takes exactly one of 'to: [x, y] or [x, y, z]' (one waypoint) or 'through: ",
        "(1 to 50 waypoints), got to, through",
        base=WITH_OBSTACLES,
    )
    assert f.code == "action"
    _check("{reach: arm, speed: 1}", DO, "got none")
    _check("{move: arm, to: [0.45, 0.1], speed: 2.5}", f"{DO}.speed", "in (0, 2]")
    _check("{move: arm, to: [0.45, 0.1], speed: 0}", f"{DO}.speed", "in (0, 2]")
    _check("{reach: arm, to: [0.45, 0.1], speed: 1, hold: -1}", f"{DO}.hold", "in [0, 3600]")
    _check("{move: arm, to: [0.45, 0.1], speed: 1, hold: 1}", f"{DO}.hold", "unknown key 'hold'")
    _check("{move: arm, to: [0.45], speed: 1}", f"{DO}.to", "expected [x, y] or [x, y, z]")
    _check("{move: arm, through: [0.45, 0.1], speed: 1}", f"{DO}.through", "'to: [x, y]'")
    _check("{move: arm, through: [], speed: 1}", f"{DO}.through", "1 to 50 waypoints, got 0")
    far = ", ".join(["[0.45, 0.1]"] * 51)
    _check(f"{{move: arm, through: [{far}], speed: 1}}", f"{DO}.through", "got 51")
    _check("{move: arm, through: [[0.45, 11]], speed: 1}", f"{DO}.through[0][1]", "[-10, 10]")


def test_the_path_of_an_unknown_obstacle_is_read_too() -> None:
    text = WITH_OBSTACLES.replace(OLD, "{move: arms, to: [0.45], speed: 5}")
    assert [f.key for f in findings_of(text)] == [f"{DO}.move", f"{DO}.to", f"{DO}.speed"]
