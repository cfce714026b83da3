"""What binding goes back to when a subtask's samples run out (mmrf_cli.skills.draws)."""

from __future__ import annotations

from pathlib import Path

from mmrf_cli.components.tamp_solver import read_domain
from mmrf_cli.logic.subtask_logic import subtasks_of
from mmrf_cli.logic.symbolic import GroundAction
from mmrf_cli.skills.draws import Draws, fewest_in_way, placed_before, revisit
from mmrf_cli.skills.param_groups import param_groups

DOMAIN = read_domain(Path(__file__).resolve().parents[1] / "pddl" / "blocks.pddl")[1]
REGIONS = frozenset({"bin"})
OPEN = REGIONS | {"table"}


def chain_of(*steps: str):
    return subtasks_of(DOMAIN, [GroundAction(s.split()[0], tuple(s.split()[1:])) for s in steps])


def into_bin(*blocks: str) -> list[str]:
    return [s for b in blocks for s in
            (f"move_free {b}", f"pick {b}", f"move_hold {b} bin", f"place_in {b} bin")]


def drawn(groups, **left):
    """Draws with every key of ``groups`` at a first value and ``left[kind_index]`` more."""
    draws = Draws()
    for g in groups:
        for key in g:
            if key is not None and key not in draws.values:
                draws.values[key] = f"{key[0]}{key[1]}-0"
                more = left.get(f"{key[0]}{key[1]}", 0)
                draws.samplers[key] = iter([f"{key[0]}{key[1]}-{k + 1}" for k in range(more)])
    return draws


def test_a_region_that_ran_out_is_packed_from_its_first_placement_on():
    chain = chain_of(*into_bin("a", "b"))
    groups = param_groups(chain)
    draws = drawn(groups)
    back = revisit(chain, groups, 6, REGIONS, draws)  # move_hold b bin: no sample left
    assert back == 2  # move_hold a bin, the first to use the bin
    assert draws.packed == {"bin"} and draws.backtracks == 1
    # a's grasp is kept (first used before), both placements and b's grasp drawn afresh
    assert set(draws.values) == {("grasp", 1)}


def test_after_packing_another_grasp_of_the_failing_block_then_an_earlier_placement():
    chain = chain_of(*into_bin("a", "b"))
    groups = param_groups(chain)
    draws = drawn(groups, grasp5=1, placement3=2)
    draws.packed.add("bin")
    assert revisit(chain, groups, 6, REGIONS, draws) == 4  # move_free b: its next grasp
    assert draws.values[("grasp", 5)] == "grasp5-1"
    assert ("placement", 7) not in draws.values  # drawn again with the new grasp
    draws.values[("placement", 7)] = "placement7-0"
    draws.samplers[("placement", 7)] = iter(())
    # b's grasps used up: a's placement moves on, and everything after it is drawn afresh
    assert revisit(chain, groups, 6, REGIONS, draws) == 2
    assert draws.values[("placement", 3)] == "placement3-1"
    assert ("grasp", 5) not in draws.values and draws.backtracks == 2
    draws.values[("placement", 3)] = "placement3-2"
    draws.samplers[("placement", 3)] = iter(())
    assert revisit(chain, groups, 6, REGIONS, draws) is None


def test_a_block_moved_again_later_is_not_resampled_where_it_no_longer_stands():
    chain = chain_of("move_free a", "pick a", "move_hold a table", "place_on_table a table",
                     "move_free a", "pick a", "move_hold a b", "place a b",
                     "move_free c", "pick c")
    groups = param_groups(chain)
    draws = drawn(groups, placement3=3, placement7=3)
    # a was put on the table and then onto b: its table spot is not what is in c's way, and a
    # block centred on another cannot be moved aside by another sample
    assert placed_before(chain, groups, 9, {"a"}, draws, OPEN) is None
    chain2 = chain_of("move_free a", "pick a", "move_hold a table", "place_on_table a table",
                      "move_free c", "pick c")
    groups2 = param_groups(chain2)
    draws2 = drawn(groups2, placement3=1)
    assert placed_before(chain2, groups2, 5, {"a"}, draws2, OPEN) == ("placement", 3)


def test_the_fewest_blocks_that_free_one_sample_are_fed_back_those_moved_anyway_first():
    chain = chain_of("move_free b3", "pick b3", "move_hold b3 b2", "place b3 b2")
    samples = [frozenset({"b0"}), frozenset({"b3"}), frozenset({"b0", "b5"})]
    # b0 and b3 each free one side; b3 is moved by the chain anyway, b0 is not
    assert fewest_in_way(samples, {"b4"}, chain) == ("b3",)
    assert fewest_in_way([frozenset({"b4"})], {"b4"}, chain) == ()
    assert fewest_in_way([frozenset({"b1", "b2"}), frozenset({"b7"})], set(), chain) == ("b7",)


def test_only_what_the_chain_put_down_itself_is_left_to_its_earlier_choices():
    from mmrf_cli.skills.draws import put_down_here

    chain = chain_of(*into_bin("a", "b"), "move_free a", "pick a")
    # at b's move_hold (6): a stands in the bin, put there by this chain
    assert put_down_here(chain, 6, ("a",))
    assert put_down_here(chain, 6, ())
    # a block that was there from the start is the search's to move
    assert not put_down_here(chain, 6, ("a", "crate"))
    # once a is picked again it is no longer where the chain put it
    assert not put_down_here(chain, 10, ("a",))


def test_a_block_set_down_knows_how_tall_the_stacks_grow_before_it_is_picked_again():
    from mmrf_cli.skills.draws import growth_before_pick

    chain = chain_of("move_free c", "pick c", "move_hold c table", "place_on_table c table",
                     "move_free a", "pick a", "move_hold a b", "place a b",
                     "move_free d", "pick d", "move_hold d a", "place d a",
                     "move_free c", "pick c", "move_hold c d", "place c d")
    # c waits on the table while a and d go onto b's stack (d onto a, on b)
    assert growth_before_pick(chain, 3, "c") == {"b": 2, "a": 1}
    # a block picked back before anything is stacked waits beside nothing growing
    back = chain_of("move_free g", "pick g", "move_hold g table", "place_on_table g table",
                    "move_free g", "pick g", "move_hold g r", "place g r",
                    "move_free h", "pick h", "move_hold h g", "place h g")
    assert growth_before_pick(back, 3, "g") == {}
    # and one never picked again needs no room at all
    assert growth_before_pick(chain, 15, "c") == {} and growth_before_pick(chain, 7, "a") == {}
