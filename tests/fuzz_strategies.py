"""Hypothesis strategies for random valid scenarios (docs/scenario-format.md).

A drawn :class:`FuzzScenario` is plain data that writes itself as scenario YAML: two to four
cubes on the reachable band of the table (centres 0.35-0.65 m from the robot base, |y| <= 0.4,
at least 12 cm apart, as in the paper's scenarios), now and then one standing on another, an
optional region away from the blocks, a reachable goal (towers of the blocks, maybe with
``on-table`` under a tower, ``in`` the region and ``hand-empty``) and zero to three interference
events with every kind of trigger and action.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

from hypothesis import strategies as st

#: Block names: colour names, so that each block is also drawn in its own colour.
NAMES = ("red", "green", "blue", "yellow")
#: Edge lengths the Panda's gripper (8 cm open) takes comfortably [m].
SIZES = (0.04, 0.05, 0.05, 0.06)
#: The reachable band of the table: distance of a centre from the robot base [m].
REACH = (0.35, 0.65)
#: Bounds of a centre on the table: x at least this [m], |y| at most this [m].
MIN_X, MAX_ABS_Y = 0.25, 0.40
#: Least distance between two table-standing block centres [m].
GAP = 0.12
#: Spacing of the candidate centres [m].
GRID = 0.01
#: Edge of the square region, when there is one [m].
REGION_SIZE = 0.20
#: Least distance of a block centre from the region's edge [m] (no block under the region).
REGION_CLEARANCE = 0.06
#: Simulated time a run may take [s]: long enough for four blocks and their interference.
TIME_LIMIT = 150
#: Largest offset of a ``displace`` [m] and turn [rad]: slight interference.
MAX_PUSH, MAX_TURN = 0.05, 0.8

Point = tuple[float, float]


def _reachable_points() -> tuple[Point, ...]:
    points = []
    for i in range(round(MIN_X / GRID), round(REACH[1] / GRID) + 1):
        for j in range(-round(MAX_ABS_Y / GRID), round(MAX_ABS_Y / GRID) + 1):
            x, y = round(i * GRID, 2), round(j * GRID, 2)
            if REACH[0] <= math.hypot(x, y) <= REACH[1]:
                points.append((x, y))
    return tuple(points)


#: Every candidate centre of a block, a region or a ``put ... at`` point.
REACHABLE = _reachable_points()


@dataclass(frozen=True)
class FuzzBlock:
    """One cube: on the table at ``position`` or standing ``on`` another block."""

    name: str
    size: float
    yaw: float
    position: Point | None = None
    on: str | None = None

    def yaml(self) -> str:
        """The block's line in the ``blocks`` mapping."""
        place = f"on: {self.on}" if self.position is None else f"position: {_point(self.position)}"
        fields = f"size: {self.size:g}, color: {self.name}, {place}, yaw: {self.yaw:g}"
        return f"  {self.name}: {{{fields}}}"


@dataclass(frozen=True)
class FuzzScenario:
    """A random valid scenario and the run's seed.

    Attributes:
        blocks: the cubes, in file order.
        region: centre of the square region ``zone``, or None.
        goal: the goal predicates, as written.
        events: the interference events, each as ``(trigger, action)`` YAML flow text.
        seed: the scenario's seed, also the run's.
        layout_jitter: std of the start jitter [m].
    """

    blocks: tuple[FuzzBlock, ...]
    region: Point | None
    goal: tuple[str, ...]
    events: tuple[tuple[str, str], ...]
    seed: int
    layout_jitter: float

    @property
    def names(self) -> tuple[str, ...]:
        """The block names."""
        return tuple(b.name for b in self.blocks)

    def yaml(self) -> str:
        """The scenario file's text."""
        lines = [
            "name: fuzz",
            f"seed: {self.seed}",
            "blocks:",
            *(b.yaml() for b in self.blocks),
        ]
        if self.region is not None:
            size = f"[{REGION_SIZE}, {REGION_SIZE}]"
            lines += ["regions:", f"  zone: {{center: {_point(self.region)}, size: {size}}}"]
        lines += ["goal:", *(f"  - {g}" for g in self.goal)]
        if self.events:
            lines.append("interference:")
            for when, do in self.events:
                lines += [f"  - when: {when}", f"    do: {do}"]
        lines += [
            f"layout_jitter: {self.layout_jitter:g}",
            f"limits: {{time: {TIME_LIMIT}}}",
            "clock: model",
            "",
        ]
        return "\n".join(lines)


def _point(p: Point) -> str:
    return f"[{p[0]:.2f}, {p[1]:.2f}]"


def _far(p: Point, others: list[Point], gap: float) -> bool:
    return all(math.hypot(p[0] - q[0], p[1] - q[1]) >= gap for q in others)


def _clear_of_region(p: Point, region: Point | None) -> bool:
    if region is None:
        return True
    reach = REGION_SIZE / 2 + REGION_CLEARANCE
    return abs(p[0] - region[0]) >= reach or abs(p[1] - region[1]) >= reach


