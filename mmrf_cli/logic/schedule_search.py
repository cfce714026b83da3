"""The optimal scheduler's search: the shortest actual plan drawn from P_n, with delete effects.

A* over (state, used subtasks) with full PDDL successors, one step per nominal subtask; see
:func:`mmrf_cli.components.subtask_scheduler.refine_optimal` for what it guarantees.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING, NamedTuple

from mmrf_cli.core.predicates import Fact
from mmrf_cli.core.subtask import Subtask
from mmrf_cli.logic.schedule_bound import RelaxedBound
from mmrf_cli.logic.symbolic import GroundAction

if TYPE_CHECKING:
    from mmrf_cli.logic.problem import Vocabulary
    from mmrf_cli.pddl.model import Action, Domain

Atom = tuple[str, ...]
State = frozenset[Atom]


class Schedule(NamedTuple):
    """What a scheduler computes from P_n (:meth:`DeleteSearch.shortest` and the schedulers of
    :mod:`mmrf_cli.components.subtask_scheduler`): the result without status and timing.

    Attributes:
        plan: the actual plan, or None when no plan from P_n reaches the goal.
        missing: for no plan, the goal facts never reached.
        reason: for no plan or a fallback, why.
        nodes: search nodes expanded.
        fallback: the search stopped at its limit; the plan is the best known, maybe not the
            shortest.
        repaired: Algorithm 1's plan broke with delete effects; this is the shortest valid
            plan from P_n instead, in another order.
    """

    plan: tuple[Subtask, ...] | None
    missing: frozenset[Fact] = frozenset()
    reason: str = ""
    nodes: int = 0
    fallback: bool = False
    repaired: bool = False


class _Found(NamedTuple):
    plan: tuple[Subtask, ...] | None
    nodes: int
    overflow: bool
    missing: frozenset[Fact]


class _Group(NamedTuple):
    """The nominal subtasks of one ground action: interchangeable at the logic level."""

    action: GroundAction
    members: int  # bit i set: nominal index i
    pre: int  # L_P as fact bits
    eff: int  # L_E as fact bits


class DeleteSearch:
    """A* over (state, used subtasks) with full PDDL successors, one step per subtask.

    States are ground atoms (domain spelling): L_curr, the ``clear`` facts and what the
    effects make of them. Of several nominal subtasks of one ground action the lowest unused
    one is taken, so a used set names each choice once. A node is dropped when another of the
    same state, with a subset of its used subtasks, took no more steps (every completion of the
    one is open to the other). The heuristic, the larger of h_max and a count of landmark subtasks
    over the unused subtasks' L_P and L_E (Algorithm 1's add-only relaxation), is admissible,
    and a node reached in fewer steps is queued again, so the first goal node expanded ends a
    shortest plan; h_max also finds dead ends. It is sound only
    when every State Evaluator fact an action adds is in its L_E, true of ``pddl/blocks.pddl``
    (its conditional effects add only ``clear``); a domain that adds such facts under ``when``
    or ``forall`` gets a blind search. Ties go to the deeper node, then to the node generated
    first, children in nominal order, so among shortest plans the search prefers P_n's order.
    """

    def __init__(
        self,
        domain: Domain,
        current: frozenset[Fact],
        goal: frozenset[Fact],
        nominal: tuple[Subtask, ...],
        full_preconditions: bool,
        obstructs: frozenset[Fact] = frozenset(),
    ) -> None:
        from mmrf_cli.logic.problem import clear_facts, vocabulary
        from mmrf_cli.logic.subtask_logic import SymbolicReplay, infer_objects
        from mmrf_cli.pddl.evaluate import Interpretation
        from mmrf_cli.pddl.model import Problem, TypedName

        vocab = vocabulary(domain)
        actions = [GroundAction(st.action, st.args) for st in nominal]
        objects = infer_objects(domain, current | goal, actions)
        self.nominal, self.goal = nominal, goal
        self._replay = SymbolicReplay(domain, objects)
        spell = vocab.spelling
        self._atom = lambda f: (spell.get(f.predicate, f.predicate), *f.args)
        facts = set(current | goal).union(*(st.pre | st.eff for st in nominal))
        order = sorted(facts, key=lambda f: (f.predicate, f.args))
        self._bit = {self._atom(f): 1 << i for i, f in enumerate(order)}
        # What the TAMP Solver knew in the way when it planned (``obstructs x s``) holds until
        # x is picked: the whole precondition is checked, so s is not built on or picked
        # meanwhile. Anything else may be in the way as far as the scheduler knows (the
        # geometry finds it), as without such facts: every other surface is clear.
        clear = clear_facts(vocab, current, objects, covering=not obstructs)
        blocked = {f.args[1] for f in obstructs}
        clear = frozenset(f for f in clear if f.args[0] not in blocked)
        full_preconditions = full_preconditions or bool(obstructs)
        self.start: State = frozenset(map(self._atom, current | clear | obstructs))
        self.goal_mask = self._mask_of(goal)
        self.relaxation_is_sound = not any(
            _hidden_adds(vocab, vocab.actions.get(a.name.lower())) for a in set(actions)
        )
        members: dict[tuple[str, tuple[str, ...]], list[int]] = {}
        for i, a in enumerate(actions):
            members.setdefault((a.name.lower(), tuple(a.args)), []).append(i)
        self.groups = [
            _Group(
                actions[idx[0]],
                sum(1 << i for i in idx),
                self._mask_of(nominal[idx[0]].pre),
                self._mask_of(nominal[idx[0]].eff),
            )
            for idx in members.values()
        ]
        self._group_of = {key: gi for gi, key in enumerate(members)}
        self._h = RelaxedBound(
            [(g.pre, g.eff, g.members) for g in self.groups],
            self.goal_mask,
            self.relaxation_is_sound,
        )
        self._world: Interpretation | None = None
        self._schemas: dict[str, Action] = vocab.actions
        if full_preconditions:
            declared = tuple(
                TypedName(n, tuple(t), 0, 0) for n, t in objects.items() if n not in vocab.constants
            )
            self._world = Interpretation(
                vocab.signature, Problem("schedule", domain.name, objects=declared)
            )
        self._masks: dict[State, int] = {}
        self._next: dict[tuple[State, int], State] = {}
        # Derived predicates may read anything: then the whole state is the key.
        self._touched = [
            None if domain.derived else _predicates_of(self._schemas[g.action.name.lower()].effect)
            for g in self.groups
        ]
        self._allowed: dict[tuple[State, int], bool] = {}

    # -- pieces ----------------------------------------------------------------------------

    def _mask_of(self, facts: Iterable[Fact]) -> int:
        m = 0
        for f in facts:
            m |= self._bit[self._atom(f)]
        return m

    def _mask(self, atoms: State) -> int:
        m = self._masks.get(atoms)
        if m is None:
            bit = self._bit
            m = 0
            for a in atoms:
                m |= bit.get(a, 0)
            self._masks[atoms] = m
        return m

    def _successor(self, atoms: State, gi: int) -> State:
        """The full PDDL successor. An effect reads and writes only atoms of the predicates it
        names, so the result on those atoms is cached by them alone: a ``move_free`` depends
        on the ``gripper-on`` atoms only, not on where the blocks are."""
        touched = self._touched[gi]
        if touched is None:
            part, rest = atoms, frozenset()
        else:
            part = frozenset(a for a in atoms if a[0] in touched)
            rest = atoms - part
        key = (part, gi)
        nxt = self._next.get(key)
        if nxt is None:
            nxt = self._next[key] = self._replay.apply_atoms(part, self.groups[gi].action)
        return nxt | rest if rest else nxt

    def _applicable(self, atoms: State, smask: int, gi: int) -> bool:
        """Whether group ``gi``'s L_P holds (and its whole precondition, when asked)."""
        if self.groups[gi].pre & ~smask:
            return False
        if self._world is None:
            return True
        key = (atoms, gi)
        ok = self._allowed.get(key)
        if ok is None:
            action = self.groups[gi].action
            schema = self._schemas[action.name.lower()]
            binding = {p.name: a for p, a in zip(schema.params, action.args, strict=True)}
            pre = schema.precondition
            ok = self._allowed[key] = pre is None or self._world.holds(pre, binding, atoms)
        return ok

    def is_valid(self, plan: Sequence[Subtask]) -> bool:
        """Whether ``plan`` runs with delete effects (each L_P holds) and reaches the goal."""
        atoms = self.start
        for st in plan:
            gi = self._group_of[(st.action.lower(), tuple(st.args))]
            if not self._applicable(atoms, self._mask(atoms), gi):
                return False
            atoms = self._successor(atoms, gi)
        return self._mask(atoms) & self.goal_mask == self.goal_mask

    def nominal_suffix(self) -> tuple[Subtask, ...] | None:
        """The shortest rest ``P_n[j:]`` of the nominal plan that is valid from the start."""
        n, goal = len(self.nominal), self.goal_mask
        need = goal & ~self._mask(self.start)
        adds = [0] * (n + 1)  # adds[j]: L_E of P_n[j:], to skip rests that miss the goal
        for j in range(n - 1, -1, -1):
            adds[j] = adds[j + 1] | self._mask_of(self.nominal[j].eff)
        for j in range(n - 1, -1, -1):
            if need & ~adds[j] or self._mask_of(self.nominal[j].pre) & ~self._mask(self.start):
                continue
            if self.is_valid(self.nominal[j:]):
                return self.nominal[j:]
        return None

    def shortest(self, paper: tuple[Subtask, ...] | None, max_nodes: int) -> Schedule:
        """The shortest valid plan, the search bounded by the best valid plan known (the rest
        of P_n, preferred on ties, or Algorithm 1's plan ``paper``); past ``max_nodes`` that
        best plan, else Algorithm 1's, with a reason and ``fallback`` set."""
        known = [("the rest of the nominal plan", self.nominal_suffix())]
        if paper is not None and self.is_valid(paper):
            known.append(("Algorithm 1's plan", paper))
        known = [(what, plan) for what, plan in known if plan is not None]
        best = min(known, key=lambda k: len(k[1])) if known else None
        found = self.run(len(best[1]) - 1 if best else math.inf, max_nodes)
        if found.plan is not None:
            return Schedule(found.plan, nodes=found.nodes)
        if not found.overflow:
            if best is not None:
                return Schedule(best[1], nodes=found.nodes)
            together = ", ".join(sorted(map(str, found.missing)))
            return Schedule(
                None,
                found.missing,
                "no order of the nominal plan's subtasks reaches the goal with delete effects"
                + (f" ({together} never holds)" if together else ""),
                found.nodes,
            )
        why = f"the search stopped at its limit of {found.nodes} nodes"
        if best is not None:
            why += f"; the plan is {best[0]}, valid with delete effects but maybe not the shortest"
            return Schedule(best[1], reason=why, nodes=found.nodes, fallback=True)
        if paper is None:
            return Schedule(None, found.missing, why, found.nodes)
        why += "; the plan is Algorithm 1's, though it is not valid with delete effects"
        return Schedule(paper, reason=why, nodes=found.nodes, fallback=True)

    # -- the search ------------------------------------------------------------------------

    def run(self, limit: float, max_nodes: int) -> _Found:
        """A shortest plan of at most ``limit`` subtasks, if one is found in ``max_nodes``."""
        goal, start = self.goal_mask, self.start
        reached = self._mask(start) & goal
        h0 = self._h(self._mask(start), 0)
        heap = [(h0, 0, 0, start, 0)] if h0 <= limit else []
        parent: dict[tuple[State, int], tuple[tuple[State, int], int] | None] = {(start, 0): None}
        seen: dict[State, list[tuple[int, int]]] = {start: [(0, 0)]}
        expanded = seq = 0
        while heap:
            _, ng, _, atoms, used = heapq.heappop(heap)
            g = -ng
            if (g, used) not in seen[atoms]:
                continue  # dominated since it was queued
            smask = self._mask(atoms)
            if smask & goal == goal:
                return _Found(self._path(parent, (atoms, used)), expanded, False, frozenset())
            if expanded >= max_nodes:
                return _Found(None, expanded, True, self._missing(reached))
            expanded += 1
            for gi, grp in enumerate(self.groups):
                free = grp.members & ~used
                if not free or not self._applicable(atoms, smask, gi):
                    continue
                nxt = self._successor(atoms, gi)
                pick = free & -free
                nused = used | pick
                nmask = self._mask(nxt)
                reached |= nmask & goal
                f = g + 1 + self._h(nmask, nused)
                if f > limit or not _admit(seen, nxt, g + 1, nused):
                    continue
                parent[(nxt, nused)] = ((atoms, used), pick.bit_length() - 1)
                seq += 1
                heapq.heappush(heap, (f, -(g + 1), seq, nxt, nused))
        return _Found(None, expanded, False, self._missing(reached))

    def _path(self, parent: dict, key: tuple[State, int]) -> tuple[Subtask, ...]:
        out = []
        step = parent[key]
        while step is not None:
            key, index = step
            out.append(self.nominal[index])
            step = parent[key]
        return tuple(reversed(out))

    def _missing(self, reached: int) -> frozenset[Fact]:
        """The goal facts no explored state held."""
        return frozenset(f for f in self.goal if not self._bit[self._atom(f)] & reached)


