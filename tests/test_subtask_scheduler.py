"""Tests of mmrf_cli.components.subtask_scheduler: Algorithm 1 exactly, and the shortest plan with
deletes.

Nominal plans come from real Fast Downward (search "optimal") on the paper's stack (4 blocks)
and rearrange (5 blocks, 2 regions) tasks; validity with delete effects is checked here on its
own, by replaying plans with apply_symbolic from the state the TAMP Solver's problem states.
"""

from __future__ import annotations

from collections import deque

import pytest
from conftest import PDDL_DIR, SCENARIOS
from hypothesis import given, settings
from hypothesis import strategies as st

from mmrf_cli.components.subtask_scheduler import (
    SCHEDULERS,
    ScheduleStatus,
    SubtaskScheduler,
    refine_optimal,
    refine_paper,
)
from mmrf_cli.core.predicates import PREDICATE_SIGNATURES, Fact
from mmrf_cli.core.subtask import Subtask, SubtaskType
from mmrf_cli.errors import MmrfError, UnknownNameError
from mmrf_cli.logic import symbolic
from mmrf_cli.logic.problem import make_problem
from mmrf_cli.logic.subtask_logic import apply_symbolic, subtasks_of
from mmrf_cli.logic.symbolic import GroundAction
from mmrf_cli.pddl.parser import parse

DOMAIN_TEXT = (PDDL_DIR / "blocks.pddl").read_text()
DOMAIN = parse(DOMAIN_TEXT).domain
#: Large enough that no test case here stops at the limit (each asserts it did not).
NODES = 100_000


def facts(*texts: str) -> frozenset[Fact]:
    return frozenset(Fact(t.split()[0], tuple(t.split()[1:])) for t in texts)


def names(plan: tuple[Subtask, ...] | None) -> list[str] | None:
    return None if plan is None else [str(s) for s in plan]


class Task:
    """A task of the paper's experiment with its real nominal plan."""

    def __init__(self, blocks: tuple[str, ...], regions: tuple[str, ...], goal: frozenset[Fact]):
        self.blocks, self.regions, self.goal = blocks, regions, goal
        self.start = facts("hand-empty", *(f"on-table {b}" for b in blocks))
        problem = make_problem(DOMAIN, blocks, regions, self.start, sorted(goal, key=str))
        found = symbolic.solve(DOMAIN_TEXT, problem.to_pddl(), search="optimal")
        assert found, found.reason
        self.nominal = subtasks_of(DOMAIN, found.plan)

    def full(self, logic: frozenset[Fact]) -> frozenset[Fact]:
        """``logic`` with the solver's clear facts, as the TAMP Solver's problem states them."""
        return make_problem(DOMAIN, self.blocks, self.regions, logic, ()).init

    def after(self, k: int) -> frozenset[Fact]:
        """The real logic state after the first ``k`` nominal subtasks."""
        state = self.full(self.start)
        for s in self.nominal[:k]:
            state = apply_symbolic(DOMAIN, state, GroundAction(s.action, s.args))
        return logic_of(state)

    def replay(self, logic: frozenset[Fact], plan: tuple[Subtask, ...]) -> frozenset[Fact] | None:
        """The state after ``plan`` with delete effects, None when some L_P fails on the way."""
        state = self.full(logic)
        for s in plan:
            if not s.pre <= state:
                return None
            state = apply_symbolic(DOMAIN, state, GroundAction(s.action, s.args))
        return state

    def valid_with_deletes(self, logic: frozenset[Fact], plan: tuple[Subtask, ...]) -> bool:
        end = self.replay(logic, plan)
        return end is not None and self.goal <= end


def logic_of(state: frozenset[Fact]) -> frozenset[Fact]:
    return frozenset(f for f in state if f.predicate in PREDICATE_SIGNATURES)


@pytest.fixture(scope="module")
def stack() -> Task:
    return Task(("red", "green", "blue", "yellow"), (), facts("on green red", "on blue green"))


@pytest.fixture(scope="module")
def rearrange() -> Task:
    goal = facts("in red left", "in green left", "in blue right", "in yellow right")
    return Task(("red", "green", "blue", "yellow", "purple"), ("left", "right"), goal)


