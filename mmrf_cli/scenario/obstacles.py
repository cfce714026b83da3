"""The obstacles of a scenario: where they stand at the start, and where ``move`` and ``reach``
may carry them.

An obstacle is a box (``size: [x, y, z]``), a cylinder (``radius``, ``height``; its axis along
its own z) or a sphere (``radius``) that stands on the table (``position: [x, y]``: its lowest
point on the table top) or floats with its centre at ``position: [x, y, z]`` (a shelf board, a
person's arm). It is upright, turned by ``yaw`` about z, or oriented at will by ``rpy: [roll,
pitch, yaw]`` (fixed axes, as URDF) or ``orientation: [x, y, z, w]`` (a quaternion), one of
the three at most. A turned obstacle is checked against the table, the blocks and the
robot's column by its bounding box in the world (conservative: never a false "free").
Obstacles are not objects of the task: no goal or subtask names one. The checks, each
against what was read without a problem: its footprint (its rectangle turned by its yaw, a
cylinder's or sphere's circle) lies on the table, its bottom is not below the table top, it
overlaps no block (at its start, stacks resolved) and no other obstacle (footprints and
heights both overlapping: touching is fine), and it keeps out of the robot's column: the
vertical cylinder of radius :data:`ROBOT_CLEARANCE` around the robot base, up to
:data:`ROBOT_HEIGHT`. Every waypoint of a ``move`` or ``reach`` is checked alike (on the table,
not below its top), and so is every straight stretch between them (from the obstacle's start
on) against the robot's column, with the area its footprint sweeps. Regions may
lie under obstacles.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace

from mmrf_cli.scenario import Obstacle, Shape, Table
from mmrf_cli.scenario.geometry import (
    TOUCH,
    Footprint,
    Outline,
    block_outline,
    distance_to,
    heights_overlap,
    off_table,
    outlines_overlap,
    swept_distance,
)
from mmrf_cli.scenario.layout import LayoutReader
from mmrf_cli.scenario.names import Names
from mmrf_cli.scenario.ranges import (
    COORDINATE,
    MAX_OBSTACLES,
    OBSTACLE_RADIUS,
    OBSTACLE_SIZE,
)
from mmrf_cli.scenario.turns import read_turn
from mmrf_cli.scenario.yaml_lines import Fields

#: The robot's column is a vertical cylinder of this radius [m] around the robot base: the arm's
#: base links and shoulder; no obstacle may come closer than this to the base.
ROBOT_CLEARANCE = 0.15
#: The robot's column reaches from the table top up to this height [m]: above it (a shelf over
#: the arm) an obstacle may be anywhere.
ROBOT_HEIGHT = 1.0
OBSTACLE_KEYS = (
    "shape", "size", "radius", "height", "position", "yaw", "rpy", "orientation", "color",
)
SHAPES = tuple(s.value for s in Shape)
#: The keys each shape takes, and how to write them.
_SHAPE_KEYS = {"box": ("size",), "cylinder": ("radius", "height"), "sphere": ("radius",)}
_SHAPE_FORM = {
    "box": "'size: [x, y, z]'", "cylinder": "'radius' and 'height'", "sphere": "'radius'",
}
_OTHER_SHAPE = {
    "box": "or give 'shape: cylinder' with 'radius' and 'height'",
    "cylinder": "or leave out 'shape' for a box with 'size: [x, y, z]'",
    "sphere": "or leave out 'shape' for a box with 'size: [x, y, z]'",
}
_POSITION_FORM = "[x, y] (standing on the table) or [x, y, z] (its centre)"

Point = tuple[float, float, float]


def outline(o: Obstacle, position: Point | None = None) -> Outline:
    """The obstacle as an outline, with its centre at ``position`` (default: its start): its
    footprint and height span; for a turned one, those of its bounding box in the world."""
    x, y, z = position if position is not None else o.position
    if o.shape is Shape.SPHERE:
        r = o.radius
        return Outline(x, y, r, r, 0.0, z - r, z + r, True)
    if o.orientation is not None:
        ex, ey, ez = o.extents
        return Outline(x, y, ex, ey, 0.0, z - ez, z + ez, False)
    hx, hy, hz = o.half_extents
    return Outline(x, y, hx, hy, o.yaw, z - hz, z + hz, o.shape is Shape.CYLINDER)


def _what(o: Obstacle) -> str:
    if o.shape is Shape.SPHERE:
        return f"a sphere of radius {o.radius:g} m"
    if o.orientation is not None:
        return f"a turned {o.shape.value} (its bounding box {2 * o.extents[0]:.3g} x " \
            f"{2 * o.extents[1]:.3g} m)"
    if o.shape is Shape.CYLINDER:
        return f"a cylinder of radius {o.radius:g} m"
    turned = f" turned by {o.yaw:g} rad" if o.yaw else ""
    return f"a {o.size[0]:g} x {o.size[1]:g} m box{turned}"


def _off_table(table: Table, o: Obstacle, at: Outline) -> str | None:
    """Where the centre would be valid, when the footprint at ``at`` leaves the table; else None."""
    mx, my = at.margins()
    hx, hy = table.size[0] / 2 - mx, table.size[1] / 2 - my
    if abs(at.x - table.center[0]) <= hx + TOUCH and abs(at.y - table.center[1]) <= hy + TOUCH:
        return None
    if hx < 0 or hy < 0:
        return f"{_what(o)} is larger than the table ({table.size[0]:g} x {table.size[1]:g} m)"
    return f"{_what(o)} needs its centre within {off_table(table, mx, my)}"


class ObstacleReader:
    """Reads the ``obstacles`` section into records, reporting to ``fields``."""

    def __init__(self, fields: Fields, names: Names, layout: LayoutReader) -> None:
        self.f, self.names, self.layout = fields, names, layout
        #: The obstacles read and placed without a problem: ``move`` and ``reach`` are checked
        #: against these only.
        self.checked: dict[str, Obstacle] = {}

    def read(
        self,
        value: object,
        table: Table | None,
        blocks: Mapping[str, Footprint],
        base: tuple[float, float] | None,
    ) -> tuple[Obstacle, ...]:
        """Reads the obstacles (file order) and checks where they stand.

        Args:
            value: the ``obstacles`` value.
            table: the table; None when it could not be read (nothing is checked against it).
            blocks: the blocks placed without a problem, at their start.
            base: the robot base (x, y); None when it could not be read.
        """
        if value is None:
            return ()
        specs = self.f.mapping(
            value, "obstacles", None, (), "a mapping of obstacle names to obstacles"
        )
        if specs is None:
            return ()
        if len(specs) > MAX_OBSTACLES:
            self.f.error(
                "obstacles",
                f"{len(specs)} obstacles; a scenario has at most {MAX_OBSTACLES}",
                "range",
            )
            return ()
        obstacles: list[Obstacle] = []
        good: list[Obstacle] = []
        for name, spec in specs.items():
            key = f"obstacles.{name}"
            if not self.layout.check_name(name, key, "obstacle"):
                continue
            if not self.names.add(name, "obstacle", key):
                continue
            before = len(self.f.findings)
            obstacle = self._obstacle(name, spec, key)
            if obstacle is not None:
                obstacles.append(obstacle)
                if len(self.f.findings) == before:
                    good.append(obstacle)
        for i, o in enumerate(good):
            before = len(self.f.findings)
            self._place(o, good[:i], table, blocks, base)
            if len(self.f.findings) == before:
                self.checked[o.name] = o
        return tuple(obstacles)

    def _obstacle(self, name: str, value: object, key: str) -> Obstacle | None:
        """The obstacle; None after a problem with its shape, size or position."""
        spec = self.f.mapping(value, key, OBSTACLE_KEYS, ("position",))
        if spec is None:
            return None
        shape = (
            self.f.choice(spec["shape"], f"{key}.shape", SHAPES, "shape")
            if "shape" in spec
            else "box"
        )
        if shape is not None:
            for other in (s for s in SHAPES if s != shape):
                for field in _SHAPE_KEYS[other]:
                    if field in spec and field not in _SHAPE_KEYS[shape]:
                        self.f.error(
                            f"{key}.{field}",
                            f"'{field}' is a {other}'s key; a {shape} takes "
                            f"{_SHAPE_FORM[shape]} ({_OTHER_SHAPE[shape]})",
                            "unknown-key",
                        )
                        spec = {k: v for k, v in spec.items() if k != field}
            for field in _SHAPE_KEYS[shape]:
                if field not in spec:
                    self.f.error(
                        key,
                        f"missing key '{field}', which a {shape} needs ({_SHAPE_FORM[shape]})",
                        "missing-key",
                    )
        size = (
            self.f.vector(spec["size"], f"{key}.size", "[x, y, z]", (3,), **OBSTACLE_SIZE)
            if "size" in spec
            else None
        )
        radius, height = (
            self.f.number(spec[k], f"{key}.{k}", **bounds) if k in spec else None
            for k, bounds in (("radius", OBSTACLE_RADIUS), ("height", OBSTACLE_SIZE))
        )
        position = (
            self.f.vector(spec["position"], f"{key}.position", _POSITION_FORM, (2, 3), **COORDINATE)
            if "position" in spec
            else None
        )
        yaw, orientation = read_turn(self.f, spec, key)
        color = self.layout.color(spec["color"], f"{key}.color") if "color" in spec else None
        if shape == "box" and size is not None:
            extent: Point | None = size  # type: ignore[assignment]
        elif shape == "cylinder" and radius is not None and height is not None:
            extent = (2 * radius, 2 * radius, height)
        elif shape == "sphere" and radius is not None:
            extent = (2 * radius,) * 3
        else:
            extent = None
        if extent is None or position is None or yaw is None:
            return None
        o = Obstacle(
            name,
            Shape(shape),
            extent,
            (0.0, 0.0, 0.0),
            yaw=yaw,
            orientation=orientation,
            **({"color": color} if color is not None else {}),
        )
        # Standing: its lowest point (of its bounding box, when turned) on the table top.
        centre = (*position, o.extents[2])[:3]
        return replace(o, position=centre)  # type: ignore[arg-type]

    def _place(
        self,
        o: Obstacle,
        earlier: Sequence[Obstacle],
        table: Table | None,
        blocks: Mapping[str, Footprint],
        base: tuple[float, float] | None,
    ) -> None:
        """Reports ``o`` off the table, below its top, overlapping a block, an ``earlier``
        obstacle or the robot."""
        key, here = f"obstacles.{o.name}.position", outline(o)
        x, y, _ = o.position
        valid = _off_table(table, o, here) if table is not None else None
        if valid is not None:
            self.f.error(key, f"{o.name} at ({x:g}, {y:g}) is off the table: {valid}", "off-table")
        if here.z0 < -TOUCH:
            self.f.error(key, f"{o.name}'s bottom is {_below_table(o, here)}", "range")
        for b in blocks.values():
            other = block_outline(b)
            if heights_overlap(here, other) and outlines_overlap(here, other):
                self.f.error(
                    key,
                    f"{o.name} overlaps block {b.name} (line {self.f.line(b.key)}) at heights "
                    f"z in [{max(here.z0, other.z0):.3g}, {min(here.z1, other.z1):.3g}] m; "
                    "move one of them (they may touch)",
                    "overlap",
                )
        for a in earlier:
            other = outline(a)
            if heights_overlap(here, other) and outlines_overlap(here, other):
                self.f.error(
                    key,
                    f"{o.name} overlaps obstacle {a.name} (line "
                    f"{self.f.line(f'obstacles.{a.name}')}); obstacles may touch but not overlap",
                    "overlap",
                )
        if base is not None and here.z0 < ROBOT_HEIGHT - TOUCH:
            apart = distance_to(here, *base)
            if apart < ROBOT_CLEARANCE - TOUCH:
                self.f.error(
                    key,
                    f"{o.name} overlaps the robot: its footprint comes {apart:.3g} m from the "
                    f"robot base, in the arm's column; {_keep_clear(base)}",
                    "overlap",
                )


def _below_table(o: Obstacle, at: Outline) -> str:
    return (
        f"at z = {at.z0:.3g} m, below the table top (z = 0); valid: its centre at "
        f"z >= {o.extents[2]:g} (half its height in the world)"
    )


def _keep_clear(base: tuple[float, float]) -> str:
    return (
        f"keep it at least {ROBOT_CLEARANCE:g} m from the base ({base[0]:g}, {base[1]:g}) "
        f"below z = {ROBOT_HEIGHT:g} m"
    )


def check_path(
    out: Fields,
    o: Obstacle,
    path: Sequence[Point],
    keys: Sequence[str],
    table: Table | None,
    base: tuple[float, float] | None,
) -> bool:
    """Reports waypoints that put ``o`` off the table or below its top, and straight stretches
    (from its start on) that enter the robot's column. True when there is no problem.

    Args:
        out: where findings go.
        o: the obstacle, from its start position.
        path: the waypoints of its centre.
        keys: the key of each waypoint, for the findings.
        table: the table; None when it could not be read.
        base: the robot base; None when it could not be read.
    """
    before = len(out.findings)
    previous, hz = o.position, o.extents[2]
    for k, (point, key) in enumerate(zip(path, keys, strict=True)):
        here = outline(o, point)
        x, y, z = point
        valid = _off_table(table, o, here) if table is not None else None
        if valid is not None:
            out.error(
                key,
                f"a path leaving the table's space: waypoint {k + 1} ({x:g}, {y:g}) puts "
                f"{o.name} off the table; valid: {valid}",
                "off-table",
            )
        if here.z0 < -TOUCH:
            out.error(
                key,
                f"waypoint {k + 1} ({x:g}, {y:g}, {z:g}) puts {o.name}'s bottom "
                f"{_below_table(o, here)}",
                "range",
            )
        stretch = _low_part(previous, point, hz) if base is not None else None
        if base is not None and stretch is not None:
            apart = swept_distance(here, *stretch, base)
            if apart < ROBOT_CLEARANCE - TOUCH:
                start = "its start" if k == 0 else f"waypoint {k}"
                px, py, pz = previous
                out.error(
                    key,
                    f"a path through the robot's column: going from {start} ({px:g}, {py:g}, "
                    f"{pz:g}) to waypoint {k + 1} ({x:g}, {y:g}, {z:g}), {o.name} passes "
                    f"{apart:.3g} m from the robot base; {_keep_clear(base)}",
                    "overlap",
                )
        previous = point
    return len(out.findings) == before


def _low_part(
    a: Point, b: Point, hz: float
) -> tuple[tuple[float, float], tuple[float, float]] | None:
    """The (x, y) ends of the part of the stretch a-b where a body of half height ``hz``
    centred on it has its bottom below ROBOT_HEIGHT; None when there is none."""
    za, zb = a[2] - hz - ROBOT_HEIGHT, b[2] - hz - ROBOT_HEIGHT  # < 0: low
    if za >= -TOUCH and zb >= -TOUCH:
        return None
    t0, t1 = 0.0, 1.0
    if za >= -TOUCH or zb >= -TOUCH:  # it crosses the column's top
        t = za / (za - zb)
        t0, t1 = (t, 1.0) if za >= -TOUCH else (0.0, t)

    def at(t: float) -> tuple[float, float]:
        return (a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))

    return at(t0), at(t1)
