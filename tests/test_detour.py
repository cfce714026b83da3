"""Re-routing while the arm moves (mmrf_cli.skills.detour): a transit the guard would stop
takes a detour around where a moving obstacle goes, reaches its own goal, and never touches
the obstacle; without re-routing (or with no detour in time) it stops as before."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from conftest import REPO_ROOT

from mmrf_cli.components.execution_result import ControllerStatus
from mmrf_cli.components.robot_controller import RobotController
from mmrf_cli.components.scenario_plan import plan_scenario
from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.episode import Episode
from mmrf_cli.scenario import Action, ActionKind, Clock, Obstacle, Shape
from mmrf_cli.scenario.loader import load_scenario, parse_scenario
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.sim.start import settled_start
from mmrf_cli.sim.world import World

TEXT = """
blocks:
  red:   {position: [0.50, -0.25]}
  green: {position: [0.45, 0.25]}
goal: [on green red]
"""
#: A person's hand (10 cm), parked high above the table until it crosses the arm's path.
HAND = Obstacle("hand", Shape.BOX, (0.10, 0.10, 0.10), (0.30, 0.60, 0.85))
SWEEP = REPO_ROOT / "scenarios" / "moving" / "sweep.yaml"


@pytest.fixture(scope="module")
def planned():
    scenario = replace(parse_scenario(TEXT), obstacles=(HAND,))
    plan = plan_scenario(scenario)
    assert plan.result, plan.result.reason
    transit = plan.result.plan[0]
    assert str(transit) == "move_free green"
    return scenario, transit, plan.seed


def _cross(world: World, path: np.ndarray, at: float, offset: float, speed: float) -> None:
    """Parks the hand ``offset`` [m] to the side of the grasp point's line at the fraction
    ``at`` of the way, at its height, and sends it across that line at ``speed`` [m/s], on
    to 0.5 m beyond it."""
    with PlanningWorld(world.scenario) as pw:
        a, b = (np.asarray(pw.kinematics.fk(q)[0]) for q in (path[0], path[-1]))
    mid = a + at * (b - a)
    d = (b - a)[:2] / np.linalg.norm((b - a)[:2])
    side = np.array([-d[1], d[0], 0.0])
    world.apply(Action(ActionKind.MOVE, "hand", path=(tuple(mid + offset * side),), speed=1.0))
    world.run(2.0)
    world.apply(Action(ActionKind.MOVE, "hand", path=(tuple(mid - 0.5 * side),), speed=speed))


def _run(planned, reroute: bool, at: float, offset: float, speed: float):
    scenario, transit, seed = planned
    path = np.asarray(transit.motion.segments[0].path)
    with World(scenario, seed=seed) as world, RobotController(world, reroute=reroute) as ctl:
        settled_start(world)
        _cross(world, path, at, offset, speed)
        result = ctl.execute(transit)
        return result, ctl.detours, world.obstacle_contacts, np.abs(world.q - path[-1]).max()


def test_a_hand_crossing_the_path_is_gone_around_and_the_transit_reaches_its_goal(planned):
    result, detours, contacts, off_goal = _run(planned, True, 0.5, 0.48, 0.4)
    assert result.status is ControllerStatus.DONE, result.reason
    assert len(detours) >= 1 and detours[0].obstacle == "hand"
    assert contacts == () and off_goal < 1e-3
    assert all(leg.path.shape[1] == 7 for d in detours for leg in d.legs)


def test_without_re_routing_the_same_hand_stops_the_transit(planned):
    result, detours, contacts, _ = _run(planned, False, 0.5, 0.48, 0.4)
    assert result.status is ControllerStatus.FAILED and result.stopped_for == "hand"
    assert detours == () and contacts == ()


def test_a_hand_that_ends_over_the_goal_leaves_no_detour_and_the_arm_stops(planned):
    """The hand comes to rest 3 cm from where the transit ends: no way there is clear, and the
    stop says why."""
    scenario, transit, seed = planned
    path = np.asarray(transit.motion.segments[0].path)
    with World(scenario, seed=seed) as world, RobotController(world, reroute=True) as ctl:
        settled_start(world)
        with PlanningWorld(scenario) as pw:
            x, y, z = pw.kinematics.fk(path[-1])[0]
        u = np.array([x, y]) / np.hypot(x, y)
        world.apply(Action(ActionKind.MOVE, "hand", path=((x + 0.4 * u[0], y + 0.4 * u[1], z),),
                           speed=1.0))
        world.run(2.0)
        world.apply(Action(ActionKind.MOVE, "hand", path=((x + 0.08 * u[0], y + 0.08 * u[1], z),),
                           speed=0.5))
        result = ctl.execute(transit)
        assert world.obstacle_contacts == ()
    assert result.status is ControllerStatus.FAILED and result.stopped_for == "hand"
    assert "no detour (" in result.reason


def test_seeded_crossings_never_touch_and_mostly_detour(planned):
    """Six crossings drawn from seeds 0-5 (where on the path, from how far, how fast): never a
    contact; a detour to the goal or, when none is clear in time, a stop that says so; a
    detour in at least 4 of them."""
    detoured = []
    for seed in range(6):
        rng = np.random.default_rng(seed)
        at, speed = float(rng.uniform(0.4, 0.7)), float(rng.uniform(0.3, 0.5))
        offset = speed * (at * 3.0 - 0.3)  # it reaches the line about when the arm does
        result, detours, contacts, off_goal = _run(planned, True, at, offset, speed)
        assert contacts == (), seed
        if result:
            assert off_goal < 1e-3, seed
        else:
            assert result.stopped_for == "hand" and "no detour" in result.reason, seed
        detoured.append(bool(result) and len(detours) > 0)
    assert sum(detoured) >= 4, detoured


@pytest.fixture(scope="module")
def sweep():
    return load_scenario(SWEEP)


def test_mmrf_goes_around_the_sweeping_forearm_without_a_stop(sweep):
    """The forearm sweeps across the table through the carried block's path: MMRF moves the
    hand out of its way and on behind it, RLDS's rule (mmrf-stop) stops, and then retreats."""
    got = {}
    for framework in ("mmrf", "mmrf-stop"):
        clock = ThinkingClock(Clock.MODEL, sweep.compute_scale)
        got[framework] = Episode(sweep, seed=0, framework=framework, clock=clock).run()
        assert got[framework].success and got[framework].obstacle_contacts == 0, framework
    mmrf, stop = got["mmrf"], got["mmrf-stop"]
    assert mmrf.detours >= 1 and mmrf.guard_stops == 0
    assert any(e.detail.startswith("detour around the obstacle arm") for e in mmrf.events)
    assert any(lane == "detour" for lane, *_ in mmrf.trace["spans"])
    assert stop.detours == 0 and stop.guard_stops >= 1
    assert mmrf.completion_time <= stop.completion_time


def test_a_detour_gives_way_to_a_quicker_one_once_the_arm_it_went_around_stops():
    """cross_move: the forearm slides in and stops short of the robot. The first detour goes
    around where it was heading; once it is measured still, a quicker way around where it
    stands replaces it, and MMRF is done no later than MMRF without re-routing, which stopped
    for it (RLDS, which retreats up and plans afresh from there, is quicker here: see
    docs/results.md)."""
    scenario = load_scenario(REPO_ROOT / "scenarios" / "cross_move.yaml")
    got = {}
    for framework in ("mmrf", "mmrf-stop"):
        clock = ThinkingClock(Clock.MODEL, scenario.compute_scale)
        got[framework] = Episode(scenario, seed=0, framework=framework, clock=clock).run()
        assert got[framework].success and got[framework].obstacle_contacts == 0, framework
    mmrf = got["mmrf"]
    quicker = [e for e in mmrf.events if "a quicker way, the prediction having changed" in e.detail]
    assert len(quicker) == 1 and mmrf.detours >= 2 and mmrf.guard_stops == 0
    assert got["mmrf-stop"].guard_stops >= 1
    assert mmrf.completion_time <= got["mmrf-stop"].completion_time
