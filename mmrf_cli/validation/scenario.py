"""Checking a scenario file: the scenario loader's findings, then its goal against its domain."""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Protocol

from mmrf_cli.core.predicates import normalize_predicate
from mmrf_cli.errors import Finding, ScenarioError, did_you_mean
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.validation.camera_view import camera_findings
from mmrf_cli.validation.reach import overflowing_regions, reach_radius
from mmrf_cli.validation.report import FileReport, blocking
from mmrf_cli.validation.source import Source

if TYPE_CHECKING:
    from mmrf_cli.scenario import Scenario


class Domains(Protocol):
    """Where a scenario's domain is read and judged, once for every file that names it
    (:class:`~mmrf_cli.validation.validator.Validator`)."""

    def source(self, path: Path) -> Source:
        """The file at ``path``, read once."""
        ...

    def domain_report(self, path: Path) -> FileReport:
        """The report on the domain file at ``path``."""
        ...


def check_scenario(path: Path, validator: Domains) -> FileReport:
    """Checks a scenario file with the scenario loader, then its goal predicates (name and
    arity) against its domain, naming the goal's line.

    Args:
        path: the YAML file.
        validator: reads and checks the domain (cached across files).

    Returns:
        The report on the scenario file.
    """
    try:
        scenario, lines = load_scenario(path, with_lines=True)
    except ScenarioError as e:
        if any(f.code == "unreadable" for f in e.findings):
            return FileReport(path, "unreadable", e.findings)
        return FileReport(path, "scenario", e.findings)
    domain = Path(scenario.domain)
    if not domain.is_absolute():
        domain = path.parent / domain
    at = lines.get("domain", 0)
    report = validator.domain_report(domain)
    parsed = validator.source(domain).parsed if report.kind == "domain" else None
    if parsed is None or parsed.domain is None or blocking(report):
        why = report.findings[0].message if report.kind == "unreadable" else "has errors"
        default = "" if "domain" in lines else " (the default domain)"
        message = f"its domain {domain}{default} {why} (check it with: mmrf validate {domain})"
        return FileReport(
            path,
            "scenario",
            (Finding(path, at, "domain", message, "error", 0, "bad-domain"),),
            against=domain,
        )
    # the loader writes goal predicates in the State Evaluator's spelling (on-table); a domain
    # may spell them ontable or on_table
    predicates = {
        normalize_predicate(name): p
        for name, p in validator.source(domain).signature.predicates.items()
    }
    findings: list[Finding] = []
    for i, fact in enumerate(scenario.goal):
        key = f"goal[{i}]"
        name = normalize_predicate(fact.predicate)
        declared = predicates.get(name)
        if declared is None:
            hint = did_you_mean(name, predicates)
            message = f"goal {str(fact)!r}: predicate {name!r} is not in the domain {domain}{hint}"
            code = "undefined-predicate"
        elif declared.arity != len(fact.args):
            message = (
                f"goal {str(fact)!r}: predicate {name!r} takes {declared.arity} arguments in the "
                f"domain {domain} (line {declared.line}), got {len(fact.args)}"
            )
            code = "arity"
        else:
            continue
        line = lines.get(key, lines.get("goal", 0))
        findings.append(Finding(path, line, key, message, "error", 0, code))
    findings += _beyond_reach(path, scenario, lines)
    findings += camera_findings(path, scenario, lines)
    return FileReport(path, "scenario", tuple(findings), against=domain)


def _beyond_reach(path: Path, scenario: Scenario, lines: dict[str, int]) -> list[Finding]:
    """Warnings, at the region's or the block's line, for what the arm provably cannot do
    from above (:mod:`~mmrf_cli.validation.reach`): a region that cannot hold the blocks the
    goal sends there, a block to be moved that stands out of reach."""
    out = []
    for name, proof in overflowing_regions(scenario, scenario.goal):
        key = f"regions.{name}"
        fix = "make it larger or nearer the robot, or send fewer blocks there"
        out.append(Finding(path, lines.get(key, 0), key, f"{proof}: the goal cannot be reached; "
                           f"{fix}", "warning", 0, "region-capacity"))
    moved = {f.args[0] for f in scenario.goal if f.predicate in ("on", "in", "on-table")}
    for block in scenario.blocks:
        if block.name not in moved or block.position is None:
            continue  # one standing on a block: the block below says where
        x, y = block.position[:2]
        bx, by = scenario.robot.base
        r, limit = math.hypot(x - bx, y - by), reach_radius(block.size / 2)
        if r > limit:
            key = f"blocks.{block.name}"
            out.append(Finding(
                path, lines.get(key, 0), key,
                f"block {block.name} stands {r:.2f} m from the robot base: no top-down grasp "
                f"reaches farther than {limit:.2f} m, so the goal cannot be reached; move it "
                "nearer", "warning", 0, "out-of-reach"))
    return sorted(out, key=lambda f: f.line)
