"""A block moved aside before the chain builds past it (mmrf_cli.components.move_aside)."""

from __future__ import annotations

from itertools import pairwise
from pathlib import Path

from mmrf_cli.components.move_aside import move_aside
from mmrf_cli.components.tamp_solver import read_domain
from mmrf_cli.core.predicates import Fact
from mmrf_cli.logic.subtask_logic import subtasks_of
from mmrf_cli.logic.symbolic import GroundAction

ROOT = Path(__file__).resolve().parents[1]
DOMAIN = read_domain(ROOT / "pddl" / "blocks.pddl")[1]
BLOCKS = ("b0", "b1", "b2", "b3", "b4")
OBJECTS = {b: ("block",) for b in BLOCKS}
START = frozenset(
    [Fact("hand-empty", ())]
    + [Fact("on-table", (b,)) for b in BLOCKS]
    + [Fact("clear", (b,)) for b in BLOCKS]
)
GOAL = [Fact("on", ("b1", "b0")), Fact("on", ("b2", "b1")), Fact("on", ("b3", "b2"))]


def tower(*blocks: str):
    steps = []
    for below, top in pairwise(blocks):
        steps += [("move_free", top), ("pick", top), ("move_hold", top, below),
                  ("place", top, below)]
    return subtasks_of(DOMAIN, [GroundAction(s[0], tuple(s[1:])) for s in steps])


def written(chain):
    return [" ".join((st.action, *st.args)) for st in chain]


def test_the_block_goes_to_the_table_before_the_stack_in_its_way_was_begun():
    chain = tower("b0", "b1", "b2", "b3")
    pick_b3 = written(chain).index("pick b3")
    # b2 (on b1 on b0 by then) is in the way of every grasp of b3
    repaired = move_aside(DOMAIN, OBJECTS, chain, pick_b3, ("b2",), START, GOAL)
    assert repaired is not None
    assert written(repaired)[:4] == [
        "move_free b3", "pick b3", "move_hold b3 table", "place_on_table b3 table"]
    assert written(repaired)[4:] == written(chain)


def test_no_repair_when_the_block_in_the_way_was_not_put_there_by_the_chain():
    chain = tower("b0", "b1", "b2", "b3")
    pick_b3 = written(chain).index("pick b3")
    assert move_aside(DOMAIN, OBJECTS, chain, pick_b3, ("b4",), START, GOAL) is None
    # nor for a subtask that is not a grasp of a block standing where it started
    place = written(chain).index("place b3 b2")
    assert move_aside(DOMAIN, OBJECTS, chain, place, ("b2",), START, GOAL) is None


def test_a_repair_that_would_not_reach_the_goal_is_not_used():
    chain = tower("b0", "b1", "b2", "b3")
    pick_b3 = written(chain).index("pick b3")
    # with b3 already held at the start nothing is picked from the table: not applicable
    held = (START - {Fact("hand-empty", ())}) | {Fact("holding", ("b4",))}
    assert move_aside(DOMAIN, OBJECTS, chain, pick_b3, ("b2",), held, GOAL) is None
