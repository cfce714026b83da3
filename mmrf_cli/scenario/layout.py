"""The start layout of a scenario: its blocks (on the table or stacked) and its regions.

Blocks keep the file order, except that a block is moved up before the block standing on it
(depth first), so that every block comes after the one it stands on. Only one block may stand
on another. The geometry is checked by :mod:`mmrf_cli.scenario.geometry`.
"""

from __future__ import annotations

import re

from mmrf_cli.errors import did_you_mean
from mmrf_cli.scenario import COLORS, Block, Region, Table
from mmrf_cli.scenario.geometry import Footprint, check_blocks_geometry, check_regions_geometry
from mmrf_cli.scenario.names import RESERVED_NAMES, Names
from mmrf_cli.scenario.ranges import (
    ANGLE,
    BLOCK_SIZE,
    COORDINATE,
    EXTENT,
    FRICTION,
    MASS,
    MAX_BLOCKS,
    MAX_REGIONS,
)
from mmrf_cli.scenario.yaml_lines import Fields, describe

#: Block, region and obstacle names: lower case because PDDL names are case-insensitive.
NAME_PATTERN = re.compile(r"^[a-z][a-z0-9_-]*$")
BLOCK_KEYS = ("size", "color", "position", "yaw", "on", "mass", "friction")
REGION_KEYS = ("center", "size", "color")
_COLOR_FORM = f"a colour name ({', '.join(COLORS)}) or [r, g, b] / [r, g, b, a] in [0, 1]"
#: The range of each number of a block.
_BLOCK_NUMBERS = (("size", BLOCK_SIZE), ("yaw", ANGLE), ("mass", MASS), ("friction", FRICTION))


