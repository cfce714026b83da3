"""Robot Controller: real physics executing a real nominal plan (TAMP Solver on stack_none)."""

from __future__ import annotations

from collections.abc import Callable, Iterator

import numpy as np
import pytest
from conftest import SCENARIOS

from mmrf_cli.components.execution_result import ControllerStatus, ExecutionResult
from mmrf_cli.components.robot_controller import RobotController
from mmrf_cli.components.scenario_plan import plan_scenario
from mmrf_cli.components.state_evaluator import StateEvaluator
from mmrf_cli.core.geometry import quaternion_yaw, yaw_quaternion
from mmrf_cli.core.panda import FINGER_OPEN
from mmrf_cli.core.predicates import Fact
from mmrf_cli.core.subtask import Subtask
from mmrf_cli.errors import MmrfError, UnknownNameError
from mmrf_cli.motion.trajectory import for_motion
from mmrf_cli.scenario import Scenario
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.sim.interference import HAND_GAP
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.sim.start import settled_start
from mmrf_cli.sim.world import World

MODES = ("impedance", "position")
OPEN_WIDTH = 2 * FINGER_OPEN


@pytest.fixture(scope="module")
def stack() -> tuple[Scenario, list[Subtask], int]:
    """stack_none, its nominal plan (move_free green, pick green, ..., place blue green) and
    the seed of the world it was planned in."""
    scenario = load_scenario(SCENARIOS / "stack_none.yaml")
    planned = plan_scenario(scenario)
    assert planned.result, planned.result.reason
    assert [str(st) for st in planned.result.plan][:2] == ["move_free green", "pick green"]
    return scenario, list(planned.result.plan), planned.seed


@pytest.fixture
def world(stack) -> Iterator[World]:
    """The physics world the plan was made for, settled as when it was planned."""
    scenario, _, seed = stack
    with World(scenario, seed=seed) as w:
        settled_start(w)
        yield w


def run_until(
    controller: RobotController, world: World, subtask: Subtask, act: Callable[[], None]
) -> ExecutionResult:
    """Executes ``subtask`` step by step, calling ``act()`` before every physics step."""
    controller.start(subtask)
    while controller.step() is ControllerStatus.RUNNING:
        act()
        world.step()
    assert controller.result is not None
    return controller.result


def assert_safe_above(world: World, block: str) -> None:
    """Gripper open, and the grasp point well above the block's top."""
    assert world.gripper_width > OPEN_WIDTH - 0.003
    top = world.block_aabb(block)[1][2]
    assert world.grasp_pose()[0][2] > top + 0.05


@pytest.mark.parametrize("mode", MODES)
def test_a_planned_transit_is_tracked_closely(stack, world, mode):
    _, plan, _ = stack
    transit = plan[0]
    with RobotController(world, mode=mode) as controller:
        result = controller.execute(transit)
    assert result, result.reason
    # Measured: about 1e-4 rad (impedance, wn 40) and 3e-5 rad (position) at speed 0.3.
    assert result.max_error < 2e-3
    assert 0 < result.mean_error <= result.max_error
    assert np.abs(world.q - transit.motion.end).max() < 2e-3
    # The straight joint-space segments were followed, not cut or overshot.
    assert result.path_length == pytest.approx(transit.motion.length, rel=0.02)
    nominal = for_motion(transit.motion, world.scenario.robot.speed)
    assert nominal <= result.duration <= nominal + 0.3
    # Handed back to the world's motors: the arm holds still with no controller in the loop.
    q_end = world.q
    world.step(240)
    assert np.abs(world.q - q_end).max() < 1e-3


def test_a_small_offset_from_the_planned_start_does_not_jerk(stack, world):
    _, plan, _ = stack
    world.move_to(plan[0].motion.start + 0.03, 0.5)
    world.step(60)
    with RobotController(world) as controller:
        result = controller.execute(plan[0])
    assert result, result.reason
    assert result.max_error < 2e-3
    assert np.abs(world.q - plan[0].motion.end).max() < 2e-3


def test_a_start_far_from_the_plan_fails_without_moving(stack, world):
    _, plan, _ = stack
    world.move_to(plan[0].motion.start + 0.3, 1.0)
    world.step(60)
    q_before = world.q
    with RobotController(world) as controller:
        result = controller.execute(plan[0])
    assert result.status is ControllerStatus.FAILED
    assert result.reason.startswith("move_free green: the arm is 0.30 rad from the start")
    assert np.abs(world.q - q_before).max() < 1e-3


