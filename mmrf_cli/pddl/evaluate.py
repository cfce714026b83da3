"""Ground evaluation of PDDL formulas over a problem's objects: truth, why a condition fails,
effects, and derived predicates.

A state is a frozenset of ground atoms ``(predicate, arg...)``. Quantifiers range over the
objects (problem objects and domain constants) of the variable's type; a type name used as a
unary predicate holds for the objects of that type. Derived predicates are computed stratum by
stratum (a predicate used negatively is complete before it is read), each to a fixpoint.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator, Mapping

from mmrf_cli.pddl.model import (
    And,
    Atom,
    CostEffect,
    Derived,
    Formula,
    FunctionTerm,
    Imply,
    Not,
    Or,
    Problem,
    Quantified,
    TypedName,
    When,
)
from mmrf_cli.pddl.signature import Signature

GroundAtom = tuple[str, ...]
State = frozenset[GroundAtom]
Binding = Mapping[str, str]


class Interpretation:
    """The objects of a problem and the rules to evaluate formulas over them.

    Args:
        signature: the domain's signature.
        problem: the problem (its objects, init and fluent values).
    """

    def __init__(self, signature: Signature, problem: Problem) -> None:
        self.sig = signature
        self.types = {n: c.types for n, c in signature.constants.items()}
        self.types.update((o.name, o.types) for o in problem.objects)
        self.values = {
            (v.fluent.name, *(t.name for t in v.fluent.args)): v.value for v in problem.init_values
        }
        self._of_type: dict[tuple[str, ...], tuple[str, ...]] = {}
        self._type_predicates = frozenset(t.name for t in signature.domain.types) - set(
            signature.predicates
        )
        self._strata = _strata(signature.domain.derived)

    def initial_state(self, problem: Problem) -> State:
        """The initial state, derived predicates included."""
        return self.derive(
            frozenset((a.predicate, *(t.name for t in a.args)) for a in problem.init)
        )

    def objects_of(self, types: tuple[str, ...]) -> tuple[str, ...]:
        """The objects whose type is one of ``types`` or below."""
        found = self._of_type.get(types)
        if found is None:
            found = tuple(n for n, t in self.types.items() if self.sig.is_subtype(t, types))
            self._of_type[types] = found
        return found

    def bindings(self, variables: tuple[TypedName, ...], base: Binding) -> Iterator[dict]:
        """Every assignment of objects to ``variables``, extending ``base``."""
        domains = [self.objects_of(v.types) for v in variables]
        for values in itertools.product(*domains):
            b = dict(base)
            b.update(zip((v.name for v in variables), values, strict=True))
            yield b

    def ground(self, a: Atom, b: Binding) -> GroundAtom:
        """The atom with its variables replaced by their objects."""
        return (a.predicate, *(b.get(t.name, t.name) for t in a.args))

    # -- conditions -----------------------------------------------------------------------------

    def holds(self, f: Formula, b: Binding, state: State) -> bool:
        """Whether the condition ``f`` holds in ``state`` under binding ``b``."""
        kind = type(f)
        if kind is Atom:
            g = self.ground(f, b)
            if f.predicate == "=":
                return len(g) == 3 and g[1] == g[2]
            if f.predicate in self._type_predicates:
                return len(g) == 2 and g[1] in self.objects_of((f.predicate,))
            return g in state
        if kind is And:
            return all(self.holds(p, b, state) for p in f.parts)
        if kind is Or:
            return any(self.holds(p, b, state) for p in f.parts)
        if kind is Not:
            return not self.holds(f.body, b, state)
        if kind is Imply:
            return not self.holds(f.antecedent, b, state) or self.holds(f.consequent, b, state)
        if kind is Quantified:
            test = all if f.quantifier == "forall" else any
            return test(self.holds(f.body, inner, state) for inner in self.bindings(f.variables, b))
        return True

    def why_not(self, f: Formula, b: Binding, state: State) -> str | None:
        """None when ``f`` holds, else which part of it fails, e.g. "(clear b) is false"."""
        if self.holds(f, b, state):
            return None
        kind = type(f)
        if kind is Atom:
            return f"{_show(self.ground(f, b))} is false"
        if kind is Not:
            return self._why_negation_fails(f, b, state)
        if kind is And:
            return next(r for p in f.parts if (r := self.why_not(p, b, state)) is not None)
        if kind is Or:
            return f"no alternative of the (or ...) at line {f.line} holds"
        if kind is Imply:
            return f"(imply ...) at line {f.line}: {self.why_not(f.consequent, b, state)}"
        if kind is Quantified and f.quantifier == "forall":
            for inner in self.bindings(f.variables, b):
                reason = self.why_not(f.body, inner, state)
                if reason is not None:
                    chosen = ", ".join(f"{v.name} = {inner[v.name]}" for v in f.variables)
                    return f"for {chosen}: {reason}"
        names = " ".join(v.name for v in f.variables) if kind is Quantified else ""
        return f"no {names} satisfies the (exists ...) at line {f.line}"

    def _why_negation_fails(self, f: Not, b: Binding, state: State) -> str:
        inner = f.body
        if type(inner) is Atom:
            shown = _show(self.ground(inner, b))
            return f"(not {shown}) is false: {shown} is true"
        if type(inner) is Quantified and inner.quantifier == "exists":
            for witness in self.bindings(inner.variables, b):
                if self.holds(inner.body, witness, state):
                    chosen = ", ".join(f"{v.name} = {witness[v.name]}" for v in inner.variables)
                    return (
                        f"the (not (exists ...)) at line {f.line} is false: {chosen} satisfies it"
                    )
        return f"the (not ...) at line {f.line} is false: its condition holds"

    def unmet(self, goal: Formula, state: State) -> list[str]:
        """Each top-level conjunct of the goal that fails, explained."""
        parts = [goal]
        out: list[str] = []
        while parts:
            f = parts.pop(0)
            if type(f) is And:
                parts[:0] = f.parts
                continue
            reason = self.why_not(f, {}, state)
            if reason is not None:
                out.append(reason)
        return out

    # -- effects --------------------------------------------------------------------------------

    def apply(self, effect: Formula | None, b: Binding, state: State) -> tuple[State, int]:
        """The successor state (deletes before adds) and the action's cost."""
        adds: set[GroundAtom] = set()
        dels: set[GroundAtom] = set()
        cost = [0]
        if effect is not None:
            self._collect(effect, b, state, adds, dels, cost)
        return self.derive(frozenset(self._basic(state) - dels | adds)), cost[0]

    def _collect(
        self, f: Formula, b: Binding, state: State, adds: set, dels: set, cost: list[int]
    ) -> None:
        kind = type(f)
        if kind is Atom:
            adds.add(self.ground(f, b))
        elif kind is Not and type(f.body) is Atom:
            dels.add(self.ground(f.body, b))
        elif kind is And:
            for p in f.parts:
                self._collect(p, b, state, adds, dels, cost)
        elif kind is Quantified:
            for inner in self.bindings(f.variables, b):
                self._collect(f.body, inner, state, adds, dels, cost)
        elif kind is When:
            if self.holds(f.condition, b, state):
                self._collect(f.effect, b, state, adds, dels, cost)
        elif kind is CostEffect:
            amount = f.amount
            if type(amount) is FunctionTerm:
                key = (amount.name, *(b.get(t.name, t.name) for t in amount.args))
                amount = int(self.values.get(key, 0))
            cost[0] += amount

    # -- derived predicates -----------------------------------------------------------------------

    def _basic(self, state: State) -> State:
        if not self._strata:
            return state
        derived = {d.head.name for d in self.sig.domain.derived}
        return frozenset(a for a in state if a[0] not in derived)

    def derive(self, state: State) -> State:
        """``state`` with its derived atoms, stratum by stratum, each to a fixpoint."""
        current = set(state)
        for stratum in self._strata:
            changed = True
            while changed:
                frozen = frozenset(current)
                new = {
                    (d.head.name, *(inner[p.name] for p in d.head.params))
                    for d in stratum
                    for inner in self.bindings(d.head.params, {})
                    if self.holds(d.body, inner, frozen)
                }
                changed = not new <= current
                current |= new
        return frozenset(current)


