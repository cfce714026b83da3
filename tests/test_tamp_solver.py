"""TAMP Solver: real Fast Downward, real OMPL, real pybullet; every plan checked independently."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from conftest import SCENARIOS, STACK_PLAN

from mmrf_cli.components.scenario_plan import plan_scenario
from mmrf_cli.components.state_evaluator import StateEvaluator
from mmrf_cli.components.tamp_solver import TampSolver, TampStatus, start_state
from mmrf_cli.core.geometry import quat_rotate
from mmrf_cli.core.predicates import Fact
from mmrf_cli.core.subtask import SubtaskType
from mmrf_cli.scenario.loader import load_scenario, parse_scenario
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.sim.start import settled_start
from mmrf_cli.sim.world import World
from mmrf_cli.skills.plan_check import check_plan

#: The four problems of the issue: (scenario, apply its start interference first).
PROBLEMS = {
    "stack": ("stack_none", False),
    "stack-obstructed": ("stack_heavy", True),
    "rearrange": ("rearrange_none", False),
    "rearrange-obstructed": ("rearrange_heavy", True),
}


def measured(scenario, seed=0, start_events=False, act=None):
    """(numeric state, logic state) of the scenario's world after it settled."""
    with World(scenario, seed=seed) as world:
        numeric = settled_start(world, start_events=start_events, act=act).numeric
    return numeric, StateEvaluator().evaluate(numeric)


def solve(scenario, numeric, logic, previous=(), seed=0, budget=20.0):
    with PlanningWorld(scenario, seed=seed) as pw:
        pw.set_state(numeric)
        solver = TampSolver(scenario, pw, seed=seed)
        start = start_state(numeric, logic)
        result = solver.solve(start, logic, previous=previous, budget=budget)
        if result:
            # Checked again here, independently, at a finer resolution than the solver uses.
            again = check_plan(
                solver.domain,
                result.plan,
                logic,
                scenario.goal,
                world=pw,
                start=start,
                resolution=0.004,
            )
            assert again, again.problems
    return result


def written(result):
    return [str(st) for st in result.plan]


@pytest.mark.parametrize("name", sorted(PROBLEMS))
def test_each_problem_is_solved_and_checked(name):
    scenario_name, events = PROBLEMS[name]
    scenario = load_scenario(SCENARIOS / f"{scenario_name}.yaml")
    numeric, logic = measured(scenario, start_events=events)
    result = solve(scenario, numeric, logic)
    assert result.status is TampStatus.SOLVED, result.reason
    assert result.check is not None and result.check
    for st in result.plan:
        assert st.motion is not None and st.end is not None
        assert st.pre and st.eff
    # The plan's last end state satisfies the goal geometrically.
    final = result.plan[-1].end
    for fact in scenario.goal:
        if fact.predicate == "on":
            top, bottom = (np.array(final.poses[b][0]) for b in fact.args)
            assert np.linalg.norm(top[:2] - bottom[:2]) < 0.01
            assert abs(top[2] - bottom[2] - 0.05) < 0.003
        elif fact.predicate == "in":
            (x, y, _), _ = final.poses[fact.args[0]]
            assert scenario.region(fact.args[1]).contains(x, y)


def test_stack_plan_is_the_paper_plan():
    scenario = load_scenario(SCENARIOS / "stack_none.yaml")
    numeric, logic = measured(scenario)
    result = solve(scenario, numeric, logic)
    assert written(result) == STACK_PLAN
    place = result.plan[3]
    assert place.pre == {Fact("holding", ("green",)), Fact("gripper-on", ("red",))}
    assert Fact("on", ("green", "red")) in place.eff


def test_heavy_stack_moves_the_unrelated_block_first():
    scenario = load_scenario(SCENARIOS / "stack_heavy.yaml")
    numeric, logic = measured(scenario, start_events=True)
    assert Fact("on", ("yellow", "red")) in logic
    steps = written(solve(scenario, numeric, logic))
    assert "pick yellow" in steps
    assert steps.index("pick yellow") < steps.index("place green red")


