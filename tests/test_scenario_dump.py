"""Tests of mmrf_cli.scenario.dump: scenarios written and read back, and edits of real files."""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import pytest
from conftest import SCENARIOS
from hypothesis import given, settings
from hypothesis import strategies as st
from scenario_text import BASE, PATH, without_lines

from mmrf_cli.core.predicates import Fact
from mmrf_cli.core.subtask import SubtaskRef, SubtaskType
from mmrf_cli.errors import ScenarioError
from mmrf_cli.scenario import (
    COLORS,
    Action,
    ActionKind,
    Block,
    Clock,
    Interference,
    Limits,
    Obstacle,
    Region,
    Robot,
    Scenario,
    Sensing,
    Shape,
    Table,
    Trigger,
    TriggerKind,
)
from mmrf_cli.scenario.loader import dump_scenario, load_scenario, parse_scenario
from mmrf_cli.scenario.records import DEFAULT_DOMAIN

SCENARIO_FILES = sorted(SCENARIOS.glob("*.yaml"))

# -- round trips ----------------------------------------------------------------------------------


@pytest.mark.parametrize("path", SCENARIO_FILES, ids=lambda p: p.name)
def test_round_trip_of_the_scenario_files(path: Path) -> None:
    s = load_scenario(path)
    text = dump_scenario(s)
    again = parse_scenario(text, s.source)
    assert without_lines(again) == without_lines(s)
    assert dump_scenario(again) == text  # the dump is a fixed point
    assert parse_scenario(dump_scenario(again), s.source) == again


#: What a scenario's texts may hold: no control characters, no unpaired surrogates.
PRINTABLE_CHARS = st.characters(
    blacklist_categories=("Cc", "Cs"), blacklist_characters="\ufffe\uffff"
)
PRINTABLE = st.text(alphabet=PRINTABLE_CHARS, min_size=1)


def _obstacle(
    draw: st.DrawFn, name: str, xy: tuple[float, float], color: st.SearchStrategy
) -> Obstacle:
    """A small obstacle of any shape at ``xy``: upright (and maybe turned by a yaw) or at a
    random orientation, standing or floating."""
    shape = draw(st.sampled_from(Shape))
    height = draw(st.floats(0.02, 0.5))
    if shape is Shape.BOX:
        size = (draw(st.floats(0.02, 0.08)), draw(st.floats(0.02, 0.08)), height)
    elif shape is Shape.SPHERE:
        size = (2 * draw(st.floats(0.01, 0.04)),) * 3
    else:
        radius = draw(st.floats(0.01, 0.04))
        size = (2 * radius, 2 * radius, height)
    turned = shape is not Shape.SPHERE and draw(st.booleans())
    orientation = None
    if turned:
        unit = st.tuples(*[st.floats(-1, 1)] * 4)
        q = draw(unit.filter(lambda v: sum(x * x for x in v) > 0.1))
        n = math.sqrt(sum(x * x for x in q))
        orientation = tuple(x / n for x in q)
        # the footprint of a turned obstacle is its bounding box's: keep it small
        size = (size[0], size[1], min(size[2], 0.08))
    o = Obstacle(name, shape, size, (0.0, 0.0, 0.0), orientation=orientation)
    z = o.extents[2] + draw(st.one_of(st.just(0.0), st.floats(0, 0.5)))
    return Obstacle(
        name,
        shape,
        size,
        (*xy, z),
        yaw=0.0 if turned or shape is Shape.SPHERE
        else draw(st.one_of(st.just(0.0), st.floats(-math.pi, math.pi))),
        color=draw(st.one_of(st.just(Obstacle.color), color)),
        orientation=orientation,
    )


def _blocks(
    draw: st.DrawFn, names: list[str], corner: tuple[float, float], color: st.SearchStrategy
) -> list[Block]:
    """Blocks on the table, on a 0.15 m grid (cells 0..4 in x and y) from the table's
    ``corner`` so that they never overlap, or on top of another block."""
    x0, y0 = corner
    cells = draw(st.permutations([(i, j) for i in range(5) for j in range(5)]))
    blocks: list[Block] = []
    tops: list[str] = []  # blocks nothing stands on yet
    for k, name in enumerate(names):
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
    return blocks