@pytest.mark.parametrize("mode", MODES)
def test_the_whole_nominal_plan_builds_the_tower(stack, world, mode):
    _, plan, _ = stack
    with RobotController(world, mode=mode) as controller:
        for subtask in plan:
            result = controller.execute(subtask)
            assert result, result.reason
            assert result.max_error < 5e-3, result
    red, green, blue = (np.array(world.block_pose(b)[0]) for b in ("red", "green", "blue"))
    for top, bottom in ((green, red), (blue, green)):
        assert np.linalg.norm(top[:2] - bottom[:2]) < 0.01
        assert abs(top[2] - bottom[2] - 0.05) < 0.003
    logic = StateEvaluator().evaluate(world.numeric_state())
    assert Fact("on", ("green", "red")) in logic
    assert Fact("on", ("blue", "green")) in logic
    assert Fact("hand-empty") in logic


def test_the_pick_follows_a_block_moved_after_planning(stack, world):
    _, plan, _ = stack
    with RobotController(world) as controller:
        assert controller.execute(plan[0])
        (x, y, z), _ = world.block_pose("green")
        world.set_block_pose("green", (x + 0.012, y - 0.016, z), yaw_quaternion(0.2))
        world.run(0.2)
        moved = np.array(world.block_pose("green")[0])
        pick = controller.execute(plan[1])
        assert pick, pick.reason
        logic = StateEvaluator().evaluate(world.numeric_state())
        assert Fact("holding", ("green",)) in logic
        # Grasped where the block is now, centred between the fingers, not where it was.
        grip = world.grasp_pose()[0]
        assert np.linalg.norm(np.array(world.block_pose("green")[0]) - grip) < 0.005
        assert pick.path_length > plan[1].motion.length
        for subtask in plan[2:4]:
            result = controller.execute(subtask)
            assert result, result.reason
    green, red = (np.array(world.block_pose(b)[0]) for b in ("green", "red"))
    assert np.linalg.norm(green[:2] - red[:2]) < 0.01
    assert np.linalg.norm(moved[:2] - red[:2]) > 0.1


def test_a_block_moved_too_far_is_not_chased(stack, world):
    _, plan, _ = stack
    with RobotController(world) as controller:
        assert controller.execute(plan[0])
        (x, y, z), orn = world.block_pose("green")
        world.set_block_pose("green", (x + 0.1, y, z), orn)
        world.run(0.2)
        q_above = world.q
        result = controller.execute(plan[1])
    assert result.status is ControllerStatus.FAILED
    assert result.reason.startswith("pick green: green is 10.0 cm from where it was planned")
    assert np.abs(world.q - q_above).max() < 1e-3


def test_a_hand_over_the_block_fails_the_pick_and_the_retry_succeeds(stack, world):
    _, plan, _ = stack
    with RobotController(world) as controller:
        assert controller.execute(plan[0])
        (x, y, _), _ = world.block_pose("green")
        top = world.block_aabb("green")[1][2]
        world.add_hand("green", (x, y, top + HAND_GAP + world.hand_half_extents[2]), 3.0)
        failed = controller.execute(plan[1])
        assert failed.status is ControllerStatus.FAILED
        assert failed.reason.startswith("pick green: the arm is blocked on the way down")
        assert not controller.busy
        assert_safe_above(world, "green")
        assert np.abs(world.q - plan[1].motion.start).max() < 2e-3
        while world.hands:
            world.step()
        retry = controller.execute(plan[1])
    assert retry, retry.reason
    assert Fact("holding", ("green",)) in StateEvaluator().evaluate(world.numeric_state())


def test_a_hand_in_the_way_of_a_transit_stops_the_arm(stack, world):
    _, plan, _ = stack
    transit = plan[0]
    with PlanningWorld(world.scenario) as pw:
        middle = pw.kinematics.fk(transit.motion.segments[0].path.mean(axis=0))[0]
    world.add_hand("green", middle, 5.0)
    with RobotController(world) as controller:
        result = controller.execute(transit)
        assert result.status is ControllerStatus.FAILED
        assert result.reason.startswith("move_free green: the arm is blocked on its way")
        # Held still where it stopped, not pushing on through the hand.
        q_stop = world.q
        world.step(240)
    assert np.abs(world.q - q_stop).max() < 5e-3
    assert np.abs(q_stop - transit.motion.end).max() > 0.1


@pytest.mark.parametrize("mode", MODES)
def test_a_block_taken_away_before_the_fingers_close_is_detected(stack, world, mode):
    _, plan, _ = stack
    with RobotController(world, mode=mode) as controller:
        assert controller.execute(plan[0])
        (x, y, z), orn = world.block_pose("green")

        def snatch() -> None:
            if controller.phase == "close" and world.block_pose("green")[0][1] < y + 0.1:
                world.set_block_pose("green", (x, y + 0.2, z), orn)

        result = run_until(controller, world, plan[1], snatch)
    assert result.status is ControllerStatus.FAILED
    assert result.reason.startswith("pick green: gripper closed on nothing (width ")
    assert_safe_above(world, "green")
    assert np.abs(world.q - plan[1].motion.start).max() < 2e-3


