"""Tests of mmrf_cli.components.subtask_scheduler: Algorithm 1 exactly, the registry and the
component, and the schedules with the TAMP Solver's plan preconditions.

Nominal plans come from real Fast Downward (search "optimal") on the paper's stack (4 blocks)
and rearrange (5 blocks, 2 regions) tasks (tests/scheduler_tasks.py).
"""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scheduler_tasks import (
    DOMAIN,
    DOMAIN_TEXT,
    Task,
    constraint_5,
    facts,
    logic_of,
    names,
    restored,
)

from mmrf_cli.components.subtask_scheduler import (
    SCHEDULERS,
    ScheduleStatus,
    SubtaskScheduler,
    refine_optimal,
    refine_paper,
)
from mmrf_cli.core.predicates import Fact
from mmrf_cli.core.subtask import Subtask, SubtaskType
from mmrf_cli.errors import MmrfError, UnknownNameError
from mmrf_cli.logic.subtask_logic import apply_symbolic, subtasks_of
from mmrf_cli.logic.symbolic import GroundAction
from mmrf_cli.pddl.parser import parse

# -- Algorithm 1, exactly --------------------------------------------------------------------


def literal_algorithm_1(current, goal, nominal):
    """Algorithm 1 transcribed line by line."""
    p_temp = list(reversed(nominal))
    l_cumu = set(current)
    p_a = []
    while not set(goal) <= l_cumu:
        flag = True
        for tau in p_temp:
            if tau.pre <= l_cumu:
                p_temp.remove(tau)
                p_a.append(tau)
                l_cumu |= tau.eff
                flag = False
                break
        if flag:
            return None
    return p_a


UNIVERSE = sorted(
    facts(
        "hand-empty",
        *(f"{p} {b}" for p in ("holding", "gripper-on", "on-table") for b in "abc"),
        "on a b",
        "on b c",
        "in a r",
    ),
    key=str,
)
fact_sets = st.frozensets(st.sampled_from(UNIVERSE), max_size=5)
random_subtasks = st.lists(
    st.tuples(fact_sets, fact_sets).map(
        lambda pe: Subtask(SubtaskType.PICK, ("a",), "pick", pe[0], pe[1])
    ),
    max_size=12,
)


@settings(derandomize=True, deadline=None, max_examples=400)
@given(fact_sets, fact_sets, random_subtasks)
def test_refine_paper_is_algorithm_1(current, goal, nominal) -> None:
    expected = literal_algorithm_1(current, goal, nominal)
    got = refine_paper(current, goal, nominal)
    if expected is None:
        assert got is None
    else:
        assert got is not None and [id(s) for s in got] == [id(s) for s in expected]


@settings(derandomize=True, deadline=None, max_examples=300)
@given(fact_sets, fact_sets, random_subtasks)
def test_a_paper_plan_satisfies_constraint_5(current, goal, nominal) -> None:
    plan = refine_paper(current, goal, nominal)
    if plan is not None:
        assert constraint_5(current, goal, plan, nominal)
    else:  # None only when the add-only closure of P_n misses the goal
        closure = set(current)
        for _ in nominal:
            closure |= set().union(*(s.eff for s in nominal if s.pre <= closure))
        assert not set(goal) <= closure


def test_algorithm_1_takes_the_last_subtask_whose_preconditions_hold(stack: Task) -> None:
    # "only the last one is added because it is closest to the goal": from the start, every
    # move_free has its L_P (hand-empty), so Algorithm 1 begins with the last one, blue's.
    plan = refine_paper(stack.start, stack.goal, stack.nominal)
    assert names(stack.nominal)[:5] == [
        "move_free green",
        "pick green",
        "move_hold green red",
        "place green red",
        "move_free blue",
    ]
    assert names(plan)[0] == "move_free blue"
    assert constraint_5(stack.start, stack.goal, plan, stack.nominal)


def test_the_goal_spelled_otherwise_is_normalized(stack: Task) -> None:
    goal = [Fact("On", ("green", "red")), Fact("on", ("blue", "green"))]
    assert names(refine_paper(stack.start, goal, stack.nominal)) == names(
        refine_paper(stack.start, stack.goal, stack.nominal)
    )
    held = stack.start - facts("hand-empty") | facts("holding blue")
    result = SubtaskScheduler().refine(held, [Fact("Holding", ("blue",))], stack.nominal)
    assert result.status is ScheduleStatus.GOAL_REACHED and result.plan == ()


# -- the component -----------------------------------------------------------------------------


def test_the_registry_and_the_result(stack: Task) -> None:
    assert set(SCHEDULERS) == {"paper", "optimal", "paper-repaired"}
    assert SubtaskScheduler().name == "paper"
    result = SubtaskScheduler().refine(stack.start, stack.goal, stack.nominal)
    assert result.status is ScheduleStatus.FOUND and result.scheduler == "paper"
    assert result.time >= 0 and result.nodes == 0 and not result.fallback and not result.missing
    done = stack.after(len(stack.nominal))
    for name in SCHEDULERS:
        reached = SubtaskScheduler(name, domain=DOMAIN).refine(done, stack.goal, stack.nominal)
        assert reached.status is ScheduleStatus.GOAL_REACHED and reached.plan == ()


