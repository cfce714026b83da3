"""State Evaluator: a truth table over hand-built numeric states, near misses included."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mmrf_cli.components.state_evaluator import StateEvaluator, Tolerances, goal_reached
from mmrf_cli.core.predicates import PREDICATE_SIGNATURES, Fact, normalize_predicate
from mmrf_cli.core.state import NumericState
from mmrf_cli.errors import MmrfError, UnknownNameError

S = 0.05  # block edge [m]
TOL = Tolerances()
HOME = np.array([0.3, 0.0, 0.5])  # gripper far above everything


def scene(
    blocks: dict[str, tuple[float, float, float]],
    gripper: tuple[float, float, float] | np.ndarray = HOME,
    width: float = 0.08,
    regions: dict[str, tuple[tuple[float, float], tuple[float, float]]] | None = None,
) -> NumericState:
    """A numeric state with 5 cm cubes at the given centres."""
    regions = regions or {}
    names = tuple(blocks)
    return NumericState(
        blocks=names,
        positions=np.array([blocks[n] for n in names], dtype=float).reshape(-1, 3),
        orientations=np.tile([0.0, 0.0, 0.0, 1.0], (len(names), 1)),
        sizes=np.full(len(names), S),
        q=np.zeros(7),
        gripper_position=np.asarray(gripper, dtype=float),
        gripper_orientation=np.array([1.0, 0.0, 0.0, 0.0]),
        gripper_width=width,
        regions=tuple(regions),
        region_centers=np.array([c for c, _ in regions.values()], dtype=float).reshape(-1, 2),
        region_sizes=np.array([s for _, s in regions.values()], dtype=float).reshape(-1, 2),
    )


EV = StateEvaluator()
REGION = {"left": ((0.45, 0.35), (0.2, 0.2))}


def facts(state: NumericState) -> set[str]:
    return {str(f) for f in EV.evaluate(state)}


def test_empty_table_blocks_resting():
    state = scene({"red": (0.5, -0.2, S / 2), "green": (0.4, 0.15, S / 2)})
    assert facts(state) == {"hand-empty", "on-table red", "on-table green"}


def test_stacked_blocks():
    state = scene({"red": (0.5, -0.2, S / 2), "green": (0.5, -0.2, 1.5 * S)})
    got = facts(state)
    assert "on green red" in got
    assert "on red green" not in got
    assert "on-table red" in got and "on-table green" not in got


def test_three_tower_has_only_adjacent_pairs():
    state = scene({"r": (0.5, 0, S / 2), "g": (0.5, 0, 1.5 * S), "b": (0.5, 0, 2.5 * S)})
    assert {f for f in facts(state) if f.startswith("on ")} == {"on g r", "on b g"}


def test_holding_block_in_gripper():
    grip = (0.4, 0.0, 0.2)
    state = scene({"red": grip, "green": (0.6, 0.1, S / 2)}, gripper=grip, width=S - 0.001)
    got = facts(state)
    assert "holding red" in got
    assert "hand-empty" not in got
    # a held block is neither resting on the table nor a surface under the gripper
    assert "on-table red" not in got and "gripper-on red" not in got


def test_held_block_lowered_onto_another_is_not_on():
    # The gripper still holds green, touching red: the place is not finished.
    green = (0.5, -0.2, 1.5 * S)
    state = scene({"red": (0.5, -0.2, S / 2), "green": green}, gripper=green, width=S)
    got = facts(state)
    assert "holding green" in got and "on green red" not in got


def test_gripper_on_block_and_region():
    state = scene({"red": (0.5, -0.2, S / 2)}, gripper=(0.5, -0.2, S + 0.1), regions=REGION)
    assert "gripper-on red" in facts(state)
    state = scene({"red": (0.5, -0.2, S / 2)}, gripper=(0.47, 0.38, 0.12), regions=REGION)
    assert "gripper-on left" in facts(state)
    assert "gripper-on red" not in facts(state)


def test_gripper_on_table_only_where_nothing_is_below():
    free_spot = (0.7, 0.1, 0.1)
    assert "gripper-on table" in facts(scene({"red": (0.5, -0.2, S / 2)}, gripper=free_spot))
    # over a block, over a region, or too high: not the table
    assert "gripper-on table" not in facts(
        scene({"red": (0.5, -0.2, S / 2)}, gripper=(0.5, -0.2, 0.1))
    )
    assert "gripper-on table" not in facts(
        scene({"red": (0.5, -0.2, S / 2)}, gripper=(0.45, 0.35, 0.1), regions=REGION)
    )
    assert "gripper-on table" not in facts(
        scene({"red": (0.5, -0.2, S / 2)}, gripper=(0.7, 0.1, 0.5))
    )
    # a held block is carried, not something under the gripper
    grip = (0.7, 0.1, 0.1)
    state = scene({"red": grip}, gripper=grip, width=S)
    assert {"holding red", "gripper-on table"} <= facts(state)



def test_once_the_plan_names_its_table_spots_the_gripper_is_on_the_table_only_above_one():
    # Right after a pick from the table the hand is above the spot it emptied: without the
    # plan's spots that counts, and Algorithm 1 would set the block down where it was lifted.
    ev = StateEvaluator()
    lifted = (0.5, -0.2, 0.125)
    holding = scene({"red": lifted}, gripper=lifted, width=S)
    assert "gripper-on table" in {str(f) for f in ev.evaluate(holding)}
    ev.put_down_at([(0.7, 0.1)])
    assert "gripper-on table" not in {str(f) for f in ev.evaluate(holding)}
    above = (0.7 + 0.5 * TOL.above_xy, 0.1, 0.125)
    there = scene({"red": above}, gripper=above, width=S)
    assert {"holding red", "gripper-on table"} <= {str(f) for f in ev.evaluate(there)}
    ev.put_down_at([])  # a plan that puts nothing on the table
    assert "gripper-on table" not in {str(f) for f in ev.evaluate(there)}
    ev.put_down_at(None)  # no plan: anywhere over the table, as before
    assert "gripper-on table" in {str(f) for f in ev.evaluate(holding)}


def test_table_spots_are_checked():
    with pytest.raises(MmrfError, match="table spot is"):
        StateEvaluator().put_down_at([(0.7, 0.1, 0.0)])
    with pytest.raises(MmrfError, match="finite"):
        StateEvaluator().put_down_at([(float("nan"), 0.1)])

def test_in_region():
    state = scene({"red": (0.50, 0.40, S / 2), "green": (0.7, 0.0, S / 2)}, regions=REGION)
    got = facts(state)
    assert "in red left" in got and "in green left" not in got


def test_block_on_block_inside_region_is_not_in_region():
    state = scene({"red": (0.45, 0.35, S / 2), "green": (0.45, 0.35, 1.5 * S)}, regions=REGION)
    got = facts(state)
    assert "in red left" in got and "in green left" not in got


# -- near misses: just inside and just outside each tolerance --------------------------------

EPS = 1e-4


@pytest.mark.parametrize("inside", [True, False])
def test_near_miss_holding_width(inside: bool):
    grip = (0.4, 0.0, 0.2)
    width = S + TOL.width - EPS if inside else S + TOL.width + EPS
    assert ("holding red" in facts(scene({"red": grip}, gripper=grip, width=width))) is inside


@pytest.mark.parametrize("inside", [True, False])
def test_near_miss_holding_distance(inside: bool):
    d = TOL.grasp_distance - EPS if inside else TOL.grasp_distance + EPS
    state = scene({"red": (0.4, 0.0, 0.2)}, gripper=(0.4, 0.0, 0.2 + d), width=S)
    assert ("holding red" in facts(state)) is inside
    assert ("hand-empty" in facts(state)) is not inside


@pytest.mark.parametrize("inside", [True, False])
def test_near_miss_on_xy(inside: bool):
    d = TOL.stack_xy - EPS if inside else TOL.stack_xy + EPS
    state = scene({"red": (0.5, 0.0, S / 2), "green": (0.5 + d, 0.0, 1.5 * S)})
    assert ("on green red" in facts(state)) is inside


@pytest.mark.parametrize("inside", [True, False])
def test_near_miss_on_z(inside: bool):
    d = TOL.rest_z - EPS if inside else TOL.rest_z + EPS
    state = scene({"red": (0.5, 0.0, S / 2), "green": (0.5, 0.0, 1.5 * S + d)})
    assert ("on green red" in facts(state)) is inside


@pytest.mark.parametrize("inside", [True, False])
def test_near_miss_on_table(inside: bool):
    d = TOL.rest_z - EPS if inside else TOL.rest_z + EPS
    assert ("on-table red" in facts(scene({"red": (0.5, 0.0, S / 2 + d)}))) is inside


@pytest.mark.parametrize("inside", [True, False])
def test_near_miss_in_region_edge(inside: bool):
    edge = 0.45 + 0.1  # right edge of the region in x
    x = edge - EPS if inside else edge + EPS
    assert ("in red left" in facts(scene({"red": (x, 0.35, S / 2)}, regions=REGION))) is inside


@pytest.mark.parametrize("inside", [True, False])
def test_near_miss_gripper_on_xy(inside: bool):
    d = TOL.above_xy - EPS if inside else TOL.above_xy + EPS
    state = scene({"red": (0.5, 0.0, S / 2)}, gripper=(0.5, d, S + 0.1))
    assert ("gripper-on red" in facts(state)) is inside


@pytest.mark.parametrize(
    ("height", "inside"),
    [
        (TOL.approach_min + EPS, True),
        (TOL.approach_min - EPS, False),
        (TOL.approach_max - EPS, True),
        (TOL.approach_max + EPS, False),
    ],
)
def test_near_miss_gripper_on_height(height: float, inside: bool):
    state = scene({"red": (0.5, 0.0, S / 2)}, gripper=(0.5, 0.0, S + height))
    assert ("gripper-on red" in facts(state)) is inside


# -- API ---------------------------------------------------------------------------------


def test_holds_checks_names_and_arity():
    state = scene({"red": (0.5, 0.0, S / 2)}, regions=REGION)
    assert EV.holds(state, Fact("OnTable", ("red",)))
    assert not EV.holds(state, Fact("gripper-on", ("table",)))
    assert not EV.holds(state, Fact("in", ("red", "left")))
    with pytest.raises(UnknownNameError, match="did you mean 'red'"):
        EV.holds(state, Fact("on-table", ("rde",)))
    with pytest.raises(UnknownNameError, match=r"valid: .*on-table"):
        EV.holds(state, Fact("under", ("red",)))
    with pytest.raises(MmrfError, match="takes 2 argument"):
        EV.holds(state, Fact("on", ("red",)))


def test_goal_reached_uses_canonical_names():
    state = scene({"red": (0.5, 0.0, S / 2), "green": (0.5, 0.0, 1.5 * S)})
    logic = EV.evaluate(state)
    assert goal_reached([Fact("on", ("green", "red")), Fact("on_table", ("red",))], logic)
    assert not goal_reached([Fact("on", ("red", "green"))], logic)


def test_tolerances_are_checked():
    with pytest.raises(MmrfError, match="width must be > 0"):
        Tolerances(width=0.0)
    with pytest.raises(MmrfError, match="approach_min"):
        Tolerances(approach_min=0.5, approach_max=0.2)


def test_normalize_predicate_spellings():
    assert normalize_predicate("HandEmpty") == "hand-empty"
    assert normalize_predicate("gripper_on") == "gripper-on"
    assert normalize_predicate("clear") == "clear"
    assert set(PREDICATE_SIGNATURES) == {
        "holding",
        "hand-empty",
        "gripper-on",
        "on",
        "in",
        "on-table",
    }


def test_evaluate_subset_of_predicates():
    state = scene({"red": (0.5, 0.0, S / 2), "green": (0.5, 0.0, 1.5 * S)})
    assert {str(f) for f in EV.evaluate(state, ["on"])} == {"on green red"}


# -- laws --------------------------------------------------------------------------------


@settings(max_examples=60, deadline=None)
@given(
    st.lists(
        st.tuples(
            st.floats(0.2, 0.8), st.floats(-0.4, 0.4), st.sampled_from([S / 2, 1.5 * S, 0.3])
        ),
        min_size=1,
        max_size=8,
    ),
    st.tuples(st.floats(0.2, 0.8), st.floats(-0.4, 0.4), st.floats(0.0, 0.6)),
    st.floats(0.0, 0.08),
)
def test_vectorized_rules_match_pairwise_definition(blocks, grip, width):
    """The vectorized evaluation equals the paper's one-combination-at-a-time traversal."""
    names = {f"b{i}": p for i, p in enumerate(blocks)}
    state = scene(names, gripper=grip, width=width)
    got = EV.evaluate(state)
    pos, g = state.positions, np.asarray(grip)
    held = [
        abs(width - S) < TOL.width and np.linalg.norm(pos[i] - g) < TOL.grasp_distance
        for i in range(len(pos))
    ]
    expected = {Fact("hand-empty")} if not any(held) else set()
    for i, a in enumerate(state.blocks):
        if held[i]:
            expected.add(Fact("holding", (a,)))
        elif abs(pos[i, 2] - S / 2) < TOL.rest_z:
            expected.add(Fact("on-table", (a,)))
        h = g[2] - (pos[i, 2] + S / 2)
        if (
            not held[i]
            and np.linalg.norm(pos[i, :2] - g[:2]) < TOL.above_xy
            and TOL.approach_min <= h <= TOL.approach_max
        ):
            expected.add(Fact("gripper-on", (a,)))
        for j, b in enumerate(state.blocks):
            if i != j and not held[i]:
                dxy = np.linalg.norm(pos[i, :2] - pos[j, :2])
                if dxy < TOL.stack_xy and abs(pos[i, 2] - pos[j, 2] - S) < TOL.rest_z:
                    expected.add(Fact("on", (a, b)))
    clear_below = all(held[i] or np.linalg.norm(pos[i, :2] - g[:2]) >= S for i in range(len(pos)))
    if clear_below and TOL.approach_min <= g[2] <= TOL.approach_max:
        expected.add(Fact("gripper-on", ("table",)))
    assert got == expected
    # hand-empty and holding exclude each other
    assert (Fact("hand-empty") in got) != any(f.predicate == "holding" for f in got)


def test_a_block_off_the_table_or_through_it_is_lost_unless_held():
    from mmrf_cli.components.state_evaluator import lost_block
    from mmrf_cli.core.subtask import Grasp, PlanState
    from mmrf_cli.scenario import Table

    table = Table(size=(1.0, 1.0), center=(0.5, 0.0))
    up = (0.0, 0.0, 0.0, 1.0)
    on_it = PlanState({"a": ((0.5, 0.0, 0.025), up), "b": ((0.6, 0.1, 0.025), up)}, (0.0,) * 7)
    assert lost_block(table, on_it) == ""
    off = on_it.moved("a", ((-0.2, 0.0, -0.3), up))
    assert lost_block(table, off).startswith("a left the table")
    assert lost_block(table, on_it.moved("b", ((0.6, 0.1, -0.2), up))).startswith("b left")
    held = PlanState(off.poses, off.q, Grasp("a", (0.0, 0.0, 0.0), up))
    assert lost_block(table, held) == ""  # carried beyond the edge: still in the gripper
