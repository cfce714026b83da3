"""Transfers: the blocks domain searched one block move at a time gives shortest plans that the
blocks domain itself accepts, from any state, and scales where the plain search does not."""

from __future__ import annotations

import random
from itertools import pairwise

import pytest
from conftest import REPO_ROOT as ROOT

from mmrf_cli.core.predicates import Fact
from mmrf_cli.logic import symbolic, transfers
from mmrf_cli.logic.problem import make_problem
from mmrf_cli.pddl.parser import parse
from mmrf_cli.pddl.plan import PlanStep, replay

DOMAIN_TEXT = (ROOT / "pddl" / "blocks.pddl").read_text()
DOMAIN = parse(DOMAIN_TEXT).domain
REGIONS = ("left", "right")


def random_problem(rng: random.Random, n: int):
    """Blocks in random piles (some in a region), perhaps one held or the gripper above one,
    perhaps obstructions; a random goal of on, in and on-table facts."""
    blocks = [f"b{i}" for i in range(n)]
    rng.shuffle(blocks)
    logic, piles, i = set(), [], 0
    while i < n:
        k = rng.randint(1, n - i)
        piles.append(blocks[i : i + k])
        i += k
    for pile in piles:
        logic.add(Fact("on-table", (pile[0],)))
        if rng.random() < 0.3:
            logic.add(Fact("in", (pile[0], rng.choice(REGIONS))))
        logic |= {Fact("on", (a, b)) for b, a in pairwise(pile)}
    tops = [p[-1] for p in piles]
    held = rng.choice(tops) if rng.random() < 0.3 else None
    if rng.random() < 0.15:  # a top block leaning on something: on nothing the evaluator names
        loose = rng.choice(tops)
        logic = {f for f in logic if loose not in f.args[:1]}
    if held is not None:
        logic = {f for f in logic if held not in f.args[:1]}
        logic.add(Fact("holding", (held,)))
        if rng.random() < 0.5:
            logic.add(Fact("gripper-on", (rng.choice([*blocks, *REGIONS, "table"]),)))
    else:
        logic.add(Fact("hand-empty", ()))
        if rng.random() < 0.5:
            logic.add(Fact("gripper-on", (rng.choice(blocks),)))
    # the gripper is never above the block it holds
    logic = {f for f in logic if not (f.predicate == "gripper-on" and f.args[0] == held)}
    obstructs = set()
    if rng.random() < 0.4:
        x, s = rng.sample(blocks, 2)
        if x != held:
            obstructs.add(Fact("obstructs", (x, rng.choice([s, *REGIONS]))))
    order = list(blocks)
    rng.shuffle(order)
    goal = set()
    for a, b in pairwise(order):
        if rng.random() < 0.5:
            goal.add(Fact("on", (b, a)))
    for b in order:
        if rng.random() < 0.3 and not any(f.args[0] == b for f in goal):
            goal.add(Fact("in", (b, rng.choice(REGIONS))))
    if not goal:
        goal.add(Fact("on-table", (order[0],)))
    goal = sorted(goal, key=lambda f: (f.predicate, f.args))
    return make_problem(DOMAIN, sorted(blocks), REGIONS, logic, goal, obstructs)


def replays(problem, plan) -> bool:
    model = parse(problem.to_pddl()).problem
    steps = tuple(PlanStep(a.name, a.args, i + 1) for i, a in enumerate(plan))
    return bool(replay(DOMAIN, model, steps))


@pytest.mark.parametrize("seed", range(100))
def test_transfer_plans_are_shortest_and_valid_in_the_blocks_domain(seed):
    """Against the plain optimal search (A* with h_max on the blocks domain itself) on random
    states of 3-4 blocks: the same plan length, and the expanded plan replays to the goal."""
    rng = random.Random(seed)
    problem = random_problem(rng, rng.choice((3, 4)))
    plain = symbolic.solve(DOMAIN_TEXT, problem.to_pddl(), search="optimal", timeout=60)
    found = transfers.search(DOMAIN, DOMAIN_TEXT, problem, search="optimal", timeout=60)
    assert found.status is plain.status
    if plain:
        assert replays(problem, found.plan)
        assert len(found.plan) == len(plain.plan), (problem.to_pddl(), found.plan, plain.plan)


def test_a_tower_of_twelve_and_sixteen_blocks_into_two_regions_are_searched_shortest():
    for n, goal, optimal in (
        (12, [Fact("on", (f"b{i + 1}", f"b{i}")) for i in range(11)], 44),
        (16, [Fact("in", (f"b{i}", REGIONS[i % 2])) for i in range(16)], 64),
    ):
        blocks = [f"b{i}" for i in range(n)]
        logic = [Fact("hand-empty", ())] + [Fact("on-table", (b,)) for b in blocks]
        problem = make_problem(DOMAIN, blocks, REGIONS, logic, goal)
        found = transfers.search(DOMAIN, DOMAIN_TEXT, problem, search="optimal", timeout=20)
        assert found, found.reason
        # every block but the tower's base moves once: 4 subtasks each
        assert len(found.plan) == optimal
        assert replays(problem, found.plan)


def test_an_obstruction_makes_the_plan_move_the_obstructing_block_first():
    blocks = ["a", "b", "c"]
    logic = [Fact("hand-empty", ())] + [Fact("on-table", (b,)) for b in blocks]
    problem = make_problem(
        DOMAIN, blocks, REGIONS, logic, [Fact("on", ("a", "b"))], [Fact("obstructs", ("c", "b"))]
    )
    found = transfers.search(DOMAIN, DOMAIN_TEXT, problem, search="optimal", timeout=20)
    steps = [str(a) for a in found.plan]
    # c goes anywhere out of the way (the table or a region: equally short), then a onto b
    assert steps[:2] == ["move_free c", "pick c"] and len(steps) == 8
    assert steps[4:] == ["move_free a", "pick a", "move_hold a b", "place a b"]


def test_another_domain_is_searched_as_it_is():
    """A domain that is not the project's blocks domain is not compiled."""
    text = DOMAIN_TEXT.replace("(domain mmrf-blocks)", "(domain my-blocks)")
    other = parse(text).domain
    blocks = ["a", "b"]
    logic = [Fact("hand-empty", ())] + [Fact("on-table", (b,)) for b in blocks]
    problem = make_problem(other, blocks, REGIONS, logic, [Fact("on", ("a", "b"))])
    assert not transfers.applies(other, problem)
    found = transfers.search(other, text, problem, search="optimal", timeout=20)
    assert [str(a) for a in found.plan] == ["move_free a", "pick a", "move_hold a b", "place a b"]
