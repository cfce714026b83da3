"""The exceptions of mmrf: all derive from :class:`MmrfError`.

Exceptions are for bad input and misuse only; planning outcomes are result objects.
Every message names the bad value and, where there is a closed set, the valid choices.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path


class MmrfError(Exception):
    """Root of every error mmrf raises on purpose."""


@dataclass(frozen=True)
class Finding:
    """One problem found in an input file.

    Attributes:
        path: the file it was found in (None when not read from a file).
        line: 1-based line, 0 when unknown.
        key: dotted key path inside the file (scenario) or a short location (PDDL).
        message: what is wrong and what would be valid.
        severity: "error", "warning" or "note".
        column: 1-based column, 0 when unknown.
        code: short machine-readable kind, e.g. "unknown-key".
    """

    path: Path | None
    line: int
    key: str
    message: str
    severity: str = "error"
    column: int = 0
    code: str = ""

    @property
    def location(self) -> str:
        """``path:line:column``, line and column where known."""
        where = str(self.path) if self.path is not None else "<input>"
        if self.line:
            where += f":{self.line}"
            if self.column:
                where += f":{self.column}"
        return where

    def __str__(self) -> str:
        key = f" {self.key}:" if self.key else ""
        prefix = "" if self.severity == "error" else f" {self.severity}:"
        return f"{self.location}:{prefix}{key} {self.message}"

    def to_dict(self) -> dict[str, object]:
        """Returns the finding as JSON-ready data."""
        return {
            "path": str(self.path) if self.path is not None else None,
            "line": self.line,
            "column": self.column,
            "key": self.key,
            "severity": self.severity,
            "code": self.code,
            "message": self.message,
        }


class InputError(MmrfError):
    """An input file is malformed; carries every finding, not only the first."""

    def __init__(self, findings: Iterable[Finding]) -> None:
        self.findings: tuple[Finding, ...] = tuple(findings)
        super().__init__("\n".join(str(f) for f in self.findings))


class ScenarioError(InputError):
    """A scenario file is malformed or inconsistent."""


class PddlError(InputError):
    """A PDDL file cannot be used."""


class SensingError(MmrfError):
    """The scenario's sensing cannot give a State Evaluator what it needs (a camera that sees
    no block); found when the world is first measured, not when the file is read.

    Args:
        message: what is wrong and the fix.
        key: the scenario key to fix (``sensing.camera``).
    """

    def __init__(self, message: str, key: str) -> None:
        super().__init__(message)
        self.key = key


class UnknownNameError(MmrfError, KeyError):
    """A name (block, region, planner, predicate, ...) is not one of the known ones."""

    def __init__(self, kind: str, name: str, choices: Iterable[str]) -> None:
        self.kind, self.name, self.choices = kind, name, tuple(choices)
        super().__init__(f"unknown {kind} {name!r}{did_you_mean(name, self.choices)}")

    def __str__(self) -> str:
        return str(self.args[0])


def did_you_mean(name: str, choices: Iterable[str]) -> str:
    """Formats a "did you mean" hint followed by the valid choices.

    Args:
        name: the unknown name.
        choices: the valid names.

    Returns:
        e.g. "; did you mean 'position'? (valid: position, size, yaw)", or "" when there
        are no choices.
    """
    choices = sorted(choices)
    if not choices:
        return ""
    close = difflib.get_close_matches(name, choices, n=1, cutoff=0.6)
    hint = f"; did you mean {close[0]!r}?" if close else ""
    return f"{hint} (valid: {', '.join(choices)})"
