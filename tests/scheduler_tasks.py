"""The paper's stack and rearrange tasks with their real nominal plans (Fast Downward, search
"optimal"), and the checks the scheduler tests share: validity with delete effects replayed here
on its own with apply_symbolic, the paper's constraint (5)."""

from __future__ import annotations

import functools

import pytest
from conftest import PDDL_DIR

from mmrf_cli.components.subtask_scheduler import (
    SubtaskScheduler,
)
from mmrf_cli.core.predicates import PREDICATE_SIGNATURES, Fact
from mmrf_cli.core.subtask import Subtask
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


@functools.cache
def stack_task() -> Task:
    """The paper's stack task: green on red, blue on green, and yellow."""
    return Task(("red", "green", "blue", "yellow"), (), facts("on green red", "on blue green"))


@functools.cache
def rearrange_task() -> Task:
    """The paper's rearrange task: two blocks into each region, and purple."""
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


def restored(stack: Task) -> frozenset[Fact]:
    """Middle interference: green put back on the table when the robot is about to pick blue."""
    logic = stack.after(5)  # move_free blue done: the gripper is over blue
    assert facts("on green red", "gripper-on blue", "hand-empty") <= logic
    return logic - facts("on green red") | facts("on-table green")


# Fixtures (conftest.py registers this module as a plugin, for the scheduler tests).
@pytest.fixture(scope="module")
def stack() -> Task:
    """The stack task, its nominal plan searched once per test module."""
    return stack_task()


@pytest.fixture(scope="module")
def rearrange() -> Task:
    """The rearrange task, its nominal plan searched once per test module."""
    return rearrange_task()
