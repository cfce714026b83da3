"""The still arm out of the way of an obstacle coming at it (mmrf_cli.skills.evasion): a
threat is an obstacle that comes nearer, the retreat is free of the scene and of where the
obstacle will be, and in a run a forearm sweeping at the stopped arm never touches it."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import REPO_ROOT

from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.episode import Episode
from mmrf_cli.scenario import Action, ActionKind, Clock
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.sim.world import World
from mmrf_cli.skills.evasion import HORIZON, Evasion
from mmrf_cli.skills.guard import ObstacleGuard

SWEEP = REPO_ROOT / "scenarios" / "moving" / "sweep.yaml"


def _look(world: World, evasion: Evasion, steps: int = 12) -> None:
    evasion.moving()
    world.step(steps)
    evasion.moving()


@pytest.fixture(scope="module")
def scenario():
    return load_scenario(SWEEP)


def test_an_obstacle_coming_at_the_arm_is_a_threat_and_one_going_away_is_not(scenario):
    with World(scenario, seed=0) as world, ObstacleGuard(world) as guard:
        evasion = Evasion(world, guard.checker)
        q = world.q
        hand = world.grasp_pose()[0]
        assert evasion.threat(q, None) is None  # nothing moves
        # the forearm set off toward the hand from 0.45 m away along y
        world.apply(Action(ActionKind.MOVE, "arm", path=((hand[0], hand[1] + 0.05, hand[2]),),
                           speed=0.5), settle=0)
        _look(world, evasion)
        assert evasion.track.moving[0]
        assert evasion.threat(q, None) == "arm"
        retreat = evasion.way_out(q, None, "arm")
        assert retreat is not None and retreat.duration < HORIZON
        # its end stays clear of the obstacle over a whole horizon after it gets there
        assert not evasion._meets(retreat.path[-1], None, retreat.duration,
                                  retreat.duration + HORIZON)
        with PlanningWorld(scenario) as pw:
            for s in np.linspace(0, 1, 20):
                assert pw.check(retreat.path[0] + (retreat.path[1] - retreat.path[0]) * s)
        # now sent back where it came from: moving away, it is no threat
        world.apply(Action(ActionKind.MOVE, "arm", path=(scenario.obstacle("arm").position,),
                           speed=0.5), settle=0)
        _look(world, evasion, 24)
        assert evasion.track.moving[0] and evasion.threat(q, None) is None


def test_a_still_arm_is_no_threat_to_itself_without_obstacles():
    plain = load_scenario(REPO_ROOT / "scenarios" / "stack_none.yaml")
    with World(plain, seed=0) as world, ObstacleGuard(world) as guard:
        evasion = Evasion(world, guard.checker)
        assert not evasion.moving() and evasion.threat(world.q, None) is None


@pytest.mark.parametrize("framework", ["rlds", "mmrf-stop"])
def test_a_forearm_sweeping_at_the_stopped_arm_meets_a_retreat_not_the_arm(scenario, framework):
    """The guard stops the carried block short of the forearm, which keeps coming: the arm
    moves out of its way, and the run goes on to its goal without a contact (MMRF itself
    takes a detour instead: ``tests/test_detour.py``)."""
    clock = ThinkingClock(Clock.MODEL, scenario.compute_scale)
    result = Episode(scenario, framework=framework, seed=0, clock=clock).run()
    assert result.success, result.failure_reason
    assert result.obstacle_contacts == 0
    assert result.guard_stops >= 1 and result.retreats >= 1
    assert any(e.detail.startswith("retreat from the obstacle arm") for e in result.events)


def test_without_the_retreat_the_sweeping_forearm_touches_the_stopped_arm(scenario, monkeypatch):
    """The same run with the look-out switched off: the forearm meets the arm the guard
    stopped, and each contact is an event of the record, at its time."""
    from mmrf_cli.components.robot_controller import RobotController

    monkeypatch.setattr(RobotController, "look_out", lambda self, held: None)
    clock = ThinkingClock(Clock.MODEL, scenario.compute_scale)
    result = Episode(scenario, framework="rlds", seed=0, clock=clock).run()
    touched = [e for e in result.events if e.detail.startswith("contact: robot link")]
    assert result.obstacle_contacts >= 1 and len(touched) == result.obstacle_contacts
    assert result.retreats == 0 and all("the obstacle arm" in e.detail for e in touched)
