"""The Robot Controller's guard: it stops the arm on its path short of an obstacle coming into
the way, names it, and never touches it."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from mmrf_cli.components.execution_result import ControllerStatus
from mmrf_cli.components.robot_controller import RobotController
from mmrf_cli.components.scenario_plan import plan_scenario
from mmrf_cli.core.obstacle_track import ObstacleTrack
from mmrf_cli.core.panda import QDDOT_MAX
from mmrf_cli.motion.control_modes import DEFAULT_CONTROL_MODE, make_law
from mmrf_cli.motion.tracker import Halt, Tracker, stop_profile
from mmrf_cli.motion.trajectory import time_parameterize
from mmrf_cli.scenario import Action, ActionKind, Obstacle, Shape
from mmrf_cli.scenario.loader import parse_scenario
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.sim.start import settled_start
from mmrf_cli.sim.world import World
from mmrf_cli.skills.guard import START_HORIZON, STRIDE, ObstacleGuard, would_stop

TEXT = """
blocks:
  red:   {position: [0.50, -0.25]}
  green: {position: [0.45, 0.25]}
goal: [on green red]
"""
#: A person's hand, parked high above the table.
ARM = Obstacle("arm", Shape.BOX, (0.08, 0.08, 0.08), (0.30, 0.60, 0.85))


@pytest.fixture(scope="module")
def planned():
    scenario = replace(parse_scenario(TEXT), obstacles=(ARM,))
    plan = plan_scenario(scenario)
    assert plan.result, plan.result.reason
    return scenario, plan.result.plan, plan.seed


def sweep_in(world: World, path: np.ndarray, speed: float) -> Action:
    """Parks the forearm 40 cm beyond the end of ``path`` (seen from the robot), at its
    height; returns the action sliding it in to 3 cm from that end."""
    with PlanningWorld(world.scenario) as pw:
        x, y, z = pw.kinematics.fk(path[-1])[0]
    ux, uy = np.array([x, y]) / np.hypot(x, y)
    world.apply(Action(ActionKind.MOVE, "arm", path=((x + 0.4 * ux, y + 0.4 * uy, z),), speed=1.0))
    world.run(2.0)
    end = (x + 0.03 * ux, y + 0.03 * uy, z)
    return Action(ActionKind.MOVE, "arm", path=(end,), speed=speed)


@pytest.mark.parametrize("speed", [0.3, 0.8])
def test_an_arm_sliding_into_a_transit_stops_it_short_and_is_never_touched(planned, speed):
    scenario, plan, seed = planned
    transit = plan[0]
    assert str(transit) == "move_free green"
    path = np.asarray(transit.motion.segments[0].path)
    with World(scenario, seed=seed) as world, RobotController(world) as controller:
        settled_start(world)
        world.apply(sweep_in(world, path, speed))
        result = controller.execute(transit)
        world.run(1.0)  # the arm, still, stays clear of the forearm come to rest
        assert world.obstacle_contacts == ()
        _, qd = world.joint_state()
    assert result.status is ControllerStatus.FAILED
    assert result.stopped_for == "arm"
    assert result.reason.startswith("move_free green: stopped short of the obstacle arm on its way")
    assert np.abs(qd[:7]).max() < 1e-2


def test_a_still_scene_lets_the_transit_through_and_checks_each_configuration_once(planned):
    scenario, plan, seed = planned
    with World(scenario, seed=seed) as world, RobotController(world) as controller:
        settled_start(world)
        result = controller.execute(plan[0])
        guard = controller._guard
        assert guard is not None and guard.looks > 0
        steps = result.duration / world.time_step
    assert result, result.reason
    # One check per STRIDE steps of the reference, not one per look and row of the horizon.
    assert guard.checks <= steps / STRIDE + 7


def test_no_guard_without_obstacles(planned):
    scenario, _, seed = planned
    bare = replace(scenario, obstacles=())
    with World(bare, seed=seed) as world, RobotController(world) as controller:
        assert controller._guard is None


def test_a_guard_sees_the_obstacle_through_the_noise_only_when_it_moves(planned):
    scenario, _, seed = planned
    noisy = replace(scenario, sensing=replace(scenario.sensing, position_noise=0.005))
    with World(noisy, seed=seed) as world, ObstacleGuard(world) as guard:

        def measure() -> np.ndarray:
            return guard.track.update(world.time, world.measure_obstacles()[0])

        for _ in range(20):
            measure()
            world.step(12)
            assert not guard.track.velocity.any()  # still: noise is no motion
        world.apply(Action(ActionKind.MOVE, "arm", path=((0.30, 0.0, 0.85),), speed=0.6))
        world.step(12)
        measure()
        world.step(12)
        assert measure()[0, 1] == pytest.approx(-0.6, abs=0.3)


@pytest.mark.parametrize("seed", range(20))
def test_a_stop_stays_on_the_path_within_the_acceleration_limits(seed):
    rng = np.random.default_rng(seed)
    path = np.cumsum(rng.uniform(-0.6, 0.6, (4, 7)), axis=0)
    speed = float(rng.uniform(0.1, 1.0))
    traj = time_parameterize(path, speed)
    t0 = float(rng.uniform(0, traj.duration))
    q, qd, qdd = stop_profile(traj, t0, speed, 1 / 240)
    # (the planned quintic itself meets its limits only to rounding)
    assert np.all(np.abs(qdd) <= speed * QDDOT_MAX * (1 + 1e-3))
    assert np.abs(qd[-1]).max() == 0.0
    # every configuration of the stop is one of the planned trajectory's
    dense = traj.sample_many(np.linspace(0, traj.duration, 20000))[0]
    gaps = [np.abs(dense - row).max(axis=1).min() for row in q]
    assert max(gaps) < 2e-3


class _HaltAt:
    """A look-out that halts the motion at its n-th look (the guard's part in a tracker's
    contract, without an obstacle to stage)."""

    period = 12

    def __init__(self, n: int) -> None:
        self.n, self.looks = n, 0

    def look(self, refs: np.ndarray, k: int, dt: float) -> Halt | None:
        self.looks += 1
        return Halt("hand", 0.3, 0.02) if self.looks == self.n else None


def test_a_motion_faster_than_the_task_stops_within_its_own_limits(planned):
    """A retreat's leg runs at 0.8 of the limits while the task's motions run at 0.3: halted
    at full speed, it brakes within its own limits, in a fraction of a second (within the
    task's, the stop could not be met at all)."""
    scenario, plan, seed = planned
    path = np.asarray(plan[0].motion.segments[0].path)
    with World(scenario, seed=seed) as world:
        settled_start(world)
        tracker = Tracker(world, make_law(DEFAULT_CONTROL_MODE, world), 0.3)
        steps = 0
        run = tracker.follow(np.array([world.q, path[-1]]), watch=_HaltAt(4), speed=0.8)
        try:
            while True:
                next(run)
                world.step()
                steps += 1
        except StopIteration as done:
            out = done.value
        _, qd = world.joint_state()
    assert isinstance(out, Halt) and out.obstacle == "hand"
    assert steps * world.time_step < 1.5 and np.abs(qd[:7]).max() < 1e-2


def _coming(scenario, q: np.ndarray, speed: float, arrive: float) -> ObstacleTrack:
    """A track that has measured the arm, twice, on its way at ``speed`` [m/s] toward the
    grasp point of the arm at ``q`` ((7,) [rad]), there ``arrive`` [s] after the last
    measurement."""
    with PlanningWorld(scenario) as pw:
        end = np.asarray(pw.kinematics.fk(q)[0])
    heading = np.array([end[0], end[1], 0.0]) / np.hypot(end[0], end[1])
    track = ObstacleTrack(("arm",), noise=0.0)
    for t in (0.0, 0.05):
        track.update(t, (end + heading * speed * (arrive + 0.05 - t))[None])
    return track


def test_a_motion_is_not_started_into_an_obstacle_measured_coming_into_its_way(planned):
    scenario, plan, _ = planned
    motion = plan[0].motion
    traj = time_parameterize(np.asarray(motion.segments[0].path), 0.3)
    orientations = np.array([ARM.quaternion])
    arrives = min(traj.duration, START_HORIZON) - 0.2  # within what is looked at
    there = traj.sample(arrives)[0]  # where the arm is then
    with PlanningWorld(scenario, obstacle_clearance=0.0) as checker:

        def stop(track: ObstacleTrack) -> Halt | None:
            return would_stop(checker, track, orientations, motion, 0.3, 1 / 240)

        halt = stop(_coming(scenario, there, 0.4, arrives))
        assert halt is not None and halt.obstacle == "arm"
        assert halt.ahead <= arrives + 0.05
        # The same arm still where it was measured, or going away: nothing to wait for.
        far = _coming(scenario, there, 0.4, arrives).positions
        still = ObstacleTrack(("arm",), noise=0.0)
        still.update(0.0, far)
        still.update(0.05, far)
        assert stop(still) is None
        assert stop(_coming(scenario, there, -0.4, -arrives)) is None
