"""PDDL text -> :class:`Domain` or :class:`Problem`, with syntax and support findings.

Why our own reader: the maintained Python parser on PyPI (``pddl`` 0.5.x) reports semantic
errors without line numbers and treats undeclared requirements as errors (0.5.1 rejects
``(:types block)`` without ``:typing``, yet lets an undefined predicate in a precondition pass),
while ``mmrf validate`` must name the line and column of every finding and only warn about
undeclared requirements.

The parser is total: any text gives a :class:`Parsed` (possibly with no model) and findings,
never an exception. It accepts what Fast Downward's translator accepts (STRIPS, typing, ADL,
derived predicates, action costs) and names every other construct of PDDL 1.2-3.1 and PDDL+ it
meets as ``unsupported``. Semantic checks (undefined names, arity, types) are in
:mod:`mmrf_cli.pddl.checker`.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import NamedTuple

from mmrf_cli.errors import Finding
from mmrf_cli.pddl.model import Domain, Problem
from mmrf_cli.pddl.problem_reader import ProblemReader
from mmrf_cli.pddl.sexpr import UNBALANCED, Node, SList, Word, lispify, read

_KIND = re.compile(r"\(\s*define\s*\(\s*(domain|problem)[\s()]", re.IGNORECASE)
_COMMENT = re.compile(r";[^\r\n]*")  # to the end of its line, whichever its line break


class Parsed(NamedTuple):
    """The result of :func:`parse`.

    Attributes:
        kind: "domain", "problem" or "unknown".
        domain: the domain, when ``kind`` is "domain" and its header could be read.
        problem: the problem, likewise.
        findings: syntax and support findings, in file order.
    """

    kind: str
    domain: Domain | None
    problem: Problem | None
    findings: tuple[Finding, ...]


def sniff_kind(text: str) -> str:
    """Whether the text defines a "domain" or a "problem" ("unknown" otherwise)."""
    match = _KIND.search(_COMMENT.sub("", text))
    return match.group(1).lower() if match else "unknown"


def parse(text: str, path: Path | None = None) -> Parsed:
    """Parses a domain or problem file; never raises.

    Args:
        text: the file content.
        path: the file, for the findings.

    Returns:
        The model (if the ``(define ...)`` header could be read and the parentheses balance)
        and every finding.
    """
    reading = read(text, path)
    if any(f.code == UNBALANCED for f in reading.findings):
        # Past a missing or extra ')' every list boundary is shifted: what the parser would say
        # about the shifted structure is noise, so the parentheses alone are reported.
        return Parsed(sniff_kind(text), None, None, reading.findings)
    parser = _Parser(path)
    parser.findings.extend(reading.findings)
    define = parser.find_define(reading.nodes)
    kind, domain, problem = "unknown", None, None
    if define is not None:
        kind, domain, problem = parser.define(define)
    parser.findings.sort(key=lambda f: (f.line, f.column))
    return Parsed(kind, domain, problem, tuple(parser.findings))


class _Parser(ProblemReader):
    """Walks one file's ``(define ...)``."""

    def find_define(self, nodes: tuple[Node, ...]) -> SList | None:
        """The file's ``(define ...)``; everything else at top level is reported."""
        define = None
        for node in nodes:
            is_define = (
                type(node) is SList
                and node.items
                and type(node.items[0]) is Word
                and node.items[0].text == "define"
            )
            if is_define and define is None:
                define = node
            elif is_define:
                self.error(
                    node,
                    "a second (define ...) in one file: put each domain and "
                    "problem in its own file",
                )
            else:
                self.error(
                    node,
                    f"unexpected {lispify(node, 30)} outside the (define ...): a "
                    "PDDL file holds one (define ...) and comments",
                )
        if define is None and not any(f.code == "syntax" for f in self.findings):
            self.findings.append(
                self._file_finding(
                    "no (define (domain NAME) ...) or (define (problem NAME) ...) in this file"
                )
            )
        elif define is None:
            self.findings.append(self._file_finding("no (define ...) found"))
        return define

    def _file_finding(self, message: str) -> Finding:
        return Finding(self.path, 1, "", message, "error", 1, "syntax")

    def define(self, node: SList) -> tuple[str, Domain | None, Problem | None]:
        items = node.items
        header = items[1] if len(items) > 1 else None
        if (
            type(header) is not SList
            or len(header.items) != 2
            or type(header.items[0]) is not Word
            or type(header.items[1]) is not Word
            or header.items[0].text not in ("domain", "problem")
        ):
            self.error(header or node, "expected (domain NAME) or (problem NAME) after 'define'")
            return "unknown", None, None
        name = header.items[1].text
        if header.items[0].text == "domain":
            return "domain", self.domain(name, node), None
        return "problem", None, self.problem(name, node)
