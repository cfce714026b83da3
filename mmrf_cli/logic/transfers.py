"""Transfers: the blocks domain searched a block move at a time, expanded after the search.

In ``pddl/blocks.pddl`` a block is moved by four subtasks (move_free, pick, move_hold, place),
and a pick's effects are conditional (what the block stood on becomes clear). With conditional
effects Fast Downward's A* can use h_max only, which is blind to how many blocks still have to
move: a tower of 8 takes more than 20 s. The transfer task is the same problem in two halves of
a block move: ``takeup`` (move_free and pick) and ``putdown`` (move_hold and place). Where the
block rests and where it goes are parameters, so no effect is conditional, and each action
costs the subtasks it stands for. A* with LM-cut then finds shortest plans for towers of 12 and
rearrangements of 16 blocks in milliseconds of search.

Why a shortest transfer plan is a shortest subtask plan:
- A shortest plan of the blocks domain never moves the gripper twice in a row, and never picks
  a block without putting it down at a target it moved to. So its subtasks pair up into the two
  halves. A half may start part-way only where the gripper is above the block or the target
  already; the cheaper ``*_at`` actions stand for those starts.
- A block is put onto another block or into a region only where the goal wants it there (the
  static ``goal-on`` and ``goal-in``), or where the gripper holding it is above already. The
  table takes any block at the same cost and never stands in anyone's way, so a shortest plan
  needs nothing else, and a block set aside goes to the table, not into a region the goal
  needs room in. Leaving the other actions out keeps the task small: 16 blocks ground to a
  few hundred actions instead of thousands.
- ``obstructs x s`` (a sampler found x in the way of s) becomes ``pending x s``. Taking x up
  deletes it, and a zero-cost ``unblock`` action, one per obstructed surface, makes that surface
  ``free`` once none of its obstructors is pending. This is the blocks domain's "clear once
  nothing else obstructs it", written without conditions. A block put down somewhere is free
  again, as a place makes it clear in the blocks domain.

:func:`expand` turns a transfer plan back into the domain's own actions. :func:`search` replays
the result in the blocks domain (:mod:`mmrf_cli.pddl.plan`), independently of this
compilation, before returning it. ``tests/test_transfers.py`` checks the plan lengths against
the plain optimal search on random states.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from typing import TYPE_CHECKING, NamedTuple

from mmrf_cli.core.predicates import Fact
from mmrf_cli.logic import symbolic
from mmrf_cli.logic.symbolic import GroundAction, SearchResult, SearchStatus
from mmrf_cli.pddl.parser import parse
from mmrf_cli.pddl.plan import PlanStep, replay

if TYPE_CHECKING:
    from mmrf_cli.logic.problem import SymbolicProblem
    from mmrf_cli.pddl.model import Domain

#: The blocks domain this compiles: its name and action names (``pddl/blocks.pddl``).
BLOCKS_DOMAIN = "mmrf-blocks"
BLOCKS_ACTIONS = frozenset(
    {"move_free", "pick", "move_hold", "place", "place_in", "place_on_table"}
)
#: Goal predicates a transfer task can state.
GOAL_PREDICATES = frozenset({"on", "in", "on-table"})
TRANSFER_DOMAIN = "mmrf-transfers"

# How a block is taken up, by where it rests: (parameters, precondition, effect). Taking it up
# ends what it obstructs, as the blocks domain's pick does.
_SOURCES = {
    "block": (
        "?from - block",
        "(on ?b ?from)",
        "(not (on ?b ?from)) (clear ?from)",
    ),
    "table": ("", "(on-table ?b)", "(not (on-table ?b)) (forall (?r - region) (not (in ?b ?r)))"),
    # On nothing the State Evaluator names (leaning on another block, say): still picked.
    "loose": ("", "(loose ?b)", "(not (loose ?b))"),
}
# Where a held block is put down: (parameters, where the goal wants it, precondition, effect,
# the place action).
_TARGETS = {
    "block": (
        "?to - block",
        "(goal-on ?b ?to)",
        "(clear ?to) (free ?to)",
        "(on ?b ?to) (not (clear ?to))",
        "place",
    ),
    "region": (
        "?to - region",
        "(goal-in ?b ?to)",
        "(free ?to)",
        "(in ?b ?to) (on-table ?b)",
        "place_in",
    ),
    "table": ("", "", "", "(on-table ?b)", "place_on_table"),
}
#: Fast Downward options per search name for a transfer task: with no conditional effects, the
#: shortest plans come from A* with LM-cut instead of h_max.
TRANSFER_SEARCHES: dict[str, tuple[str, ...]] = {
    **symbolic.SEARCHES,
    "optimal": ("--search", "astar(lmcut())"),
}


class TransferTask(NamedTuple):
    """A transfer task: the PDDL domain and problem text Fast Downward reads."""

    domain: str
    problem: str


def applies(domain: Domain, problem: SymbolicProblem) -> bool:
    """Whether ``problem`` over ``domain`` can be searched as a transfer task: the domain is the
    project's blocks domain and the goal speaks of where blocks rest only."""
    return (
        domain.name == BLOCKS_DOMAIN
        and {a.name for a in domain.actions} == BLOCKS_ACTIONS
        and all(f.predicate in GOAL_PREDICATES for f in problem.goal)
    )


