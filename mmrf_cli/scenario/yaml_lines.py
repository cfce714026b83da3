"""YAML read with the line of every key and list item, and typed field reading with findings.

Input files are read through PyYAML's composer with the scalars of YAML 1.2 and no tags
(:mod:`mmrf_cli.scenario.yaml_schema`), so every key and list item keeps the line it was written
on and every problem can be reported as ``file:line: key.path: message``. Key paths are dotted
for mapping keys and indexed for list items: ``blocks.blue.position``, ``goal[1]``,
``interference[0].when``.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import yaml

from mmrf_cli.errors import Finding, did_you_mean
from mmrf_cli.scenario.input_limits import (
    MAX_DEPTH,
    MAX_VALUES,
    TooBig,
    line_and_column,
    text_finding,
    too_deep,
    unprintable,
    visible_lines,
)
from mmrf_cli.scenario.yaml_schema import Loader

_MERGE = "tag:yaml.org,2002:merge"

#: Hints for the YAML syntax problems people make most often.
_SYNTAX_HINTS = {
    "mapping values are not allowed here": "check the indentation, or quote a value with ': '",
    "found character '\\t' that cannot start any token": "indent with spaces, not tabs",
    "could not find expected ':'": "every key needs a ': ' after it; check the indentation",
    "expected <block end>, but found": "check the indentation of this line",
    "found undefined alias": "define the anchor (&name) before using the alias (*name)",
    "but found another document": "a scenario file holds one document; remove the '---'",
    "expected ',' or ']'": "close the list with ']' (or quote a value containing ':')",
    "expected ',' or '}'": "close the mapping with '}' (or quote a value containing ':')",
    "found unexpected end of stream": "close the quote or bracket opened earlier",
}


@dataclass(frozen=True)
class YamlDocument:
    """A YAML document as plain Python data, with the line of every key.

    Attributes:
        data: dicts (str keys), lists, str, int, float, bool or None; None for an empty document.
        lines: key path -> 1-based line, for every mapping key and list item ("" is the root).
        findings: problems found while reading (syntax errors, duplicate keys, unsupported tags).
        syntax_ok: False when the text is not YAML at all (``data`` is then None).
    """

    data: object
    lines: dict[str, int]
    findings: tuple[Finding, ...]
    syntax_ok: bool = True


def parent_key(key: str) -> str:
    """The key path one level up: ``blocks.red.position[0]`` -> ``blocks.red.position``."""
    return re.sub(r"(?:\.[^.\[]*|\[\d+\]|^[^.\[]*)$", "", key)


def read_yaml(text: str, path: Path | None = None) -> YamlDocument:
    """Reads one YAML document, keeping lines; never raises on bad YAML.

    Args:
        text: the YAML text.
        path: the file it came from, for the findings (None for a string).

    Returns:
        The document; its findings carry the syntax error, duplicate keys and tags.
    """
    bad = text_finding(text, path)
    if bad is not None:
        return YamlDocument(None, {}, (bad,), syntax_ok=False)
    text = visible_lines(text)
    loader = Loader(text)
    try:
        root = loader.get_single_node()
    except yaml.MarkedYAMLError as exc:
        return YamlDocument(None, {}, (_syntax_finding(exc, path),), syntax_ok=False)
    except yaml.YAMLError as exc:
        line, _ = line_and_column(text, getattr(exc, "position", 0))
        finding = Finding(path, line, "", f"not valid YAML: {exc}", code="yaml-syntax")
        return YamlDocument(None, {}, (finding,), syntax_ok=False)
    except RecursionError:
        return YamlDocument(None, {}, (too_deep(path, 1),), syntax_ok=False)
    finally:
        loader.dispose()
    if root is None:
        return YamlDocument(None, {"": 1}, ())
    walker = _Walker(loader, path)
    walker.lines[""] = root.start_mark.line + 1
    try:
        data = walker.walk(root, "")
    except TooBig as exc:
        return YamlDocument(None, {}, (exc.finding,), syntax_ok=False)
    # tags on what is not walked as a value (a merge's source, a list used as a key) last
    return YamlDocument(data, walker.lines, (*walker.findings, *loader.other_tags(path)))


def _syntax_finding(exc: yaml.MarkedYAMLError, path: Path | None) -> Finding:
    mark = exc.problem_mark or exc.context_mark
    problem = exc.problem or exc.context or "unreadable YAML"
    message = f"YAML syntax error: {problem}"
    if exc.context and exc.problem and exc.context_mark is not None:
        message += f" ({exc.context} at line {exc.context_mark.line + 1})"
    hint = next((h for p, h in _SYNTAX_HINTS.items() if problem.startswith(p)), None)
    message += f"; {hint}" if hint else "; see https://yaml.org/spec/1.2.2/ for the syntax"
    line, column = (mark.line + 1, mark.column + 1) if mark is not None else (0, 0)
    return Finding(path, line, "", message, column=column, code="yaml-syntax")


class _Walker:
    """Turns a node tree into plain data, recording lines and reporting problems."""

    def __init__(self, loader: Loader, path: Path | None) -> None:
        self.loader, self.path = loader, path
        self.lines: dict[str, int] = {}
        self.findings: list[Finding] = []
        self._active: set[int] = set()  # nodes being walked, to catch recursive aliases
        self._values = 0  # values walked, aliases expanded

    def error(self, node: yaml.Node, key: str, message: str, code: str) -> None:
        self.findings.append(Finding(self.path, node.start_mark.line + 1, key, message, code=code))

    def walk(self, node: yaml.Node, key: str, depth: int = 0) -> object:
        self._values += 1
        if self._values > MAX_VALUES:
            message = (
                f"the file expands to more than {MAX_VALUES:,} values (aliases expanded); "
                "write the scenario out without aliases that repeat aliases"
            )
            raise TooBig(
                Finding(self.path, node.start_mark.line + 1, key, message, code="too-large")
            )
        if depth > MAX_DEPTH:
            raise TooBig(too_deep(self.path, node.start_mark.line + 1))
        if id(node) in self._active:
            self.error(
                node, key, "an alias refers to a node containing it; expand it", "yaml-alias"
            )
            return None
        self._tag(node, key)
        self._active.add(id(node))
        try:
            if isinstance(node, yaml.MappingNode):
                return self._mapping(node, key, depth)
            if isinstance(node, yaml.SequenceNode):
                items = []
                for i, item in enumerate(node.value):
                    self.lines[f"{key}[{i}]"] = item.start_mark.line + 1
                    items.append(self.walk(item, f"{key}[{i}]", depth + 1))
                return items
            value = self.loader.construct_object(node, deep=True)  # untagged: always builds
            problem = unprintable(value)
            if problem:
                self.error(node, key, problem, "yaml-character")
                return None
            return value
        finally:
            self._active.discard(id(node))

    def _tag(self, node: yaml.Node, key: str) -> None:
        finding = self.loader.take_tag(node, self.path, key)
        if finding is not None:
            self.findings.append(finding)

    def _mapping(self, node: yaml.MappingNode, key: str, depth: int) -> dict[str, object]:
        out: dict[str, object] = {}
        merged: dict[str, object] = {}
        for knode, vnode in node.value:
            if knode.tag == _MERGE:
                merged.update(self._merge(vnode, key, depth))
                continue
            if not isinstance(knode, yaml.ScalarNode):
                self.error(
                    knode, key, "a key must be a plain name, not a list or mapping", "yaml-key"
                )
                continue
            name = str(knode.value)
            sub = f"{key}.{name}" if key else name
            self._tag(knode, sub)
            line = knode.start_mark.line + 1
            if name in out:
                first = self.lines[sub]
                self.error(
                    knode,
                    sub,
                    f"duplicate key {name!r} (first at line {first}); give each key once",
                    "duplicate-key",
                )
                continue
            self.lines[sub] = line
            out[name] = self.walk(vnode, sub, depth + 1)
        for name, value in merged.items():
            out.setdefault(name, value)
        return out

    def _merge(self, node: yaml.Node, key: str, depth: int) -> dict[str, object]:
        """Entries of a ``<<: *anchor`` merge; keys written in the mapping itself win."""
        sources = node.value if isinstance(node, yaml.SequenceNode) else [node]
        merged: dict[str, object] = {}
        for source in sources:
            if not isinstance(source, yaml.MappingNode):
                self.error(node, key, "'<<' merges a mapping or a list of mappings", "yaml-merge")
                continue
            for name, value in self._mapping(source, key, depth).items():
                merged.setdefault(name, value)
        return merged


def describe(value: object) -> str:
    """A short description of a YAML value for messages: ``3 numbers``, ``the text 'x'``."""
    if value is None:
        return "nothing (null)"
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, float) and not math.isfinite(value):
        return "nan (not a number)" if math.isnan(value) else "a number too large to use"
    if isinstance(value, int) and abs(value) >= 10**16:
        return f"a {len(str(abs(value)))}-digit number"
    if isinstance(value, (int, float)):
        return f"{value!r}"
    if isinstance(value, str):
        return f"the text {value!r}"
    if isinstance(value, list):
        if value and all(is_number(v) for v in value):
            return f"{len(value)} number{'s' if len(value) != 1 else ''}"
        return f"a list of {len(value)} item{'s' if len(value) != 1 else ''}"
    if isinstance(value, dict):
        return "a mapping" + (f" (keys: {', '.join(value)})" if value else " with no keys")
    return type(value).__name__


def is_number(value: object) -> bool:
    """Whether ``value`` is a YAML int or float (booleans are not numbers)."""
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def range_text(gt: float | None = None, ge: float | None = None, le: float | None = None) -> str:
    """``a number > 0``, ``a number in (0, 1]``, ``a number >= 0`` or ``a number``."""
    low = f"({gt:g}" if gt is not None else (f"[{ge:g}" if ge is not None else None)
    if low is not None and le is not None:
        return f"a number in {low}, {le:g}]"
    if gt is not None:
        return f"a number > {gt:g}"
    if ge is not None:
        return f"a number >= {ge:g}"
    return f"a number <= {le:g}" if le is not None else "a number"


class Fields:
    """Typed reading of a document's values; every problem becomes a Finding, nothing raises.

    Each reader returns the value in its Python type, or None after recording a finding.
    """

    def __init__(self, doc: YamlDocument, path: Path | None) -> None:
        self.path = path
        self.lines = doc.lines
        self.findings: list[Finding] = list(doc.findings)

    def line(self, key: str) -> int:
        """Line of ``key``, or of its nearest ancestor written in the file."""
        while key not in self.lines and key:
            key = parent_key(key)
        return self.lines.get(key, 0)

    def error(self, key: str, message: str, code: str = "value") -> None:
        """Records a finding at the line of ``key``."""
        self.findings.append(Finding(self.path, self.line(key), key, message, code=code))

    def mapping(
        self,
        value: object,
        key: str,
        allowed: Sequence[str] | None = None,
        required: Iterable[str] = (),
        what: str = "",
    ) -> dict[str, object] | None:
        """A mapping; reports unknown keys (with did-you-mean) and missing required ones.

        Args:
            allowed: the valid keys, or None when any key is fine (a mapping of names).
            what: how to describe the wanted mapping in a type error.
        """
        if not isinstance(value, dict):
            want = what or (f"a mapping with keys {', '.join(allowed)}" if allowed else "a mapping")
            self.error(key, f"expected {want}, got {describe(value)}", "type")
            return None
        if allowed is not None:
            for name in value:
                if name not in allowed:
                    sub = f"{key}.{name}" if key else name
                    self.error(
                        sub, f"unknown key {name!r}{did_you_mean(name, allowed)}", "unknown-key"
                    )
        for name in required:
            if name not in value:
                self.error(key, f"missing key {name!r}, which is required here", "missing-key")
        return {k: v for k, v in value.items() if allowed is None or k in allowed}

    def number(
        self,
        value: object,
        key: str,
        *,
        gt: float | None = None,
        ge: float | None = None,
        le: float | None = None,
    ) -> float | None:
        """A finite number within the given bounds (``gt``: >, ``ge``: >=, ``le``: <=)."""
        want = range_text(gt, ge, le)
        if not is_number(value):
            self.error(key, f"expected {want}, got {describe(value)}", "type")
            return None
        try:
            number = float(value) + 0.0  # type: ignore[arg-type]  # + 0.0 turns -0 into 0
        except OverflowError:  # an int beyond any float
            number = math.inf
        if not math.isfinite(number):
            self.error(key, f"expected {want}, got {describe(number)}", "range")
            return None
        low_bad = (gt is not None and number <= gt) or (ge is not None and number < ge)
        if low_bad or (le is not None and number > le):
            self.error(key, f"expected {want}, got {describe(value)}", "range")
            return None
        return number

    def integer(self, value: object, key: str, *, ge: int, le: int) -> int | None:
        """An int (not a float, not a boolean) in [``ge``, ``le``]."""
        want = f"a whole number in [{ge}, {le}]"
        if not isinstance(value, int) or isinstance(value, bool):
            # an integer of more digits than Python converts is read as inf: out of range
            code = "range" if value in (math.inf, -math.inf) else "type"
            self.error(key, f"expected {want}, got {describe(value)}", code)
            return None
        if not ge <= value <= le:
            self.error(key, f"expected {want}, got {describe(value)}", "range")
            return None
        return value

    def string(self, value: object, key: str, what: str = "a text") -> str | None:
        """A string."""
        if not isinstance(value, str):
            self.error(key, f"expected {what}, got {describe(value)}", "type")
            return None
        return value

    def vector(
        self,
        value: object,
        key: str,
        form: str = "[x, y]",
        sizes: Sequence[int] = (2,),
        **bounds: float,
    ) -> tuple[float, ...] | None:
        """A list of numbers, its length one of ``sizes``, each within ``bounds`` (see number)."""
        if not isinstance(value, list) or len(value) not in sizes:
            self.error(key, f"expected {form}, got {describe(value)}", "type")
            return None
        items = [self.number(v, f"{key}[{i}]", **bounds) for i, v in enumerate(value)]
        return None if any(v is None for v in items) else tuple(items)  # type: ignore[arg-type]

    def choice(self, value: object, key: str, choices: Sequence[str], what: str) -> str | None:
        """One of ``choices`` (a string), with did-you-mean."""
        if not isinstance(value, str) or value not in choices:
            shown = repr(value) if isinstance(value, str) else describe(value)
            self.error(
                key, f"unknown {what} {shown}{did_you_mean(str(value), choices)}", "unknown-name"
            )
            return None
        return value
