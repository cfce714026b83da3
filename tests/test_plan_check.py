"""Tests of mmrf_cli.skills.plan_check: plans checked at the logic level and, in a real planning
world, at the motion level."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from conftest import PDDL_DIR, SCENARIOS

from mmrf_cli.core.geometry import compose_pose, relative_pose, top_down_orientation
from mmrf_cli.core.panda import HOME_Q
from mmrf_cli.core.predicates import Fact
from mmrf_cli.core.subtask import Grasp, GripperCommand, Motion, PlanState, Segment, Subtask
from mmrf_cli.errors import MmrfError
from mmrf_cli.logic.problem import make_problem
from mmrf_cli.logic.subtask_logic import subtask_of, subtasks_of
from mmrf_cli.logic.symbolic import GroundAction, solve
from mmrf_cli.pddl.parser import parse
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.sim.planning_world import HELD_TOLERANCE, PlanningWorld
from mmrf_cli.sim.scene import start_poses
from mmrf_cli.skills.plan_check import check_plan

DOMAIN_TEXT = (PDDL_DIR / "blocks.pddl").read_text()
DOMAIN = parse(DOMAIN_TEXT).domain
STACK = ("red", "green", "blue", "yellow")
START_LOGIC = frozenset(
    {Fact("hand-empty"), *(Fact("on-table", (b,)) for b in STACK)},
)
GOAL = (Fact("on", ("green", "red")),)
DOWN = top_down_orientation(0.0)
LIFT = 0.12  # [m] approach height above a grasp or placement


def act(text: str) -> GroundAction:
    name, *args = text.split()
    return GroundAction(name, tuple(args))


@pytest.fixture(scope="module")
def world() -> PlanningWorld:
    with PlanningWorld(load_scenario(SCENARIOS / "stack_none.yaml"), seed=0) as w:
        yield w


def _ik(world: PlanningWorld, position: tuple[float, float, float], seed: np.ndarray) -> np.ndarray:
    result = world.kinematics.ik(np.array(position), DOWN, seed)
    assert result, position
    return result.q


def _line(world: PlanningWorld, q0: np.ndarray, end: tuple[float, float, float]) -> np.ndarray:
    """(6, 7) waypoints moving the grasp target straight from where q0 has it to ``end``."""
    start = world.kinematics.fk(q0)[0]
    path = [np.asarray(q0, dtype=float)]
    for t in np.linspace(0.0, 1.0, 6)[1:]:
        path.append(_ik(world, tuple(start + t * (np.array(end) - start)), path[-1]))
    return np.array(path)


@pytest.fixture(scope="module")
def stack_plan(world: PlanningWorld) -> tuple[PlanState, tuple[Subtask, ...]]:
    """move_free green, pick green, move_hold green red, place green red: real IK paths."""
    poses = start_poses(world.scenario)
    (gx, gy, gz), _ = poses["green"]
    (rx, ry, rz), _ = poses["red"]
    start = PlanState(poses, tuple(HOME_Q), None)
    above_green = _ik(world, (gx, gy, gz + LIFT), HOME_Q)
    move_free = Motion((Segment(np.array([HOME_Q, above_green])),))
    down = _line(world, above_green, (gx, gy, gz))
    p, o = world.kinematics.fk(down[-1])
    grasp = Grasp("green", *map(tuple, relative_pose(p, o, *map(np.array, poses["green"]))))
    up = _line(world, down[-1], (gx, gy, gz + LIFT))
    pick = Motion(
        (
            Segment(down, None, GripperCommand.CLOSE, "approach"),
            Segment(up, grasp, None, "retreat"),
        )
    )
    top = rz + 0.05 / 2 + 0.05 / 2
    above_red = _ik(world, (rx, ry, top + LIFT), up[-1])
    move_hold = Motion((Segment(np.array([up[-1], above_red]), grasp),))
    lower = _line(world, above_red, (rx, ry, top))
    raise_ = _line(world, lower[-1], (rx, ry, top + LIFT))
    place = Motion(
        (
            Segment(lower, grasp, GripperCommand.OPEN, "approach"),
            Segment(raise_, None, None, "retreat"),
        )
    )
    p, o = world.kinematics.fk(lower[-1])
    placed = compose_pose(p, o, np.array(grasp.position), np.array(grasp.orientation))
    placed_poses = {**poses, "green": tuple(tuple(map(float, v)) for v in placed)}
    ends = [
        PlanState(poses, tuple(above_green), None),
        PlanState(poses, tuple(up[-1]), grasp),
        PlanState(poses, tuple(above_red), grasp),
        PlanState(placed_poses, tuple(raise_[-1]), None),
    ]
    actions = ("move_free green", "pick green", "move_hold green red", "place green red")
    plan = tuple(
        replace(subtask_of(DOMAIN, act(a)), motion=m, end=e)
        for a, m, e in zip(actions, (move_free, pick, move_hold, place), ends, strict=True)
    )
    return start, plan


def _check(world, start, plan, goal=GOAL):
    return check_plan(DOMAIN, plan, START_LOGIC, goal, world=world, start=start)


def test_a_valid_plan_passes_both_levels(world, stack_plan) -> None:
    start, plan = stack_plan
    verdict = _check(world, start, plan)
    assert verdict, verdict.problems
    assert verdict.problems == ()
    assert verdict.motions_checked == 4
    # the replay moved green onto red in the planning world, and put it back afterwards
    assert world.block_pose("green") == start.poses["green"]


def test_a_path_through_a_block_fails_naming_the_subtask(world, stack_plan) -> None:
    start, plan = stack_plan
    (bx, by, bz), _ = world.block_pose("blue")
    hold = plan[2]
    transit = hold.motion.segments[0]
    through_blue = _ik(world, (bx, by, bz + 0.01), transit.path[0])
    detour = np.array([transit.path[0], through_blue, transit.path[-1]])
    bad = replace(hold, motion=Motion((replace(transit, path=detour),)))
    verdict = _check(world, start, (*plan[:2], bad, plan[3]))
    assert not verdict
    assert len(verdict.problems) == 1
    problem = verdict.problems[0]
    assert problem.startswith("subtask 3 (move_hold green red): segment 1 (transit): collides")
    assert "blue" in problem


def test_a_discontinuous_path_fails(world, stack_plan) -> None:
    start, plan = stack_plan
    pick = plan[1]
    approach = pick.motion.segments[0]
    jumped = approach.path.copy()
    jumped[0, 0] += 0.01
    bad = replace(pick, motion=Motion((replace(approach, path=jumped), pick.motion.segments[1])))
    verdict = _check(world, start, (plan[0], bad, *plan[2:]))
    assert not verdict
    assert verdict.problems == (
        "subtask 2 (pick green): segment 1 (approach): starts 0.01 rad away from where the "
        "motion before ends (continuity tolerance 1e-06 rad)",
    )


def test_a_place_may_press_its_block_onto_the_surface_but_a_transit_may_not(
    world, stack_plan
) -> None:
    """1 mm beyond the held block's touching tolerance into red, so only the place's approach,
    whose point is that contact, accepts it."""
    start, plan = stack_plan
    hold, place = plan[2], plan[3]
    (rx, ry, rz), _ = world.block_pose("red")
    above = hold.motion.end
    pressed = _line(world, above, (rx, ry, rz + 0.05 - HELD_TOLERANCE - 0.001))
    back = _line(world, pressed[-1], tuple(world.kinematics.fk(above)[0]))
    grasp = place.motion.segments[0].held
    p, o = world.kinematics.fk(pressed[-1])
    (x, y, _), orn = (
        tuple(map(float, v)) for v in compose_pose(p, o, grasp.position, grasp.orientation)
    )
    # released, it comes to rest on red
    end = replace(place.end.moved("green", ((x, y, rz + 0.05), orn)), q=tuple(back[-1]))
    motion = Motion(
        (
            Segment(pressed, grasp, GripperCommand.OPEN, "approach"),
            Segment(back, None, None, "retreat"),
        )
    )
    verdict = _check(world, start, (*plan[:3], replace(place, motion=motion, end=end)))
    assert verdict, verdict.problems
    as_transit = Motion((replace(motion.segments[0], kind="transit"), motion.segments[1]))
    verdict = _check(world, start, (*plan[:3], replace(place, motion=as_transit, end=end)))
    assert len(verdict.problems) == 1
    assert "segment 1 (transit): collides" in verdict.problems[0]
    assert "held green hits red" in verdict.problems[0]


def test_the_first_segment_must_start_at_the_start_state(world, stack_plan) -> None:
    start, plan = stack_plan
    moved = replace(start, q=tuple(np.asarray(start.q) + 0.02))
    verdict = _check(world, moved, plan)
    assert [p.split(":")[0] for p in verdict.problems] == ["subtask 1 (move_free green)"]
    assert "from where the start state ends" in verdict.problems[0]


def test_subtasks_out_of_order_fail_at_the_first_bad_one() -> None:
    plan = subtasks_of(
        DOMAIN, [act("pick green"), act("move_free green"), act("move_hold green red")]
    )
    verdict = check_plan(DOMAIN, plan, START_LOGIC, GOAL)
    assert not verdict
    assert verdict.problems == (
        "subtask 1 (pick green): L_P not met: gripper-on green false at the start",
    )
    assert verdict.motions_checked == 0


def test_an_unmet_goal_fails(world, stack_plan) -> None:
    start, plan = stack_plan
    verdict = _check(world, start, plan, (*GOAL, Fact("on", ("blue", "green"))))
    assert verdict.problems == ("goal not reached: on blue green false after subtask 4",)


def test_a_place_whose_block_floats_fails(world, stack_plan) -> None:
    start, plan = stack_plan
    place = plan[3]
    (x, y, z), orn = place.end.poses["green"]
    floating = place.end.moved("green", ((x, y, z + 0.01), orn))
    verdict = _check(world, start, (*plan[:3], replace(place, end=floating)))
    assert verdict.problems == (
        "subtask 4 (place green red): end state has green +10.0 mm from resting on red "
        "(tolerance 2 mm)",
    )


def test_a_place_beside_its_surface_fails(world, stack_plan) -> None:
    start, plan = stack_plan
    place = plan[3]
    (x, y, z), orn = place.end.poses["green"]
    beside = place.end.moved("green", ((x + 0.06, y, z), orn))
    verdict = _check(world, start, (*plan[:3], replace(place, end=beside)))
    assert len(verdict.problems) == 1
    assert "not over red" in verdict.problems[0]


def test_a_pick_ending_empty_handed_fails(world, stack_plan) -> None:
    start, plan = stack_plan
    pick = plan[1]
    verdict = _check(
        world, start, (plan[0], replace(pick, end=replace(pick.end, held=None)), *plan[2:])
    )
    assert "subtask 2 (pick green): end state holds nothing, expected green" in verdict.problems
    # what the next subtask carries then disagrees with that end state too
    assert any(p.startswith("subtask 3 (move_hold green red): segment 1") for p in verdict.problems)


def test_recorded_logic_must_match_the_domain() -> None:
    plan = subtasks_of(DOMAIN, [act("move_free green"), act("pick green")])
    wrong = (replace(plan[0], pre=frozenset()), plan[1])
    verdict = check_plan(DOMAIN, wrong, START_LOGIC, ())
    assert len(verdict.problems) == 1
    assert verdict.problems[0].startswith("subtask 1 (move_free green): records L_P {}")


def test_symbolic_only_without_a_world() -> None:
    plan = subtasks_of(
        DOMAIN,
        [
            act("move_free green"),
            act("pick green"),
            act("move_hold green red"),
            act("place green red"),
        ],
    )
    assert check_plan(DOMAIN, plan, START_LOGIC, GOAL)


@pytest.mark.parametrize("drop", range(8))
def test_dropping_any_step_of_an_optimal_plan_is_caught(drop: int) -> None:
    """Fast Downward's plan passes; without any one of its steps it fails there or at the goal."""
    goal = (Fact("on", ("green", "red")), Fact("on", ("blue", "green")))
    problem = make_problem(DOMAIN, STACK, (), START_LOGIC, goal)
    result = solve(DOMAIN_TEXT, problem.to_pddl(), search="optimal", timeout=60)
    plan = subtasks_of(DOMAIN, result.plan)
    assert len(plan) == 8
    assert check_plan(DOMAIN, plan, START_LOGIC, goal)
    verdict = check_plan(DOMAIN, plan[:drop] + plan[drop + 1 :], START_LOGIC, goal)
    assert len(verdict.problems) == 1
    expected = f"subtask {drop + 1} ({plan[drop + 1]})" if drop < 7 else "goal not reached"
    assert verdict.problems[0].startswith(expected)


def test_misuse_is_refused(world, stack_plan) -> None:
    start, plan = stack_plan
    with pytest.raises(MmrfError, match="both a planning world and a start state"):
        check_plan(DOMAIN, plan, START_LOGIC, GOAL, world=world)
    with pytest.raises(MmrfError, match="resolution must be > 0"):
        check_plan(DOMAIN, plan, START_LOGIC, GOAL, world=world, start=start, resolution=0)