def search(
    domain: Domain,
    domain_text: str,
    problem: SymbolicProblem,
    *,
    search: str = symbolic.DEFAULT_SEARCH,
    timeout: float = 20.0,
) -> SearchResult:
    """A plan of ``problem`` in the domain's own actions: searched as a transfer task where
    :func:`applies`, else as it is.

    The expanded plan is replayed in ``domain`` from the problem's initial state; should it
    not reach the goal there (which would be a fault of this module), the problem is searched
    as it is. Arguments as :func:`mmrf_cli.logic.symbolic.solve`.
    """
    if not applies(domain, problem):
        return symbolic.solve(domain_text, problem.to_pddl(), search=search, timeout=timeout)
    task = compile_task(problem)
    found = symbolic.solve(
        task.domain,
        task.problem,
        search=search,
        timeout=timeout,
        options=TRANSFER_SEARCHES[search],
    )
    if found.status is not SearchStatus.SOLVED:
        return found
    plan = expand(found.plan)
    if not _replays(domain, problem, plan):
        return symbolic.solve(domain_text, problem.to_pddl(), search=search, timeout=timeout)
    return replace(found, plan=plan, cost=float(len(plan)))


def _replays(domain: Domain, problem: SymbolicProblem, plan: Sequence[GroundAction]) -> bool:
    """Whether ``plan`` reaches the goal of ``problem`` in ``domain`` (replayed as VAL does)."""
    model = parse(problem.to_pddl()).problem
    if model is None:
        return False
    steps = tuple(PlanStep(a.name, tuple(a.args), i + 1) for i, a in enumerate(plan))
    return bool(replay(domain, model, steps))


def compile_task(problem: SymbolicProblem) -> TransferTask:
    """The transfer task of a blocks-domain problem (see the module docstring)."""
    obstructors: dict[str, list[str]] = {}
    for f in problem.solver:
        if f.predicate == "obstructs":
            obstructors.setdefault(f.args[1], []).append(f.args[0])
    return TransferTask(_domain(problem, obstructors), _problem(problem, obstructors))


def expand(plan: Sequence[GroundAction]) -> tuple[GroundAction, ...]:
    """The blocks-domain actions of a transfer plan, in order (``unblock`` steps dropped).

    Raises:
        ValueError: an action that is not one of :func:`compile_task`'s.
    """
    places = {target: spec[4] for target, spec in _TARGETS.items()}
    out: list[GroundAction] = []
    for action in plan:
        half, _, rest = action.name.partition("_")
        if half == "unblock":
            continue
        kind, _, at = rest.partition("_")
        block = action.args[0]
        if half == "takeup" and kind in _SOURCES:
            if not at:
                out.append(GroundAction("move_free", (block,)))
            out.append(GroundAction("pick", (block,)))
        elif half == "putdown" and kind in places:
            to = action.args[-1] if kind != "table" else "table"
            if not at:
                out.append(GroundAction("move_hold", (block, to)))
            out.append(GroundAction(places[kind], (block, to)))
        else:
            raise ValueError(f"not an action of a transfer task: {action}")
    return tuple(out)


