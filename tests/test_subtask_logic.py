"""Tests of mmrf_cli.logic.subtask_logic: ground actions -> subtasks with L_P and L_E, and the full
PDDL successor."""

from __future__ import annotations

import itertools

import pytest
from conftest import PDDL_DIR, STACK_PLAN
from hypothesis import given, settings
from hypothesis import strategies as st

from mmrf_cli.core.predicates import PREDICATE_SIGNATURES, Fact
from mmrf_cli.core.subtask import SubtaskType
from mmrf_cli.errors import MmrfError, UnknownNameError
from mmrf_cli.logic.problem import make_problem
from mmrf_cli.logic.subtask_logic import (
    SymbolicReplay,
    apply_symbolic,
    infer_objects,
    subtask_of,
    subtasks_of,
)
from mmrf_cli.logic.symbolic import GroundAction
from mmrf_cli.pddl.evaluate import Interpretation
from mmrf_cli.pddl.parser import parse
from mmrf_cli.pddl.signature import Signature

DOMAIN = parse((PDDL_DIR / "blocks.pddl").read_text()).domain


def facts(*texts: str) -> frozenset[Fact]:
    return frozenset(Fact(t.split()[0], tuple(t.split()[1:])) for t in texts)


def act(text: str) -> GroundAction:
    name, *args = text.split()
    return GroundAction(name, tuple(args))


# -- L_P and L_E ---------------------------------------------------------------------------------


def test_the_papers_place_example() -> None:
    s = subtask_of(DOMAIN, act("place green red"))
    assert s.type is SubtaskType.PLACE
    assert s.args == ("green", "red")
    assert s.action == "place"
    assert str(s) == "place green red"
    assert s.pre == facts("holding green", "gripper-on red")
    assert facts("on green red") <= s.eff
    assert s.motion is None and s.end is None and s.params.grasp is None


@pytest.mark.parametrize(
    ("action", "kind", "pre", "eff"),
    [
        ("pick blue", SubtaskType.PICK, {"hand-empty", "gripper-on blue"}, {"holding blue"}),
        ("move_free blue", SubtaskType.MOVE_FREE, {"hand-empty"}, {"gripper-on blue"}),
        ("move_hold blue r1", SubtaskType.MOVE_HOLD, {"holding blue"}, {"gripper-on r1"}),
        (
            "place_in blue r1",
            SubtaskType.PLACE,
            {"holding blue", "gripper-on r1"},
            {"in blue r1", "on-table blue", "hand-empty"},
        ),
        (
            "place_on_table blue table",
            SubtaskType.PLACE,
            {"holding blue", "gripper-on table"},
            {"on-table blue", "hand-empty"},
        ),
    ],
)
def test_each_action_gives_its_subtask(
    action: str, kind: SubtaskType, pre: set[str], eff: set[str]
) -> None:
    s = subtask_of(DOMAIN, act(action))
    assert s.type is kind
    assert s.pre == facts(*pre)
    assert s.eff == facts(*eff)


def test_the_table_stays_an_argument_of_the_written_form() -> None:
    s = subtask_of(DOMAIN, act("place_on_table yellow table"))
    assert s.args == ("yellow", "table")
    assert str(s) == "place yellow table"
    assert s.action == "place_on_table"


def test_no_solver_fact_negation_or_equality_enters_the_logic() -> None:
    for a in ("pick red", "place green red", "place_in red r1", "move_hold red green"):
        s = subtask_of(DOMAIN, act(a))
        assert {f.predicate for f in s.pre | s.eff} <= set(PREDICATE_SIGNATURES), a
    # place deletes clear and holding, pick deletes hand-empty: deletes are no part of L_E.
    assert Fact("holding", ("green",)) not in subtask_of(DOMAIN, act("place green red")).eff
    assert Fact("hand-empty") not in subtask_of(DOMAIN, act("pick red")).eff


def test_every_call_gives_a_new_subtask() -> None:
    a, b = subtasks_of(DOMAIN, [act("move_free red"), act("move_free red")])
    assert a is not b and a.pre == b.pre


def test_subtasks_of_a_plan_keep_its_order() -> None:
    plan = [act("move_free red"), act("pick red"), act("move_hold red r1"), act("place_in red r1")]
    assert [str(s) for s in subtasks_of(DOMAIN, plan)] == [
        "move_free red",
        "pick red",
        "move_hold red r1",
        "place red r1",
    ]