def test_a_block_slipping_out_while_carried_is_detected(stack, world):
    _, plan, _ = stack
    with RobotController(world) as controller:
        for subtask in plan[:2]:
            assert controller.execute(subtask)
        start = world.steps

        def drop() -> None:
            if world.steps == start + 100:
                world.set_block_pose("green", (0.3, 0.3, 0.0255), (0.0, 0.0, 0.0, 1.0))

        result = run_until(controller, world, plan[2], drop)
    assert result.status is ControllerStatus.FAILED
    assert result.reason.startswith("move_hold green red: green slipped out of the gripper")
    assert world.gripper_width > OPEN_WIDTH - 0.003


def test_a_block_that_does_not_stay_where_it_was_placed_is_detected(stack, world):
    _, plan, _ = stack
    with RobotController(world) as controller:
        for subtask in plan[:3]:
            assert controller.execute(subtask)
        pushed = []

        def push() -> None:
            if controller.phase == "retreat" and not pushed:
                (x, y, z), orn = world.block_pose("green")
                world.set_block_pose("green", (x + 0.08, y, z), orn)
                pushed.append(True)

        result = run_until(controller, world, plan[3], push)
    assert result.status is ControllerStatus.FAILED
    assert result.reason.startswith("place green red: green came to rest")
    assert result.reason.endswith("from its placement on red")


def test_no_new_subtask_starts_while_one_runs(stack, world):
    _, plan, _ = stack
    with RobotController(world) as controller:
        controller.start(plan[0])
        for _ in range(10):
            assert controller.step() is ControllerStatus.RUNNING
            world.step()
        with pytest.raises(MmrfError, match="executing move_free green and never switches"):
            controller.start(plan[1])
        assert controller.busy and str(controller.subtask) == "move_free green"
        while controller.step() is ControllerStatus.RUNNING:
            world.step()
        assert controller.result is not None and controller.result
        assert not controller.busy
        assert controller.execute(plan[1])


def test_misuse_is_refused_with_a_clear_message(stack, world):
    _, plan, _ = stack
    with pytest.raises(UnknownNameError, match=r"unknown control mode 'torque'.*impedance"):
        RobotController(world, mode="torque")
    with pytest.raises(MmrfError, match=r"speed must be in \(0, 1\]"):
        RobotController(world, speed=1.5)
    with RobotController(world) as controller:
        with pytest.raises(MmrfError, match="call start"):
            controller.step()
        with pytest.raises(MmrfError, match="no subtask is running"):
            controller.abort("stop")
        with pytest.raises(MmrfError, match="pick green: no motion to execute"):
            controller.start(Subtask(plan[1].type, plan[1].args, plan[1].action))


def test_a_subtask_past_its_time_limit_is_aborted(stack, world):
    _, plan, _ = stack
    with RobotController(world) as controller:
        result = controller.execute(plan[0], max_time=0.5)
        assert result.status is ControllerStatus.FAILED
        assert result.reason == "move_free green: did not finish within 0.5 s"
        assert result.duration == pytest.approx(0.5, abs=world.time_step)
        assert not controller.busy
        q_stop = world.q
        world.step(120)
    assert np.abs(world.q - q_stop).max() < 2e-3


def test_impedance_control_outlasts_a_snapshot_restore_mid_motion(stack, world):
    """A restore re-sends the world's stale position targets; the next step() must switch
    them off again, or they fight the torques for the rest of the motion."""
    _, plan, _ = stack
    with RobotController(world, mode="impedance") as controller:
        controller.start(plan[0])
        restore_at = world.steps + 200
        while True:
            if world.steps == restore_at:
                world.restore(world.snapshot())
            if controller.step() is not ControllerStatus.RUNNING:
                break
            world.step()
        result = controller.result
    assert result is not None and result, result
    assert result.max_error < 2e-3


def test_same_world_same_execution(stack, world):
    """Deterministic: executing from a restored snapshot repeats the execution exactly."""
    _, plan, _ = stack
    with RobotController(world) as controller:
        assert controller.execute(plan[0])
        snap = world.snapshot()
        first = controller.execute(plan[1])
        q_first = world.q
        world.restore(snap)
        second = controller.execute(plan[1])
    assert first == second
    assert np.array_equal(world.q, q_first)


def test_a_turned_block_is_grasped_by_its_nearest_faces(stack, world):
    """Turned by 80 deg, a cube is gripped by the face pair 10 deg from the planned grasp."""
    _, plan, _ = stack
    with RobotController(world) as controller:
        assert controller.execute(plan[0])
        (x, y, z), orn = world.block_pose("green")
        world.set_block_pose("green", (x, y, z), yaw_quaternion(quaternion_yaw(orn) + 1.4))
        world.run(0.2)
        at_grasp = []

        def watch() -> None:
            if controller.phase == "close" and not at_grasp:
                at_grasp.append(world.q)

        result = run_until(controller, world, plan[1], watch)
    assert result, result.reason
    q_planned = plan[1].motion.segments[0].path[-1]
    wrist_turn = abs(at_grasp[0][6] - q_planned[6])
    assert 0.1 < wrist_turn < 0.25
