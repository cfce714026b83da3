"""The bounds of what a scenario file may be: its size, its nesting, how far its aliases
expand, and the characters YAML allows. Checked before and while the YAML is read, so that a
hostile file gets a clear finding instead of a traceback, a hang or exhausted memory.
"""

from __future__ import annotations

import re
from pathlib import Path

from mmrf_cli.errors import Finding

#: Largest file read [characters]: the longest scenario here is 2 kB.
MAX_CHARS = 1_000_000
#: Deepest nesting of mappings and lists: a scenario needs 4.
MAX_DEPTH = 32
#: Most values a document may expand to, aliases expanded: guards against alias bombs.
MAX_VALUES = 100_000
#: What YAML allows in a file: tab, newline, carriage return, printable characters.
NOT_PRINTABLE = re.compile(
    "[^\x09\x0a\x0d\x20-\x7e\x85\xa0-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]"
)

#: A line break: LF, CRLF, or a lone CR (old Mac files), as editors and ``grep -n`` count.
LINE_BREAK = re.compile("\r\n|[\r\n]")
#: What YAML 1.1 also reads as a line break but no editor shows as one: NEL, LINE SEPARATOR,
#: PARAGRAPH SEPARATOR. Read as spaces, so lines are numbered as the user sees them.
HIDDEN_BREAK = re.compile("[\x85\u2028\u2029]")


def visible_lines(text: str) -> str:
    """``text`` with :data:`HIDDEN_BREAK` characters as spaces (same length, same indices)."""
    return HIDDEN_BREAK.sub(" ", text)


def line_and_column(text: str, index: int) -> tuple[int, int]:
    """The 1-based line and column of ``text[index]``, counting :data:`LINE_BREAK` s."""
    starts = [m.end() for m in LINE_BREAK.finditer(text, 0, index)]
    return len(starts) + 1, index - (starts[-1] if starts else 0) + 1


def text_finding(text: str, path: Path | None) -> Finding | None:
    """What makes ``text`` unreadable before any YAML is parsed: its size, or a character that
    YAML does not allow (with its line and column)."""
    if len(text) > MAX_CHARS:
        line, column = line_and_column(text, MAX_CHARS)
        message = (
            f"the file has {len(text):,} characters; a scenario has at most {MAX_CHARS:,}, "
            "which this line passes"
        )
        return Finding(path, line, "", message, column=column, code="too-large")
    bad = NOT_PRINTABLE.search(text)
    if bad is None:
        return None
    line, column = line_and_column(text, bad.start())
    message = (
        f"character U+{ord(bad.group()):04X} is not allowed in YAML (control characters and "
        "unpaired surrogates are not); delete it or write it as an escape in a quoted string"
    )
    return Finding(path, line, "", message, column=column, code="yaml-character")


def not_utf8(data: bytes, error: UnicodeDecodeError, path: Path | None) -> Finding:
    """The finding for the first bytes of ``data`` that are not UTF-8, at their line and column.

    Args:
        data: the file's bytes.
        error: what decoding them raised.
        path: the file.
    """
    before = data[: error.start].decode("utf-8", errors="replace")
    line, column = line_and_column(before, len(before))
    message = (
        f"byte 0x{data[error.start]:02X} is not UTF-8 ({error.reason}); a scenario is UTF-8 "
        "text: save the file as UTF-8"
    )
    return Finding(path, line, "", message, column=column, code="encoding")


def too_deep(path: Path | None, line: int) -> Finding:
    message = f"mappings and lists nest more than {MAX_DEPTH} levels deep; a scenario needs 4"
    return Finding(path, line, "", message, code="too-deep")


class TooBig(Exception):
    """The document is nested or expands beyond the limits."""

    def __init__(self, finding: Finding) -> None:
        super().__init__(finding.message)
        self.finding = finding


def unprintable(value: object) -> str:
    """Why a text value (an escape in a quoted string) is not printable text, or ""."""
    if isinstance(value, str) and NOT_PRINTABLE.search(value):
        shown = value.encode("unicode_escape").decode()
        return f"{shown!r} holds a control character or an unpaired surrogate; write printable text"
    return ""
