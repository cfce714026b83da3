"""From ground actions to subtasks: their type, L_P and L_E (paper, Section III-A).

``L_P`` is the positive precondition atoms of the grounded action and ``L_E`` its unconditional
add effects, both restricted to the predicates the State Evaluator observes
(:data:`~mmrf_cli.core.predicates.PREDICATE_SIGNATURES`): never a solver predicate (``clear``,
``obstructs``), a negative literal or an equality. Only the action's top-level conjunction
counts: an atom under ``not``, ``or``, ``imply`` or a quantifier is no definite requirement, and
an effect under ``when`` or ``forall`` is no definite add. In ``pddl/blocks.pddl`` the quantified
and conditional parts only delete facts or touch solver facts, so nothing the scheduler needs is
lost. So ``place green red`` has ``L_P = {holding green, gripper-on red}`` and
``L_E = {on green red, hand-empty, gripper-on green}``.

The ``table`` constant stays an argument: ``place_on_table yellow table`` is the subtask
``place yellow table``.

:func:`apply_symbolic` is the full PDDL successor (deletes, conditional and quantified effects),
by :class:`mmrf_cli.pddl.evaluate.Interpretation`, the semantics ``mmrf validate`` replays plans
with.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import replace
from typing import NamedTuple

from mmrf_cli.core.predicates import PREDICATE_SIGNATURES, Fact, normalize_predicate
from mmrf_cli.core.subtask import SUBTASK_TYPES, Subtask, SubtaskType
from mmrf_cli.errors import MmrfError, UnknownNameError
from mmrf_cli.logic.problem import Vocabulary, vocabulary
from mmrf_cli.logic.symbolic import GroundAction
from mmrf_cli.pddl.evaluate import Interpretation
from mmrf_cli.pddl.model import Action, And, Atom, Domain, Formula, Problem, TypedName
from mmrf_cli.pddl.readiness import subtask_type_of

#: An argument of a lifted fact: a parameter's index, or a constant's name.
_Ref = int | str


class _Lifted(NamedTuple):
    """A fact of an action schema: canonical predicate and argument references."""

    predicate: str
    args: tuple[_Ref, ...]

    def ground(self, args: tuple[str, ...]) -> Fact:
        return Fact(self.predicate, tuple(args[a] if type(a) is int else a for a in self.args))


class _Schema(NamedTuple):
    """What :func:`subtask_of` needs of one action, computed once per domain."""

    type: SubtaskType
    arity: int
    pre: tuple[_Lifted, ...]
    eff: tuple[_Lifted, ...]


class _Logic(NamedTuple):
    """L_P and L_E of one ground action."""

    type: SubtaskType
    pre: frozenset[Fact]
    eff: frozenset[Fact]


def subtask_of(domain: Domain, action: GroundAction) -> Subtask:
    """The subtask of one ground action, with its L_P and L_E (no params, no motion).

    Every call gives a new :class:`Subtask`: subtasks compare by identity, so a plan that does
    ``move_free red`` twice holds two distinct subtasks. L_P and L_E are cached per domain and
    ground action.

    Args:
        domain: the parsed domain.
        action: the ground action, e.g. ``GroundAction("place", ("green", "red"))``.

    Raises:
        UnknownNameError: the domain has no such action.
        MmrfError: the action maps to no subtask type, or has the wrong number of arguments.
    """
    logic = _logic(vocabulary(domain), action)
    return Subtask(logic.type, tuple(action.args), action.name, logic.pre, logic.eff)


def subtasks_of(domain: Domain, plan: Sequence[GroundAction]) -> tuple[Subtask, ...]:
    """The subtasks of a symbolic plan, in order; see :func:`subtask_of`."""
    vocab = vocabulary(domain)
    out = []
    for action in plan:
        logic = _logic(vocab, action)
        out.append(Subtask(logic.type, tuple(action.args), action.name, logic.pre, logic.eff))
    return tuple(out)


def _logic(vocab: Vocabulary, action: GroundAction) -> _Logic:
    cache = vocab.cache.setdefault("subtask-logic", {})
    key = (action.name, tuple(action.args))
    found = cache.get(key)
    if found is None:
        schema = _schema(vocab, action.name.lower())  # PDDL names are case-insensitive
        args = tuple(action.args)
        if len(args) != schema.arity:
            params = " ".join(p.name for p in vocab.actions[action.name.lower()].params)
            raise MmrfError(
                f"action {action}: {action.name} takes {schema.arity} argument(s) ({params}), "
                f"got {len(args)}"
            )
        found = _Logic(
            schema.type,
            frozenset(f.ground(args) for f in schema.pre),
            frozenset(f.ground(args) for f in schema.eff),
        )
        if len(cache) > 4096:
            cache.clear()
        cache[key] = found
    return found


def _schema(vocab: Vocabulary, name: str) -> _Schema:
    schemas = vocab.cache.setdefault("subtask-schemas", {})
    found = schemas.get(name)
    if found is not None:
        return found
    action = vocab.actions.get(name)
    if action is None:
        raise UnknownNameError("action", name, vocab.actions)
    kind = subtask_type_of(name)
    if kind is None:
        raise MmrfError(
            f"action {name!r} maps to no subtask type (valid: {', '.join(SUBTASK_TYPES)}, "
            "or a form of one such as place_in)"
        )
    index = {p.name: i for i, p in enumerate(action.params)}
    pre = tuple(dict.fromkeys(_lift(vocab, index, _conjuncts(action.precondition))))
    eff = tuple(dict.fromkeys(_lift(vocab, index, _conjuncts(action.effect))))
    found = _Schema(SubtaskType(kind), len(action.params), pre, eff)
    schemas[name] = found
    return found


def _conjuncts(f: Formula | None) -> Iterable[Atom]:
    """The positive atoms of a formula's top-level conjunction."""
    if f is None:
        return
    if type(f) is Atom:
        yield f
    elif type(f) is And:
        for part in f.parts:
            yield from _conjuncts(part)


