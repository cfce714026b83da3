"""Subtask Scheduler (paper, Section III-B): (L_curr, L_goal, P_n) -> actual plan P_a or None.

An actual plan ``P_a = (t_1, ..., t_m)`` draws its subtasks from the nominal plan ``P_n``, each
at most once, and satisfies the paper's constraint (5): ``L_P`` of ``t_{i+1}`` is a subset of
``L_curr`` united with ``L_E`` of ``t_1..t_i``, and ``L_goal`` a subset of the union over the
whole plan. The schedulers of :data:`SCHEDULERS`:

- ``paper``: Algorithm 1 exactly (:func:`refine_paper`). It scans ``P_n`` from its end for the
  first subtask whose ``L_P`` holds in the cumulative state, takes it, adds its ``L_E`` (add-only:
  nothing is ever deleted) and scans again. Fast, but not the shortest plan in general, and its
  plan need not run in order: add-only, ``hand-empty`` stays true after a ``pick``.
- ``optimal`` (beyond the paper: its future work): the shortest plan drawn from ``P_n`` that is
  valid with delete effects (:func:`refine_optimal`): each ``L_P`` holds in the state the full
  PDDL successor (:func:`~mmrf_cli.logic.subtask_logic.apply_symbolic`) of the subtasks before it
  leaves, from ``L_curr`` plus the ``clear`` facts the TAMP Solver would state. Among plans of
  one length it keeps the rest of ``P_n`` (with no interference ``P_a`` is ``P_n``). Past its
  node limit it returns the best valid plan it knows (the rest of ``P_n`` or Algorithm 1's),
  else Algorithm 1's, and says so (:attr:`ScheduleResult.fallback`).
- ``paper-repaired`` (the MMRF loop's): Algorithm 1, its plan replayed with delete effects
  (:func:`~mmrf_cli.skills.plan_check.check_plan`); when the replay breaks, the ``optimal`` plan
  instead (:attr:`ScheduleResult.repaired`), so that the Subtask Planner never verifies a chain
  that cannot run.

When the paper's plan is valid with deletes, the optimal one is never longer (the paper's plan
bounds the search); when it is not, the optimal plan may be longer, or None when no order of
``P_n``'s subtasks reaches the goal with deletes (the TAMP Solver must replan). When Algorithm 1
finds no plan, neither does the optimal scheduler. All check only ``L_P`` (State Evaluator
predicates), never ``clear``: the geometry must find what stands on a target, as the paper's
heavy interference needs (``full_preconditions=True`` checks whole PDDL preconditions).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Collection, Iterable, Mapping, Sequence
from dataclasses import dataclass
from enum import Enum
from typing import TYPE_CHECKING, Any, NamedTuple

from mmrf_cli.core.predicates import (
    Fact,
    evaluator_facts,
)
from mmrf_cli.core.subtask import Subtask
from mmrf_cli.errors import MmrfError, UnknownNameError
from mmrf_cli.logic.algorithm1 import algorithm1
from mmrf_cli.logic.schedule_memo import SearchMemo
from mmrf_cli.logic.schedule_search import DeleteSearch, Schedule
from mmrf_cli.skills.plan_check import check_plan

if TYPE_CHECKING:
    from mmrf_cli.pddl.model import Domain

#: Nodes the optimal search expands at most (about 40 ms at 20 subtasks, 3 s at 100).
DEFAULT_MAX_NODES = 1000
DEFAULT_SCHEDULER = "paper"


class ScheduleStatus(str, Enum):
    """Outcome of a refine."""

    FOUND = "found"  # a non-empty actual plan
    GOAL_REACHED = "goal-reached"  # the goal holds already: the plan is empty
    STUCK = "stuck"  # no plan from P_n reaches the goal: the TAMP Solver must replan


@dataclass(frozen=True, eq=False)
class ScheduleResult:
    """What a refine returned.

    Attributes:
        status: the outcome.
        plan: the actual plan P_a, records of P_n in execution order; None when STUCK.
        time: wall time of the refine [s].
        scheduler: the name of the scheduler used.
        missing: for STUCK, the goal facts no plan from P_n reaches, sorted.
        reason: for STUCK or a fallback, why, for the log.
        nodes: search nodes this refine expanded (``optimal``, ``paper-repaired``; 0 for
            ``paper``, and for an answer remembered from the last refine or search).
        fallback: the optimal search stopped at its node limit; the plan is the best it knew
            (``reason`` says which), maybe not the shortest.
        repaired: (``paper-repaired``) Algorithm 1's plan broke with delete effects; the plan
            is the shortest valid one from P_n, in another order.
        remembered: the input was the last refine's: its answer is given again, nothing
            computed (the model clock prices it apart, as a lookup).
    """

    status: ScheduleStatus
    plan: tuple[Subtask, ...] | None
    time: float
    scheduler: str
    missing: tuple[Fact, ...] = ()
    reason: str = ""
    nodes: int = 0
    fallback: bool = False
    repaired: bool = False
    remembered: bool = False

    def __bool__(self) -> bool:
        """Whether there is an actual plan (empty when the goal holds already)."""
        return self.status is not ScheduleStatus.STUCK


class Task(NamedTuple):
    """What a scheduler is given: checked L_curr and L_goal, P_n, the domain (or None) and
    the scheduler's options."""

    current: frozenset[Fact]
    goal: frozenset[Fact]
    nominal: tuple[Subtask, ...]
    domain: Domain | None
    options: Mapping[str, Any]