def _admit(seen: dict[State, list[tuple[int, int]]], atoms: State, g: int, used: int) -> bool:
    """Records node (atoms, used), reached in ``g`` steps, unless a known node dominates it."""
    entries = seen.get(atoms)
    if entries is None:
        seen[atoms] = [(g, used)]
        return True
    for g0, u0 in entries:
        if g0 <= g and not u0 & ~used:
            return False
    entries[:] = [(g0, u0) for g0, u0 in entries if g0 < g or used & ~u0]
    entries.append((g, used))
    return True


def _hidden_adds(vocab: Vocabulary, schema: Action | None) -> bool:
    """Whether an action adds a State Evaluator fact outside its top-level conjunction."""
    from mmrf_cli.pddl.model import And, Quantified, When
    from mmrf_cli.pddl.model import Atom as PddlAtom

    def walk(f: object, top: bool) -> bool:
        if isinstance(f, PddlAtom):
            return not top and vocab.canonical.get(f.predicate) in vocab.observed
        if isinstance(f, And):
            return any(walk(p, top) for p in f.parts)
        if isinstance(f, Quantified):
            return walk(f.body, False)
        if isinstance(f, When):
            return walk(f.effect, False)
        return False

    return schema is not None and schema.effect is not None and walk(schema.effect, True)


def _predicates_of(f: object) -> frozenset[str]:
    """The predicate names a formula mentions, at any depth."""
    from mmrf_cli.pddl.model import And, Imply, Not, Or, Quantified, When
    from mmrf_cli.pddl.model import Atom as PddlAtom

    if isinstance(f, PddlAtom):
        return frozenset((f.predicate,))
    if isinstance(f, (And, Or)):
        return frozenset().union(*map(_predicates_of, f.parts))
    if isinstance(f, Not):
        return _predicates_of(f.body)
    if isinstance(f, Imply):
        return _predicates_of(f.antecedent) | _predicates_of(f.consequent)
    if isinstance(f, Quantified):
        return _predicates_of(f.body)
    if isinstance(f, When):
        return _predicates_of(f.condition) | _predicates_of(f.effect)
    return frozenset()
