"""Tests of mmrf_cli.logic.problem: problems from the logic state, solved by real Fast Downward."""

from __future__ import annotations

from pathlib import Path

import pytest
from conftest import PDDL_DIR, STACK_PLAN

from mmrf_cli.core.predicates import Fact
from mmrf_cli.errors import MmrfError, UnknownNameError
from mmrf_cli.logic.problem import ProblemError, SymbolicProblem, make_problem
from mmrf_cli.logic.symbolic import SearchStatus, solve
from mmrf_cli.pddl.checker import check_problem
from mmrf_cli.pddl.parser import parse
from mmrf_cli.pddl.plan import PlanStep, ReplayStatus, replay

DOMAIN_TEXT = (PDDL_DIR / "blocks.pddl").read_text()
DOMAIN = parse(DOMAIN_TEXT, PDDL_DIR / "blocks.pddl").domain
STACK = ("red", "green", "blue", "yellow")
REARRANGE = ("red", "green", "blue", "yellow", "white")


def facts(*texts: str) -> tuple[Fact, ...]:
    """``facts("on green red", "hand-empty")`` -> Fact records."""
    return tuple(Fact(t.split()[0], tuple(t.split()[1:])) for t in texts)


def on_table(*blocks: str) -> tuple[Fact, ...]:
    return (*facts("hand-empty"), *(Fact("on-table", (b,)) for b in blocks))


def roundtrip(problem: SymbolicProblem) -> None:
    """The text parses with our reader and checks clean against pddl/blocks.pddl."""
    parsed = parse(problem.to_pddl(), Path("problem.pddl"))
    assert parsed.kind == "problem"
    assert not [f for f in parsed.findings if f.severity == "error"], parsed.findings
    assert parsed.problem is not None
    errors = [f for f in check_problem(parsed.problem, DOMAIN) if f.severity == "error"]
    assert not errors, errors


def plan_of(problem: SymbolicProblem) -> list[str]:
    """Fast Downward's optimal plan, checked by replaying it with our own PDDL semantics."""
    result = solve(DOMAIN_TEXT, problem.to_pddl(), search="optimal", timeout=60)
    assert result.status is SearchStatus.SOLVED, result.reason
    parsed = parse(problem.to_pddl()).problem
    assert parsed is not None
    steps = tuple(PlanStep(a.name, a.args, i) for i, a in enumerate(result.plan, start=1))
    assert replay(DOMAIN, parsed, steps).status is ReplayStatus.VALID
    return [str(a) for a in result.plan]


# -- the initial state ---------------------------------------------------------------------------


def test_clear_for_every_surface_nothing_stands_on_and_not_held() -> None:
    logic = facts("holding blue", "on-table red", "on yellow red", "on-table green")
    problem = make_problem(DOMAIN, STACK, ("r1",), logic, facts("on green red"))
    clear = {f.args[0] for f in problem.solver if f.predicate == "clear"}
    assert clear == {"green", "yellow", "r1"}  # red is covered, blue held, the table implicit
    assert problem.logic == frozenset(logic)
    assert problem.init == problem.logic | problem.solver


def test_obstructed_surface_is_not_clear_and_keeps_the_fact() -> None:
    logic = on_table(*STACK)
    solver = facts("obstructs yellow red", "obstructs blue r1")
    problem = make_problem(DOMAIN, STACK, ("r1", "r2"), logic, facts("on green red"), solver)
    clear = {f.args[0] for f in problem.solver if f.predicate == "clear"}
    assert clear == {"green", "blue", "yellow", "r2"}
    assert set(solver) <= problem.solver


def test_obstruction_by_a_held_block_is_dropped() -> None:
    logic = (*facts("holding yellow"), *(Fact("on-table", (b,)) for b in STACK[:3]))
    problem = make_problem(DOMAIN, STACK, (), logic, (), facts("obstructs yellow red"))
    assert Fact("obstructs", ("yellow", "red")) not in problem.solver
    assert Fact("clear", ("red",)) in problem.solver


def test_text_declares_objects_by_type_but_not_the_table() -> None:
    problem = make_problem(
        DOMAIN, STACK, ("r1", "r2"), on_table(*STACK), facts("in red r1", "on-table green")
    )
    text = problem.to_pddl()
    assert "(:domain mmrf-blocks)" in text
    assert "(:objects red green blue yellow - block r1 r2 - region)" in text
    assert "(:goal (and (in red r1) (on-table green)))" in text
    assert "table -" not in text
    assert problem.constants == ("table",)
    roundtrip(problem)


def test_predicate_spellings_are_canonical_in_records() -> None:
    problem = make_problem(DOMAIN, STACK, (), facts("HandEmpty", "on_table red"), ())
    assert problem.logic == frozenset(facts("hand-empty", "on-table red"))


def test_equal_problems_give_equal_text() -> None:
    a = make_problem(DOMAIN, STACK, (), on_table(*STACK), facts("on green red"))
    b = make_problem(DOMAIN, STACK, (), reversed(on_table(*STACK)), facts("on green red"))
    assert a.to_pddl() == b.to_pddl()