def _goal(draw: st.DrawFn, blocks: list[str], regions: list[str]) -> list[Fact]:
    """A consistent goal: a tower of some blocks, the others on the table or in a region."""
    order = draw(st.permutations(blocks))
    height = draw(st.integers(1, len(order)))
    goal = [Fact("on", pair) for pair in itertools.pairwise(order[:height])]
    for name in order[height - 1 :]:
        where = draw(st.sampled_from(["none", "table", *regions]))
        if where == "table":
            goal.append(Fact("on-table", (name,)))
        elif where != "none":
            goal.append(Fact("in", (name, where)))
    if draw(st.booleans()) or not goal:
        goal.append(Fact("hand-empty"))
    return goal


def _trigger(blocks: list[str], regions: list[str], limits: Limits) -> st.SearchStrategy:
    """Any trigger: the start, a time within the limit, or before or after any subtask."""
    surfaces = [*blocks, *regions, "table"]
    subtask = st.one_of(
        st.builds(
            lambda t, b: SubtaskRef(t, (b,)),
            st.sampled_from([SubtaskType.PICK, SubtaskType.MOVE_FREE]),
            st.sampled_from(blocks),
        ),
        st.builds(
            lambda t, b, s: SubtaskRef(t, (b, s)),
            st.sampled_from([SubtaskType.PLACE, SubtaskType.MOVE_HOLD]),
            st.sampled_from(blocks),
            st.sampled_from(surfaces),
        ).filter(lambda r: r.args[0] != r.args[1]),
    )
    return st.one_of(
        st.just(Trigger(TriggerKind.START)),
        st.builds(
            lambda t: Trigger(TriggerKind.AT, time=t),
            st.floats(0, limits.time, exclude_max=True),
        ),
        st.builds(
            lambda k, r: Trigger(k, subtask=r),
            st.sampled_from([TriggerKind.BEFORE, TriggerKind.AFTER]),
            subtask,
        ),
    )


def _actions(
    table: Table, blocks: list[str], regions: list[str], obstacles: list[Obstacle],
    band: tuple[st.SearchStrategy, float],
) -> list[st.SearchStrategy]:
    """Every kind of action on these blocks, regions and obstacles; an obstacle moves within
    ``band`` (its x strategy and its y)."""
    target = st.sampled_from(blocks)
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
    if len(blocks) > 1:
        actions.append(
            st.builds(
                lambda p: Action(ActionKind.PUT, p[0], on=p[1]),
                st.permutations(blocks).map(lambda p: p[:2]),
            )
        )
    if regions:
        actions.append(
            st.builds(
                lambda b, r: Action(ActionKind.PUT, b, region=r), target, st.sampled_from(regions)
            )
        )
    xs, y = band
    for o in obstacles:
        lift = st.floats(o.extents[2], o.extents[2] + 0.5)
        path = st.lists(st.tuples(xs, st.just(y), lift), min_size=1, max_size=4)
        speed = st.floats(0.01, 2.0)
        common = {"target": st.just(o.name), "path": path.map(tuple), "speed": speed}
        actions.append(st.builds(Action, st.just(ActionKind.MOVE), **common))
        actions.append(
            st.builds(Action, st.just(ActionKind.REACH), **common, duration=st.floats(0, 60))
        )
    return actions


