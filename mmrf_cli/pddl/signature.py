"""The vocabulary of a domain, indexed for look-ups: types with their ancestors, predicates,
functions and constants."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

from mmrf_cli.pddl.model import OBJECT, Domain, Function, Predicate, TypedName


@dataclass(frozen=True)
class Signature:
    """Look-up tables over a :class:`Domain`.

    Attributes:
        domain: the domain.
        parents: type -> its parent types; every type mentioned in ``:types`` is a key.
        predicates: name -> declaration (the first one when declared twice).
        functions: name -> declaration.
        constants: name -> declaration.
    """

    domain: Domain
    parents: dict[str, tuple[str, ...]]
    predicates: dict[str, Predicate]
    functions: dict[str, Function]
    constants: dict[str, TypedName]

    @classmethod
    def of(cls, domain: Domain) -> Signature:
        """Indexes a domain."""
        parents: dict[str, tuple[str, ...]] = {OBJECT: ()}
        for t in domain.types:
            for parent in t.types:
                parents.setdefault(parent, (OBJECT,) if parent != OBJECT else ())
        for t in domain.types:
            if t.name == OBJECT:
                continue
            known = parents.get(t.name, ())
            parents[t.name] = tuple(dict.fromkeys((*(p for p in known if p != OBJECT), *t.types)))
        predicates: dict[str, Predicate] = {}
        for p in domain.predicates:
            predicates.setdefault(p.name, p)
        functions: dict[str, Function] = {}
        for f in domain.functions:
            functions.setdefault(f.name, f)
        constants: dict[str, TypedName] = {}
        for c in domain.constants:
            constants.setdefault(c.name, c)
        return cls(domain, parents, predicates, functions, constants)

    @cached_property
    def _ancestors(self) -> dict[str, frozenset[str]]:
        out: dict[str, frozenset[str]] = {}
        for start in self.parents:
            seen = {start, OBJECT}
            todo = list(self.parents.get(start, ()))
            while todo:
                t = todo.pop()
                if t not in seen:
                    seen.add(t)
                    todo.extend(self.parents.get(t, ()))
            out[start] = frozenset(seen)
        return out

    def has_type(self, name: str) -> bool:
        """Whether ``name`` is a declared type (or ``object``)."""
        return name in self.parents

    def ancestors(self, name: str) -> frozenset[str]:
        """The type itself, its ancestors and ``object``."""
        return self._ancestors.get(name, frozenset({name, OBJECT}))

    def is_subtype(self, sub: tuple[str, ...], sup: tuple[str, ...]) -> bool:
        """Whether every value of type ``sub`` (``either`` = several) may be of type ``sup``:
        true when one of ``sub``'s types descends from one of ``sup``'s."""
        return any(not self.ancestors(s).isdisjoint(sup) for s in sub)

    def may_overlap(self, a: tuple[str, ...], b: tuple[str, ...]) -> bool:
        """Whether some object could have both types (one descends from the other)."""
        return self.is_subtype(a, b) or self.is_subtype(b, a)

    def cyclic_types(self) -> tuple[str, ...]:
        """The types that are their own ancestor (a cycle in ``:types``), in declaration order."""
        return tuple(
            t
            for t, parents in self.parents.items()
            if t != OBJECT and any(t in self.ancestors(p) for p in parents)
        )