# -- bad input -----------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("logic", "goal", "solver", "error", "words"),
    [
        (facts("stacked red"), (), (), UnknownNameError, ["stacked", "on-table"]),
        (facts("clear red"), (), (), ProblemError, ["solver's own", "hand-empty"]),
        ((), facts("clear red"), (), ProblemError, ["clear", "the goal"]),
        (facts("on red"), (), (), ProblemError, ["on takes 2", "got 1"]),
        (facts("on-table purple"), (), (), UnknownNameError, ["purple", "red"]),
        (facts("on red r1"), (), (), ProblemError, ["argument 2", "'r1' is a region"]),
        ((), facts("in red green"), (), ProblemError, ["must be a region", "r1"]),
        ((), (), facts("clear red"), ProblemError, ["only 'obstructs"]),
        ((), (), facts("obstructs red red"), ProblemError, ["itself"]),
        ((), (), facts("obstructs r1 red"), ProblemError, ["argument 1", "block"]),
    ],
)
def test_bad_facts_name_the_value_and_the_choices(
    logic: tuple[Fact, ...],
    goal: tuple[Fact, ...],
    solver: tuple[Fact, ...],
    error: type[Exception],
    words: list[str],
) -> None:
    with pytest.raises(error) as caught:
        make_problem(DOMAIN, STACK, ("r1",), logic, goal, solver)
    assert isinstance(caught.value, MmrfError)
    for w in words:
        assert w in str(caught.value)


@pytest.mark.parametrize(
    ("blocks", "regions", "words"),
    [
        (("red", "Red"), (), ["'Red'", "lower-case"]),
        (("red", "table"), (), ["constant"]),
        (("red",), ("red",), ["given twice"]),
        (("red block",), (), ["bad block name"]),
    ],
)
def test_bad_object_names(blocks: tuple[str, ...], regions: tuple[str, ...], words: list[str]):
    with pytest.raises(ProblemError) as caught:
        make_problem(DOMAIN, blocks, regions, (), ())
    for w in words:
        assert w in str(caught.value)


# -- Fast Downward solves the generated text -----------------------------------------------------


def test_stack_from_the_table() -> None:
    problem = make_problem(
        DOMAIN, STACK, (), on_table(*STACK), facts("on green red", "on blue green")
    )
    roundtrip(problem)
    assert plan_of(problem) == STACK_PLAN


def test_stack_with_yellow_on_red_moves_yellow_first() -> None:
    logic = (*on_table("red", "green", "blue"), *facts("on yellow red"))
    problem = make_problem(DOMAIN, STACK, (), logic, facts("on green red", "on blue green"))
    roundtrip(problem)
    plan = plan_of(problem)
    assert len(plan) == 12
    assert plan.index("pick yellow") < plan.index("place green red")
    assert plan[-1] == "place blue green"


def test_rearrange_two_blocks_into_each_region() -> None:
    goal = facts("in red r1", "in green r1", "in blue r2", "in yellow r2")
    problem = make_problem(DOMAIN, REARRANGE, ("r1", "r2"), on_table(*REARRANGE), goal)
    roundtrip(problem)
    plan = plan_of(problem)
    assert len(plan) == 16
    assert {p for p in plan if p.startswith("place")} == {
        "place_in red r1",
        "place_in green r1",
        "place_in blue r2",
        "place_in yellow r2",
    }
    assert not any("white" in p for p in plan)


def test_rearrange_moves_the_block_lying_on_a_target_first() -> None:
    logic = (*on_table("red", "green", "blue", "yellow"), *facts("on white red"))
    goal = facts("in red r1", "in green r1", "in blue r2", "in yellow r2")
    problem = make_problem(DOMAIN, REARRANGE, ("r1", "r2"), logic, goal)
    roundtrip(problem)
    plan = plan_of(problem)
    assert len(plan) == 20
    assert plan.index("pick white") < plan.index("pick red")


def test_an_obstruction_makes_the_plan_move_the_obstructing_block_first() -> None:
    goal = facts("on green red", "on blue green")
    free = make_problem(DOMAIN, STACK, (), on_table(*STACK), goal)
    blocked = make_problem(DOMAIN, STACK, (), on_table(*STACK), goal, facts("obstructs yellow red"))
    roundtrip(blocked)
    assert not any("yellow" in p for p in plan_of(free))
    plan = plan_of(blocked)
    assert len(plan) == 12
    assert plan.index("pick yellow") < plan.index("place green red")


@pytest.mark.parametrize("goal", [("on red red",), ("on green red", "on green blue")])
def test_impossible_goals_are_unsolvable(goal: tuple[str, ...]) -> None:
    problem = make_problem(DOMAIN, STACK, (), on_table(*STACK), facts(*goal))
    roundtrip(problem)
    result = solve(DOMAIN_TEXT, problem.to_pddl(), search="optimal", timeout=60)
    assert result.status is SearchStatus.UNSOLVABLE
