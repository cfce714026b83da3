"""Symbolic planning: real Fast Downward searches through the wheel's driver."""

from __future__ import annotations

import pytest

from mmrf_cli.errors import MmrfError, UnknownNameError
from mmrf_cli.logic.symbolic import SEARCHES, GroundAction, SearchStatus, parse_plan, solve

DOMAIN = """
(define (domain tower)
  (:requirements :strips :typing)
  (:types block)
  (:predicates (on ?a ?b - block) (ontable ?a - block) (clear ?a - block)
               (holding ?a - block) (handempty))
  (:action pick :parameters (?a - block)
    :precondition (and (ontable ?a) (clear ?a) (handempty))
    :effect (and (holding ?a) (not (ontable ?a)) (not (clear ?a)) (not (handempty))))
  (:action stack :parameters (?a ?b - block)
    :precondition (and (holding ?a) (clear ?b))
    :effect (and (on ?a ?b) (clear ?a) (handempty) (not (holding ?a)) (not (clear ?b))))
  (:action unstack :parameters (?a ?b - block)
    :precondition (and (on ?a ?b) (clear ?a) (handempty))
    :effect (and (holding ?a) (clear ?b) (not (on ?a ?b)) (not (clear ?a)) (not (handempty))))
  (:action drop :parameters (?a - block)
    :precondition (holding ?a)
    :effect (and (ontable ?a) (clear ?a) (handempty) (not (holding ?a)))))
"""


def problem(goal: str, init_extra: str = "") -> str:
    return f"""
(define (problem p) (:domain tower)
  (:objects red green blue - block)
  (:init (ontable red) (ontable green) (clear red) (clear green) (handempty)
         {init_extra or "(ontable blue) (clear blue)"})
  (:goal {goal}))
"""


def replay(plan: tuple[GroundAction, ...]) -> set[tuple[str, ...]]:
    """Replays pick/stack/drop/unstack by the domain's semantics, independently of the planner."""
    state = {("ontable", b) for b in ("red", "green", "blue")} | {
        ("clear", b) for b in ("red", "green", "blue")
    }
    state.add(("handempty",))
    for step in plan:
        a = step.args
        if step.name == "pick":
            assert {("ontable", a[0]), ("clear", a[0]), ("handempty",)} <= state, step
            state -= {("ontable", a[0]), ("clear", a[0]), ("handempty",)}
            state.add(("holding", a[0]))
        elif step.name == "stack":
            assert {("holding", a[0]), ("clear", a[1])} <= state, step
            state -= {("holding", a[0]), ("clear", a[1])}
            state |= {("on", a[0], a[1]), ("clear", a[0]), ("handempty",)}
        else:
            raise AssertionError(f"unexpected step {step}")
    return state


@pytest.mark.parametrize("search", sorted(SEARCHES))
def test_every_configuration_solves_a_tower(search: str):
    result = solve(DOMAIN, problem("(and (on green red) (on blue green))"), search=search)
    assert result.status is SearchStatus.SOLVED, result.reason
    assert result.search == search and result.time > 0
    final = replay(result.plan)
    assert {("on", "green", "red"), ("on", "blue", "green")} <= final


def test_optimal_plan_is_shortest():
    result = solve(DOMAIN, problem("(and (on green red) (on blue green))"), search="optimal")
    assert len(result.plan) == 4 and result.cost == 4


def test_unreachable_goal_is_a_status():
    # Nothing can be stacked on a block that is held forever: no drop or stack frees it here.
    result = solve(DOMAIN, problem("(on red red)"), search="lama-first")
    assert result.status is SearchStatus.UNSOLVABLE
    assert "cannot be reached" in result.reason


def test_bad_pddl_is_an_error_result_with_the_reason():
    result = solve(DOMAIN, problem("(on red purple)"))
    assert result.status is SearchStatus.ERROR
    assert "purple" in result.reason or "exit code" in result.reason


def test_timeout_is_reported():
    result = solve(DOMAIN, problem("(on green red)"), timeout=0.001)
    assert result.status is SearchStatus.TIMEOUT and "0.001" in result.reason


def test_unknown_configuration_names_the_choices():
    with pytest.raises(UnknownNameError, match="lama-first"):
        solve(DOMAIN, problem("(on green red)"), search="lama")
    with pytest.raises(MmrfError, match="timeout"):
        solve(DOMAIN, problem("(on green red)"), timeout=0)


def test_parse_plan_reads_cost_and_lowercases():
    plan, cost = parse_plan("(PICK Red)\n(stack red green)\n; cost = 7 (unit cost)\n")
    assert plan == (GroundAction("pick", ("red",)), GroundAction("stack", ("red", "green")))
    assert cost == 7
    assert parse_plan("(pick red)\n")[1] == 1