def _domain(problem: SymbolicProblem, obstructors: dict[str, list[str]]) -> str:
    actions = []
    for source, (params, pre, eff) in _SOURCES.items():
        # takeup_*_at: the gripper is above the block already (no move_free).
        for suffix, extra, cost in (("", "", 2), ("_at", "(gripper-on ?b)", 1)):
            actions.append(
                f"  (:action takeup_{source}{suffix}\n"
                f"    :parameters ({' '.join(p for p in ('?b - block', params) if p)})\n"
                f"    :precondition (and (hand-empty) (clear ?b) (free ?b) {pre} {extra})\n"
                f"    :effect (and {eff} (holding ?b) (not (hand-empty))"
                " (forall (?s - surface) (not (pending ?b ?s)))"
                " (forall (?o - surface) (not (gripper-on ?o)))"
                f" (increase (total-cost) {cost})))"
            )
    for target, (params, wanted, pre, eff, _) in _TARGETS.items():
        # putdown_*_at: the gripper is above the target already (no move_hold). Only a start
        # can be so, and there, putting the block down where it is may beat the table.
        above = "(gripper-on ?to)" if params else "(gripper-on table)"
        for suffix, extra, cost in (("", wanted, 2), ("_at", above, 1)):
            actions.append(
                f"  (:action putdown_{target}{suffix}\n"
                f"    :parameters ({' '.join(p for p in ('?b - block', params) if p)})\n"
                f"    :precondition (and (holding ?b) {pre} {extra})\n"
                # Put down elsewhere, the block has left what was in its way.
                f"    :effect (and {eff} (clear ?b) (free ?b) (not (holding ?b)) (hand-empty)"
                " (forall (?x - block) (not (pending ?x ?b)))"
                " (forall (?o - surface) (not (gripper-on ?o)))"
                f" (increase (total-cost) {cost})))"
            )
    for surface, xs in sorted(obstructors.items()):
        pending = " ".join(f"(not (pending {x} {surface}))" for x in sorted(xs))
        actions.append(
            f"  (:action unblock_{surface}\n"
            f"    :parameters ()\n"
            f"    :precondition (and {pending})\n"
            f"    :effect (and (free {surface})))"
        )
    return (
        f"(define (domain {TRANSFER_DOMAIN})\n"
        "  (:requirements :strips :typing :negative-preconditions :action-costs)\n"
        "  (:types surface - object block region table - surface)\n"
        # The objects are the domain's constants, so that unblock actions can name them.
        f"  (:constants {problem.declarations} table - table)\n"
        "  (:predicates (holding ?b - block) (hand-empty) (gripper-on ?s - surface)\n"
        "    (on ?b - block ?s - block) (in ?b - block ?r - region) (on-table ?b - block)\n"
        "    (clear ?s - surface) (free ?s - surface) (goal-on ?b - block ?s - block)\n"
        "    (goal-in ?b - block ?r - region)\n"
        "    (pending ?x - block ?s - surface) (loose ?b - block))\n"
        "  (:functions (total-cost) - number)\n" + "\n".join(actions) + ")\n"
    )


def _problem(problem: SymbolicProblem, obstructors: dict[str, list[str]]) -> str:
    logic = problem.logic
    held = {f.args[0] for f in logic if f.predicate == "holding"}
    covered = {f.args[1] for f in logic if f.predicate == "on"}
    facts = set(logic)
    facts |= {Fact("clear", (b,)) for b in problem.blocks if b not in covered | held}
    facts |= {Fact("clear", (r,)) for r in problem.regions}
    facts |= {
        Fact("free", (s,)) for s in (*problem.blocks, *problem.regions) if s not in obstructors
    }
    facts |= {Fact("pending", (x, s)) for s, xs in obstructors.items() for x in xs}
    facts |= {Fact("goal-on", f.args) for f in problem.goal if f.predicate == "on"}
    facts |= {Fact("goal-in", f.args) for f in problem.goal if f.predicate == "in"}
    resting = held | {f.args[0] for f in logic if f.predicate in ("on", "on-table")}
    facts |= {Fact("loose", (b,)) for b in problem.blocks if b not in resting}

    def atom(f: Fact) -> str:
        return "(" + " ".join((f.predicate, *f.args)) + ")"

    init = " ".join(atom(f) for f in sorted(facts, key=lambda f: (f.predicate, f.args)))
    return (
        f"(define (problem {problem.name}) (:domain {TRANSFER_DOMAIN})\n"
        f"  (:init (= (total-cost) 0) {init})\n"
        f"  (:goal (and {' '.join(atom(f) for f in problem.goal)}))\n"
        "  (:metric minimize (total-cost)))\n"
    )
