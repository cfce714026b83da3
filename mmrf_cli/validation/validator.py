"""``mmrf validate``: files and folders -> one report per file.

A PDDL file is judged a domain or a problem by its content. A problem is checked against the
domain given with it (``--problem``), else against a domain in the same folder (the IPC layout:
``domain.pddl`` beside ``instance-*.pddl``). Scenario files (``*.yaml``, ``*.yml``) are checked by
the scenario loader, then their goal against their domain. Nothing here prints; the CLI does.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from pathlib import Path

from mmrf_cli.errors import Finding, MmrfError
from mmrf_cli.pddl.checker import check_domain, check_problem
from mmrf_cli.pddl.plan import read_plan, replay, replay_findings
from mmrf_cli.pddl.readiness import check_readiness
from mmrf_cli.validation.report import FileReport, ValidationReport, blocking, unreadable
from mmrf_cli.validation.scenario import check_scenario
from mmrf_cli.validation.source import Source

PDDL_SUFFIXES = (".pddl",)
SCENARIO_SUFFIXES = (".yaml", ".yml")


class Validator:
    """Validates files, reading and parsing each file once.

    Args:
        strict_mmrf: whether MMRF readiness findings are errors (else notes).
    """

    def __init__(self, strict_mmrf: bool = False) -> None:
        self.strict_mmrf = strict_mmrf
        self._sources: dict[Path, Source] = {}
        self._domain_reports: dict[Path, FileReport] = {}

    def source(self, path: Path) -> Source:
        """The (cached) file at ``path``."""
        key = path.resolve()
        if key not in self._sources:
            self._sources[key] = Source(path)
        return self._sources[key]

    def validate(
        self, paths: Sequence[Path], problem: Path | None = None, plan: Path | None = None
    ) -> ValidationReport:
        """Validates files and folders (folders recursively: *.pddl, *.yaml, *.yml).

        Args:
            paths: files and folders; with ``problem``, exactly one domain file.
            problem: a problem to check against the domain in ``paths``.
            plan: a plan to replay (needs ``problem``).

        Returns:
            One report per file, in the order given (folders sorted).

        Raises:
            MmrfError: on misuse (``plan`` without ``problem``, ``problem`` without one domain).
        """
        if plan is not None and problem is None:
            raise MmrfError("--plan needs --problem: a plan is replayed from a problem's init")
        if problem is not None:
            return self._with_problem(paths, problem, plan)
        files, reports = self._expand(paths)
        domains_by_dir: dict[Path, list[Path]] = {}
        for f in files:
            if self._is_domain(f):
                domains_by_dir.setdefault(f.parent.resolve(), []).append(f)
        for f in files:
            reports.append(self._file(f, domains_by_dir))
        return ValidationReport(tuple(reports))

    def _is_domain(self, path: Path) -> bool:
        if path.suffix.lower() in SCENARIO_SUFFIXES:
            return False
        src = self.source(path)
        return src.text is not None and src.parsed.kind == "domain"

    def _expand(self, paths: Iterable[Path]) -> tuple[list[Path], list[FileReport]]:
        files: list[Path] = []
        missing: list[FileReport] = []
        seen: set[Path] = set()
        for p in paths:
            if p.is_dir():
                found = sorted(
                    f
                    for f in p.rglob("*")
                    if f.is_file() and f.suffix.lower() in PDDL_SUFFIXES + SCENARIO_SUFFIXES
                )
                if not found:
                    missing.append(unreadable(p, "no *.pddl, *.yaml or *.yml files in this folder"))
            elif p.exists():
                found = [p]
            else:
                missing.append(unreadable(p, "no such file or directory"))
                found = []
            for f in found:
                if f.resolve() not in seen:
                    seen.add(f.resolve())
                    files.append(f)
        return files, missing

    def _file(self, path: Path, domains_by_dir: dict[Path, list[Path]]) -> FileReport:
        if path.suffix.lower() in SCENARIO_SUFFIXES:
            return check_scenario(path, self)
        src = self.source(path)
        if src.text is None:
            return unreadable(path, src.problem)
        kind = src.parsed.kind
        if kind == "domain":
            return self.domain_report(path)
        if kind == "problem":
            return self._problem_report(path, self._find_domain(path, domains_by_dir))
        return FileReport(path, "unknown", src.parsed.findings)

    def domain_report(self, path: Path) -> FileReport:
        """The (cached) report on a domain file: syntax, semantics, MMRF readiness."""
        key = path.resolve()
        if key in self._domain_reports:
            return self._domain_reports[key].at(path)
        src = self.source(path)
        if src.text is None:
            return unreadable(path, src.problem)
        parsed = src.parsed
        findings = list(parsed.findings)
        readiness = None
        if parsed.domain is not None:
            findings.extend(check_domain(parsed.domain, src.signature))
            readiness = check_readiness(parsed.domain, self.strict_mmrf)
            findings.extend(readiness.findings)
        findings.sort(key=lambda f: (f.line, f.column))
        report = FileReport(path, parsed.kind, tuple(findings), readiness).at(path)
        self._domain_reports[key] = report
        return report

    def _find_domain(self, problem: Path, domains_by_dir: dict[Path, list[Path]]) -> Path | None:
        folder = problem.parent.resolve()
        candidates = domains_by_dir.get(folder)
        if candidates is None:
            candidates = [f for f in sorted(problem.parent.glob("*.pddl")) if self._is_domain(f)]
            domains_by_dir[folder] = candidates
        if len(candidates) <= 1:
            return candidates[0] if candidates else None
        wanted = self.source(problem).parsed.problem
        for c in candidates:
            d = self.source(c).parsed.domain
            if wanted is not None and d is not None and d.name == wanted.domain_name:
                return c
        return None

    def _problem_report(self, path: Path, domain: Path | None) -> FileReport:
        parsed = self.source(path).parsed
        findings = list(parsed.findings)
        if parsed.problem is not None:
            if domain is None:
                why = "no domain found beside this problem: only its syntax was checked (pass "
                findings.append(_note(path, why + "its domain too, or use --problem)", "no-domain"))
            elif blocking(self.domain_report(domain)) or self.source(domain).parsed.domain is None:
                why = f"its domain {domain} has errors: only the problem's syntax was checked"
                findings.append(_note(path, why, "bad-domain"))
            else:
                d = self.source(domain)
                findings.extend(check_problem(parsed.problem, d.parsed.domain, d.signature))
        findings.sort(key=lambda f: (f.line, f.column))
        return FileReport(path, parsed.kind, tuple(findings), against=domain).at(path)

    def _with_problem(
        self, paths: Sequence[Path], problem: Path, plan: Path | None
    ) -> ValidationReport:
        if len(paths) != 1 or not paths[0].is_file():
            raise MmrfError(
                "--problem takes exactly one domain FILE to check it against, got "
                f"{' '.join(map(str, paths)) or 'none'}"
            )
        domain = paths[0]
        reports = [self._file(domain, {})]
        if reports[0].kind not in ("domain", "unreadable"):
            raise MmrfError(
                f"{domain} is not a domain (it defines a {reports[0].kind}); "
                "--problem needs the domain FILE first"
            )
        problem_src = self.source(problem)
        if not problem.is_file() or problem_src.text is None:
            reports.append(unreadable(problem, problem_src.problem or "not a file"))
        elif problem_src.parsed.kind != "problem":
            message = "not a problem: expected (define (problem NAME) ...)"
            finding = Finding(problem, 1, "", message, "error", 1, "not-a-problem")
            reports.append(FileReport(problem, problem_src.parsed.kind, (finding,)))
        else:
            reports.append(self._problem_report(problem, domain))
        if plan is not None:
            reports.append(self._plan_report(plan, domain, problem, reports))
        return ValidationReport(tuple(reports))

    def _plan_report(
        self, plan: Path, domain: Path, problem: Path, reports: list[FileReport]
    ) -> FileReport:
        try:
            text = plan.read_bytes().decode("utf-8", errors="replace")
        except OSError as e:
            return unreadable(plan, f"cannot be read: {e.strerror or e}")
        steps = read_plan(text, plan)
        findings = list(steps.findings)
        if any(blocking(r) for r in reports) or findings:
            why = "plan not replayed: fix the errors above first"
            findings.append(_note(plan, why, "not-replayed"))
        else:
            d, p = self.source(domain), self.source(problem)
            assert d.parsed.domain is not None and p.parsed.problem is not None
            result = replay(d.parsed.domain, p.parsed.problem, steps.steps, d.signature)
            findings.extend(replay_findings(result, steps, plan))
        return FileReport(plan, "plan", tuple(findings), against=domain)


def _note(path: Path, message: str, code: str) -> Finding:
    return Finding(path, 0, "", message, "note", 0, code)