def optimal(task: Task, logic: frozenset[Fact], **kw: object):
    result = SubtaskScheduler("optimal", domain=DOMAIN, max_nodes=NODES, **kw).refine(
        logic, task.goal, task.nominal
    )
    assert not result.fallback
    return result


def paper(task: Task, logic: frozenset[Fact]):
    return SubtaskScheduler("paper").refine(logic, task.goal, task.nominal)


def constraint_5(current, goal, plan, nominal) -> bool:
    """The paper's constraint (5), every t_i from P_n and none twice."""
    union = set(current)
    for s in plan:
        if not s.pre <= union:
            return False
        union |= s.eff
    ids = [id(s) for s in plan]
    return (
        set(goal) <= union
        and len(set(ids)) == len(ids) <= len(nominal)
        and (set(ids) <= {id(s) for s in nominal})
    )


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


# -- interference ----------------------------------------------------------------------------


def test_without_interference_the_optimal_plan_is_the_nominal_plan(
    stack: Task, rearrange: Task
) -> None:
    for task in (stack, rearrange):
        result = optimal(task, task.start)
        assert result.status is ScheduleStatus.FOUND
        assert [id(s) for s in result.plan] == [id(s) for s in task.nominal]


@pytest.mark.parametrize("name", ["stack", "rearrange"])
def test_progress_leaves_the_rest_of_the_nominal_plan(name: str, request) -> None:
    task: Task = request.getfixturevalue(name)
    for k in range(len(task.nominal) + 1):
        logic = task.after(k)
        result = optimal(task, logic)
        assert names(result.plan) == names(task.nominal[k:]), k
        if k == len(task.nominal):
            assert result.status is ScheduleStatus.GOAL_REACHED
        found = refine_paper(logic, task.goal, task.nominal)
        assert found is not None and constraint_5(logic, task.goal, found, task.nominal)


def restored(stack: Task) -> frozenset[Fact]:
    """Middle interference: green put back on the table when the robot is about to pick blue."""
    logic = stack.after(5)  # move_free blue done: the gripper is over blue
    assert facts("on green red", "gripper-on blue", "hand-empty") <= logic
    return logic - facts("on green red") | facts("on-table green")


def test_after_a_restore_the_undone_subtasks_come_back(stack: Task) -> None:
    logic = restored(stack)
    undone = ["move_free green", "pick green", "move_hold green red", "place green red"]
    # Algorithm 1: pick blue has its L_P, so blue goes first, onto green on the table; the
    # undone green subtasks (pick, move_hold, place) follow, add-only.
    plan = paper(stack, logic).plan
    assert names(plan) == [
        "pick blue",
        "move_hold blue green",
        "place blue green",
        "move_free blue",
        *undone[1:],
    ]
    assert constraint_5(logic, stack.goal, plan, stack.nominal)
    assert not stack.valid_with_deletes(logic, plan)  # move_free blue moved off green
    # With deletes the hand must come back over green: its move_free returns too.
    best = optimal(stack, logic).plan
    assert stack.valid_with_deletes(logic, best)
    assert set(undone) <= set(names(best)) and len(best) == 7
    # Whole PDDL preconditions (clear green before picking it) restore the nominal order:
    # the green subtasks come back before place blue green.
    whole = optimal(stack, logic, full_preconditions=True).plan
    blue = ["move_free blue", "pick blue", "move_hold blue green", "place blue green"]
    assert names(whole) == [*undone, *blue]


def test_after_a_restore_in_rearrange_the_block_goes_back_in(rearrange: Task) -> None:
    # The first block placed is put back on the table while the gripper is over the second.
    block, region = rearrange.nominal[3].args
    logic = rearrange.after(5) - facts(f"in {block} {region}") | facts(f"on-table {block}")
    best = optimal(rearrange, logic).plan
    assert rearrange.valid_with_deletes(logic, best)
    assert names(best)[:3] == names(rearrange.nominal[5:8])  # the second block goes on
    assert set(names(rearrange.nominal[:4])) <= set(names(best))  # the first comes back
    assert len(best) == len(rearrange.nominal) - 5 + 4


