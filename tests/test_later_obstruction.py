"""A stack the chain builds in the way of a block still to pick, said to the search
(mmrf_cli.components.later_obstruction)."""

from __future__ import annotations

from itertools import pairwise
from pathlib import Path

from mmrf_cli.components.later_obstruction import built_in_the_way
from mmrf_cli.components.tamp_solver import read_domain
from mmrf_cli.core.predicates import Fact
from mmrf_cli.logic.subtask_logic import subtasks_of
from mmrf_cli.logic.symbolic import GroundAction

ROOT = Path(__file__).resolve().parents[1]
DOMAIN = read_domain(ROOT / "pddl" / "blocks.pddl")[1]


def chain(*steps: tuple[str, ...]):
    return subtasks_of(DOMAIN, [GroundAction(s[0], tuple(s[1:])) for s in steps])


def tower(*blocks: str):
    steps: list[tuple[str, ...]] = []
    for below, top in pairwise(blocks):
        steps += [("move_free", top), ("pick", top), ("move_hold", top, below),
                  ("place", top, below)]
    return chain(*steps)


def index_of(subtasks, written: str) -> int:
    return [" ".join((st.action, *st.args)) for st in subtasks].index(written)


def test_the_block_must_be_out_of_the_way_before_the_stack_in_its_way_is_begun():
    plan = tower("b0", "b1", "b2", "b3")
    # b2, on b1 on b0 by then, is in the way of every grasp of b3: b0 is where it began
    assert built_in_the_way(plan, index_of(plan, "pick b3"), ("b2",)) == Fact(
        "obstructs", ("b3", "b0"))
    assert built_in_the_way(plan, index_of(plan, "move_free b3"), ("b1",)) == Fact(
        "obstructs", ("b3", "b0"))


def test_a_block_in_the_way_that_the_chain_did_not_stack_is_an_ordinary_obstruction():
    plan = tower("b0", "b1", "b2", "b3")
    assert built_in_the_way(plan, index_of(plan, "pick b3"), ("b4",)) is None
    # nor is a subtask that does not grasp a block, or one the chain moved before
    assert built_in_the_way(plan, index_of(plan, "place b3 b2"), ("b2",)) is None
    moved = chain(("move_free", "b3"), ("pick", "b3"), ("move_hold", "b3", "table"),
                  ("place_on_table", "b3", "table"), *[
                      (st.action, *st.args) for st in tower("b0", "b1", "b2", "b3")])
    assert built_in_the_way(moved, index_of(moved, "place b2 b1") + 2, ("b2",)) is None


def test_a_stack_begun_on_another_block_names_that_block():
    plan = chain(("move_free", "b1"), ("pick", "b1"), ("move_hold", "b1", "b5"),
                 ("place", "b1", "b5"), ("move_free", "b2"), ("pick", "b2"),
                 ("move_hold", "b2", "b1"), ("place", "b2", "b1"), ("move_free", "b3"),
                 ("pick", "b3"))
    assert built_in_the_way(plan, 9, ("b2",)) == Fact("obstructs", ("b3", "b5"))