def test_a_block_found_in_the_way_feeds_back_into_the_search():
    """yellow lies on red, off-centre: too far off for the State Evaluator's ``on``, so the logic
    state does not say it is in the way; the placement sampler finds it, and the next search
    moves it first."""
    scenario = load_scenario(SCENARIOS / "stack_none.yaml")

    def lean(world):
        (x, y, z), _ = world.block_pose("red")
        world.set_block_pose("yellow", (x + 0.023, y, z + 0.0505), (0, 0, 0, 1))
        world.run(0.3)

    numeric, logic = measured(scenario, act=lean)
    assert not any(f.predicate == "on" for f in logic)
    assert numeric.position("yellow")[2] > 0.07  # still lying on red
    result = solve(scenario, numeric, logic)
    assert result.status is TampStatus.SOLVED, result.reason
    assert Fact("obstructs", ("yellow", "red")) in result.solver_facts
    assert result.searches == 2
    steps = written(result)
    assert steps.index("pick yellow") < steps.index("place green red")


def test_a_block_knocked_onto_its_side_is_built_on_as_the_upright_cube_it_is():
    scenario = load_scenario(SCENARIOS / "stack_none.yaml")

    def tip(world):
        (x, y, z), _ = world.block_pose("red")
        world.set_block_pose("red", (x, y, z + 0.001), (np.sqrt(0.5), 0.0, 0.0, np.sqrt(0.5)))
        world.run(0.3)

    numeric, logic = measured(scenario, act=tip)
    assert abs(quat_rotate(numeric.orientations[numeric.index("red")], [0, 0, 1])[2]) < 0.01
    result = solve(scenario, numeric, logic)  # checked again inside, at a fine resolution
    assert result.status is TampStatus.SOLVED, result.reason
    assert "place green red" in written(result)


def test_warm_start_after_a_slight_displacement_reuses_bindings():
    scenario = load_scenario(SCENARIOS / "stack_none.yaml")
    numeric, logic = measured(scenario)
    cold = solve(scenario, numeric, logic)
    assert cold and cold.searches == 1

    def push(world):
        (x, y, z), orn = world.block_pose("blue")
        world.set_block_pose("blue", (x + 0.03, y - 0.02, z), orn)
        world.run(0.2)

    numeric2, logic2 = measured(scenario, act=push)
    assert logic2 == logic  # a slight interference: the logic state is unchanged
    warm = solve(scenario, numeric2, logic2, previous=cold.plan)
    assert warm.status is TampStatus.SOLVED, warm.reason
    assert warm.searches == 0  # the previous skeleton still reaches the goal
    assert written(warm) == written(cold)
    assert warm.reused_params >= 3  # grasps and placements are object-centric
    assert warm.reused_motions >= 1  # the first motion, to green, did not change
    # The pick of blue follows blue to where it was pushed.
    pick_blue = next(st for st in warm.plan if str(st) == "pick blue")
    carried = np.array(pick_blue.end.poses["blue"][0])
    assert carried[0] == pytest.approx(numeric2.position("blue")[0], abs=0.005)


UNREACHABLE = """
name: crowded
blocks:
  red:   {size: 0.05, color: red,   position: [0.45, -0.20]}
  green: {size: 0.05, color: green, position: [0.55, -0.20]}
regions:
  small: {center: [0.45, 0.30], size: [0.07, 0.07]}
goal:
  - in red small
  - in green small
"""


def test_a_region_too_small_for_the_goal_is_proved_infeasible_at_once():
    scenario = parse_scenario(UNREACHABLE)
    numeric, logic = measured(scenario)
    result = solve(scenario, numeric, logic, budget=15.0)
    assert result.status is TampStatus.INFEASIBLE
    assert result.reason.startswith("proved: region small holds at most 1 of the 2 blocks")
    assert result.searches == 0 and result.time < 1.0