def test_slight_interference_leaves_the_plan_unchanged() -> None:
    from mmrf_cli.components.state_evaluator import StateEvaluator
    from mmrf_cli.scenario import TriggerKind
    from mmrf_cli.scenario.loader import load_scenario
    from mmrf_cli.sim.start import settled_start
    from mmrf_cli.sim.world import World

    scenario = load_scenario(SCENARIOS / "stack_slight.yaml")
    (event,) = [e for e in scenario.interference if e.when.kind is TriggerKind.BEFORE]
    with World(scenario, seed=0) as world:
        before = StateEvaluator().evaluate(settled_start(world, noise=False).numeric)
        world.apply(event.do)
        after = StateEvaluator().evaluate(world.numeric_state(noise=False))
    blocks = tuple(b.name for b in scenario.blocks)
    problem = make_problem(DOMAIN, blocks, (), before, scenario.goal)
    found = symbolic.solve(DOMAIN_TEXT, problem.to_pddl(), search="optimal")
    nominal = subtasks_of(DOMAIN, found.plan)
    assert after == before  # blue moved a few cm: no logic fact changed
    for name in SCHEDULERS:
        scheduler = SubtaskScheduler(name, domain=DOMAIN)
        plan = scheduler.refine(after, scenario.goal, nominal).plan
        assert plan is not None
        assert [id(s) for s in plan] == [
            id(s) for s in scheduler.refine(before, scenario.goal, nominal).plan
        ]


def test_heavy_interference_is_not_seen_at_logic_level(stack: Task) -> None:
    # Yellow put onto red: L_P leaves out clear, so a plan is found and the Subtask Planner
    # must find that red is taken (the paper's point about heavy interference).
    logic = stack.start - facts("on-table yellow") | facts("on yellow red")
    for result in (paper(stack, logic), optimal(stack, logic)):
        assert result.status is ScheduleStatus.FOUND
        assert "place green red" in names(result.plan)
    # Checking whole preconditions sees it: nothing in P_n clears red.
    whole = optimal(stack, logic, full_preconditions=True)
    assert whole.status is ScheduleStatus.STUCK and whole.plan is None
    assert whole.missing == (Fact("on", ("green", "red")),)


def test_a_goal_no_subtask_provides_is_stuck(stack: Task) -> None:
    goal = stack.goal | facts("on yellow blue")
    for name in SCHEDULERS:
        result = SubtaskScheduler(name, domain=DOMAIN).refine(stack.start, goal, stack.nominal)
        assert result.status is ScheduleStatus.STUCK and result.plan is None
        assert result.missing == (Fact("on", ("yellow", "blue")),)
        assert "on yellow blue" in result.reason
    assert refine_paper(stack.start, goal, stack.nominal) is None
    assert refine_optimal(stack.start, goal, stack.nominal, domain=DOMAIN) is None


def test_executing_the_optimal_plans_first_subtask_each_cycle_reaches_the_goal(
    stack: Task,
) -> None:
    for logic in (stack.start, restored(stack)):
        state, cycles = stack.full(logic), 0
        scheduler = SubtaskScheduler("optimal", domain=DOMAIN)
        first = scheduler.refine(logic, stack.goal, stack.nominal).plan
        while (result := scheduler.refine(logic_of(state), stack.goal, stack.nominal)).plan:
            s = result.plan[0]
            assert s.pre <= state
            state = apply_symbolic(DOMAIN, state, GroundAction(s.action, s.args))
            cycles += 1
        assert result.status is ScheduleStatus.GOAL_REACHED and cycles == len(first)


# -- the optimal scheduler against Algorithm 1 and brute force ----------------------------------


def shortest_by_brute_force(task: Task, logic: frozenset[Fact]) -> int | None:
    """Breadth-first over (state, used indices), every order of distinct nominal subtasks."""
    start = (task.full(logic), frozenset())
    queue, seen = deque([(start, 0)]), {start}
    while queue:
        (state, used), depth = queue.popleft()
        if task.goal <= state:
            return depth
        for i, s in enumerate(task.nominal):
            if i in used or not s.pre <= state:
                continue
            nxt = (apply_symbolic(DOMAIN, state, GroundAction(s.action, s.args)), used | {i})
            if nxt not in seen:
                seen.add(nxt)
                queue.append((nxt, depth + 1))
    return None


