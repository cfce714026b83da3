"""Tests of mmrf_cli.scenario.obstacles: the obstacles section, and where obstacles may stand."""

from __future__ import annotations

import pytest
from scenario_text import PATH, WITH_OBSTACLES, check, findings_of, line_of

from mmrf_cli.scenario import COLORS, Obstacle, Shape
from mmrf_cli.scenario.geometry import Outline, distance_to, swept_distance
from mmrf_cli.scenario.loader import parse_scenario
from mmrf_cli.scenario.obstacles import ROBOT_CLEARANCE, ROBOT_HEIGHT

BASE = WITH_OBSTACLES
WALL = "position: [0.80, 0.0]"
POST = "position: [0.20, 0.40]"
ARM = "position: [0.45, 0.75, 0.20]"


def test_obstacles_load_with_their_defaults() -> None:
    s = parse_scenario(BASE, PATH)
    assert s.obstacles == (
        Obstacle("wall", Shape.BOX, (0.04, 0.5, 0.3), (0.8, 0.0, 0.15), color=COLORS["gray"]),
        Obstacle("post", Shape.CYLINDER, (0.06, 0.06, 0.4), (0.2, 0.4, 0.2)),
        Obstacle("arm", Shape.BOX, (0.5, 0.08, 0.08), (0.45, 0.75, 0.2), color=COLORS["pink"]),
    )
    assert s.obstacle("post").radius == pytest.approx(0.03)
    assert s.obstacles[1].color == Obstacle.color and s.obstacles[0].yaw == 0.0
    # obstacles are not PDDL objects
    assert set(s.object_types()) == {"red", "green", "blue", "yellow", "left", "right"}


def test_a_turned_wall_and_a_floating_board_over_blocks_are_fine() -> None:
    text = BASE.replace(WALL, "position: [0.80, 0.0], yaw: 0.5").replace(
        ARM, "position: [0.50, -0.20, 0.20]"
    )  # the arm floats over red
    s = parse_scenario(text)
    assert s.obstacle("wall").yaw == 0.5 and s.obstacle("arm").position[2] == 0.2


def test_sizes_must_be_positive() -> None:
    f = check(
        "size: [0.04, 0.50, 0.30]", "size: [0.04, 0, 0.30]", "obstacles.wall.size[1]", base=BASE
    )
    assert f.code == "range" and "in (0, 2]" in f.message and "got 0" in f.message
    check(
        "size: [0.04, 0.50, 0.30]",
        "size: [-0.04, 0.5, 0.3]",
        "obstacles.wall.size[0]",
        "got -0.04",
        base=BASE,
    )
    check("radius: 0.03", "radius: -1", "obstacles.post.radius", "in (0, 1]", base=BASE)
    check("height: 0.40", "height: 2.5", "obstacles.post.height", "in (0, 2]", base=BASE)
    check(
        "size: [0.04, 0.50, 0.30]",
        "size: [0.04, 0.5]",
        "obstacles.wall.size",
        "[x, y, z]",
        base=BASE,
    )


def test_keys_of_the_other_shape_name_the_right_ones() -> None:
    f = check(
        "color: pink}",
        "color: pink, radius: 0.1}",
        "obstacles.arm.radius",
        "'radius' is a cylinder's key; a box takes 'size: [x, y, z]'",
        "shape: cylinder",
        base=BASE,
    )
    assert f.code == "unknown-key"
    check(
        "radius: 0.03, height: 0.40,",
        "radius: 0.03, height: 0.40, size: [1, 1, 1],",
        "obstacles.post.size",
        "a cylinder takes 'radius' and 'height'",
        base=BASE,
    )
    f = check(
        "radius: 0.03, height: 0.40,",
        "radius: 0.03,",
        "obstacles.post",
        "missing key 'height', which a cylinder needs",
        base=BASE,
    )
    assert f.code == "missing-key"
    check(
        "size: [0.04, 0.50, 0.30], ",
        "",
        "obstacles.wall",
        "missing key 'size'",
        line=line_of(BASE, "wall:"),
        base=BASE,
    )
    check(
        "shape: box", "shape: cone", "obstacles.wall.shape", "unknown shape 'cone'", base=BASE
    )