@st.composite
def layouts(draw: st.DrawFn) -> tuple[tuple[FuzzBlock, ...], Point | None]:
    """Two to four cubes, the first always on the table, and maybe a region."""
    region: Point | None = None
    if draw(st.integers(0, 3)) == 0:
        region = draw(st.sampled_from([p for p in REACHABLE if abs(p[1]) <= 0.28]))
    names = draw(st.permutations(NAMES))[: draw(st.integers(2, 4))]
    blocks: list[FuzzBlock] = []
    taken: list[Point] = []
    carrying: set[str] = set()  # blocks something already stands on
    for i, name in enumerate(names):
        size = draw(st.sampled_from(SIZES))
        yaw = round(draw(st.floats(-math.pi / 2, math.pi / 2)), 3)
        free = [p for p in REACHABLE if _far(p, taken, GAP) and _clear_of_region(p, region)]
        supports = [b.name for b in blocks if b.name not in carrying]
        stacked = i > 0 and supports and (not free or draw(st.integers(0, 4)) == 0)
        if stacked:
            below = draw(st.sampled_from(supports))
            carrying.add(below)
            blocks.append(FuzzBlock(name, size, yaw, on=below))
            continue
        if not free:  # no room left on the band and nothing to stand on
            break
        p = draw(st.sampled_from(free))
        taken.append(p)
        blocks.append(FuzzBlock(name, size, yaw, position=p))
    return tuple(blocks), region


@st.composite
def goals(draw: st.DrawFn, names: tuple[str, ...], region: Point | None) -> tuple[str, ...]:
    """A reachable goal: one or two towers of the blocks, maybe more facts around them."""
    order = draw(st.permutations(names))
    towers: list[list[str]] = []
    rest = list(order)
    while len(rest) >= 2 and (not towers or draw(st.booleans())):
        height = draw(st.integers(2, len(rest)))
        towers.append(rest[:height])
        rest = rest[height:]
    facts: list[str] = []
    for tower in towers:
        facts += [f"on {up} {down}" for down, up in itertools.pairwise(tower)]
        base = tower[0]
        if region is not None and draw(st.integers(0, 2)) == 0:
            facts.append(f"in {base} zone")
            region = None  # one tower at most in the region: it has room for one
        elif draw(st.booleans()):
            facts.append(f"on-table {base}")
    if region is not None and rest and draw(st.booleans()):
        facts.append(f"in {rest[0]} zone")
    if draw(st.booleans()):
        facts.append("hand-empty")
    return tuple(draw(st.permutations(facts)))


def _subtasks(names: tuple[str, ...], region: Point | None) -> list[str]:
    surfaces = [*names, "table", *(["zone"] if region is not None else [])]
    out = []
    for b in names:
        out += [f"move_free {b}", f"pick {b}"]
        out += [f"{kind} {b} {s}" for kind in ("move_hold", "place") for s in surfaces if s != b]
    return out


@st.composite
def triggers(draw: st.DrawFn, subtasks: list[str]) -> str:
    """``start``, ``{at: t}``, ``{before: subtask}`` or ``{after: subtask}``."""
    kind = draw(st.sampled_from(("start", "at", "before", "after")))
    if kind == "start":
        return "start"
    if kind == "at":
        return f"{{at: {draw(st.integers(0, 400)) / 10:g}}}"
    return f"{{{kind}: {draw(st.sampled_from(subtasks))}}}"


@st.composite
def actions(draw: st.DrawFn, names: tuple[str, ...], region: Point | None) -> str:
    """Any interference action on a block of ``names``."""
    target = draw(st.sampled_from(names))
    kinds = [
        "displace",
        "restore",
        "put on",
        "put at",
        "block",
        *(["put in"] * (region is not None)),
    ]
    kind = draw(st.sampled_from(kinds))
    if kind == "displace":
        push = st.integers(-round(MAX_PUSH * 1000), round(MAX_PUSH * 1000)).map(lambda v: v / 1000)
        by = [draw(push), draw(push)]
        if draw(st.booleans()):
            by.append(round(draw(st.floats(-MAX_TURN, MAX_TURN)), 3))
        return f"{{displace: {target}, by: [{', '.join(f'{v:g}' for v in by)}]}}"
    if kind == "restore":
        return f"{{restore: {target}}}"
    if kind == "put on":
        other = draw(st.sampled_from([n for n in names if n != target]))
        return f"{{put: {target}, on: {other}}}"
    if kind == "put at":
        return f"{{put: {target}, at: {_point(draw(st.sampled_from(REACHABLE)))}}}"
    if kind == "put in":
        return f"{{put: {target}, in: zone}}"
    return f"{{block: {target}, for: {draw(st.integers(5, 60)) / 10:g}}}"


@st.composite
def fuzz_scenarios(draw: st.DrawFn) -> FuzzScenario:
    """A random valid scenario with a random interference timeline and seed."""
    blocks, region = draw(layouts())
    names = tuple(b.name for b in blocks)
    goal = draw(goals(names, region))
    subtasks = _subtasks(names, region)
    events = tuple(
        (draw(triggers(subtasks)), draw(actions(names, region)))
        for _ in range(draw(st.integers(0, 3)))
    )
    return FuzzScenario(
        blocks=blocks,
        region=region,
        goal=goal,
        events=events,
        seed=draw(st.integers(0, 2**16)),
        layout_jitter=draw(st.sampled_from((0.0, 0.005))),
    )