def perturbed(task: Task, k: int, ops: list[tuple[int, int, int]]) -> frozenset[Fact]:
    """The state after ``k`` nominal subtasks, then a person's changes (and gripper moves)."""
    logic = set(task.after(k))
    blocks, surfaces = task.blocks, (*task.blocks, *task.regions, "table")
    for kind, i, j in ops:
        b, s = blocks[i % len(blocks)], surfaces[j % len(surfaces)]
        if kind == 3:  # the gripper drifts over another surface
            logic = {f for f in logic if f.predicate != "gripper-on"} | {Fact("gripper-on", (s,))}
            continue
        if Fact("holding", (b,)) in logic or any(
            f.predicate == "on" and f.args[1] == b for f in logic
        ):
            continue  # a person moves only a free block with nothing on it
        logic = {
            f for f in logic if not (f.predicate in ("on", "in", "on-table") and f.args[0] == b)
        }
        if kind == 1 and s in blocks and s != b:
            logic.add(Fact("on", (b, s)))
        elif kind == 2 and s in task.regions:
            logic |= {Fact("in", (b, s)), Fact("on-table", (b,))}
        else:
            logic.add(Fact("on-table", (b,)))
    return frozenset(logic)


interference = st.lists(
    st.tuples(st.integers(0, 3), st.integers(0, 9), st.integers(0, 9)), max_size=3
)


@pytest.mark.parametrize("name", ["stack", "rearrange"])
@settings(derandomize=True, deadline=None, max_examples=150)
@given(data=st.data())
def test_optimal_is_valid_and_never_longer_than_a_valid_paper_plan(name, request, data) -> None:
    task: Task = request.getfixturevalue(name)
    logic = perturbed(task, data.draw(st.integers(0, len(task.nominal))), data.draw(interference))
    best = optimal(task, logic)
    ours = refine_paper(logic, task.goal, task.nominal)
    if best.plan is not None:
        assert task.valid_with_deletes(logic, best.plan)
        assert constraint_5(logic, task.goal, best.plan, task.nominal)
    if ours is not None and task.valid_with_deletes(logic, ours):
        assert best.plan is not None and len(best.plan) <= len(ours)
    if ours is None:
        assert best.plan is None
    if name == "stack":  # small enough to enumerate every order
        shortest = shortest_by_brute_force(task, logic)
        assert (None if best.plan is None else len(best.plan)) == shortest


def test_optimal_is_shorter_than_algorithm_1_when_that_wastes_steps(rearrange: Task) -> None:
    # All done, then a person takes red out of its region. Algorithm 1 scans from the end of
    # P_n, so it first finds yellow's subtasks (their L_P hold) and moves yellow again;
    # the shortest plan only brings red back.
    logic = rearrange.after(len(rearrange.nominal)) - facts("in red left")
    ours = paper(rearrange, logic).plan
    yellow = ["move_free yellow", "pick yellow", "move_hold yellow right", "place yellow right"]
    assert names(ours)[:4] == yellow
    assert rearrange.valid_with_deletes(logic, ours)
    best = optimal(rearrange, logic).plan
    assert names(best) == ["move_free red", "pick red", "move_hold red left", "place red left"]
    assert len(ours) == 8


def test_at_its_node_limit_the_optimal_scheduler_falls_back(stack: Task) -> None:
    def limited(logic):
        scheduler = SubtaskScheduler("optimal", domain=DOMAIN, max_nodes=1)
        result = scheduler.refine(logic, stack.goal, stack.nominal)
        assert result.fallback and result.nodes == 1 and "limit of 1 nodes" in result.reason
        assert result.status is ScheduleStatus.FOUND
        return result

    # To the best valid plan known: here the whole nominal plan, green's subtasks again first.
    result = limited(restored(stack))
    assert names(result.plan) == names(stack.nominal) and "rest of the nominal" in result.reason
    # Else to Algorithm 1's plan, as the paper would: green restored while blue is held.
    logic = stack.after(6) - facts("on green red") | facts("on-table green")
    result = limited(logic)
    assert names(result.plan) == names(refine_paper(logic, stack.goal, stack.nominal))
    assert not stack.valid_with_deletes(logic, result.plan)
    assert "Algorithm 1's, though it is not valid with delete effects" in result.reason
    best = optimal(stack, logic).plan
    assert stack.valid_with_deletes(logic, best) and len(best) == 6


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
