"""What the loop knows of the obstacles between decisions (mmrf_cli.loop.obstacle_watch): an
obstacle is about while it stands away from its start or is measured moving, and a velocity
measured long ago says nothing of now."""

from __future__ import annotations

from conftest import REPO_ROOT

from mmrf_cli.loop.obstacle_watch import ObstacleWatch
from mmrf_cli.scenario import Action, ActionKind
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.sim.world import World

SWEEP = REPO_ROOT / "scenarios" / "moving" / "sweep.yaml"


def test_an_obstacle_is_about_while_measured_moving_and_not_on_a_stale_velocity():
    scenario = load_scenario(SWEEP)
    arm = scenario.obstacle("arm")
    at_rest = {"arm": (arm.position, tuple(arm.quaternion))}
    with World(scenario, seed=0) as world:
        watch = ObstacleWatch(world, tolerance=0.01)
        watch.measure()
        assert watch.about(at_rest) == ()
        world.apply(Action(ActionKind.MOVE, "arm", path=((0.55, -0.62, 0.20),), speed=0.5),
                    settle=0)
        world.step(12)
        watch.measure()
        assert watch.track.moving[0] and watch.about(at_rest) == ("arm",)
        assert watch.moved_from(at_rest) == ("arm",)
        # measured moving, then not looked at for a second: that velocity is no news of now
        world.step(240)
        assert watch.about(at_rest) == ()
        # looked at again (twice: motion shows between measurements), it moves still
        watch.measure()
        world.step(12)
        watch.measure()
        assert watch.about(at_rest) == ("arm",)
