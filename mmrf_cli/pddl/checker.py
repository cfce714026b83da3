"""Semantic checks of a parsed domain and problem: undefined types, predicates, constants,
objects and variables, arity mismatches, type errors, and requirements used but not declared.

Undeclared requirements are warnings (planners accept them); everything Fast Downward's
translator would reject is an error. In a domain, an argument whose type cannot match the
predicate's is a warning (the action simply never applies to it); in a problem it is an error.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable, Mapping
from pathlib import Path

from mmrf_cli.errors import Finding, did_you_mean
from mmrf_cli.pddl.features import FEATURE_REQUIREMENTS, FEATURE_SYNTAX
from mmrf_cli.pddl.model import (
    OBJECT,
    And,
    Atom,
    CostEffect,
    Domain,
    Formula,
    FunctionTerm,
    Imply,
    Not,
    Or,
    Problem,
    Quantified,
    Requirement,
    Term,
    TypedName,
    Use,
    When,
)
from mmrf_cli.pddl.signature import Signature

Scope = Mapping[str, tuple[str, ...]]


class _Checker:
    """Collects findings for one file against one signature."""

    def __init__(self, signature: Signature, path: Path | None, names: Scope, ground: bool) -> None:
        self.sig = signature
        self.path = path
        self.names = names  # constants (domain) or constants + objects (problem)
        self.ground = ground  # problem: type errors are errors, no free variables
        self.findings: list[Finding] = []
        self.key = ""

    def add(self, line: int, column: int, message: str, code: str, severity: str = "error") -> None:
        self.findings.append(Finding(self.path, line, self.key, message, severity, column, code))

    # -- declarations -------------------------------------------------------------------------

    def typed(self, names: Iterable[TypedName], what: str) -> dict[str, tuple[str, ...]]:
        """Checks the types of declared names; returns name -> types."""
        out: dict[str, tuple[str, ...]] = {}
        reported: set[tuple[int, int]] = set()  # one finding for "a b - blok", not two
        for n in names:
            for t in n.types:
                if not self.sig.has_type(t) and (n.type_line, n.type_column) not in reported:
                    reported.add((n.type_line, n.type_column))
                    self.add(
                        n.type_line or n.line,
                        n.type_column or n.column,
                        f"undefined type {t!r} of {what} {n.name!r}{_hint(t, self.sig.parents)}",
                        "undefined-type",
                    )
            if n.name in out:
                self.add(
                    n.line,
                    n.column,
                    f"{what} {n.name!r} is declared twice",
                    "duplicate",
                    "warning" if what in ("parameter", "variable") else "error",
                )
            out[n.name] = n.types
        return out

    # -- formulas -----------------------------------------------------------------------------

    def condition(self, f: Formula, scope: Scope) -> None:
        kind = type(f)
        if kind is Atom:
            self.atom(f, scope, effect=False)
        elif kind is And or kind is Or:
            for part in f.parts:
                self.condition(part, scope)
        elif kind is Not:
            self.condition(f.body, scope)
        elif kind is Imply:
            self.condition(f.antecedent, scope)
            self.condition(f.consequent, scope)
        elif kind is Quantified:
            inner = {**scope, **self.typed(f.variables, "variable")}
            self.condition(f.body, inner)

    def effect(self, f: Formula, scope: Scope) -> None:
        kind = type(f)
        if kind is Atom:
            self.atom(f, scope, effect=True)
        elif kind is Not:
            self.effect(f.body, scope)
        elif kind is And:
            for part in f.parts:
                self.effect(part, scope)
        elif kind is Quantified:
            self.effect(f.body, {**scope, **self.typed(f.variables, "variable")})
        elif kind is When:
            self.condition(f.condition, scope)
            self.effect(f.effect, scope)
        elif kind is CostEffect and type(f.amount) is FunctionTerm:
            self.function_term(f.amount, scope)

    def atom(self, a: Atom, scope: Scope, effect: bool) -> None:
        if a.predicate == "=":
            if effect:
                self.add(a.line, a.column, "equality (=) cannot be an effect", "bad-effect")
            params: tuple[tuple[str, ...], ...] = ((OBJECT,), (OBJECT,))
        elif a.predicate in self.sig.predicates:
            params = tuple(p.types for p in self.sig.predicates[a.predicate].params)
            if effect and a.predicate in self.derived_names:
                self.add(
                    a.line,
                    a.column,
                    f"derived predicate {a.predicate!r} cannot be an "
                    "action effect; it is computed from the others",
                    "bad-effect",
                )
        elif not effect and self.sig.has_type(a.predicate) and a.predicate in self.declared_types:
            params = ((a.predicate,),)  # a type used as a unary predicate, as planners allow
        else:
            choices = list(self.sig.predicates)
            self.add(
                a.line,
                a.column,
                f"undefined predicate {a.predicate!r}{_hint(a.predicate, choices)}",
                "undefined-predicate",
            )
            self.terms(a.args, scope)
            return
        if len(a.args) != len(params):
            self.add(
                a.line,
                a.column,
                f"predicate {a.predicate!r} takes {len(params)} "
                f"argument{'s' if len(params) != 1 else ''}, got {len(a.args)} in {a}",
                "arity",
            )
        for term, types in zip(self.terms(a.args, scope), params, strict=False):
            if term is not None:
                self.argument_type(a, *term, types)

    def argument_type(
        self, a: Atom, term: Term, has: tuple[str, ...], wants: tuple[str, ...]
    ) -> None:
        """Checks an argument's type against the predicate's; undefined types are reported
        where they are declared, not at every use."""
        if not all(self.sig.has_type(t) for t in (*has, *wants)):
            return
        if self.ground or not term.is_variable:
            if not self.sig.is_subtype(has, wants):
                self.add(
                    term.line,
                    term.column,
                    f"{term.name!r} is of type {_types(has)} but "
                    f"{a.predicate!r} expects {_types(wants)} here",
                    "type-mismatch",
                )
        elif not self.sig.may_overlap(has, wants):
            self.add(
                term.line,
                term.column,
                f"{term.name} is of type {_types(has)} but "
                f"{a.predicate!r} expects {_types(wants)} here: it can never hold",
                "type-mismatch",
                "warning",
            )

    def terms(self, args: Iterable[Term], scope: Scope) -> list[tuple[Term, tuple] | None]:
        """Resolves each term to (term, its types); None for undefined ones (reported)."""
        out: list[tuple[Term, tuple] | None] = []
        for t in args:
            if t.is_variable:
                types = scope.get(t.name)
                if types is None:
                    where = f" (in scope: {', '.join(scope)})" if scope else ""
                    self.add(
                        t.line,
                        t.column,
                        f"undefined variable {t.name!r}{where}",
                        "undefined-variable",
                    )
            else:
                types = self.names.get(t.name)
                if types is None:
                    what = "object" if self.ground else "constant"
                    hint = _hint(t.name, self.names)
                    self.add(
                        t.line, t.column, f"undefined {what} {t.name!r}{hint}", f"undefined-{what}"
                    )
            out.append(None if types is None else (t, types))
        return out

    def function_term(self, f: FunctionTerm, scope: Scope) -> None:
        function = self.sig.functions.get(f.name)
        if function is None:
            self.add(
                f.line,
                f.column,
                f"undefined function {f.name!r}{_hint(f.name, self.sig.functions)}",
                "undefined-function",
            )
            return
        if len(f.args) != len(function.params):
            self.add(
                f.line,
                f.column,
                f"function {f.name!r} takes {len(function.params)} arguments, got {len(f.args)}",
                "arity",
            )
        self.terms(f.args, scope)

    # -- requirements -------------------------------------------------------------------------

    def requirements(self, uses: Iterable[Use], declared: Iterable[Requirement]) -> None:
        names = {r.name for r in declared}
        for use in uses:
            wanted = FEATURE_REQUIREMENTS.get(use.feature)
            if wanted and names.isdisjoint(wanted):
                main = f":{use.feature}"
                self.add(
                    use.line,
                    use.column,
                    f"uses {FEATURE_SYNTAX[use.feature]} but "
                    f":requirements does not declare {main}; add it",
                    "requirement",
                    "warning",
                )

    @property
    def declared_types(self) -> frozenset[str]:
        return frozenset(t.name for t in self.sig.domain.types)

    @property
    def derived_names(self) -> frozenset[str]:
        return frozenset(d.head.name for d in self.sig.domain.derived)


def _hint(name: str, choices: Iterable[str], listed: int = 40) -> str:
    """A "did you mean" hint, with the valid choices when there are at most ``listed``."""
    choices = list(choices)
    if len(choices) <= listed:
        return did_you_mean(name, choices)
    close = difflib.get_close_matches(name, choices, n=1, cutoff=0.6)
    return f"; did you mean {close[0]!r}?" if close else ""


def _types(types: tuple[str, ...]) -> str:
    return types[0] if len(types) == 1 else f"(either {' '.join(types)})"


def check_domain(domain: Domain, signature: Signature | None = None) -> list[Finding]:
    """Semantic findings of a domain (parse it with :func:`mmrf_cli.pddl.parser.parse`)."""
    sig = signature or Signature.of(domain)
    c = _Checker(sig, domain.path, {}, ground=False)
    for t in sig.cyclic_types():
        decl = next(d for d in domain.types if d.name == t)
        c.add(
            decl.line,
            decl.column,
            f"type {t!r} is its own ancestor (a cycle in :types)",
            "type-cycle",
        )
    seen_types: dict[str, tuple[str, ...]] = {}
    for t in domain.types:
        if t.name in seen_types and seen_types[t.name] != t.types:
            c.add(
                t.line,
                t.column,
                f"type {t.name!r} is declared twice with different parents",
                "duplicate",
                "warning",
            )
        seen_types[t.name] = t.types
    c.names = c.typed(domain.constants, "constant")
    seen: set[str] = set()
    for p in domain.predicates:
        c.key = f"predicate {p.name}"
        if p.name in seen:
            c.add(
                p.line, p.column, f"predicate {p.name!r} is declared twice", "duplicate", "warning"
            )
        seen.add(p.name)
        c.typed(p.params, "parameter")
    for f in domain.functions:
        c.key = f"function {f.name}"
        c.typed(f.params, "parameter")
    seen = set()
    for a in domain.actions:
        c.key = f"action {a.name}"
        if a.name in seen:
            c.add(a.line, a.column, f"action {a.name!r} is defined twice", "duplicate", "warning")
        seen.add(a.name)
        scope = c.typed(a.params, "parameter")
        if a.precondition is not None:
            c.condition(a.precondition, scope)
        if a.effect is not None:
            c.effect(a.effect, scope)
    for d in domain.derived:
        c.key = f"derived {d.head.name}"
        declared = sig.predicates.get(d.head.name)
        if declared is None:
            c.add(
                d.head.line,
                d.head.column,
                f"derived predicate {d.head.name!r} is not declared in :predicates",
                "undeclared-derived",
                "warning",
            )
        elif declared.arity != d.head.arity:
            c.add(
                d.head.line,
                d.head.column,
                f"derived predicate {d.head.name!r} has "
                f"{d.head.arity} parameters but is declared with {declared.arity}",
                "arity",
            )
        c.condition(d.body, c.typed(d.head.params, "parameter"))
    c.key = ""
    c.requirements(domain.uses, domain.requirements)
    return c.findings


def check_problem(
    problem: Problem, domain: Domain, signature: Signature | None = None
) -> list[Finding]:
    """Semantic findings of a problem against its domain."""
    sig = signature or Signature.of(domain)
    c = _Checker(sig, problem.path, {}, ground=True)
    if problem.domain_name and problem.domain_name != domain.name:
        c.add(
            problem.domain_line,
            problem.domain_column,
            f"problem is for domain "
            f"{problem.domain_name!r} but the domain file defines {domain.name!r}",
            "domain-mismatch",
        )
    c.key = ":objects"
    objects = c.typed(problem.objects, "object")
    for o in problem.objects:
        if o.name in sig.constants:
            c.add(
                o.line,
                o.column,
                f"object {o.name!r} is already a constant of the domain; remove it from :objects",
                "duplicate",
            )
    c.names = {**{n: t.types for n, t in sig.constants.items()}, **objects}
    c.key = ":init"
    values: dict[tuple, set[bool]] = {}
    for atoms, truth in ((problem.init, True), (problem.init_negated, False)):
        for a in atoms:
            if a.predicate not in sig.predicates:
                c.add(
                    a.line,
                    a.column,
                    f"undefined predicate {a.predicate!r}{_hint(a.predicate, sig.predicates)}",
                    "undefined-predicate",
                )
                c.terms(a.args, {})
                continue
            c.atom(a, {}, effect=False)
            key = (a.predicate, *(t.name for t in a.args))
            if (not truth) in values.get(key, ()):
                c.add(a.line, a.column, f"{a} is stated both true and false", "contradiction")
            values.setdefault(key, set()).add(truth)
    assigned: dict[tuple, float] = {}
    for v in problem.init_values:
        c.function_term(v.fluent, {})
        key = (v.fluent.name, *(t.name for t in v.fluent.args))
        if assigned.get(key, v.value) != v.value:
            c.add(v.line, v.column, f"conflicting values for ({' '.join(key)})", "contradiction")
        assigned[key] = v.value
    c.key = ":goal"
    if problem.goal is not None:
        c.condition(problem.goal, {})
    c.key = ""
    c.requirements(problem.uses, (*domain.requirements, *problem.requirements))
    return c.findings
