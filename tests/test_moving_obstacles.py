"""The loop's rules for people moving about: the still arm's look-out measures a moving
obstacle's velocity, MMRF's verdicts see it where that takes it, and that is what lets MMRF
go on while a hand is still leaving."""

from __future__ import annotations

import pytest
from conftest import SCENARIOS

from mmrf_cli.components.robot_controller import RobotController
from mmrf_cli.loop import moving_obstacles
from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.episode import Episode
from mmrf_cli.scenario import Action, ActionKind, Clock
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.sim.world import World


def test_the_look_out_predicts_a_moving_obstacle_on_its_velocity_and_forgets_it_when_old():
    scenario = load_scenario(SCENARIOS / "cross_place.yaml")  # the hand at x = 0.84
    with World(scenario, seed=0) as world, RobotController(world) as controller:
        assert controller.obstacles_ahead(1.0) == {}  # nothing measured yet
        world.apply(Action(ActionKind.MOVE, "hand", path=((0.54, -0.20, 0.095),), speed=0.2))
        for _ in range(4):  # the look-out, while the arm holds still
            world.step(12)
            controller.look_out(lambda: None)
        x_now = world.obstacle_pose("hand")[0][0]
        ahead = controller.obstacles_ahead(1.0)
        assert set(ahead) == {"hand"}
        assert ahead["hand"][0][0] == pytest.approx(x_now - 0.2, abs=0.02)  # 0.2 m/s, -x
        world.step(240)  # a second without a look: the measurement says nothing of now
        assert controller.obstacles_ahead(1.0) == {}


def test_a_hand_leaving_where_the_next_subtask_goes_does_not_hold_mmrf(monkeypatch):
    """toward_hand: the hand stands over the tower, then rises and leaves. Verdicts on where
    it will be a second on let the carry start while it leaves; on where it is, MMRF waits
    until it has gone."""
    scenario = load_scenario(SCENARIOS / "moving" / "toward_hand.yaml")

    def run():
        return Episode(scenario, framework="mmrf", clock=ThinkingClock(Clock.MODEL)).run()

    ahead = run()
    monkeypatch.setattr(moving_obstacles, "PREDICTION", 0.0)
    now = run()
    for result in (ahead, now):
        assert result.success and result.obstacle_contacts == 0
    assert ahead.completion_time <= now.completion_time - 0.3