FAR = """
name: far
blocks:
  red:   {size: 0.05, color: red,   position: [0.45, -0.20]}
  green: {size: 0.05, color: green, position: [0.45, 0.10]}
  blue:  {size: 0.05, color: blue,  position: [0.93, 0.30]}
regions:
  beyond: {center: [0.90, -0.45], size: [0.12, 0.12]}
goal: [%s]
"""


@pytest.mark.parametrize(
    ("goal", "proof"),
    [
        ("in red beyond", "region beyond holds at most 0 of the 1 block the goal"),
        ("on blue red", "block blue stands 0.98 m from the robot base"),
        ("on red blue", "on red blue: blue stands 0.98 m from the robot base"),
    ],
)
def test_what_lies_beyond_the_arms_reach_from_above_is_proved_infeasible(goal, proof):
    scenario = parse_scenario(FAR % goal)
    numeric, logic = measured(scenario)
    result = solve(scenario, numeric, logic)
    assert result.status is TampStatus.INFEASIBLE
    assert proof in result.reason


def test_a_search_that_gives_up_says_so_with_what_it_tried_and_the_closest_failure():
    result = solve_stress("repro_bin", backtracks=0)
    assert result.status is TampStatus.NO_PLAN  # not proved: the geometry is not all tried
    assert result.reason.startswith("gave up after 1 symbolic search, ")
    assert "0 steps back" in result.reason
    assert "closest: subtask 11 of 12 (move_hold c bin) infeasible at motion level" in (
        result.reason)


def test_contradictory_goal_is_unreachable_at_symbolic_level():
    scenario = load_scenario(SCENARIOS / "stack_none.yaml")
    numeric, logic = measured(scenario)
    with PlanningWorld(scenario) as pw:
        pw.set_state(numeric)
        solver = TampSolver(scenario, pw)
        goal = (Fact("on", ("green", "red")), Fact("on", ("blue", "red")))
        result = solver.solve(start_state(numeric, logic), logic, goal)
    assert result.status is TampStatus.UNREACHABLE
    assert "symbolic level" in result.reason


def test_plan_scenario_reports_start_events_and_seed():
    scenario = load_scenario(SCENARIOS / "stack_heavy.yaml")
    made = plan_scenario(scenario, seed=3, start_events=True)
    assert made.seed == 3 and made.events == ("put yellow on red",)
    assert made.result


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(PROBLEMS))
def test_success_rate_over_twenty_seeds(name):
    scenario_name, events = PROBLEMS[name]
    scenario = load_scenario(SCENARIOS / f"{scenario_name}.yaml")
    failures = []
    for seed in range(20):
        numeric, logic = measured(scenario, seed=seed, start_events=events)
        result = solve(scenario, numeric, logic, seed=seed)
        if not result:
            failures.append((seed, result.reason))
        else:
            types = [st.type for st in result.plan]
            assert types.count(SubtaskType.PICK) == types.count(SubtaskType.PLACE)
    assert not failures, failures


def test_a_measured_state_is_planned_from_as_the_robot_and_cubes_can_be():
    from dataclasses import replace

    from mmrf_cli.core.geometry import quat_rotate
    from mmrf_cli.core.panda import Q_UPPER

    scenario = load_scenario(SCENARIOS / "stack_none.yaml")
    numeric, logic = measured(scenario)
    q = numeric.q.copy()
    q[2] = Q_UPPER[2] + 1e-4  # a joint pushed a hair past its limit
    tipped = numeric.orientations.copy()
    tipped[0] = [np.sqrt(0.5), 0.0, 0.0, np.sqrt(0.5)]  # the first block on its side
    start = start_state(replace(numeric, q=q, orientations=tipped), logic)
    assert start.q[2] == Q_UPPER[2]
    orn = np.array(start.poses[numeric.blocks[0]][1])
    assert quat_rotate(orn, np.array([0.0, 0.0, 1.0]))[2] == pytest.approx(1.0)


