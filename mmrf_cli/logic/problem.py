"""Symbolic problems from the current state: the PDDL task the TAMP Solver hands Fast Downward.

The initial state is the logic state ``L_curr`` (State Evaluator facts: ``on-table``,
``hand-empty``, ``gripper-on``, ...) plus the solver's own bookkeeping (see the header of
``pddl/blocks.pddl``):

- ``clear s`` for every block nothing is known to stand on (no ``on x s`` fact) and that is not
  held, and for every region; a surface some block obstructs is not clear;
- ``obstructs x s`` for each block ``x`` a sampler found in the way of a grasp of, or a placement
  on, ``s`` (the ``solver_facts``). An obstruction by a block that is now held is dropped: picking
  the block removed it, as the domain's ``pick`` effect says;
- ``graspable b`` for each block that fits between the open fingers, in a domain that has the
  predicate (``pddl/push_blocks.pddl``).

The ``table`` is the domain's constant and is never declared as an object. Facts use the State
Evaluator's canonical predicate names; a domain that spells a predicate otherwise (``HandEmpty``,
as :mod:`mmrf_cli.pddl.readiness` accepts) gets its own spelling in the PDDL text.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

from mmrf_cli.core.predicates import (
    PREDICATE_SIGNATURES,
    SOLVER_PREDICATES,
    Fact,
    normalize_predicate,
)
from mmrf_cli.errors import MmrfError, UnknownNameError
from mmrf_cli.scenario.layout import NAME_PATTERN

if TYPE_CHECKING:
    from mmrf_cli.pddl.model import Action, Domain, Predicate
    from mmrf_cli.pddl.signature import Signature

BLOCK_TYPE = "block"
REGION_TYPE = "region"
#: Problem name written into the PDDL text by default.
DEFAULT_NAME = "mmrf-task"


class ProblemError(MmrfError):
    """A symbolic problem cannot be made from the given objects and facts."""


class Vocabulary:
    """A domain's names, indexed once: predicates in both spellings, actions, types, constants.

    Build it with :func:`vocabulary`, which keeps one per domain object.

    Attributes:
        domain: the parsed domain.
        signature: its look-up tables.
        predicates: domain predicate name -> declaration.
        spelling: canonical predicate name -> the domain's name for it.
        canonical: domain predicate name -> canonical name (State Evaluator spelling, or the
            domain's own for the rest).
        observed: canonical names of the domain's State Evaluator predicates (never a solver one).
        actions: action name -> declaration.
        constants: constant name -> its types.
    """

    def __init__(self, domain: Domain) -> None:
        from mmrf_cli.pddl.signature import Signature

        self.domain = domain
        self.signature: Signature = Signature.of(domain)
        self.predicates: dict[str, Predicate] = dict(self.signature.predicates)
        self.canonical: dict[str, str] = {}
        for name, p in self.predicates.items():
            key = normalize_predicate(name)
            observed = key in PREDICATE_SIGNATURES and name not in SOLVER_PREDICATES
            self.canonical[name] = (
                key if observed and len(PREDICATE_SIGNATURES[key]) == p.arity else name
            )
        self.spelling = {c: n for n, c in self.canonical.items()}
        self.observed = frozenset(c for c in self.spelling if c in PREDICATE_SIGNATURES)
        self.actions: dict[str, Action] = {a.name: a for a in domain.actions}
        self.constants = {n: c.types for n, c in self.signature.constants.items()}
        #: Per-vocabulary caches of :mod:`mmrf_cli.logic.subtask_logic`.
        self.cache: dict[object, object] = {}

    def predicate(self, name: str, what: str) -> Predicate:
        """The declaration of canonical predicate ``name``; ``what`` names the fact's role.

        Raises:
            UnknownNameError: the domain declares no such predicate.
        """
        declared = self.spelling.get(name)
        if declared is None:
            choices = self.observed if name in PREDICATE_SIGNATURES else self.spelling
            raise UnknownNameError(f"predicate in {what}", name, choices)
        return self.predicates[declared]


_VOCABULARIES: dict[int, tuple[Domain, Vocabulary]] = {}


def vocabulary(domain: Domain) -> Vocabulary:
    """The (cached) vocabulary of ``domain``.

    Keyed by object identity: hashing a parsed domain walks its whole tree, which would cost
    more than the look-ups the cache saves. The entry keeps the domain alive, so an id is never
    reused while cached.
    """
    entry = _VOCABULARIES.get(id(domain))
    if entry is not None and entry[0] is domain:
        return entry[1]
    if len(_VOCABULARIES) >= 32:
        _VOCABULARIES.clear()
    vocab = Vocabulary(domain)
    _VOCABULARIES[id(domain)] = (domain, vocab)
    return vocab


@dataclass(frozen=True)
class SymbolicProblem:
    """A PDDL task over the blocks domain.

    Attributes:
        domain: the domain's name (``mmrf-blocks``).
        blocks: block objects, in the given order.
        regions: region objects, in the given order.
        logic: the State Evaluator facts of the initial state (canonical names).
        solver: the solver's facts of the initial state: ``clear`` and ``obstructs``.
        goal: the goal facts (State Evaluator predicates only).
        constants: the domain's constants (``table``), declared by the domain, not here.
        name: the problem name.
        spelling: (canonical, domain) pairs for the predicates the domain spells otherwise.
    """

    domain: str
    blocks: tuple[str, ...]
    regions: tuple[str, ...]
    logic: frozenset[Fact]
    solver: frozenset[Fact]
    goal: tuple[Fact, ...]
    constants: tuple[str, ...] = ()
    name: str = DEFAULT_NAME
    spelling: tuple[tuple[str, str], ...] = ()

    @property
    def init(self) -> frozenset[Fact]:
        """Every fact of the initial state: logic and solver facts."""
        return self.logic | self.solver

    def to_pddl(self) -> str:
        """The problem as PDDL text, facts sorted so equal problems give equal text."""
        return self._text

    @property
    def declarations(self) -> str:
        """The blocks and regions, typed, as PDDL declares them (``a b - block r - region``)."""
        objects = []
        if self.blocks:
            objects.append(" ".join((*self.blocks, "-", BLOCK_TYPE)))
        if self.regions:
            objects.append(" ".join((*self.regions, "-", REGION_TYPE)))
        return " ".join(objects)

    @cached_property
    def _text(self) -> str:
        rename = dict(self.spelling)

        def atom(f: Fact) -> str:
            return "(" + " ".join((rename.get(f.predicate, f.predicate), *f.args)) + ")"

        init = sorted(self.init, key=lambda f: (f.predicate, f.args))
        return (
            f"(define (problem {self.name}) (:domain {self.domain})\n"
            f"  (:objects {self.declarations})\n"
            f"  (:init {' '.join(atom(f) for f in init)})\n"
            f"  (:goal (and {' '.join(atom(f) for f in self.goal)})))\n"
        )


def make_problem(
    domain: Domain,
    blocks: Sequence[str],
    regions: Sequence[str],
    logic: Iterable[Fact],
    goal: Sequence[Fact],
    solver_facts: Iterable[Fact] = frozenset(),
    *,
    graspable: Iterable[str] = (),
    name: str = DEFAULT_NAME,
) -> SymbolicProblem:
    """Builds the symbolic problem of the current state.

    Args:
        domain: the parsed domain (:func:`mmrf_cli.pddl.parser.parse` of ``pddl/blocks.pddl``).
        blocks: the block names.
        regions: the region names.
        logic: the logic state L_curr: State Evaluator facts (predicate names in any spelling
            :func:`~mmrf_cli.core.predicates.normalize_predicate` accepts).
        goal: the goal facts, State Evaluator predicates only.
        solver_facts: ``obstructs x s`` facts found by the samplers (``clear`` is computed).
        graspable: the blocks that fit between the open fingers; stated as ``graspable b``
            when the domain has that predicate (``pddl/push_blocks.pddl``: only they are
            picked, the others pushed).
        name: the problem name.

    Returns:
        The problem; its :meth:`SymbolicProblem.to_pddl` is what Fast Downward reads.

    Raises:
        UnknownNameError: a predicate the domain lacks or an object that is neither a block, a
            region nor a constant.
        ProblemError: a bad object name, a wrong arity or argument type, a solver predicate
            where only State Evaluator ones belong, or an obstruction of a surface by itself.
    """
    vocab = vocabulary(domain)
    types = _objects(vocab, tuple(blocks), tuple(regions))
    logic_facts = frozenset(_fact(vocab, types, f, "the logic state", observed=True) for f in logic)
    goal_facts = tuple(
        dict.fromkeys(_fact(vocab, types, f, "the goal", observed=True) for f in goal)
    )
    obstructions = frozenset(_obstruction(vocab, types, f) for f in solver_facts)
    fits = frozenset()
    if "graspable" in vocab.predicates:
        fits = frozenset(
            _fact(vocab, types, Fact("graspable", (b,)), "the graspable blocks", observed=False)
            for b in graspable
        )
    return SymbolicProblem(
        domain=domain.name,
        blocks=tuple(blocks),
        regions=tuple(regions),
        logic=logic_facts,
        solver=_solver_facts(tuple(blocks), tuple(regions), logic_facts, obstructions) | fits,
        goal=goal_facts,
        constants=tuple(vocab.constants),
        name=name,
        spelling=tuple((c, n) for c, n in vocab.spelling.items() if c != n),
    )


def _objects(
    vocab: Vocabulary, blocks: tuple[str, ...], regions: tuple[str, ...]
) -> dict[str, tuple[str, ...]]:
    """Object name -> types (constants included), after checking the names."""
    for kind, names in ((BLOCK_TYPE, blocks), (REGION_TYPE, regions)):
        if names and not vocab.signature.has_type(kind):
            raise ProblemError(
                f"domain {vocab.domain.name!r} has no type {kind!r} for the {kind}s "
                f"{', '.join(names)} (types: {', '.join(sorted(vocab.signature.parents))})"
            )
    types: dict[str, tuple[str, ...]] = dict(vocab.constants)
    for kind, names in ((BLOCK_TYPE, blocks), (REGION_TYPE, regions)):
        for n in names:
            if not isinstance(n, str) or not NAME_PATTERN.match(n):
                raise ProblemError(
                    f"bad {kind} name {n!r}: a name is lower-case letters, digits, '-' and '_', "
                    "starting with a letter"
                )
            if n in vocab.constants:
                raise ProblemError(
                    f"{kind} name {n!r} is a constant of domain {vocab.domain.name!r}; "
                    "name the object otherwise"
                )
            if n in types:
                raise ProblemError(f"{kind} name {n!r} is given twice; every object needs its own")
            types[n] = (kind,)
    return types


def _fact(
    vocab: Vocabulary, types: Mapping[str, tuple[str, ...]], fact: Fact, what: str, observed: bool
) -> Fact:
    """``fact`` with its canonical predicate name, checked against the domain and objects."""
    key = normalize_predicate(fact.predicate)
    if key not in vocab.spelling and fact.predicate in vocab.spelling:
        key = fact.predicate
    if observed and key not in PREDICATE_SIGNATURES:
        valid = sorted(vocab.observed)
        if key in SOLVER_PREDICATES:
            raise ProblemError(
                f"{fact} in {what}: {key!r} is the solver's own predicate, not one the State "
                f"Evaluator observes (valid: {', '.join(valid)})"
            )
        raise _unknown(f"{fact} in {what}", "predicate", fact.predicate, valid)
    try:
        declared = vocab.predicate(key, what)
    except UnknownNameError as e:
        raise _unknown(f"{fact} in {what}", "predicate", fact.predicate, e.choices) from None
    if len(fact.args) != declared.arity:
        params = " ".join(f"<{p.types[0]}>" for p in declared.params) or "no arguments"
        raise ProblemError(
            f"{fact} in {what}: {key} takes {declared.arity} argument(s) ({params}), "
            f"got {len(fact.args)}"
        )
    for i, (arg, param) in enumerate(zip(fact.args, declared.params, strict=True), start=1):
        arg_types = types.get(arg)
        expected = " or ".join(param.types)
        if arg_types is not None and vocab.signature.is_subtype(arg_types, param.types):
            continue
        fitting = [n for n, t in types.items() if vocab.signature.is_subtype(t, param.types)]
        if arg_types is None:
            raise _unknown(f"{fact} in {what}", expected, arg, fitting)
        raise ProblemError(
            f"{fact} in {what}: argument {i} of {key} must be a {expected}, but {arg!r} is a "
            f"{' or '.join(arg_types)} (valid: {', '.join(sorted(fitting))})"
        )
    return Fact(key, tuple(fact.args))


def _unknown(where: str, kind: str, name: str, choices: Iterable[str]) -> UnknownNameError:
    """An UnknownNameError whose message starts by saying where the name was met."""
    error = UnknownNameError(kind, name, choices)
    error.args = (f"{where}: {error}",)
    return error


def _obstruction(vocab: Vocabulary, types: Mapping[str, tuple[str, ...]], fact: Fact) -> Fact:
    """A checked ``obstructs x s`` solver fact."""
    if fact.predicate != "obstructs":
        raise ProblemError(
            f"solver fact {fact}: only 'obstructs <block> <surface>' may be given "
            "('clear' is computed from the logic state; State Evaluator facts go in the logic "
            "state)"
        )
    checked = _fact(vocab, types, fact, "the solver facts", observed=False)
    if checked.args[0] == checked.args[1]:
        raise ProblemError(f"solver fact {fact}: a block cannot obstruct itself")
    return checked


def _solver_facts(
    blocks: tuple[str, ...],
    regions: tuple[str, ...],
    logic: frozenset[Fact],
    obstructions: frozenset[Fact],
) -> frozenset[Fact]:
    held = {f.args[0] for f in logic if f.predicate == "holding"}
    covered = {f.args[1] for f in logic if f.predicate == "on"}
    standing = frozenset(f for f in obstructions if f.args[0] not in held)
    blocked = {f.args[1] for f in standing}
    clear = [b for b in blocks if b not in covered and b not in held and b not in blocked]
    clear += [r for r in regions if r not in blocked]
    return standing | {Fact("clear", (s,)) for s in clear}


def clear_facts(
    vocab: Vocabulary,
    logic: frozenset[Fact],
    objects: Mapping[str, tuple[str, ...]],
    *,
    covering: bool = True,
) -> frozenset[Fact]:
    """The ``clear`` facts the TAMP Solver states (``tamp_solver._with_solver_facts``): every
    block nothing is on (when ``covering``; else regardless) and that is not held, and every
    region.

    Args:
        vocab: the domain's vocabulary (no ``clear`` predicate: no facts).
        logic: the logic state.
        objects: object name -> its types.
        covering: whether a block something stands on is left out.
    """
    if "clear" not in vocab.predicates:
        return frozenset()
    sig = vocab.signature
    covered = {f.args[1] for f in logic if f.predicate == "on"} if covering else set()
    held = {f.args[0] for f in logic if f.predicate == "holding"}
    return frozenset(
        Fact("clear", (name,))
        for name, types in objects.items()
        if sig.is_subtype(types, ("region",))
        or (sig.is_subtype(types, ("block",)) and name not in covered and name not in held)
    )
