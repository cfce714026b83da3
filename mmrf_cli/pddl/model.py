"""The PDDL model: small immutable records, each knowing the line and column it was read from.

Names are lower-case (PDDL is case-insensitive). A formula is one of :class:`Atom`, :class:`Not`,
:class:`And`, :class:`Or`, :class:`Imply`, :class:`Quantified` (conditions), plus
:class:`When` and :class:`CostEffect` in effects. Constructs the tool does not support are
reported by the parser and left out of the model.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

#: The root type every declared type descends from.
OBJECT = "object"
#: The action-cost fluent, the one numeric fluent Fast Downward supports.
TOTAL_COST = "total-cost"


class Term(NamedTuple):
    """An argument: a variable (``?x``) or an object/constant name."""

    name: str
    line: int
    column: int

    @property
    def is_variable(self) -> bool:
        """Whether the term is a variable (``?x``)."""
        return self.name.startswith("?")


class Atom(NamedTuple):
    """``(predicate arg...)``; ``=`` is the equality predicate."""

    predicate: str
    args: tuple[Term, ...]
    line: int
    column: int

    def __str__(self) -> str:
        return "(" + " ".join((self.predicate, *(t.name for t in self.args))) + ")"


@dataclass(frozen=True)
class TypedName:
    """A name with its type(s): a parameter ``?x - block``, an object, a constant or a type.

    Attributes:
        name: the name (``?x`` for variables).
        types: its type; several for ``(either a b)``; for a declared type, its parents.
        line, column: where the name is.
        type_line, type_column: where its type is (0 when the type is the default).
    """

    name: str
    types: tuple[str, ...]
    line: int
    column: int
    type_line: int = 0
    type_column: int = 0


@dataclass(frozen=True)
class Not:
    """``(not body)``."""

    body: Formula
    line: int
    column: int


@dataclass(frozen=True)
class And:
    """``(and part...)``; ``()`` is the empty conjunction (true)."""

    parts: tuple[Formula, ...]
    line: int
    column: int


@dataclass(frozen=True)
class Or:
    """``(or part...)``."""

    parts: tuple[Formula, ...]
    line: int
    column: int


@dataclass(frozen=True)
class Imply:
    """``(imply antecedent consequent)``."""

    antecedent: Formula
    consequent: Formula
    line: int
    column: int


@dataclass(frozen=True)
class Quantified:
    """``(forall (vars) body)`` or ``(exists (vars) body)``; forall also as an effect."""

    quantifier: str
    variables: tuple[TypedName, ...]
    body: Formula
    line: int
    column: int


@dataclass(frozen=True)
class When:
    """The conditional effect ``(when condition effect)``."""

    condition: Formula
    effect: Formula
    line: int
    column: int


@dataclass(frozen=True)
class FunctionTerm:
    """A numeric fluent applied to arguments, e.g. ``(road-length ?from ?to)``."""

    name: str
    args: tuple[Term, ...]
    line: int
    column: int


@dataclass(frozen=True)
class CostEffect:
    """``(increase (total-cost) amount)``: amount is an integer or a static fluent."""

    amount: int | FunctionTerm
    line: int
    column: int


Formula = Atom | Not | And | Or | Imply | Quantified | When | CostEffect


@dataclass(frozen=True)
class Requirement:
    """One ``:requirements`` entry, e.g. ``:typing``."""

    name: str
    line: int
    column: int


@dataclass(frozen=True)
class Predicate:
    """A declared predicate (or the head of a derived predicate)."""

    name: str
    params: tuple[TypedName, ...]
    line: int
    column: int

    @property
    def arity(self) -> int:
        """Number of parameters."""
        return len(self.params)


@dataclass(frozen=True)
class Function:
    """A declared function (fluent); ``type`` is ``number`` for numeric fluents."""

    name: str
    params: tuple[TypedName, ...]
    type: str
    line: int
    column: int


@dataclass(frozen=True)
class Action:
    """An ``:action`` with its parameters, precondition (None: true) and effect."""

    name: str
    params: tuple[TypedName, ...]
    precondition: Formula | None
    effect: Formula | None
    line: int
    column: int


@dataclass(frozen=True)
class Derived:
    """A derived predicate ``(:derived (name params) body)``."""

    head: Predicate
    body: Formula
    line: int
    column: int


class Use(NamedTuple):
    """Where a language feature (e.g. ``negative-preconditions``) is first used."""

    feature: str
    line: int
    column: int


@dataclass(frozen=True)
class Domain:
    """A parsed domain.

    Attributes:
        name: domain name.
        requirements: the declared requirements.
        types: declared types, each with its parent types (``object`` by default).
        constants: domain constants.
        predicates: declared predicates.
        functions: declared functions.
        actions: actions.
        derived: derived predicates.
        uses: first use of each language feature, for the requirement check.
        path: the file it was read from.
        line, column: where ``(define`` is.
    """

    name: str
    requirements: tuple[Requirement, ...] = ()
    types: tuple[TypedName, ...] = ()
    constants: tuple[TypedName, ...] = ()
    predicates: tuple[Predicate, ...] = ()
    functions: tuple[Function, ...] = ()
    actions: tuple[Action, ...] = ()
    derived: tuple[Derived, ...] = ()
    uses: tuple[Use, ...] = ()
    path: Path | None = None
    line: int = 1
    column: int = 1


@dataclass(frozen=True)
class FunctionValue:
    """An initial fluent value ``(= (f args) value)``."""

    fluent: FunctionTerm
    value: float
    line: int
    column: int


@dataclass(frozen=True)
class Problem:
    """A parsed problem.

    Attributes:
        name: problem name.
        domain_name: the name after ``:domain``, and where it is.
        requirements: the problem's own requirements.
        objects: declared objects.
        init: the true atoms of the initial state.
        init_negated: atoms stated false in ``:init`` (closed world: only checked).
        init_values: initial fluent values.
        goal: the goal (None when missing).
        uses: first use of each language feature.
        path: the file it was read from.
        line, column: where ``(define`` is.
    """

    name: str
    domain_name: str = ""
    domain_line: int = 0
    domain_column: int = 0
    requirements: tuple[Requirement, ...] = ()
    objects: tuple[TypedName, ...] = ()
    init: tuple[Atom, ...] = ()
    init_negated: tuple[Atom, ...] = ()
    init_values: tuple[FunctionValue, ...] = ()
    goal: Formula | None = None
    uses: tuple[Use, ...] = ()
    path: Path | None = None
    line: int = 1
    column: int = 1
