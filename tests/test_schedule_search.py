"""Tests of the delete-aware scheduler (mmrf_cli.logic.schedule_search through the ``optimal``
scheduler): plans under interference, against Algorithm 1 and against brute force.

Validity with delete effects is checked on its own, by replaying plans with apply_symbolic from
the state the TAMP Solver's problem states (tests/scheduler_tasks.py).
"""

from __future__ import annotations

from collections import deque

import pytest
from conftest import SCENARIOS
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
    optimal,
    paper,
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
from mmrf_cli.logic import symbolic
from mmrf_cli.logic.problem import make_problem
from mmrf_cli.logic.subtask_logic import apply_symbolic, subtasks_of
from mmrf_cli.logic.symbolic import GroundAction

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