def test_a_block_overlapping_an_obstacle() -> None:
    f = check(
        WALL,
        "position: [0.52, -0.2]",
        "obstacles.wall.position",
        f"wall overlaps block red (line {line_of(BASE, 'red:    {')})",
        "they may touch",
        base=BASE,
    )
    assert f.code == "overlap"
    parse_scenario(BASE.replace(WALL, "position: [0.545, -0.2]"))  # touching red


def test_two_obstacles_overlapping() -> None:
    f = check(
        ARM,
        "position: [0.20, 0.40, 0.20]",
        "obstacles.arm.position",
        f"arm overlaps obstacle post (line {line_of(BASE, 'post:')})",
        base=BASE,
    )
    assert f.code == "overlap"
    parse_scenario(BASE.replace(ARM, "position: [0.20, 0.40, 0.44]"))  # lying on the post


def test_an_obstacle_off_the_table() -> None:
    f = check(
        WALL,
        "position: [1.0, 0.0]",
        "obstacles.wall.position",
        "wall at (1, 0) is off the table",
        "x in [-0.18, 0.98], y in [-0.55, 0.55]",
        base=BASE,
    )
    assert f.code == "off-table"
    check(POST, "position: [0.20, -0.79]", "obstacles.post.position", "radius 0.03 m", base=BASE)
    check(
        WALL,
        "position: [0.80, -0.7], yaw: 1.5708",
        "obstacles.wall.position",
        "a 0.04 x 0.5 m box turned by 1.5708 rad needs its centre within x in [0.05, 0.75]",
        base=BASE,
    )


def test_an_obstacle_below_the_table_top() -> None:
    f = check(
        ARM,
        "position: [0.45, 0.75, 0.02]",
        "obstacles.arm.position",
        "below the table top",
        "z >= 0.04",
        base=BASE,
    )
    assert f.code == "range"


def test_an_obstacle_in_the_robots_column() -> None:
    f = check(
        POST,
        "position: [0.10, 0.05]",
        "obstacles.post.position",
        "post overlaps the robot",
        "keep it at least 0.15 m from the base (0, 0)",
        base=BASE,
    )
    assert f.code == "overlap"
    # above the arm's column it may be anywhere
    parse_scenario(BASE.replace(ARM, "position: [0.10, 0.0, 1.05]"))
    # a robot base that could not be read is not measured against
    text = BASE.replace(POST, "position: [0.10, 0.05]").replace(
        "name: base", "name: base\nrobot: {base: [0.0]}"
    )
    assert [f.key for f in findings_of(text)] == ["robot.base"]


def test_obstacle_names_share_the_name_space_and_are_no_surface() -> None:
    f = check(
        "  arm:  {",
        "  red:  {",
        "obstacles.red",
        "already the name of a block",
        "blocks, regions and obstacles need different names",
        base=BASE,
    )
    assert f.code == "duplicate-name"
    f = check(
        "- on blue green",
        "- on blue wall",
        "goal[1]",
        "'wall' is an obstacle, but 'on blue wall' needs a block there",
        base=BASE,
    )
    assert f.code == "wrong-kind"
    check("- on blue green", "- gripper-on wall", "goal[1]", "'wall' is an obstacle", base=BASE)
    check("  arm:  {", "  table:  {", "obstacles.table", "reserved word", base=BASE)


def test_at_most_64_obstacles() -> None:
    many = "".join(
        f"  o{i}: {{size: [0.01, 0.01, 0.01], position: [0.9, 0.0, {1.1 + i / 10}]}}\n"
        for i in range(65)
    )
    text = BASE.replace(
        BASE[BASE.index("obstacles:\n") : BASE.index("goal:")], "obstacles:\n" + many
    )
    (f,) = findings_of(text)
    assert (f.key, f.code) == ("obstacles", "range") and "at most 64" in f.message


def test_swept_and_point_distances() -> None:
    box = Outline(0.0, 0.0, 0.1, 0.05, 0.0, 0.0, 0.1)
    assert distance_to(box, 0.3, 0.0) == pytest.approx(0.2)
    assert distance_to(box, 0.05, 0.0) == 0.0
    assert swept_distance(box, (-1.0, 0.2), (1.0, 0.2), (0.0, 0.0)) == pytest.approx(0.15)
    disc = Outline(0.0, 0.0, 0.1, 0.1, 0.0, 0.0, 0.1, round=True)
    assert swept_distance(disc, (-1.0, 0.5), (1.0, 0.5), (0.0, 0.0)) == pytest.approx(0.4)
    assert (ROBOT_CLEARANCE, ROBOT_HEIGHT) == (0.15, 1.0)