def _lift(vocab: Vocabulary, index: Mapping[str, int], atoms: Iterable[Atom]) -> Iterable[_Lifted]:
    for a in atoms:
        canonical = vocab.canonical.get(a.predicate)
        if canonical not in vocab.observed:
            continue  # equality, a solver predicate, a type used as a predicate
        refs: list[_Ref] = []
        for t in a.args:
            if t.is_variable and t.name not in index:
                break  # bound by a quantifier: not at the top level after all
            refs.append(index[t.name] if t.is_variable else t.name)
        else:
            yield _Lifted(canonical, tuple(refs))


# -- full PDDL successors ----------------------------------------------------------------------


class SymbolicReplay:
    """Applies ground actions by the domain's full semantics over a fixed set of objects.

    Args:
        domain: the parsed domain.
        objects: object name -> its types (constants need not be given).

    The state is a set of facts with canonical predicate names; solver facts (``clear``,
    ``obstructs``) are kept and updated like the others.
    """

    def __init__(self, domain: Domain, objects: Mapping[str, tuple[str, ...]]) -> None:
        self.vocab = vocab = vocabulary(domain)
        declared = tuple(
            TypedName(n, tuple(t), 0, 0) for n, t in objects.items() if n not in vocab.constants
        )
        self._world = Interpretation(
            vocab.signature, Problem("replay", domain.name, objects=declared)
        )

    def apply(self, facts: Iterable[Fact], action: GroundAction) -> frozenset[Fact]:
        """The successor of ``facts`` under ``action`` (its precondition is not checked).

        Raises:
            UnknownNameError: the domain has no such action.
            MmrfError: wrong number of arguments.
        """
        return self.to_facts(self.apply_atoms(self.to_atoms(facts), action))

    def allows(self, facts: Iterable[Fact], action: GroundAction) -> bool:
        """Whether ``action``'s whole precondition holds in ``facts`` (solver facts included:
        ``clear``, which no L_P has, is what keeps a pick from under another block).

        Raises:
            UnknownNameError: the domain has no such action.
            MmrfError: wrong number of arguments.
        """
        schema, binding = self._schema(action)
        pre = schema.precondition
        return pre is None or self._world.holds(pre, binding, self.to_atoms(facts))

    def to_atoms(self, facts: Iterable[Fact]) -> frozenset[tuple[str, ...]]:
        """Facts as ground atoms in the domain's spelling."""
        spell = self.vocab.spelling
        return frozenset((spell.get(f.predicate, f.predicate), *f.args) for f in facts)

    def to_facts(self, atoms: Iterable[tuple[str, ...]]) -> frozenset[Fact]:
        """Ground atoms as facts with canonical predicate names."""
        canon = self.vocab.canonical
        return frozenset(Fact(canon.get(a[0], a[0]), a[1:]) for a in atoms)

    def apply_atoms(
        self, state: frozenset[tuple[str, ...]], action: GroundAction
    ) -> frozenset[tuple[str, ...]]:
        """:meth:`apply` on ground atoms (domain spelling), for replays that step many times."""
        schema, binding = self._schema(action)
        return self._world.apply(schema.effect, binding, state)[0]

    def _schema(self, action: GroundAction) -> tuple[Action, dict[str, str]]:
        """The action's schema and its parameter binding; the checks of a ground action."""
        schema = self.vocab.actions.get(action.name.lower())
        if schema is None:
            raise UnknownNameError("action", action.name, self.vocab.actions)
        if len(action.args) != len(schema.params):
            raise MmrfError(
                f"action {action}: {action.name} takes {len(schema.params)} argument(s), "
                f"got {len(action.args)}"
            )
        return schema, {p.name: a for p, a in zip(schema.params, action.args, strict=True)}