class LayoutReader:
    """Reads the ``blocks`` and ``regions`` sections into records, reporting to ``fields``."""

    def __init__(self, fields: Fields, names: Names) -> None:
        self.f, self.names = fields, names
        #: The blocks checked against the table and each other, at their start (stacks resolved).
        self.placed: dict[str, Footprint] = {}

    def blocks(self, value: object, table: Table | None) -> tuple[Block, ...]:
        """Reads the blocks; ``table`` is None when it could not be read."""
        specs = self.f.mapping(value, "blocks", None, (), "a mapping of block names to blocks")
        if specs is None:
            return ()
        if not specs:
            self.f.error("blocks", "expected at least one block, got none", "range")
        if len(specs) > MAX_BLOCKS:
            self.f.error(
                "blocks", f"{len(specs)} blocks; a scenario has at most {MAX_BLOCKS}", "range"
            )
            return ()
        blocks: dict[str, Block] = {}
        ok: set[str] = set()  # read without a problem: only those take part in geometry checks
        for name, spec in specs.items():
            key = f"blocks.{name}"
            if not self.check_name(name, key, "block"):
                continue
            self.names.add(name, "block", key)
            before = len(self.f.findings)
            block = self._block(name, spec, key)
            if block is not None:
                blocks[name] = block
                if len(self.f.findings) == before:
                    ok.add(name)
        order = self._stack_order(blocks, set(self.names.of("block")))
        self.placed = check_blocks_geometry(self.f, [blocks[n] for n in order], ok, table)
        return tuple(blocks[n] for n in order)

    def regions(self, value: object, table: Table | None) -> tuple[Region, ...]:
        """Reads the regions; ``table`` is None when it could not be read."""
        if value is None:
            return ()
        specs = self.f.mapping(value, "regions", None, (), "a mapping of region names to regions")
        if specs is not None and len(specs) > MAX_REGIONS:
            self.f.error(
                "regions", f"{len(specs)} regions; a scenario has at most {MAX_REGIONS}", "range"
            )
            return ()
        regions: list[Region] = []
        for name, spec in (specs or {}).items():
            key = f"regions.{name}"
            if not self.check_name(name, key, "region") or not self.names.add(name, "region", key):
                continue
            region = self.f.mapping(spec, key, REGION_KEYS, ("center", "size")) or {}
            center = (
                self.f.vector(region["center"], f"{key}.center", **COORDINATE)
                if "center" in region
                else None
            )
            size = (
                self.f.vector(region["size"], f"{key}.size", **EXTENT) if "size" in region else None
            )
            color = (
                self.color(region["color"], f"{key}.color") if "color" in region else Region.color
            )
            if center is not None and size is not None and color is not None:
                regions.append(Region(name, center, size, color))  # type: ignore[arg-type]
        check_regions_geometry(self.f, regions, table)
        return tuple(regions)

    def check_name(self, name: str, key: str, kind: str) -> bool:
        """Whether ``name`` may name a ``kind``; reports and returns False otherwise."""
        if name in RESERVED_NAMES:
            self.f.error(
                key,
                f"{name!r} is a reserved word; name the {kind} something else "
                f"(reserved: {', '.join(RESERVED_NAMES)})",
                "bad-name",
            )
            return False
        if not NAME_PATTERN.match(name):
            self.f.error(
                key,
                f"bad {kind} name {name!r}; a name is lower-case letters, digits, '-' "
                "and '_', starting with a letter",
                "bad-name",
            )
            return False
        return True

    def color(self, value: object, key: str) -> tuple[float, float, float, float] | None:
        """A colour name or [r, g, b(, a)], as RGBA."""
        if isinstance(value, str):
            name = self.f.choice(value, key, tuple(COLORS), "colour")
            return COLORS[name] if name is not None else None
        if isinstance(value, list) and len(value) in (3, 4):
            rgba = self.f.vector(value, key, _COLOR_FORM, (3, 4), ge=0, le=1)
            return (*rgba, 1.0)[:4] if rgba is not None else None  # type: ignore[return-value]
        self.f.error(key, f"expected {_COLOR_FORM}, got {describe(value)}", "type")
        return None

    def _block(self, name: str, value: object, key: str) -> Block | None:
        """The block, with defaults for fields that had a problem; None without a place."""
        spec = self.f.mapping(value, key, BLOCK_KEYS)
        if spec is None:
            return None
        fields: dict[str, object] = {}
        for field, bounds in _BLOCK_NUMBERS:
            if field in spec:
                fields[field] = self.f.number(spec[field], f"{key}.{field}", **bounds)
        if "color" in spec:
            fields["color"] = self.color(spec["color"], f"{key}.color")
        if ("position" in spec) == ("on" in spec):
            given = "both" if "position" in spec else "neither"
            self.f.error(
                key,
                "give exactly one of 'position: [x, y]' (on the table) or 'on: <block>' "
                f"(on another block), got {given}",
                "place",
            )
            return None
        if "position" in spec:
            fields["position"] = self.f.vector(spec["position"], f"{key}.position", **COORDINATE)
        else:
            fields["on"] = self.f.string(spec["on"], f"{key}.on", "the name of a block")
        if fields.get("position", fields.get("on")) is None:
            return None
        return Block(name=name, **{k: v for k, v in fields.items() if v is not None})  # type: ignore[arg-type]

    def _stack_order(self, blocks: dict[str, Block], written: set[str]) -> list[str]:
        """File order, except that a block is moved up before the block standing on it.

        Leaves out (after a finding) blocks standing on an unknown block, on themselves, in a
        circle, or on a block another one already stands on, and (silently) blocks standing on
        those or on a block that could not be read.
        """
        bad: set[str] = set()
        carrier: dict[str, str] = {}  # block -> the block standing on it
        for b in blocks.values():
            key = f"blocks.{b.name}.on"
            if b.on is None:
                continue
            if b.on == b.name:
                self.f.error(
                    key,
                    f"{b.name} cannot stand on itself; name another block or give a position",
                    "cycle",
                )
            elif b.on not in written:
                self.f.error(
                    key,
                    f"unknown block {b.on!r}{did_you_mean(b.on, written - {b.name})}",
                    "unknown-name",
                )
            elif b.on in carrier:
                self.f.error(
                    key,
                    f"{carrier[b.on]} already stands on {b.on} and only one block fits "
                    f"on another: stand {b.name} on {carrier[b.on]} or give it a position",
                    "stack",
                )
            else:
                carrier[b.on] = b.name
                continue
            bad.add(b.name)
        for name in blocks:
            chain, below = [name], blocks[name].on
            while below is not None and below in blocks and below not in bad and below not in chain:
                chain.append(below)
                below = blocks[below].on
            if below in chain and below not in bad:
                circle = [*chain[chain.index(below) :], below]
                self.f.error(
                    f"blocks.{circle[0]}.on",
                    "blocks stand on each other in a circle "
                    f"({' on '.join(circle)}); one of them must stand on the table "
                    "(position: [x, y])",
                    "cycle",
                )
                bad.update(circle)
        order: list[str] = []

        def grounded(name: str) -> bool:
            below = blocks[name].on
            return name not in bad and (below is None or (below in blocks and grounded(below)))

        def visit(name: str) -> None:
            below = blocks[name].on
            if below is not None:
                visit(below)
            if name not in order:
                order.append(name)

        for name in blocks:
            if grounded(name):
                visit(name)
        return order
