"""MMRF readiness of a domain: can the framework execute and observe it?

MMRF executes an action only as one of its four subtask types (move_free, pick, move_hold,
place) and observes the world only through the State Evaluator's predicate rules. A domain is
MMRF-ready when every action maps to a subtask type and every predicate has a State Evaluator
rule with the same arity or is one the TAMP Solver states itself. Valid PDDL need not be
MMRF-ready (the IPC domains are not), so the findings are notes unless ``strict`` asks for
errors.
"""

from __future__ import annotations

from dataclasses import dataclass

from mmrf_cli.core.predicates import PREDICATE_SIGNATURES, SOLVER_PREDICATES, normalize_predicate
from mmrf_cli.core.subtask import SUBTASK_TYPES
from mmrf_cli.errors import Finding
from mmrf_cli.pddl.model import Domain


def subtask_type_of(action: str) -> str | None:
    """The subtask type an action name maps to, or None.

    The name matches up to case and '-'/'_', as the type itself (``Move-Free``) or as one form
    of it with a qualifier (``place_in``, ``place_on_table``: forms of ``place``).
    """
    name = action.lower().replace("-", "_")
    for t in SUBTASK_TYPES:
        if name == t or name.startswith(t + "_"):
            return t
    return None


@dataclass(frozen=True)
class Readiness:
    """Which parts of a domain MMRF can execute and observe.

    Attributes:
        actions: action name -> its subtask type (None when it maps to none).
        predicates: predicate name -> its State Evaluator rule (None when it has none,
            "solver" for one of :data:`SOLVER_PREDICATES`).
        findings: one finding per action or predicate MMRF cannot handle.
    """

    actions: dict[str, str | None]
    predicates: dict[str, str | None]
    findings: tuple[Finding, ...]

    @property
    def ready(self) -> bool:
        """Whether every action and predicate is covered."""
        return not self.findings

    def summary(self) -> list[str]:
        """A short human-readable section: counts and what is missing."""
        mapped = [a for a, t in self.actions.items() if t]
        unmapped = [a for a, t in self.actions.items() if not t]
        solver = [p for p, r in self.predicates.items() if r == "solver"]
        ruled = [p for p, r in self.predicates.items() if r and r != "solver"]
        unruled = [p for p, r in self.predicates.items() if not r]
        lines = [
            f"actions mapped to subtask types: {len(mapped)}/{len(self.actions)}"
            + (f" (none for: {', '.join(unmapped)})" if unmapped else "")
        ]
        observed = len(self.predicates) - len(solver)
        lines.append(
            f"predicates with a State Evaluator rule: {len(ruled)}/{observed}"
            + (f" (none for: {', '.join(unruled)})" if unruled else "")
            + (f"; stated by the TAMP Solver: {', '.join(solver)}" if solver else "")
        )
        missing = sorted(set(SUBTASK_TYPES) - {t for t in self.actions.values() if t})
        if missing:
            lines.append(f"subtask types without an action: {', '.join(missing)}")
        lines.append("MMRF-ready" if self.ready else "not MMRF-ready")
        return lines


def check_readiness(domain: Domain, strict: bool = False) -> Readiness:
    """Maps a domain's actions to subtask types and its predicates to State Evaluator rules.

    Args:
        domain: the parsed domain.
        strict: whether what MMRF cannot handle is an error (else a note).

    Returns:
        The mapping and one finding per action or predicate that is not covered.
    """
    severity = "error" if strict else "note"
    findings: list[Finding] = []
    actions: dict[str, str | None] = {}
    for a in domain.actions:
        actions[a.name] = subtask_type_of(a.name)
        if actions[a.name] is None:
            findings.append(
                Finding(
                    domain.path,
                    a.line,
                    f"action {a.name}",
                    f"maps to no MMRF subtask type (valid: "
                    f"{', '.join(SUBTASK_TYPES)}; matched by name)",
                    severity,
                    a.column,
                    "mmrf-subtask",
                )
            )
    predicates: dict[str, str | None] = {}
    for p in domain.predicates:
        if p.name in SOLVER_PREDICATES:
            predicates[p.name] = "solver"
            continue
        rule = normalize_predicate(p.name)
        signature = PREDICATE_SIGNATURES.get(rule)
        if signature is None:
            predicates[p.name] = None
            findings.append(
                Finding(
                    domain.path,
                    p.line,
                    f"predicate {p.name}",
                    f"has no State Evaluator rule (rules: {', '.join(PREDICATE_SIGNATURES)})",
                    severity,
                    p.column,
                    "mmrf-predicate",
                )
            )
        elif len(signature) != p.arity:
            predicates[p.name] = None
            findings.append(
                Finding(
                    domain.path,
                    p.line,
                    f"predicate {p.name}",
                    f"has {p.arity} parameters but the State Evaluator rule "
                    f"{rule!r} takes {len(signature)} "
                    f"({' '.join(signature) or 'none'})",
                    severity,
                    p.column,
                    "mmrf-predicate",
                )
            )
        else:
            predicates[p.name] = rule
    return Readiness(actions, predicates, tuple(findings))