# -- geometry that does not give up: backtracking over earlier choices -----------------------

STRESS = Path(__file__).parent / "data" / "stress"


def solve_stress(name, seed=0, backtracks=None):
    """The TAMP solve of ``tests/data/stress/NAME.yaml``, plan checked again (as ``solve``);
    ``backtracks`` limits the binder's steps back to earlier choices."""
    scenario = load_scenario(STRESS / f"{name}.yaml")
    numeric, logic = measured(scenario, seed)
    with PlanningWorld(scenario, seed=seed) as pw:
        pw.set_state(numeric)
        solver = TampSolver(scenario, pw, seed=seed)
        if backtracks is not None:
            solver.binder.backtracks = backtracks
        start = start_state(numeric, logic)
        result = solver.solve(start, logic)
        if result:
            again = check_plan(solver.domain, result.plan, logic, scenario.goal, world=pw,
                               start=start, resolution=0.004)
            assert again, again.problems
    return result


def test_three_blocks_go_into_the_bin_behind_the_wall_once_earlier_placements_are_revisited():
    # The reproducer: the first two placements took the bin's far side, loosely, and
    # left the third only spots the arm cannot reach over the wall.
    refused = solve_stress("repro_bin", backtracks=0)
    assert refused.status is TampStatus.NO_PLAN
    assert "move_hold c bin" in refused.reason
    result = solve_stress("repro_bin")
    assert result, result.reason
    assert [str(st) for st in result.plan if st.type is SubtaskType.PLACE] == [
        "place a bin", "place b bin", "place c bin"]


def test_a_block_the_tower_would_grow_past_is_moved_aside_before_it_is_built(monkeypatch):
    # b3 stands 12 cm from the tower's base and 7.5 cm from b4: once b1 is on b0, every grasp
    # of b3 meets the tower or b4.
    from mmrf_cli.components import tamp_solver

    monkeypatch.setattr(tamp_solver, "built_in_the_way", lambda *args: None)
    assert not solve_stress("crowd_boxed")
    monkeypatch.undo()
    result = solve_stress("crowd_boxed")
    assert result, result.reason
    assert Fact("obstructs", ("b3", "b0")) in result.solver_facts
    steps = [" ".join((st.action, *st.args)) for st in result.plan]
    assert steps.index("pick b3") < steps.index("place b1 b0")
    assert steps[-1] == "place b4 b3"


def test_a_descent_blocked_from_where_the_gripper_hovers_is_approached_afresh():
    # The gripper hovers over b5 with its fingers toward b0, 8 cm away: no descent from there
    # misses b0. A fresh approach turned a quarter does; moving b0 aside is not needed.
    from mmrf_cli.core.subtask import Grasp, PlanState
    from mmrf_cli.skills.skill import APPROACH

    scenario = load_scenario(STRESS / "hover.yaml")
    numeric, logic = measured(scenario)
    toward_b0 = Grasp("b5", (0.0, 0.0, 0.0), (-np.sqrt(0.5), np.sqrt(0.5), 0.0, 0.0))
    with PlanningWorld(scenario) as pw:
        pw.set_state(numeric)
        solver = TampSolver(scenario, pw)
        start = start_state(numeric, logic)
        q, why = solver.skills.ik_above(start.poses["b5"], toward_b0, APPROACH, start.q)
        assert q is not None, why
        hovering = PlanState(start.poses, tuple(map(float, q)), None, start.obstacles)
        over_b5 = logic | {Fact("gripper-on", ("b5",))}
        result = solver.solve(hovering, over_b5)
        assert result, result.reason
        assert result.left_hover == {Fact("gripper-on", ("b5",))}
        assert [str(st) for st in result.plan[:2]] == ["move_free b5", "pick b5"]
        assert "b0" not in {st.args[0] for st in result.plan}
        again = check_plan(solver.domain, result.plan, over_b5, scenario.goal, world=pw,
                           start=hovering, resolution=0.004)
        assert again, again.problems