@st.composite
def _scenario_strategy(draw: st.DrawFn) -> Scenario:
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
    n_obstacles = draw(st.integers(0, min(3, len(names) - n_regions - 1)))
    region_names = names[:n_regions]
    obstacle_names = names[n_regions : n_regions + n_obstacles]
    block_names = names[n_regions + n_obstacles :]
    color = st.one_of(
        st.sampled_from(list(COLORS.values())),
        st.tuples(*[st.floats(0, 1)] * 3).map(lambda c: (*c, 1.0)),
        st.tuples(*[st.floats(0, 1)] * 4),
    )
    blocks = _blocks(draw, block_names, (x0, y0), color)
    regions = tuple(
        Region(
            name,
            center=(x0 + 0.16 + 0.3 * k, table.center[1] + table.size[1] / 2 - 0.16),
            size=(draw(st.floats(0.05, 0.3)), draw(st.floats(0.05, 0.3))),
            color=draw(color),
        )
        for k, name in enumerate(region_names)
    )
    # Obstacles in a band beyond the blocks' grid (y0 + 0.9), far from the robot base in the
    # table's corner, small enough never to overlap each other or leave the table.
    obstacles = [_obstacle(draw, name, (x0 + 0.1 + 0.2 * k, y0 + 0.9), color)
                 for k, name in enumerate(obstacle_names)]
    goal = _goal(draw, block_names, region_names)
    limits = Limits(*(draw(st.floats(0.1, 3600)) for _ in range(3)))
    actions = _actions(table, block_names, region_names, obstacles,
                       (st.floats(x0 + 0.1, x0 + 0.5), y0 + 0.9))
    events = draw(st.lists(
        st.builds(Interference, _trigger(block_names, region_names, limits), st.one_of(actions)),
        max_size=4,
    ))
    source = draw(st.sampled_from([None, SCENARIOS / "generated.yaml"]))
    far_corner = (x0 + table.size[0] - 0.1, y0 + 0.1)  # at least 0.34 m from every obstacle
    base = far_corner if obstacles else table.center
    return Scenario(
        name=draw(PRINTABLE.filter(str.strip)),
        domain=draw(st.sampled_from([DEFAULT_DOMAIN, Path(__file__).resolve()])),
        description=draw(st.text(alphabet=PRINTABLE_CHARS)),
        seed=draw(st.integers(0, 2**32 - 1)),
        robot=Robot(base=base, speed=draw(st.floats(0.01, 1.0))),
        table=table,
        blocks=tuple(blocks),
        regions=regions,
        obstacles=tuple(obstacles),
        goal=tuple(goal),
        interference=tuple(events),
        layout_jitter=draw(st.floats(0, 0.05, allow_nan=False, allow_infinity=False)),
        limits=limits,
        sensing=Sensing(draw(st.floats(0, 0.05))),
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


OBSTACLES = """\
obstacles:
  wall: {shape: box, size: [0.04, 0.50, 0.30], position: [0.75, 0.0], yaw: 0.3, color: gray}
  post: {shape: cylinder, radius: 0.03, height: 0.40, position: [0.40, 0.60]}
  arm:  {size: [0.50, 0.08, 0.08], position: [0.45, 0.75, 0.20], color: [0.9, 0.7, 0.6]}
"""


def test_round_trip_of_obstacles_and_their_actions() -> None:
    text = BASE.replace("goal:", OBSTACLES + "goal:") + (
        "  - when: {at: 2.0}\n"
        "    do: {move: arm, to: [0.45, 0.10], speed: 0.3}\n"
        "  - when: {before: place green red}\n"
        "    do: {reach: arm, through: [[0.45, 0.40], [0.45, 0.05, 0.18]], speed: 0.5}\n"
    )
    s = parse_scenario(text, PATH)
    dumped = dump_scenario(s)
    assert "  post: {shape: cylinder, radius: 0.03, height: 0.4, position: [0.4, 0.6, 0.2]}" in (
        dumped
    )
    assert "yaw: 0.3, color: gray}" in dumped and "color: [0.9, 0.7, 0.6]" in dumped
    assert "do: {move: arm, to: [0.45, 0.1, 0.2], speed: 0.3}" in dumped
    assert "speed: 0.5, hold: 1.0}" in dumped
    again = parse_scenario(dumped, PATH)
    assert without_lines(again) == without_lines(s)
    assert dump_scenario(again) == dumped
