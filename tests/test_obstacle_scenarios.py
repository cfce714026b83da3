"""The obstacle scenarios: walls that block the straight lines, and a person's arm crossing the
robot's path; checked independently of the planner (fine re-checks, the physics' contacts)."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import SCENARIOS

from mmrf_cli.components.execution_result import ControllerStatus
from mmrf_cli.components.robot_controller import RobotController
from mmrf_cli.components.scenario_plan import plan_scenario
from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.episode import Episode
from mmrf_cli.motion.path_sampling import interpolate
from mmrf_cli.scenario import Clock
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.sim.start import settled_start
from mmrf_cli.sim.world import World

FINE = 0.001  # [rad], five times finer than the planner checks


def touches(pw: PlanningWorld, q: np.ndarray, held, obstacle: str) -> bool:
    return any(c.b == obstacle for c in pw.collisions(q, held))


def test_every_planned_and_executed_path_keeps_clear_of_the_wall():
    scenario = load_scenario(SCENARIOS / "stack_wall_none.yaml")
    planned = plan_scenario(scenario)
    assert planned.result, planned.result.reason
    plan = planned.result.plan
    # true size, no clearance: what the physics has
    with PlanningWorld(scenario, obstacle_clearance=0.0) as pw:
        hold = next(st for st in plan if str(st) == "move_hold green red")
        ends = np.array([hold.start.q, hold.end.q])
        assert any(touches(pw, q, hold.start.held, "wall") for q in interpolate(ends, 0.01))
        for st in plan:
            for seg in st.motion.segments:
                for q in interpolate(np.asarray(seg.path), FINE):
                    assert not touches(pw, q, seg.held, "wall"), f"{st} touches the wall"
        executed = []
        with World(scenario, seed=planned.seed) as world, RobotController(world) as controller:
            settled_start(world)
            for st in plan:
                controller.start(st)
                while controller.step() is ControllerStatus.RUNNING:
                    world.step()
                    executed.append(world.q)
                assert controller.result, controller.result.reason
            assert world.obstacle_contacts == ()
        for q in executed[::4]:
            assert not touches(pw, q, None, "wall")


@pytest.mark.parametrize("framework", ["mmrf", "mmrf-stop", "rlds", "rc"])
@pytest.mark.parametrize("name", ["cross_move", "cross_place"])
def test_an_arm_crossing_the_path_stops_the_robot_short_or_is_gone_around_and_the_run_ends(
    name, framework
):
    """Every framework stops short of the crossing arm; MMRF may go around it instead (a
    transit), but it must do one or the other."""
    scenario = load_scenario(SCENARIOS / f"{name}.yaml")
    result = Episode(scenario, framework=framework, clock=ThinkingClock(Clock.MODEL)).run()
    assert result.success, result.failure_reason
    assert result.obstacle_contacts == 0
    assert result.guard_stops + result.detours >= 1
    assert result.detours == 0 or framework == "mmrf"
    obstacle = scenario.obstacles[0].name
    stops = [e for e in result.events if f"stopped short of the obstacle {obstacle}" in e.detail]
    assert len(stops) == result.guard_stops


def test_a_place_stopped_for_a_hand_coming_over_its_block_waits_for_it_rather_than_start_again():
    """The hand comes as the place starts: every framework is stopped once. RLDS starts again
    into the hand and is stopped again; MMRF sees it coming on its measured velocity and
    waits, the arm still, until the hand has gone, and is not later for it."""
    scenario = load_scenario(SCENARIOS / "cross_place.yaml")
    runs = {
        fw: Episode(scenario, framework=fw, clock=ThinkingClock(Clock.MODEL)).run()
        for fw in ("rlds", "mmrf")
    }
    for result in runs.values():
        assert result.success, result.failure_reason
        assert result.obstacle_contacts == 0
    assert runs["rlds"].guard_stops >= 2
    assert runs["mmrf"].guard_stops == 1
    assert any("place green red waits: the obstacle hand" in e.detail for e in runs["mmrf"].events)
    assert runs["mmrf"].completion_time <= runs["rlds"].completion_time


@pytest.mark.parametrize("height", [0.26, 0.30, 0.35])
def test_cyan_is_carried_over_a_tall_box_and_put_down_beside_it(height: float) -> None:
    from dataclasses import replace

    scenario = load_scenario(SCENARIOS / "tall_box.yaml")
    box = scenario.obstacles[0]
    taller = replace(box, size=(*box.size[:2], height), position=(*box.position[:2], height / 2))
    planned = plan_scenario(replace(scenario, obstacles=(taller,)))
    assert planned.result, planned.result.reason
    # Every planned configuration keeps clear of the box at its true size.
    with PlanningWorld(replace(scenario, obstacles=(taller,)), obstacle_clearance=0.0) as pw:
        for st in planned.result.plan:
            for seg in st.motion.segments:
                for q in interpolate(np.asarray(seg.path), 0.005):
                    assert not touches(pw, q, seg.held, box.name), f"{st} touches the box"


def test_obstacles_at_any_pose_are_planned_around_and_never_touched() -> None:
    scenario = load_scenario(SCENARIOS / "turned_obstacles.yaml")
    kinds = {o.shape.value for o in scenario.obstacles}
    assert kinds == {"box", "cylinder", "sphere"}
    assert sum(o.orientation is not None for o in scenario.obstacles) == 3
    result = Episode(scenario, framework="mmrf", clock=ThinkingClock(Clock.MODEL)).run()
    assert result.success, result.failure_reason
    assert result.obstacle_contacts == 0
