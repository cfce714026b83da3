"""Tests of mmrf_cli.motion.motion_planner: straight lines, OMPL searches around towers, dense
validity, held blocks, statuses, shortening, still_valid, every registered planner, seeding."""

from __future__ import annotations

import itertools
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from conftest import SCENARIOS
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from mmrf_cli.core.geometry import top_down_orientation
from mmrf_cli.core.panda import HOME_Q, Q_UPPER
from mmrf_cli.core.path import path_length
from mmrf_cli.core.subtask import Grasp
from mmrf_cli.errors import MmrfError, UnknownNameError
from mmrf_cli.motion.motion_planner import MotionPlanner, MotionStatus
from mmrf_cli.motion.path_sampling import interpolate, refinement_order
from mmrf_cli.motion.planners import PLANNERS
from mmrf_cli.scenario import COLORS, Block, Scenario
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.sim.planning_world import PlanningWorld

FINE = 0.005  # [rad] joint step of the re-checks: four times finer than the search's
UPRIGHT = (0.0, 0.0, 0.0, 1.0)

#: Red and green with a tower of six cubes (0.3 m) between them; "spare" waits aside.
TOWER = Scenario(
    name="tower",
    domain=Path("blocks.pddl"),
    blocks=(
        Block("red", color=COLORS["red"], position=(0.5, -0.2)),
        Block("green", color=COLORS["green"], position=(0.5, 0.2)),
        Block("t0", position=(0.5, 0.0)),
        *(Block(f"t{i}", on=f"t{i - 1}") for i in range(1, 6)),
        Block("spare", position=(0.3, -0.4)),
    ),
)

#: Cubes (size, centre) making a cabinet on the table: its roof has a 0.19 m slot the hand
#: passes through but the 0.25 m crate cannot, and its walls and lips close it elsewhere.
CABINET = {
    "side_l": (0.5, (0.55, 0.415, 0.25)),
    "side_r": (0.5, (0.55, -0.415, 0.25)),
    "far": (0.4, (0.91, 0.0, 0.2)),
    "near": (0.3, (0.24, 0.0, 0.15)),
    **{f"lip_l{k}": (0.07, (0.425 + 0.07 * k, 0.13, 0.315)) for k in range(5)},
    **{f"lip_r{k}": (0.07, (0.425 + 0.07 * k, -0.13, 0.315)) for k in range(5)},
}
#: The crate hangs 0.1 m below the grasp target, clear of the arm's links.
CRATE = Grasp("crate", (0.0, 0.0, 0.1), UPRIGHT)


@pytest.fixture(scope="module")
def stack() -> PlanningWorld:
    with PlanningWorld(load_scenario(SCENARIOS / "stack_none.yaml")) as world:
        yield world


@pytest.fixture(scope="module")
def tower() -> PlanningWorld:
    with PlanningWorld(TOWER) as world:
        yield world


@pytest.fixture(scope="module")
def cabinet() -> PlanningWorld:
    blocks = [Block("crate", size=0.25, position=(0.0, 0.6))]
    blocks += [Block(n, size=s, position=(-0.1, -0.7)) for n, (s, _) in CABINET.items()]
    with PlanningWorld(Scenario("cabinet", Path("blocks.pddl"), blocks=tuple(blocks))) as world:
        for name, (_, centre) in CABINET.items():
            world.set_block_pose(name, centre, UPRIGHT)
        yield world


def _ik(pw: PlanningWorld, position: tuple[float, float, float], yaw: float = 0.0) -> np.ndarray:
    res = pw.kinematics.ik(position, top_down_orientation(yaw), HOME_Q)
    assert res, position
    return res.q


def _above(pw: PlanningWorld, block: str, height: float = 0.1) -> np.ndarray:
    """Grasp-target configuration ``height`` above a block's top, pointing down."""
    (x, y, z), _ = pw.block_pose(block)
    return _ik(pw, (x, y, z + 0.025 + height))


def _free(pw: PlanningWorld, path: np.ndarray, held: Grasp | None = None) -> bool:
    """Re-check, independently of the planner's own code, every FINE rad along ``path``."""
    return all(pw.check_motion(a, b, held, resolution=FINE) for a, b in itertools.pairwise(path))