#: A scheduler: its task -> its schedule.
SchedulerFunction = Callable[[Task], Schedule]


@dataclass(frozen=True)
class SchedulerSpec:
    """A registered scheduler.

    Attributes:
        run: computes the schedule from checked input.
        needs_domain: whether it needs the parsed PDDL domain.
        summary: one line for help texts and logs.
    """

    run: SchedulerFunction
    needs_domain: bool
    summary: str


# -- input checks ------------------------------------------------------------------------------


def _check(
    current: Iterable[Fact], goal: Collection[Fact], nominal: Sequence[Subtask]
) -> tuple[frozenset[Fact], frozenset[Fact], tuple[Subtask, ...]]:
    plan = tuple(nominal)
    seen: set[int] = set()
    for i, st in enumerate(plan, start=1):
        if not isinstance(st, Subtask):
            raise MmrfError(f"nominal plan step {i} is {st!r}, not a Subtask")
        if id(st) in seen:
            raise MmrfError(
                f"nominal plan step {i} ({st}) is the same record as an earlier step; give "
                "each step its own Subtask (as subtasks_of does)"
            )
        seen.add(id(st))
    return evaluator_facts(current, "L_curr"), evaluator_facts(goal, "the goal"), plan


def _obstructions(facts: Iterable[Fact]) -> frozenset[Fact]:
    out = frozenset(facts)
    bad = [f for f in out if f.predicate != "obstructs" or len(f.args) != 2]
    if bad:
        raise MmrfError(f"obstructs facts must be 'obstructs <block> <surface>', got {bad[0]}")
    return out


def _options(max_nodes: int, full_preconditions: bool) -> dict[str, Any]:
    if isinstance(max_nodes, bool) or not isinstance(max_nodes, int) or max_nodes < 1:
        raise MmrfError(f"max_nodes must be a whole number >= 1, got {max_nodes!r}")
    return {"max_nodes": max_nodes, "full_preconditions": bool(full_preconditions)}


# -- Algorithm 1 ---------------------------------------------------------------------------------


def refine_paper(
    current: Iterable[Fact], goal: Collection[Fact], nominal: Sequence[Subtask]
) -> tuple[Subtask, ...] | None:
    """The paper's Algorithm 1: an actual plan from ``nominal``, or None.

    Args:
        current: L_curr, State Evaluator facts.
        goal: L_goal (predicate names in any spelling ``normalize_predicate`` accepts).
        nominal: P_n, in order.

    Returns:
        The actual plan (records of ``nominal``), empty when the goal holds already, None when
        a scan finds no subtask whose L_P holds before the goal does.

    Raises:
        MmrfError: a fact of an unknown predicate or of the wrong arity, or a bad nominal plan.
    """
    return algorithm1(*_check(current, goal, nominal))[0]


