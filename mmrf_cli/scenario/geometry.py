"""Geometric checks of a scenario's start layout: on the table, nothing overlapping.

A block's footprint is its square turned by its yaw. It must lie on the table, and two blocks
whose heights overlap (stacks excepted: a block and the one it stands on only touch) may touch
but not overlap; the square test is exact (separating axes), so close rotated blocks are fine.
Regions are axis-aligned rectangles: on the table, and touching but not overlapping each other.
Obstacles (:mod:`mmrf_cli.scenario.obstacles`) are measured as :class:`Outline`: a turned
rectangle or a circle, between two heights.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import NamedTuple, Protocol

from mmrf_cli.scenario import Block, Region, Table

#: Overlaps up to this depth [m] count as touching (rounding in the written numbers).
TOUCH = 1e-9


class _Reporter(Protocol):
    def line(self, key: str) -> int: ...

    def error(self, key: str, message: str, code: str = "value") -> None: ...


class Footprint(NamedTuple):
    """A placed block: centre x, y, bottom and top z0, z1, half size [m]; yaw [rad]."""

    name: str
    x: float
    y: float
    z0: float
    z1: float
    half: float
    yaw: float
    key: str


def half_extent(half: float, yaw: float) -> float:
    """Half side [m] of the box around a square of half size ``half`` turned by ``yaw``."""
    return half * (abs(math.cos(yaw)) + abs(math.sin(yaw)))


def off_table(table: Table, margin: float, margin_y: float | None = None) -> str:
    """Centres ``margin`` [m] (in y: ``margin_y``) inside the table edge: ``x in [a, b], ...``.

    Used in messages to say where a centre would be valid.
    """
    hx = table.size[0] / 2 - margin
    hy = table.size[1] / 2 - (margin if margin_y is None else margin_y)
    cx, cy = table.center
    return f"x in [{cx - hx:.3g}, {cx + hx:.3g}], y in [{cy - hy:.3g}, {cy + hy:.3g}]"


def check_blocks_geometry(
    out: _Reporter, blocks: Sequence[Block], ok: Iterable[str], table: Table | None
) -> dict[str, Footprint]:
    """Reports blocks off the table and blocks overlapping each other.

    Args:
        out: where findings go.
        blocks: in stack order (a block after the one it stands on).
        ok: names of the blocks read without a problem; only those (and stacks of them) are checked.
        table: the table; None when it could not be read (nothing is checked against it).

    Returns:
        The footprint of every block checked (at its start, stacks resolved), by name.
    """
    good = set(ok)
    placed: dict[str, Footprint] = {}
    for b in blocks:
        if b.name not in good or (b.on is not None and b.on not in placed):
            continue
        if b.on is None:
            assert b.position is not None
            (x, y), z0, key = b.position, 0.0, f"blocks.{b.name}.position"
        else:
            below = placed[b.on]
            x, y, z0, key = below.x, below.y, below.z1, f"blocks.{b.name}.on"
        foot = Footprint(b.name, x, y, z0, z0 + b.size, b.size / 2, b.yaw, key)
        margin = half_extent(foot.half, b.yaw)
        if table is not None and not table.contains(x, y, margin):
            out.error(
                key,
                f"{b.name} at ({x:g}, {y:g}) is off the table: a {b.size:g} m block"
                + (f" turned by {b.yaw:g} rad" if b.yaw else "")
                + f" needs its centre within {off_table(table, margin)}",
                "off-table",
            )
        placed[b.name] = foot
    feet = list(placed.values())
    for i, a in enumerate(feet):
        for b in feet[i + 1 :]:
            outline_a, outline_b = block_outline(a), block_outline(b)
            if heights_overlap(outline_a, outline_b) and outlines_overlap(outline_a, outline_b):
                apart = math.hypot(b.x - a.x, b.y - a.y)
                out.error(
                    b.key,
                    f"{b.name} overlaps {a.name} (line {out.line(a.key)}): their "
                    f"centres are {apart:.3g} m apart, side by side they need at least "
                    f"{a.half + b.half:.3g} m; move one (blocks may touch), or stand "
                    f"{b.name} on {a.name} with 'on: {a.name}'",
                    "overlap",
                )
    return placed


def check_regions_geometry(out: _Reporter, regions: Sequence[Region], table: Table | None) -> None:
    """Reports regions off the table (unless ``table`` is None) and regions overlapping."""
    for r in regions:
        (cx, cy), (sx, sy) = r.center, r.size
        corners = [(cx + dx * sx / 2, cy + dy * sy / 2) for dx in (-1, 1) for dy in (-1, 1)]
        if table is not None and not all(table.contains(x, y, -TOUCH) for x, y in corners):
            fits = sx <= table.size[0] and sy <= table.size[1]
            valid = (
                f"for this size its centre must lie within {off_table(table, sx / 2, sy / 2)}"
                if fits
                else f"it is larger than the table ({table.size[0]:g} x {table.size[1]:g} m)"
            )
            out.error(
                f"regions.{r.name}.center",
                f"region {r.name} spans x [{cx - sx / 2:.3g}, "
                f"{cx + sx / 2:.3g}], y [{cy - sy / 2:.3g}, {cy + sy / 2:.3g}], beyond the "
                f"table; {valid}",
                "off-table",
            )
    for i, a in enumerate(regions):
        for b in regions[i + 1 :]:
            dx = (a.size[0] + b.size[0]) / 2 - abs(a.center[0] - b.center[0])
            dy = (a.size[1] + b.size[1]) / 2 - abs(a.center[1] - b.center[1])
            if dx > TOUCH and dy > TOUCH:
                out.error(
                    f"regions.{b.name}",
                    f"region {b.name} overlaps region {a.name} "
                    f"(line {out.line(f'regions.{a.name}')}) by {dx:.3g} x {dy:.3g} m; "
                    "regions may touch but not overlap",
                    "overlap",
                )


# -- outlines: turned rectangles and circles ------------------------------------------------------


class Outline(NamedTuple):
    """A body seen from above, between two heights: centre x, y [m]; half sizes hx, hy [m]
    before the yaw [rad]; bottom and top z0, z1 [m]; ``round``: a circle of radius hx."""

    x: float
    y: float
    hx: float
    hy: float
    yaw: float
    z0: float
    z1: float
    round: bool = False

    def corners(self, x: float | None = None, y: float | None = None) -> list[tuple[float, float]]:
        """The rectangle's corners (a circle's: of its square), with its centre at (x, y)."""
        cx, cy = self.x if x is None else x, self.y if y is None else y
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        return [
            (cx + dx * self.hx * c - dy * self.hy * s, cy + dx * self.hx * s + dy * self.hy * c)
            for dx, dy in ((-1, -1), (1, -1), (1, 1), (-1, 1))
        ]

    def margins(self) -> tuple[float, float]:
        """Half sides (x, y) [m] of its axis-aligned bounding box."""
        if self.round:
            return self.hx, self.hx
        c, s = abs(math.cos(self.yaw)), abs(math.sin(self.yaw))
        return self.hx * c + self.hy * s, self.hx * s + self.hy * c


def block_outline(f: Footprint) -> Outline:
    """A placed block as an outline."""
    return Outline(f.x, f.y, f.half, f.half, f.yaw, f.z0, f.z1)


def heights_overlap(a: Outline, b: Outline) -> bool:
    """Whether the two height spans overlap deeper than TOUCH."""
    return min(a.z1, b.z1) - max(a.z0, b.z0) > TOUCH


def outlines_overlap(a: Outline, b: Outline) -> bool:
    """Whether two footprints overlap deeper than TOUCH: separating axes for two rectangles,
    the distance of the centres for circles."""
    if a.round and b.round:
        return math.hypot(b.x - a.x, b.y - a.y) < a.hx + b.hx - TOUCH
    if a.round or b.round:
        circle, box = (a, b) if a.round else (b, a)
        return distance_to(box, circle.x, circle.y) < circle.hx - TOUCH
    for yaw in (a.yaw, b.yaw):
        for ux, uy in ((math.cos(yaw), math.sin(yaw)), (-math.sin(yaw), math.cos(yaw))):
            gap = abs((b.x - a.x) * ux + (b.y - a.y) * uy)
            if gap >= _shadow(a, ux, uy) + _shadow(b, ux, uy) - TOUCH:
                return False
    return True


def _shadow(o: Outline, ux: float, uy: float) -> float:
    c, s = math.cos(o.yaw), math.sin(o.yaw)
    return o.hx * abs(ux * c + uy * s) + o.hy * abs(-ux * s + uy * c)


def distance_to(o: Outline, px: float, py: float) -> float:
    """Horizontal distance [m] from the point (px, py) to the footprint (0 inside it)."""
    return swept_distance(o, (o.x, o.y), (o.x, o.y), (px, py))


def swept_distance(
    o: Outline, start: tuple[float, float], end: tuple[float, float], point: tuple[float, float]
) -> float:
    """Horizontal distance [m] from ``point`` to the area the footprint sweeps when its centre
    goes straight from ``start`` to ``end`` (its yaw kept); 0 when the point is in it."""
    if o.round:
        return max(0.0, _segment_distance(start, end, point) - o.hx)
    hull = _convex_hull([*o.corners(*start), *o.corners(*end)])
    edges = list(zip(hull, hull[1:] + hull[:1], strict=True))
    if all(_cross(a, b, point) >= 0 for a, b in edges):
        return 0.0
    return min(_segment_distance(a, b, point) for a, b in edges)


def _cross(o: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> float:
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def _convex_hull(points: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """The convex hull, counter-clockwise (Andrew's monotone chain)."""
    pts = sorted(set(points))

    def half(seq: Iterable[tuple[float, float]]) -> list[tuple[float, float]]:
        out: list[tuple[float, float]] = []
        for p in seq:
            while len(out) >= 2 and _cross(out[-2], out[-1], p) <= 0:
                out.pop()
            out.append(p)
        return out[:-1]

    return half(pts) + half(reversed(pts))


def _segment_distance(
    a: tuple[float, float], b: tuple[float, float], p: tuple[float, float]
) -> float:
    """Distance [m] from the point p to the segment a-b."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    length2 = dx * dx + dy * dy
    t = (
        0.0
        if length2 == 0
        else max(0.0, min(1.0, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / length2))
    )
    return math.hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy)