def _show(atom: GroundAtom) -> str:
    return "(" + " ".join(atom) + ")"


def _strata(derived: tuple[Derived, ...]) -> list[list[Derived]]:
    """Derived rules grouped so a predicate read negatively is computed in an earlier group."""
    if not derived:
        return []
    names = {d.head.name for d in derived}
    level = dict.fromkeys(names, 0)
    deps = {n: [] for n in names}  # name -> [(other, negative)]
    for d in derived:
        deps[d.head.name].extend(_dependencies(d.body, names, False))
    for _ in range(len(names) + 1):
        changed = False
        for n, ds in deps.items():
            wanted = max((level[o] + (1 if neg else 0) for o, neg in ds), default=0)
            if wanted > level[n] and wanted <= len(names):
                level[n], changed = wanted, True
        if not changed:
            break
    groups: dict[int, list[Derived]] = {}
    for d in derived:
        groups.setdefault(level[d.head.name], []).append(d)
    return [groups[k] for k in sorted(groups)]


def _dependencies(f: Formula, names: set[str], negative: bool) -> Iterator[tuple[str, bool]]:
    kind = type(f)
    if kind is Atom:
        if f.predicate in names:
            yield f.predicate, negative
    elif kind is And or kind is Or:
        for p in f.parts:
            yield from _dependencies(p, names, negative)
    elif kind is Not:
        yield from _dependencies(f.body, names, not negative)
    elif kind is Imply:
        yield from _dependencies(f.antecedent, names, not negative)
        yield from _dependencies(f.consequent, names, negative)
    elif kind is Quantified:
        yield from _dependencies(f.body, names, negative)