def _run_paper(task: Task) -> Schedule:
    current, goal, nominal, _, _ = task
    plan, cumu = algorithm1(current, goal, nominal)
    if plan is None:
        return Schedule(None, goal - cumu, _unreached(goal - cumu))
    return Schedule(plan)


def _unreached(missing: frozenset[Fact]) -> str:
    return (
        f"no subtask of the nominal plan makes {', '.join(sorted(map(str, missing)))} hold "
        "from the current state"
    )


# -- the shortest plan valid with deletes ------------------------------------------------------


def refine_optimal(
    current: Iterable[Fact],
    goal: Collection[Fact],
    nominal: Sequence[Subtask],
    *,
    domain: Domain,
    max_nodes: int = DEFAULT_MAX_NODES,
    full_preconditions: bool = False,
) -> tuple[Subtask, ...] | None:
    """The shortest actual plan from ``nominal`` that is valid with delete effects, or None.

    Args:
        current: L_curr, State Evaluator facts.
        goal: L_goal.
        nominal: P_n, in order; its L_P and L_E those of ``domain`` (as ``subtasks_of`` makes).
        domain: the parsed PDDL domain the subtasks ground.
        max_nodes: search nodes to expand at most; past it the best valid plan known is
            returned (the rest of ``nominal`` or Algorithm 1's plan), else Algorithm 1's plan
            (:class:`SubtaskScheduler` says so in its result).
        full_preconditions: check each action's whole PDDL precondition (``clear`` included)
            instead of its L_P alone.

    Raises:
        MmrfError: bad facts, a bad nominal plan or a bad ``max_nodes``.
    """
    checked = _check(current, goal, nominal)
    return _run_optimal(Task(*checked, domain, _options(max_nodes, full_preconditions))).plan


def _run_optimal(task: Task) -> Schedule:
    current, goal, nominal, domain, _ = task
    if domain is None:
        raise MmrfError("the optimal scheduler needs the PDDL domain (domain=parse(text).domain)")
    paper, cumu = algorithm1(current, goal, nominal)
    if paper == ():
        return Schedule(())
    search = _delete_search(task)
    if paper is None and search.relaxation_is_sound:
        # Algorithm 1 fails only when the add-only closure misses the goal; deletes reach less.
        return Schedule(None, goal - cumu, _unreached(goal - cumu))
    return _shortest(task, search, paper)


def _delete_search(task: Task) -> DeleteSearch:
    assert task.domain is not None
    full, obstructs = task.options["full_preconditions"], task.options.get("obstructs")
    return DeleteSearch(
        task.domain, task.current, task.goal, task.nominal, full, obstructs or frozenset()
    )


def _shortest(task: Task, search: DeleteSearch, paper: tuple[Subtask, ...] | None) -> Schedule:
    memo: SearchMemo | None = task.options.get("memo")
    if memo is None:  # refine_optimal called on its own, without a SubtaskScheduler
        return search.shortest(paper, task.options["max_nodes"])
    assert task.domain is not None  # both callers checked
    key = (task.goal, task.nominal)
    obstructs = task.options.get("obstructs") or frozenset()
    return memo.shortest(
        search, paper, task.options["max_nodes"], key, task.current, obstructs, task.domain
    )


# -- Algorithm 1, repaired where deletes break it (the loop's) --------------------------------


def _run_repaired(task: Task) -> Schedule:
    """Algorithm 1, its plan replayed with delete effects; when the replay breaks, the shortest
    valid plan from P_n instead (Algorithm 1's plan stays when there is none)."""
    current, goal, _, domain, _ = task
    paper = _run_paper(task)
    if not paper.plan:
        return paper
    assert domain is not None
    search = _delete_search(task)
    if task.options.get("obstructs"):
        if search.is_valid(paper.plan):
            return paper
    elif check_plan(domain, paper.plan, current, goal):
        return paper
    # Algorithm 1's add-only look-ahead can order subtasks that do not follow one another once
    # deletes count; the Subtask Planner would then verify a chain that cannot happen.
    valid = _shortest(task, search, paper.plan)
    if not valid.plan:
        return paper
    repaired = [st.ref for st in valid.plan] != [st.ref for st in paper.plan]
    return valid._replace(repaired=repaired)