def test_bad_input_is_named(stack: Task) -> None:
    with pytest.raises(UnknownNameError, match=r"'optimum'; did you mean 'optimal'"):
        SubtaskScheduler("optimum")
    with pytest.raises(MmrfError, match="needs the PDDL domain"):
        SubtaskScheduler("optimal")
    with pytest.raises(MmrfError, match="max_nodes"):
        SubtaskScheduler("optimal", domain=DOMAIN, max_nodes=0)
    scheduler = SubtaskScheduler()
    cases = [
        (stack.start, facts("ontop green red"), stack.nominal, "ontop green red in the goal"),
        (stack.start, facts("on green"), stack.nominal, "on takes 2 argument"),
        (stack.start | facts("clear red"), stack.goal, stack.nominal, "solver's own predicate"),
        (stack.start, stack.goal, [*stack.nominal, "pick red"], "step 9 is 'pick red'"),
        (stack.start, stack.goal, [*stack.nominal, stack.nominal[0]], "same record"),
    ]
    for current, goal, nominal, message in cases:
        with pytest.raises(MmrfError, match=message):
            scheduler.refine(current, goal, nominal)
    with pytest.raises(MmrfError, match="valid: gripper-on, hand-empty"):
        refine_paper(stack.start, facts("ontop green red"), stack.nominal)


def test_the_scheduler_remembers_its_last_answer(stack: Task) -> None:
    scheduler = SubtaskScheduler("optimal", domain=DOMAIN)
    first = scheduler.refine(stack.start, stack.goal, stack.nominal)
    again = scheduler.refine(set(stack.start), list(stack.goal), list(stack.nominal))
    assert again.plan is first.plan
    # Nothing is computed again: the model clock charges a lookup, no refine and no node.
    assert again.remembered and not first.remembered and again.nodes == 0
    moved = scheduler.refine(stack.after(1), stack.goal, stack.nominal)
    assert names(moved.plan) == names(stack.nominal[1:])


def test_optimal_follows_adds_that_l_e_leaves_out() -> None:
    # A domain whose pick adds holding only under a condition: L_E of pick lacks it, so the
    # add-only Algorithm 1 never gets holding, while the full semantics does.
    text = DOMAIN_TEXT.replace(
        "(holding ?b) (not (hand-empty))", "(when (hand-empty) (holding ?b)) (not (hand-empty))"
    )
    assert text != DOMAIN_TEXT
    domain = parse(text).domain
    actions = [GroundAction("move_free", ("red",)), GroundAction("pick", ("red",))]
    nominal = subtasks_of(domain, actions)
    assert Fact("holding", ("red",)) not in nominal[1].eff
    current, goal = facts("hand-empty", "on-table red"), facts("holding red")
    assert refine_paper(current, goal, nominal) is None
    assert names(refine_optimal(current, goal, nominal, domain=domain)) == [
        "move_free red",
        "pick red",
    ]


# -- with the TAMP Solver's L_P: each subtask's precondition within its plan ----------------


def regressed(task: Task) -> tuple[Subtask, ...]:
    from mmrf_cli.logic.subtask_logic import regress_preconditions

    return regress_preconditions(DOMAIN, task.nominal, task.goal, task.full(task.start))


@pytest.mark.parametrize("which", ["stack", "rearrange"])
def test_with_plan_preconditions_execution_follows_the_nominal_plan(which, request) -> None:
    """Cycle by cycle, executing each actual plan's first subtask runs P_n in order.

    (The look-ahead past the first subtask may skip a move_hold whose gripper-on an earlier
    move_free already added: Algorithm 1's update is add-only. The scheduler runs again on the
    measured state after every subtask, so the executed order is P_n's.)
    """
    task: Task = request.getfixturevalue(which)
    nominal = regressed(task)
    logic, executed = task.start, []
    while not task.goal <= logic:
        plan = SubtaskScheduler("paper").refine(logic, task.goal, nominal).plan
        assert plan, f"stuck after {executed}"
        first = plan[0]
        executed.append(str(first))
        state = apply_symbolic(DOMAIN, task.full(logic), GroundAction(first.action, first.args))
        logic = logic_of(state)
        assert len(executed) <= len(nominal)
    assert executed == names(nominal)


def test_with_plan_preconditions_progress_starts_where_the_plan_is(stack: Task) -> None:
    nominal = regressed(stack)
    for k in range(len(nominal)):
        got = SubtaskScheduler("paper").refine(stack.after(k), stack.goal, nominal).plan
        assert str(got[0]) == str(nominal[k]), k


def test_with_plan_preconditions_a_restore_brings_the_undone_subtasks_back(stack: Task) -> None:
    nominal = regressed(stack)
    got = names(SubtaskScheduler("paper").refine(restored(stack), stack.goal, nominal).plan)
    assert got[:4] == ["move_free green", "pick green", "move_hold green red", "place green red"]
    assert got.index("place green red") < got.index("place blue green")
    # place blue green now needs green on red: the paper's middle-interference backtracking
    place_blue = next(s for s in nominal if str(s) == "place blue green")
    assert Fact("on", ("green", "red")) in place_blue.pre


