"""S-expression reader for PDDL: every token keeps its 1-based line and column.

One compiled regular expression splits the text into newlines, comments, parentheses and words;
a stack builds the nested lists. The reader is total: unbalanced parentheses, stray words outside
any list and non-ASCII characters become findings, and the tree is still returned (unclosed lists
are closed at the end of the text) so later stages can report more than the first problem.
Words are lower-cased because PDDL is case-insensitive.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import NamedTuple

from mmrf_cli.errors import Finding

#: Deepest nesting read; deeper lists are dropped (with a finding) so that the recursive stages
#: after the reader stay within Python's recursion limit. Real PDDL nests about 10 deep.
MAX_DEPTH = 100

# Line break | comment | parenthesis | word. Other whitespace is skipped by finditer. A line
# breaks at LF, CRLF or a lone CR (old Mac files), so that a comment ends there too and lines
# are counted as an editor shows them.
_TOKEN = re.compile(r"(\r\n?|\n)|(;[^\r\n]*)|([()])|([^\s();]+)")


class Word(NamedTuple):
    """A word (symbol, variable, number or keyword), lower-cased, with where it starts."""

    text: str
    line: int
    column: int


class SList(NamedTuple):
    """A parenthesised list with where its '(' and its ')' are (1-based)."""

    items: tuple[Node, ...]
    line: int
    column: int
    end_line: int
    end_column: int


Node = Word | SList


class Reading(NamedTuple):
    """What :func:`read` returns: the top-level nodes and the syntax findings."""

    nodes: tuple[Node, ...]
    findings: tuple[Finding, ...]


def read(text: str, path: Path | None = None) -> Reading:
    """Reads every top-level s-expression of ``text``; never raises.

    Args:
        text: the file content.
        path: the file, for the findings.

    Returns:
        The top-level nodes and the findings (unbalanced parentheses, non-ASCII characters).
    """
    findings: list[Finding] = []
    # Open lists: [line, column, parent items, indentation when it starts its line (else 0),
    # line of a '(' at the same or lower indentation opened inside it].
    stack: list[list] = []
    current: list[Node] = []
    top = current
    line, line_start = 1, 0
    first_on_line = True
    skipping = 0  # depth inside a list dropped for nesting deeper than MAX_DEPTH
    indented = False  # whether some line starts with '(' after spaces: the hint needs it
    suspect: tuple[int, int, int] | None = None  # first list closed after a same-indented '('
    for match in _TOKEN.finditer(text):
        kind = match.lastindex
        if kind == 1:
            line += 1
            line_start = match.end()
            first_on_line = True
            continue
        if kind == 2:
            continue
        column = match.start() - line_start + 1
        token = match.group()
        if skipping:
            skipping += 1 if token == "(" else -1 if token == ")" else 0
            first_on_line = False
            continue
        if kind == 3:
            if token == "(" and len(stack) >= MAX_DEPTH:
                skipping = 1
                findings.append(
                    _syntax(
                        path,
                        line,
                        column,
                        f"lists nested deeper than "
                        f"{MAX_DEPTH} levels; the rest of this list is ignored",
                    )
                )
            elif token == "(":
                indent = 0
                if first_on_line:
                    # tabs count to the next multiple of 8, as editors show them
                    indent = len(text[line_start : match.start()].expandtabs(8)) + 1
                    indented = indented or indent > 1
                    _flag_same_indentation(stack, indent, line)
                stack.append([line, column, current, indent, 0])
                current = []
            elif stack:
                open_line, open_column, parent, _, flagged = stack.pop()
                if flagged and suspect is None:
                    suspect = (open_line, open_column, flagged)
                parent.append(SList(tuple(current), open_line, open_column, line, column))
                current = parent
            else:
                findings.append(
                    _syntax(path, line, column, "unbalanced parentheses: ')' closes nothing", True)
                )
        else:
            if not token.isascii():
                findings.append(_non_ascii(path, line, column, token))
            current.append(Word(token.lower(), line, column))
        first_on_line = False
    if stack:
        findings.append(_unclosed(path, stack, skipping, suspect if indented else None))
        while stack:
            open_line, open_column, parent, _, _ = stack.pop()
            parent.append(SList(tuple(current), open_line, open_column, line, 0))
            current = parent
    return Reading(tuple(top), tuple(findings))


def _flag_same_indentation(stack: list[list], indent: int, line: int) -> None:
    """Marks the open lists that started a line at ``indent`` or further right: well-indented
    PDDL never nests a line's list under one at the same indentation, so such a list most
    likely lacks its ')'. Only the first such line is kept per list."""
    for entry in stack:
        if entry[3] and not entry[4] and entry[3] >= indent:
            entry[4] = line


def _unclosed(
    path: Path | None, stack: list[list], dropped: int, suspect: tuple[int, int, int] | None
) -> Finding:
    """The finding for lists still open at the end (``dropped`` more inside a too-deep list).

    A missing ')' lets a later ')' close the wrong list, so the list left open is usually the
    outermost one. The likely culprit is a list that a line at its own indentation opened a
    '(' inside (``suspect``: its line, column and that line); without one, the innermost
    open list is named.
    """
    count = len(stack) + dropped
    if suspect is not None:
        open_line, open_column, flagged = suspect
        return _syntax(
            path,
            open_line,
            open_column,
            f"unbalanced parentheses: {count} '(' never closed; probably this list lacks its "
            f"')' before line {flagged}, whose '(' starts at the same indentation",
            True,
        )
    open_line, open_column = stack[-1][0], stack[-1][1]
    return _syntax(
        path,
        open_line,
        open_column,
        f"unbalanced parentheses: {count} '(' never closed; missing ')' at the end "
        "(this is the innermost one)",
        True,
    )


#: Code of the findings after which the tree's shape is unreliable.
UNBALANCED = "unbalanced-parentheses"


def _syntax(
    path: Path | None, line: int, column: int, message: str, unbalanced: bool = False
) -> Finding:
    return Finding(path, line, "", message, "error", column, UNBALANCED if unbalanced else "syntax")


def _non_ascii(path: Path | None, line: int, column: int, token: str) -> Finding:
    bad = next(ch for ch in token if not ch.isascii())
    return Finding(
        path,
        line,
        "",
        f"non-ASCII character {bad!r} in {token!r}: PDDL names are ASCII (only comments may "
        "hold other characters)",
        "error",
        column,
        "syntax",
    )


def lispify(node: Node, limit: int = 60) -> str:
    """Writes a node back as text, cut to about ``limit`` characters, for messages."""
    parts: list[str] = []
    size = 0

    def walk(n: Node) -> None:
        nonlocal size
        if size > limit:
            return
        if type(n) is Word:
            parts.append(n.text)
            size += len(n.text) + 1
            return
        parts.append("(")
        for i, item in enumerate(n.items):
            if i:
                parts.append(" ")
            walk(item)
            if size > limit:
                parts.append(" ...")
                break
        parts.append(")")

    walk(node)
    return "".join(parts).replace("( ", "(")