SCHEDULERS: dict[str, SchedulerSpec] = {
    "paper": SchedulerSpec(_run_paper, False, "Algorithm 1 of the paper (add-only, fast)"),
    "optimal": SchedulerSpec(
        _run_optimal, True, "shortest plan from P_n valid with delete effects (bounded search)"
    ),
    "paper-repaired": SchedulerSpec(
        _run_repaired,
        True,
        "Algorithm 1, and the shortest valid plan from P_n when deletes break its plan",
    ),
}


class SubtaskScheduler:
    """Refines actual plans from nominal ones with a registered scheduler.

    Args:
        name: a key of :data:`SCHEDULERS`.
        domain: the parsed PDDL domain (needed by ``optimal``).
        max_nodes: the optimal search's node limit.
        full_preconditions: whether ``optimal`` checks whole PDDL preconditions, not only L_P.

    Raises:
        UnknownNameError: an unknown scheduler name.
        MmrfError: a scheduler that needs the domain without one, or a bad ``max_nodes``.
    """

    def __init__(
        self,
        name: str = DEFAULT_SCHEDULER,
        *,
        domain: Domain | None = None,
        max_nodes: int = DEFAULT_MAX_NODES,
        full_preconditions: bool = False,
    ) -> None:
        spec = SCHEDULERS.get(name)
        if spec is None:
            raise UnknownNameError("scheduler", name, SCHEDULERS)
        if spec.needs_domain and domain is None:
            raise MmrfError(
                f"scheduler {name!r} needs the PDDL domain (pass domain=parse(text).domain)"
            )
        self.name = name
        self.domain = domain
        self._spec = spec
        self._options = _options(max_nodes, full_preconditions)
        self._last: tuple[tuple[object, ...], Schedule] | None = None
        self._memo = SearchMemo()

    def refine(
        self,
        current: Iterable[Fact],
        goal: Collection[Fact],
        nominal: Sequence[Subtask],
        obstructs: frozenset[Fact] = frozenset(),
    ) -> ScheduleResult:
        """Refines the actual plan P_a.

        Args:
            current: L_curr, State Evaluator facts.
            goal: L_goal.
            nominal: P_n, in order.
            obstructs: ``obstructs x s`` facts the TAMP Solver's geometry found when it made
                P_n. The delete-checking schedulers then keep s unpicked and unbuilt-on until
                x is picked, as P_n does: without them, the shortest plan would skip moving
                x out of the way, and the Subtask Planner would find the same obstruction
                again. Algorithm 1 alone (``paper``) ignores them.

        Returns:
            The result; STUCK (the TAMP Solver should replan) is a status, not an exception.

        Raises:
            MmrfError: a fact of an unknown predicate or of the wrong arity, or a bad nominal
                plan.
        """
        t0 = time.perf_counter()
        checked = (*_check(current, goal, nominal), _obstructions(obstructs))
        # Called every control cycle, mostly with an unchanged logic state: keep the last answer.
        remembered = False
        if self._last is not None and self._last[0] == checked:
            s, remembered = self._last[1]._replace(nodes=0), True  # nothing searched
        else:
            options = {**self._options, "obstructs": checked[3], "memo": self._memo}
            s = self._spec.run(Task(*checked[:3], self.domain, options))
            self._last = (checked, s)
        if s.plan is None:
            status = ScheduleStatus.STUCK
        else:
            status = ScheduleStatus.FOUND if s.plan else ScheduleStatus.GOAL_REACHED
        return ScheduleResult(
            status,
            s.plan,
            time.perf_counter() - t0,
            self.name,
            tuple(sorted(s.missing, key=lambda f: (f.predicate, f.args))),
            s.reason,
            s.nodes,
            s.fallback,
            s.repaired,
            remembered,
        )