def test_unknown_actions_and_wrong_arity_are_named() -> None:
    with pytest.raises(UnknownNameError, match=r"'pik'.*did you mean 'pick'"):
        subtask_of(DOMAIN, act("pik red"))
    with pytest.raises(MmrfError, match=r"place takes 2 argument\(s\) \(\?b \?s\), got 1"):
        subtask_of(DOMAIN, act("place red"))


OTHER = parse(
    """
(define (domain other)
  (:requirements :strips :typing :conditional-effects :disjunctive-preconditions)
  (:types block surface)
  (:predicates (HandEmpty) (Holding ?b - block) (gripper_on ?s - block) (clear ?s - block)
               (on ?a - block ?b - block) (marked ?b - block))
  (:action Pick :parameters (?b - block)
    :precondition (and (HandEmpty) (gripper_on ?b) (or (clear ?b) (marked ?b)))
    :effect (and (Holding ?b) (not (HandEmpty)) (when (marked ?b) (on ?b ?b))))
  (:action stack :parameters (?b - block) :precondition (Holding ?b) :effect (HandEmpty)))
"""
).domain


def test_other_spellings_come_out_canonical_and_only_the_top_level_counts() -> None:
    s = subtask_of(OTHER, act("Pick red"))
    assert s.type is SubtaskType.PICK and s.action == "Pick"
    assert s.pre == facts("hand-empty", "gripper-on red")  # the (or ...) part is no requirement
    assert s.eff == facts("holding red")  # the (when ...) add is no definite effect


def test_an_action_of_no_subtask_type_is_refused() -> None:
    with pytest.raises(MmrfError, match=r"'stack' maps to no subtask type \(valid: move_free"):
        subtask_of(OTHER, act("stack red"))


# -- full successors -----------------------------------------------------------------------------


def test_pick_from_a_block_frees_it_and_ends_the_obstruction() -> None:
    state = facts(
        "hand-empty",
        "on-table red",
        "on yellow red",
        "gripper-on yellow",
        "clear yellow",
        "obstructs yellow blue",
        "on-table blue",
    )
    after = apply_symbolic(DOMAIN, state, act("pick yellow"))
    assert after == facts(
        "holding yellow",
        "on-table red",
        "clear red",
        "clear blue",
        "gripper-on yellow",
        "clear yellow",
        "on-table blue",
    )


def test_moves_take_the_gripper_off_every_other_surface() -> None:
    state = facts("holding red", "gripper-on green", "gripper-on r1", "in blue r1", "on-table blue")
    after = apply_symbolic(DOMAIN, state, act("move_hold red r2"))
    assert after == facts("holding red", "gripper-on r2", "in blue r1", "on-table blue")


def test_pick_out_of_a_region_deletes_in() -> None:
    state = facts("hand-empty", "gripper-on red", "clear red", "in red r1", "on-table red")
    after = apply_symbolic(DOMAIN, state, act("pick red"))
    assert after == facts("holding red", "gripper-on red", "clear red")


def test_inferred_objects_take_the_most_specific_type() -> None:
    found = infer_objects(DOMAIN, facts("gripper-on red", "on-table red", "gripper-on r1"))
    assert found == {"red": ("block",), "r1": ("surface",)}
    with pytest.raises(MmrfError, match="'red' is a block elsewhere but a region"):
        infer_objects(DOMAIN, [Fact("on-table", ("red",)), Fact("in", ("blue", "red"))])


# -- laws over random walks through the domain --------------------------------------------------

BLOCKS = ("red", "green", "blue", "yellow")
REGIONS = ("r1", "r2")


def _start(tower: list[int]) -> frozenset[Fact]:
    """Blocks put into towers: ``tower[i]`` says which of 4 piles block i goes onto."""
    piles: dict[int, list[str]] = {}
    out = {Fact("hand-empty")}
    for block, pile in zip(BLOCKS, tower, strict=True):
        below = piles.setdefault(pile, [])
        out.add(Fact("on", (block, below[-1])) if below else Fact("on-table", (block,)))
        below.append(block)
    return frozenset(out)


def _applicable(world: Interpretation, state: frozenset) -> list[GroundAction]:
    names = (*BLOCKS, *REGIONS, "table")
    found = []
    for a in DOMAIN.actions:
        for args in itertools.product(names, repeat=len(a.params)):
            if not all(
                world.sig.is_subtype(world.types[v], p.types)
                for v, p in zip(args, a.params, strict=True)
            ):
                continue
            binding = {p.name: v for p, v in zip(a.params, args, strict=True)}
            if world.holds(a.precondition, binding, state):
                found.append(GroundAction(a.name, args))
    return found


