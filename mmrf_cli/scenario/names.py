"""The names of a scenario's objects, and the reading of what names them.

Blocks, regions and obstacles share one name space; blocks and regions are PDDL objects,
obstacles are not (no goal or subtask names one, only the ``move`` and ``reach`` actions). An
argument that names an object must name one of the right kind: a block, a region, an obstacle,
or for a surface (where a block can be put) a block, a region or ``table``. Subtasks are
written ``pick blue``, ``place green red``.
"""

from __future__ import annotations

from collections.abc import Sequence

from mmrf_cli.core.subtask import SUBTASK_TYPES, SubtaskRef, SubtaskType
from mmrf_cli.errors import did_you_mean
from mmrf_cli.scenario.yaml_lines import Fields, describe

#: The table as a surface a subtask or predicate may name.
TABLE = "table"
#: The kinds of object that are surfaces a block can be put on (besides the table).
SURFACE_KINDS = ("block", "region")
#: Names a block, region or obstacle may not take: the table surface and YAML's special words.
RESERVED_NAMES = ("false", "null", "table", "true")


def form(word: str, kinds: Sequence[str]) -> str:
    """The written form of a predicate or subtask: ``place <block> <surface>``."""
    return " ".join([word, *(f"<{k}>" for k in kinds)])


def _a(noun: str) -> str:
    """``a block``, ``an obstacle``."""
    return f"{'an' if noun[0] in 'aeiou' else 'a'} {noun}"


class Names:
    """The scenario's object names and the readers of what refers to them."""

    def __init__(self, fields: Fields) -> None:
        self.f = fields
        self.kind: dict[str, str] = {}  # name -> "block" | "region" | "obstacle"
        self._key: dict[str, str] = {}

    def add(self, name: str, kind: str, key: str) -> bool:
        """Registers an object; False (after a finding) when the name is taken by another kind."""
        if name in self.kind:
            other = self.kind[name]
            self.f.error(
                key,
                f"{name!r} is already the name of {_a(other)} (line "
                f"{self.f.line(self._key[name])}); blocks, regions and obstacles need "
                "different names",
                "duplicate-name",
            )
            return False
        self.kind[name], self._key[name] = kind, key
        return True

    def of(self, kind: str) -> list[str]:
        """The names of one kind; for "surface": blocks, regions and the table."""
        if kind == "surface":
            return [*(n for n, k in self.kind.items() if k in SURFACE_KINDS), TABLE]
        return [n for n, k in self.kind.items() if k == kind]

    def argument(self, arg: str, kind: str, key: str, written: str) -> bool:
        """Checks that ``arg`` names an object of ``kind``; reports and returns False otherwise."""
        if arg in self.of(kind):
            return True
        choices = self.of(kind)
        valid = f" ({kind}s: {', '.join(choices) or 'none'})"
        if arg in self.kind or arg == TABLE:
            actual = "the table" if arg == TABLE else _a(self.kind[arg])
            self.f.error(
                key,
                f"{arg!r} is {actual}, but '{written}' needs {_a(kind)} there{valid}",
                "wrong-kind",
            )
        else:
            self.f.error(
                key,
                f"unknown {kind} {arg!r} in '{written}'{did_you_mean(arg, choices)}",
                "unknown-name",
            )
        return False

    def subtask(self, value: object, key: str) -> SubtaskRef | None:
        """Reads a subtask written ``pick blue`` / ``place green red``."""
        forms = ", ".join(repr(form(t.value, t.signature)) for t in SubtaskType)
        if not isinstance(value, str) or not value.split():
            self.f.error(
                key, f"expected a subtask written as one of {forms}, got {describe(value)}", "type"
            )
            return None
        word, *args = value.split()
        if word not in SUBTASK_TYPES:
            self.f.error(
                key,
                f"unknown subtask type {word!r}{did_you_mean(word, SUBTASK_TYPES)}",
                "unknown-name",
            )
            return None
        kind = SubtaskType(word)
        kinds = kind.signature
        if len(args) != len(kinds):
            self.f.error(
                key,
                f"{word} takes {len(kinds)} argument{'s' if len(kinds) != 1 else ''} "
                f"('{form(word, kinds)}'), got {len(args)} in {value!r}",
                "arity",
            )
            return None
        if not all([self.argument(a, k, key, value) for a, k in zip(args, kinds, strict=True)]):
            return None
        if len(args) == 2 and args[0] == args[1]:
            self.f.error(
                key,
                f"'{value}': a block cannot go onto itself; name another surface",
                "contradiction",
            )
            return None
        return SubtaskRef(kind, tuple(args))