@pytest.mark.parametrize("which", ["stack", "rearrange"])
def test_the_loops_scheduler_repairs_algorithm_1_where_deletes_break_its_plan(which, request):
    task: Task = request.getfixturevalue(which)
    nominal = regressed(task)
    repaired = 0
    for k in range(len(nominal) + 1):
        logic = task.after(k)
        got = SubtaskScheduler("paper-repaired", domain=DOMAIN).refine(logic, task.goal, nominal)
        theirs = SubtaskScheduler("paper").refine(logic, task.goal, nominal).plan
        if not got.plan:
            assert got.status is ScheduleStatus.GOAL_REACHED and theirs == ()
            continue
        assert task.valid_with_deletes(logic, got.plan), (k, names(got.plan))
        if task.valid_with_deletes(logic, theirs):
            assert names(got.plan) == names(theirs) and not got.repaired
        else:
            assert got.repaired and names(got.plan) != names(theirs)
            repaired += 1
    assert repaired  # the paper's add-only plan does break on these tasks at the start


@pytest.mark.parametrize("which", ["stack", "rearrange"])
def test_following_a_searched_plan_gives_its_rest_without_searching_again(which, request):
    """One scheduler along the plan, state after state, answers as a fresh scheduler does at
    each state; once a search made the plan, its rest comes without a node expanded."""
    task: Task = request.getfixturevalue(which)
    nominal = regressed(task)
    along = SubtaskScheduler("paper-repaired", domain=DOMAIN)
    searched = followed = 0
    for k in range(len(nominal) + 1):
        logic = task.after(k)
        got = along.refine(logic, task.goal, nominal)
        fresh = SubtaskScheduler("paper-repaired", domain=DOMAIN).refine(logic, task.goal, nominal)
        assert names(got.plan or ()) == names(fresh.plan or ()), k
        searched += bool(fresh.nodes)
        followed += bool(fresh.nodes and not got.nodes)
    assert searched and followed


# -- what the TAMP Solver's geometry found in the way ----------------------------------------

MOVE_B_FIRST = [
    GroundAction(a.split()[0], tuple(a.split()[1:]))
    for a in (
        "move_free b",
        "pick b",
        "move_hold b table",
        "place_on_table b table",
        "move_free a",
        "pick a",
        "move_hold a c",
        "place a c",
    )
]


def test_a_block_found_in_the_way_is_moved_first_as_the_nominal_plan_says() -> None:
    nominal = subtasks_of(DOMAIN, MOVE_B_FIRST)
    logic = facts("hand-empty", "on-table a", "on-table b", "on-table c")
    goal = facts("on a c")
    loop = SubtaskScheduler("paper-repaired", domain=DOMAIN)
    # L_P alone: moving b adds nothing a later subtask needs, so it is skipped...
    assert names(loop.refine(logic, goal, nominal).plan)[0] == "move_free a"
    # ...but b was found in the way of a grasp of a: it must be picked before a is.
    obstructs = frozenset({Fact("obstructs", ("b", "a"))})
    got = names(loop.refine(logic, goal, nominal, obstructs).plan)
    assert got == [str(s) for s in nominal]


def test_obstructs_facts_are_checked() -> None:
    nominal = subtasks_of(DOMAIN, MOVE_B_FIRST)
    with pytest.raises(MmrfError, match="obstructs <block> <surface>"):
        SubtaskScheduler("paper-repaired", domain=DOMAIN).refine(
            facts("hand-empty"), facts("on a c"), nominal, frozenset(facts("on-table a"))
        )


def test_a_state_seen_again_after_the_obstruction_was_picked_is_not_the_plans_rest() -> None:
    """The plan puts b down, picks a (in the way of c) and puts it back, then builds: after its
    ``move_free b`` the State Evaluator's facts are those right after b was put down. Seen
    there with a still in the way, the rest of that plan would skip picking a."""
    plan = [
        GroundAction(a.split()[0], tuple(a.split()[1:]))
        for a in (
            "place_on_table b table",
            "move_free a",
            "pick a",
            "move_hold a table",
            "place_on_table a table",
            "move_free b",
            "pick b",
            "move_hold b a",
            "place b a",
            "move_free c",
            "pick c",
            "move_hold c b",
            "place c b",
        )
    ]
    nominal = subtasks_of(DOMAIN, plan)
    goal = facts("on b a", "on c b")
    obstructs = frozenset({Fact("obstructs", ("a", "c"))})
    along = SubtaskScheduler("paper-repaired", domain=DOMAIN)
    holding = facts("holding b", "gripper-on table", "on-table a", "on-table c")
    assert names(along.refine(holding, goal, nominal, obstructs).plan) == [str(s) for s in nominal]
    put_down = facts("hand-empty", "gripper-on b", "on-table a", "on-table b", "on-table c")
    got = names(along.refine(put_down, goal, nominal, obstructs).plan)
    fresh = SubtaskScheduler("paper-repaired", domain=DOMAIN)
    assert got == names(fresh.refine(put_down, goal, nominal, obstructs).plan)
    assert got.index("pick a") < got.index("pick c")