def infer_objects(
    domain: Domain, facts: Iterable[Fact], actions: Iterable[GroundAction] = ()
) -> dict[str, tuple[str, ...]]:
    """The objects named by facts and ground actions, each with the most specific type its
    positions give (``gripper-on x`` says surface, ``on-table x`` block: x is a block).

    Raises:
        MmrfError: a name used as two unrelated types (a block here, a region there).
    """
    vocab = vocabulary(domain)
    sig = vocab.signature
    found: dict[str, tuple[str, ...]] = {}

    def note(name: str, types: tuple[str, ...], where: object) -> None:
        if name in vocab.constants:
            return
        known = found.get(name)
        if known is None or sig.is_subtype(types, known):
            found[name] = types
        elif not sig.is_subtype(known, types):
            raise MmrfError(
                f"{name!r} is a {' or '.join(known)} elsewhere but a {' or '.join(types)} in "
                f"'{where}'"
            )

    for f in facts:
        declared = vocab.predicates.get(vocab.spelling.get(f.predicate, f.predicate))
        if declared is None or declared.arity != len(f.args):
            continue
        for arg, param in zip(f.args, declared.params, strict=True):
            note(arg, param.types, f)
    for a in actions:
        schema = vocab.actions.get(a.name.lower())
        if schema is None or len(schema.params) != len(a.args):
            continue
        for arg, param in zip(a.args, schema.params, strict=True):
            note(arg, param.types, a)
    return found


def apply_symbolic(
    domain: Domain,
    facts: frozenset[Fact],
    action: GroundAction,
    *,
    objects: Mapping[str, tuple[str, ...]] | None = None,
) -> frozenset[Fact]:
    """The full PDDL successor of a logic state (with solver facts) under a ground action.

    Args:
        domain: the parsed domain.
        facts: logic and solver facts, canonical predicate names.
        action: the ground action; its precondition is not checked.
        objects: object name -> types, over which quantified effects range; default: the
            objects the facts and the action name (:func:`infer_objects`), which is exact for
            ``pddl/blocks.pddl``, whose quantified effects only touch facts about named objects.

    Returns:
        The successor state, canonical predicate names.
    """
    if objects is None:
        objects = infer_objects(domain, facts, (action,))
    return SymbolicReplay(domain, objects).apply(facts, action)


def regress_preconditions(
    domain: Domain,
    plan: Sequence[Subtask],
    goal: Iterable[Fact],
    start: Iterable[Fact] | None = None,
) -> tuple[Subtask, ...]:
    """Each subtask's L_P within its plan: its own L_P and what the rest needs from before it.

    Goal regression from the end: K_n+1 = the goal, K_i = L_P(own, i) | (K_i+1 - L_E(i)). With
    these, the Subtask Scheduler's add-only Algorithm 1 picks the subtask nearest the goal that
    can run now and keeps the plan's order when nothing interferes; a fact an earlier subtask
    made and a later one needs (``on green red`` before ``place blue green``) is part of the
    later subtask's L_P, so undoing it brings the earlier subtasks back. The paper's example,
    ``place green red`` with L_P = {holding green, gripper-on red}, is what this gives for the
    stack plan.

    Given the plan's ``start`` facts (the problem's init, solver facts included), where the plan
    leaves every block it moves (its ``on``, ``in`` and ``on-table`` facts at the end that were
    not true at the start) is regressed as if it were goal too: a block moved only because it
    was in the way (stack_heavy's yellow, known to the solver by ``clear`` and ``obstructs``,
    which no sensor gives) then stays in the plan for the scheduler, and must stay moved.

    Args:
        domain: the domain (for each action's own L_P and the full successor states).
        plan: the subtasks, in order.
        goal: the goal facts (State Evaluator predicates).
        start: the facts the plan starts from, or None to regress the goal alone.

    Returns:
        The subtasks with ``pre`` replaced by K_i.
    """
    needed = {
        Fact(normalize_predicate(f.predicate), f.args)
        for f in goal
        if normalize_predicate(f.predicate) in PREDICATE_SIGNATURES
    }
    if start is not None and plan:
        first = frozenset(start)
        state = first
        for st in plan:
            state = apply_symbolic(domain, state, GroundAction(st.action, st.args))
        needed |= {f for f in state - first if f.predicate in _RESTING}
    out: list[Subtask] = []
    k = frozenset(needed)
    for st in reversed(plan):
        own = subtask_of(domain, GroundAction(st.action, st.args)).pre
        k = own | (k - st.eff)
        out.append(replace(st, pre=k))
    return tuple(reversed(out))


#: Facts that say where a block rests.
_RESTING = frozenset({"on", "in", "on-table"})