# ----- straight lines ----------------------------------------------------------------------
def test_the_straight_line_is_used_when_free(stack: PlanningWorld) -> None:
    mp = MotionPlanner(stack)
    goals = [_above(stack, b) for b in ("red", "green", "blue", "yellow")]
    for start, goal in [(HOME_Q, g) for g in goals] + [(goals[0], goals[1])]:
        res = mp.plan(start, goal)
        assert res and res.straight_line and res.planner == "rrtconnect"
        np.testing.assert_allclose(res.path, [start, goal])
        assert res.length == pytest.approx(np.linalg.norm(goal - start)) == res.length_raw
        # The line is checked every 0.005 rad: about max|goal - start| / 0.005 checks.
        assert res.checks >= np.abs(goal - start).max() / 0.005
        assert _free(stack, res.path)


def test_a_query_to_where_the_arm_is_gives_a_standing_path(stack: PlanningWorld) -> None:
    res = MotionPlanner(stack).plan(HOME_Q, HOME_Q)
    assert res and res.straight_line and res.length == 0.0 and res.path.shape == (2, 7)


# ----- searches ----------------------------------------------------------------------------
# The compiled search's raw paths are tauter (0.5 rad steps, against OMPL's 2.6 rad range), so
# shortening gains less on them.
@pytest.mark.parametrize(("planner", "gain"), [("rrtconnect", 0.7), ("omplrrtconnect", 0.6)])
def test_rrtconnect_goes_around_a_tower(tower: PlanningWorld, planner: str, gain: float) -> None:
    start, goal = _above(tower, "red"), _above(tower, "green")
    assert not tower.check_motion(start, goal)  # the tower stands in the way
    results = [
        MotionPlanner(tower, seed=s).plan(start, goal, planner=planner) for s in range(20)
    ]
    assert sum(bool(r) for r in results) >= 19
    for res in (r for r in results if r):
        assert not res.straight_line and res.detail == "Exact solution"
        np.testing.assert_allclose(res.path[[0, -1]], [start, goal])
        assert _free(tower, res.path)
        assert res.length == pytest.approx(path_length(res.path))
        assert res.length <= res.length_raw + 1e-9
    # Shortening matters: the raw searches wander far more than the shortened paths.
    raw = np.median([r.length_raw for r in results])
    assert np.median([r.length for r in results]) < gain * raw


def test_a_raw_query_returns_the_searched_path_as_found(tower: PlanningWorld) -> None:
    """shorten=False: the path around the tower as RRT-Connect found it (length = length_raw),
    longer than the rope-shortened one of the same seed, and both free at 0.005 rad."""
    start, goal = _above(tower, "red"), _above(tower, "green")
    raw = MotionPlanner(tower, seed=3).plan(start, goal, shorten=False)
    short = MotionPlanner(tower, seed=3).plan(start, goal)
    assert raw and short and not raw.straight_line
    np.testing.assert_allclose(raw.path[[0, -1]], [start, goal])
    assert raw.length == pytest.approx(raw.length_raw) == pytest.approx(path_length(raw.path))
    assert raw.length_raw == pytest.approx(short.length_raw)  # the same search
    assert raw.length > short.length
    assert _free(tower, raw.path) and _free(tower, short.path)
    # Where the straight line is free, it stays the straight line.
    a, b = _above(tower, "red"), _above(tower, "spare")
    line = MotionPlanner(tower).plan(a, b, shorten=False)
    assert line.straight_line
    np.testing.assert_allclose(line.path, [a, b])


def test_returned_paths_are_free_when_rechecked_finely(tower: PlanningWorld) -> None:
    """Random top-down poses among the tower and cubes, a third of them carrying a cube: no
    returned path collides at any configuration of a 0.005 rad re-check, although the first
    search checks only every 0.02 rad."""
    rng = np.random.default_rng(7)
    mp = MotionPlanner(tower, seed=7)
    searched = 0
    for k in range(45):
        held = Grasp.centered("red") if k % 3 == 0 else None
        qs = []
        while len(qs) < 2:
            x, y, z = rng.uniform((0.3, -0.35, 0.05), (0.7, 0.35, 0.4))
            ik = tower.kinematics.ik((x, y, z), top_down_orientation(rng.uniform(-1.5, 1.5)))
            if ik and tower.check(ik.q, held):
                qs.append(ik.q)
        res = mp.plan(qs[0], qs[1], held=held)
        assert res, res
        searched += not res.straight_line
        assert _free(tower, res.path, held), k
    assert searched >= 8  # enough of them went around something


