"""What scenario YAML means: the YAML 1.2 core schema, and no explicit tags.

Scalars follow YAML 1.2 where YAML 1.1 surprises people: only ``true`` and ``false`` are booleans
(``on``, ``yes``, ``no`` stay text, so a block may be called ``on``), integers are decimal,
``0o`` octal or ``0x`` hexadecimal (``010`` is ten, ``1:20`` and ``0b1`` are text), ``1e3`` is a
number, and dates and ``=`` are text. The 1.1 forms are not merely surprising: on ``2001-13-45``
or ``0x_`` PyYAML raises a ValueError, not a YAML error.

A tag (``!!set``, ``!!binary``, ``!!python/object:...``, ``!foo``) would make a value something
other than text, a number, true/false, null, a list or a mapping. The loader removes every tag
while the document is composed, so the value is read as if it were written without it, and
:meth:`Loader.take_tag` lets the reader report each one where it was written.
"""

from __future__ import annotations

import re
from pathlib import Path

import yaml

from mmrf_cli.errors import Finding

_CORE = "tag:yaml.org,2002:"
_BOOL, _INT, _FLOAT = _CORE + "bool", _CORE + "int", _CORE + "float"
#: Tags whose 1.1 resolvers are replaced (bool, int, float) or dropped (timestamp, value).
_DROPPED = {_BOOL, _INT, _FLOAT, _CORE + "timestamp", _CORE + "value"}
_BOOL_RX = re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$")
_INT_RX = re.compile(r"^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$")
_FLOAT_RX = re.compile(
    r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?"
    r"|[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$"
)
#: Longest decimal integer built as an int: Python refuses to convert more than 4300 digits,
#: and no value a scenario takes needs more than 10.
_MAX_DIGITS = 1000


def _core_resolvers(keep_1_1: bool) -> dict[str | None, list[tuple[str, re.Pattern[str]]]]:
    """SafeLoader's implicit resolvers with the 1.2 bool, int and float ones.

    Args:
        keep_1_1: keep the 1.1 int, float, timestamp and value resolvers too (for the dumper,
            which then quotes a text any YAML reader could take for something else).
    """
    resolvers = {
        first: [
            (tag, rx) for tag, rx in pairs if tag != _BOOL and (keep_1_1 or tag not in _DROPPED)
        ]
        for first, pairs in yaml.SafeLoader.yaml_implicit_resolvers.items()
    }
    # ahead of the 1.1 ones, int before float: "12" matches both, and the first match wins
    for tag, rx, firsts in (
        (_FLOAT, _FLOAT_RX, "-+0123456789."),
        (_INT, _INT_RX, "-+0123456789"),
        (_BOOL, _BOOL_RX, "tTfF"),
    ):
        for first in firsts:
            resolvers.setdefault(first, []).insert(0, (tag, rx))
    return resolvers


def _construct_int(loader: yaml.SafeLoader, node: yaml.ScalarNode) -> int | float:
    """A 1.2 integer; one of more than :data:`_MAX_DIGITS` digits becomes inf (out of range)."""
    text = str(loader.construct_scalar(node))
    if text.startswith(("0o", "0x")):
        return int(text[2:], 8 if text[1] == "o" else 16)
    return int(text) if len(text) <= _MAX_DIGITS else float(text)


class Loader(yaml.SafeLoader):
    """SafeLoader with the YAML 1.2 core scalars, that strips and remembers explicit tags."""

    yaml_implicit_resolvers = _core_resolvers(keep_1_1=False)

    def __init__(self, stream: str) -> None:
        super().__init__(stream)
        self._tags: dict[int, tuple[str, yaml.Mark]] = {}  # id(node) -> tag as given, its mark

    def compose_node(self, parent: yaml.Node | None, index: object) -> yaml.Node | None:
        """Composes the next node as if it had no tag, remembering the tag it had."""
        event = self.peek_event()
        tag = getattr(event, "tag", None)
        if tag is not None:  # an alias has no tag: it repeats its node's
            event.tag = None
            if isinstance(event, yaml.ScalarEvent):
                # how the parser marks an untagged scalar: plain ones are resolved, quoted are text
                event.implicit = (event.style is None, event.style is not None)
        node = super().compose_node(parent, index)
        if tag is not None and node is not None:
            self._tags[id(node)] = (tag, event.start_mark)
        return node

    def take_tag(self, node: yaml.Node, path: Path | None, key: str) -> Finding | None:
        """The finding for the tag ``node`` was written with, once (an alias repeats none)."""
        if id(node) not in self._tags:
            return None
        return _tag_finding(*self._tags.pop(id(node)), path, key)

    def other_tags(self, path: Path | None) -> list[Finding]:
        """The findings for the tags no :meth:`take_tag` took (keyless), and forgets them."""
        findings = [_tag_finding(tag, mark, path, "") for tag, mark in self._tags.values()]
        self._tags.clear()
        return findings


def _tag_finding(tag: str, mark: yaml.Mark, path: Path | None, key: str) -> Finding:
    shown = "!!" + tag[len(_CORE) :] if tag.startswith(_CORE) else tag
    message = (
        f"YAML tag {shown} is not allowed: a scenario holds plain values only (text, numbers, "
        "true/false, null, lists and mappings); delete the tag and write the plain value (a "
        "list for a set, quotes for a text)"
    )
    return Finding(path, mark.line + 1, key, message, column=mark.column + 1, code="yaml-tag")


Loader.add_constructor(_INT, _construct_int)


class Dumper(yaml.SafeDumper):
    """SafeDumper that agrees with the reader: ``on`` needs no quotes, ``1e3`` does.

    It quotes what YAML 1.1 readers would take for a number or a date too: quotes never hurt.
    """

    yaml_implicit_resolvers = _core_resolvers(keep_1_1=True)