@settings(max_examples=25, deadline=None)
@given(tower=st.lists(st.integers(0, 3), min_size=4, max_size=4), data=st.data())
def test_walks_keep_the_logic_laws(tower: list[int], data: st.DataObject) -> None:
    """Along any applicable walk: L_P holds wherever the full precondition does, L_E holds after,
    and the state stays physically sensible (one hand, one support per block)."""
    logic = _start(tower)
    problem = make_problem(DOMAIN, BLOCKS, REGIONS, logic, ())
    parsed = parse(problem.to_pddl()).problem
    assert parsed is not None
    world = Interpretation(Signature.of(DOMAIN), parsed)
    state = problem.init
    for _ in range(10):
        atoms = frozenset((f.predicate, *f.args) for f in state)
        action = data.draw(st.sampled_from(_applicable(world, atoms)))
        s = subtask_of(DOMAIN, action)
        assert s.pre <= state, action
        state = apply_symbolic(DOMAIN, state, action)
        assert s.eff <= state, action
        held = [f for f in state if f.predicate == "holding"]
        assert len(held) + (Fact("hand-empty") in state) == 1
        assert sum(f.predicate == "gripper-on" for f in state) <= 1
        for b in BLOCKS:
            supports = [f for f in state if f.predicate in ("on", "on-table") and f.args[0] == b]
            assert len(supports) == (0 if Fact("holding", (b,)) in state else 1), (b, state)


# -- preconditions within a plan -------------------------------------------------------------


def test_regressed_preconditions_give_the_papers_example_and_the_order():
    from mmrf_cli.logic.subtask_logic import regress_preconditions

    plan = subtasks_of(DOMAIN, [act(a) for a in STACK_PLAN])
    goal = facts("on green red", "on blue green")
    got = {str(s): s.pre for s in regress_preconditions(DOMAIN, plan, goal)}
    assert got["place green red"] == facts("holding green", "gripper-on red")  # the paper's
    assert got["place blue green"] == facts("holding blue", "gripper-on green", "on green red")
    assert got["move_free blue"] == facts("hand-empty", "on green red")
    assert got["move_free green"] == facts("hand-empty")


def test_where_a_moved_block_rests_is_kept_as_a_precondition():
    """yellow is moved off red only because it is in the way (a solver fact): the plan's
    later subtasks need it to stay moved, so the scheduler keeps its subtasks."""
    from mmrf_cli.logic.subtask_logic import regress_preconditions

    yellow = [
        "move_free yellow",
        "pick yellow",
        "move_hold yellow table",
        "place_on_table yellow table",
    ]
    plan = subtasks_of(DOMAIN, [act(a) for a in yellow + STACK_PLAN])
    goal = facts("on green red", "on blue green")
    logic = facts("hand-empty", "on-table red", "on-table green", "on-table blue", "on yellow red")
    start = make_problem(
        DOMAIN, ("red", "green", "blue", "yellow"), (), logic, sorted(goal, key=str)
    ).init
    got = {str(s): s.pre for s in regress_preconditions(DOMAIN, plan, goal, start)}
    assert Fact("on-table", ("yellow",)) in got["place green red"]
    assert Fact("on-table", ("yellow",)) not in got["pick yellow"]


def test_the_whole_precondition_forbids_a_pick_under_another_block_where_l_p_does_not() -> None:
    objects = {b: ("block",) for b in ("a", "b")}
    replay = SymbolicReplay(DOMAIN, objects)
    pick_a = act("pick a")
    under = {Fact("hand-empty"), Fact("gripper-on", ("a",)), Fact("on", ("b", "a"))}
    assert subtask_of(DOMAIN, pick_a).pre <= under  # L_P leaves "nothing on a" to geometry
    assert not replay.allows(under | {Fact("clear", ("b",))}, pick_a)
    assert replay.allows(under - {Fact("on", ("b", "a"))} | {Fact("clear", ("a",))}, pick_a)


def test_a_surface_is_clear_once_the_last_block_in_its_way_is_picked() -> None:
    held = {Fact("hand-empty"), Fact("gripper-on", ("b",)), Fact("clear", ("b",))}
    both = {Fact("obstructs", ("b", "a")), Fact("obstructs", ("c", "a"))}
    after = apply_symbolic(DOMAIN, frozenset(held | both), act("pick b"))
    assert Fact("obstructs", ("b", "a")) not in after
    assert Fact("clear", ("a",)) not in after  # c is still in the way
    after = apply_symbolic(DOMAIN, frozenset(held | {Fact("obstructs", ("b", "a"))}), act("pick b"))
    assert Fact("clear", ("a",)) in after