def test_a_held_block_is_carried_around_the_tower(tower: PlanningWorld) -> None:
    held = Grasp.centered("red")
    start, goal = _above(tower, "red", 0.05), _above(tower, "green", 0.05)
    assert not tower.check_motion(start, goal, held)
    res = MotionPlanner(tower, seed=1).plan(start, goal, held=held)
    assert res and not res.straight_line
    assert _free(tower, res.path, held)


def test_the_held_block_collides_too(cabinet: PlanningWorld) -> None:
    """The hand slips out of the cabinet's slot; holding the crate, it cannot: no path, and
    reported after about the budget."""
    inside = _ik(cabinet, (0.55, 0.0, 0.245), yaw=math.pi / 2)
    outside = _ik(cabinet, (0.1, -0.5, 0.45))
    mp = MotionPlanner(cabinet, seed=0)
    free = mp.plan(inside, outside)
    assert free and _free(cabinet, free.path)
    assert cabinet.check(inside, CRATE) and cabinet.check(outside, CRATE)
    trapped = mp.plan(inside, outside, held=CRATE, budget=1.0)
    assert trapped.status is MotionStatus.NO_PATH and trapped.path is None
    assert math.isnan(trapped.length) and trapped.detail == "Timeout"
    assert 1.0 <= trapped.time < 2.0


def test_a_colliding_start_or_goal_has_its_own_status(tower: PlanningWorld) -> None:
    in_tower = _ik(tower, (0.5, 0.0, 0.15))
    assert not tower.check(in_tower)
    ok = _above(tower, "red")
    mp = MotionPlanner(tower)
    start = mp.plan(in_tower, ok)
    goal = mp.plan(ok, in_tower)
    assert start.status is MotionStatus.START_INVALID and goal.status is MotionStatus.GOAL_INVALID
    assert start.path is None and goal.path is None and not start
    assert start.checks == 1 and goal.checks == 2
    # Touching an allowed block is no collision.
    allowed = mp.plan(in_tower, ok, allowed=[f"t{i}" for i in range(6)])
    assert allowed.status is not MotionStatus.START_INVALID


# ----- shortening and re-validation --------------------------------------------------------
def test_shortening_never_lengthens_and_keeps_paths_free(tower: PlanningWorld) -> None:
    start, goal = _above(tower, "red"), _above(tower, "green")
    mp = MotionPlanner(tower, seed=2)
    for _ in range(5):
        res = mp.plan(start, goal)
        assert res
        for raw in (res.path, mp.plan(start, goal, planner="kpiece").path):
            short = mp.shorten(raw, budget=0.05)
            assert path_length(short) <= path_length(raw) + 1e-12
            np.testing.assert_allclose(short[[0, -1]], raw[[0, -1]])
            assert _free(tower, short)


def test_shortening_straightens_a_detour_in_free_space(stack: PlanningWorld) -> None:
    a, b = _above(stack, "red"), _above(stack, "green")
    detour = np.array([a, HOME_Q + np.array([0.8, 0.3, 0, 0, 0, 0, 0]), b])
    assert MotionPlanner(stack).still_valid(detour)
    short = MotionPlanner(stack).shorten(detour)
    assert path_length(short) < 0.8 * path_length(detour) and _free(stack, short)
    line = np.array([a, b])
    np.testing.assert_array_equal(MotionPlanner(stack).shorten(line), line)


