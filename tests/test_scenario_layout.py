"""Tests of mmrf_cli.scenario.layout and .geometry: blocks, regions and the robot on the table."""

from __future__ import annotations

from scenario_text import BASE, check, findings_of

from mmrf_cli.scenario.loader import parse_scenario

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