def test_obstacles_at_any_pose_read_their_orientation_and_stand_on_their_lowest_point() -> None:
    import math

    text = BASE.replace(WALL, "position: [0.80, 0.0], rpy: [0.0, 1.5707963267948966, 0.0]")
    text = text.replace(
        "radius: 0.03, height: 0.40, position: [0.20, 0.40]",
        "radius: 0.03, height: 0.40, position: [0.20, 0.40], orientation: [1, 0, 0, 1]",
    ).replace(ARM, "position: [0.45, 0.75, 0.20], shape: sphere, radius: 0.05").replace(
        "arm:  {size: [0.50, 0.08, 0.08], ", "arm:  {"
    )
    s = parse_scenario(text, PATH)
    wall, post, arm = s.obstacle("wall"), s.obstacle("post"), s.obstacle("arm")
    # The wall turned by 90 degrees about y: lying, 0.30 m long in x and 0.04 m high.
    assert wall.orientation == pytest.approx((0.0, math.sqrt(0.5), 0.0, math.sqrt(0.5)))
    assert wall.extents == pytest.approx((0.15, 0.25, 0.02))
    assert wall.position[2] == pytest.approx(0.02)  # standing on its lowest point
    # The post lying along y (its axis turned from z onto -y), its quaternion normalised.
    assert post.orientation == pytest.approx((math.sqrt(0.5), 0.0, 0.0, math.sqrt(0.5)))
    assert post.extents == pytest.approx((0.03, 0.2, 0.03))
    assert arm.shape is Shape.SPHERE and arm.radius == pytest.approx(0.05)
    assert arm.position == (0.45, 0.75, 0.2)


def test_one_way_of_turning_an_obstacle_and_a_real_quaternion() -> None:
    f = check(WALL, WALL + ", yaw: 0.3, rpy: [0, 0, 0.3]", "obstacles.wall.rpy",
              "give one of 'yaw', 'rpy' and 'orientation', not yaw and rpy", base=BASE)
    assert f.code == "conflict"
    check(WALL, WALL + ", orientation: [0, 0, 0, 0]", "obstacles.wall.orientation",
          "length 0", "[0, 0, 0, 1] is upright", base=BASE)
    check(WALL, WALL + ", orientation: [0, 0, 1]", "obstacles.wall.orientation",
          "a quaternion [x, y, z, w]", base=BASE)
    check(WALL, WALL + ", rpy: [0, 9, 0]", "obstacles.wall.rpy[1]", "got 9", base=BASE)
    findings = findings_of(BASE.replace("color: pink}", "color: pink, shape: sphere}"))
    assert [f.key for f in findings] == ["obstacles.arm.size", "obstacles.arm"]
    assert "'size' is a box's key; a sphere takes 'radius'" in findings[0].message
    assert "missing key 'radius'" in findings[1].message


def test_a_turned_obstacle_is_checked_by_its_bounding_box() -> None:
    # Upright, the wall's 4 cm stand clear of the table's edge; lying along x (turned about y)
    # it is 30 cm long and its end leaves the table.
    text = BASE.replace(WALL, "position: [0.94, 0.0]")
    parse_scenario(text, PATH)
    (f,) = findings_of(text.replace("position: [0.94, 0.0]",
                                    "position: [0.94, 0.0], rpy: [0, 1.5708, 0]"))
    assert f.code == "off-table" and f.key == "obstacles.wall.position"


def test_the_yaml_of_a_turned_obstacle_reads_back_the_same() -> None:
    from mmrf_cli.scenario.dump import dump_scenario

    text = BASE.replace(WALL, "position: [0.80, 0.0], rpy: [0.3, 0.2, 0.1]").replace(
        ARM, "position: [0.45, 0.75, 0.20], shape: sphere, radius: 0.05"
    ).replace("arm:  {size: [0.50, 0.08, 0.08], ", "arm:  {")
    s = parse_scenario(text, PATH)
    again = parse_scenario(dump_scenario(s), PATH)
    assert again.obstacles == s.obstacles