def test_still_valid_notices_a_block_moved_onto_the_path(tower: PlanningWorld) -> None:
    start, goal = _above(tower, "red", 0.05), _above(tower, "green", 0.05)
    mp = MotionPlanner(tower, seed=0)
    path = mp.plan(start, goal).path
    assert mp.still_valid(path)
    # Put the spare cube where the gripper passes halfway along the path.
    mid = interpolate(path, 0.01)[len(interpolate(path, 0.01)) // 2]
    pos, _ = tower.kinematics.fk(mid)
    home = tower.block_pose("spare")
    try:
        tower.set_block_pose("spare", pos, UPRIGHT)
        assert not mp.still_valid(path)
        assert mp.still_valid(path, allowed=["spare"])
    finally:
        tower.set_block_pose("spare", *home)
    assert mp.still_valid(path)


# ----- planners and seeds ------------------------------------------------------------------
@pytest.mark.slow
@pytest.mark.parametrize("planner", sorted(PLANNERS))
def test_every_planner_solves_an_easy_problem(tower: PlanningWorld, planner: str) -> None:
    """From home up to a pose above the table, a cube floating where the straight line's
    gripper passes halfway (the anytime planners spend the whole budget)."""
    goal = _ik(tower, (0.4, 0.35, 0.4))
    line = interpolate(np.array([HOME_Q, goal]), 0.01)
    spare = tower.block_pose("spare")
    try:
        tower.set_block_pose("spare", tower.kinematics.fk(line[len(line) // 2])[0], UPRIGHT)
        assert not tower.check_motion(HOME_Q, goal)
        res = MotionPlanner(tower, seed=0).plan(HOME_Q, goal, planner=planner, budget=1.0)
        assert res, res.detail
        assert res.planner == planner and not res.straight_line and _free(tower, res.path)
        assert res.time < 1.0 + 1.0
    finally:
        tower.set_block_pose("spare", *spare)


def test_the_same_seed_repeats_and_another_seed_differs(tower: PlanningWorld) -> None:
    start, goal = _above(tower, "red"), _above(tower, "green")
    first, again = (MotionPlanner(tower, seed=3) for _ in range(2))
    path = first.plan(start, goal).path
    np.testing.assert_array_equal(again.plan(start, goal).path, path)
    # The second query of a planner draws other numbers than its first, another seed too.
    assert not np.array_equal(first.plan(start, goal).path, path)
    assert not np.array_equal(MotionPlanner(tower, seed=4).plan(start, goal).path, path)


def test_registry_names_are_plain_and_the_classes_exist() -> None:
    from ompl import geometric as og

    for name, spec in PLANNERS.items():
        assert re.fullmatch(r"[a-z]+", name)
        assert hasattr(og, spec.ompl_class), spec


def test_importing_motion_leaves_ompl_unloaded() -> None:
    code = "import sys, mmrf_cli.motion.motion_planner; print('ompl' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


# ----- bad input ---------------------------------------------------------------------------
def test_bad_arguments_are_refused_with_a_clear_message(stack: PlanningWorld) -> None:
    mp = MotionPlanner(stack)
    with pytest.raises(MmrfError, match="q_start must have 7 joint angles"):
        mp.plan(HOME_Q[:6], HOME_Q)
    above = Q_UPPER + 0.1
    with pytest.raises(MmrfError, match=r"q_goal joint 1 = 2\.9973 rad is outside its limits"):
        mp.plan(HOME_Q, above)
    with pytest.raises(UnknownNameError, match=r"unknown planner 'rrt-connect'.*rrtconnect"):
        mp.plan(HOME_Q, HOME_Q, planner="rrt-connect")
    with pytest.raises(MmrfError, match="budget must be > 0 s"):
        mp.plan(HOME_Q, HOME_Q, budget=0)
    with pytest.raises(UnknownNameError, match="unknown block 'purple'"):
        mp.plan(HOME_Q, HOME_Q, held=Grasp.centered("purple"))
    with pytest.raises(MmrfError, match="finite"):
        mp.plan(np.full(7, np.nan), HOME_Q)
    with pytest.raises(MmrfError, match=r"\(K, 7\)"):
        mp.still_valid(np.zeros((1, 7)))
    with pytest.raises(MmrfError, match="resolution must be > 0"):
        MotionPlanner(stack, resolution=0)


# ----- helpers -----------------------------------------------------------------------------
@settings(max_examples=50, deadline=None)
@given(
    arrays(np.float64, st.tuples(st.integers(1, 5), st.just(7)), elements=st.floats(-3, 3)),
    st.floats(0.001, 0.5),
)
def test_interpolate_steps_at_most_the_resolution_through_every_waypoint(
    path: np.ndarray, resolution: float
) -> None:
    dense = interpolate(path, resolution)
    assert np.all(np.abs(np.diff(dense, axis=0)) <= resolution * (1 + 1e-9))
    # Every waypoint appears, in order, and the ends are exact.
    np.testing.assert_array_equal(dense[0], path[0])
    at = 0
    for w in path[1:]:
        at += 1 + int(np.flatnonzero(np.all(dense[at + 1 :] == w, axis=1))[0])
    assert at == len(dense) - 1
    assert path_length(dense) == pytest.approx(path_length(path), rel=1e-9, abs=1e-9)


def test_refinement_order_is_a_coarse_to_fine_permutation() -> None:
    order = refinement_order(9)
    assert order.tolist() == [0, 8, 4, 2, 6, 1, 3, 5, 7]
    assert sorted(refinement_order(1000).tolist()) == list(range(1000))
    assert refinement_order(0).tolist() == []
