"""The reports of ``mmrf validate``: one per file, and how a finding is written."""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

from mmrf_cli.errors import Finding
from mmrf_cli.pddl.readiness import Readiness

_SEVERITIES = ("error", "warning", "note")


@dataclass(frozen=True)
class FileReport:
    """The verdict on one file.

    Attributes:
        path: the file.
        kind: "domain", "problem", "plan", "scenario", "unknown" (not PDDL) or "unreadable".
        findings: everything found, in file order.
        readiness: MMRF readiness (domains only).
        against: the domain a problem was checked against (None when none was found).
    """

    path: Path
    kind: str
    findings: tuple[Finding, ...]
    readiness: Readiness | None = None
    against: Path | None = None

    @property
    def valid(self) -> bool:
        """Whether the file has no error."""
        return self.kind != "unreadable" and not any(f.severity == "error" for f in self.findings)

    def counts(self) -> dict[str, int]:
        """Number of findings per severity."""
        return {s: sum(f.severity == s for f in self.findings) for s in _SEVERITIES}

    def summary(self) -> str:
        """One line, e.g. "pddl/blocks.pddl: valid (2 warnings)"."""
        if self.kind == "unreadable":
            return f"{self.path}: unreadable"
        parts = [f"{n} {s}{'s' if n != 1 else ''}" for s, n in self.counts().items() if n]
        verdict = "valid" if self.valid else "invalid"
        return f"{self.path}: {verdict}" + (f" ({', '.join(parts)})" if parts else "")

    def at(self, path: Path) -> FileReport:
        """The same report named by ``path``, for a file reached by two spellings of its path."""
        if path == self.path and all(f.path == path for f in self.findings):
            return self
        return replace(
            self, path=path, findings=tuple(replace(f, path=path) for f in self.findings)
        )

    def to_dict(self) -> dict[str, object]:
        """JSON-ready data."""
        out: dict[str, object] = {
            "path": str(self.path),
            "kind": self.kind,
            "valid": self.valid,
            "findings": [f.to_dict() for f in self.findings],
        }
        if self.against is not None:
            out["domain"] = str(self.against)
        if self.readiness is not None:
            out["readiness"] = {
                "ready": self.readiness.ready,
                "actions": self.readiness.actions,
                "predicates": self.readiness.predicates,
            }
        return out


@dataclass(frozen=True)
class ValidationReport:
    """The verdict on every file of one ``mmrf validate`` call."""

    files: tuple[FileReport, ...]

    @property
    def valid(self) -> bool:
        """Whether every file is valid."""
        return all(f.valid for f in self.files)

    @property
    def unreadable(self) -> bool:
        """Whether a file was missing or could not be read."""
        return any(f.kind == "unreadable" for f in self.files)

    def text_lines(self) -> list[str]:
        """The report for people: each file's findings (``path:line:column: severity: ...``),
        its MMRF readiness section (domains; the readiness notes themselves are left out), its
        summary line, and a total when there are several files."""
        lines: list[str] = []
        for r in self.files:
            lines.extend(
                format_finding(f)
                for f in r.findings
                if not (f.severity == "note" and f.code.startswith("mmrf-"))
            )
            if r.readiness is not None:
                lines.append(f"{r.path}: MMRF readiness:")
                lines.extend(f"  {line}" for line in r.readiness.summary())
            lines.append(r.summary())
        if len(self.files) > 1:
            valid = sum(r.valid for r in self.files)
            invalid = len(self.files) - valid
            lines.append(f"{len(self.files)} files: {valid} valid, {invalid} invalid")
        return lines

    def to_dict(self) -> dict[str, object]:
        """JSON-ready data: ``{"valid": bool, "files": [...]}``."""
        return {"valid": self.valid, "files": [f.to_dict() for f in self.files]}


def format_finding(f: Finding) -> str:
    """``path:line:column: severity: key: message`` (line and column when known)."""
    key = f"{f.key}: " if f.key else ""
    return f"{f.location}: {f.severity}: {key}{f.message}"


def blocking(report: FileReport) -> bool:
    """Whether a report has an error other than MMRF readiness (which --mmrf makes errors)."""
    return report.kind == "unreadable" or any(
        f.severity == "error" and not f.code.startswith("mmrf-") for f in report.findings
    )


def unreadable(path: Path, why: str) -> FileReport:
    """A report on a file that is missing or cannot be read as text."""
    return FileReport(path, "unreadable", (Finding(path, 0, "", why, "error", 0, "unreadable"),))
