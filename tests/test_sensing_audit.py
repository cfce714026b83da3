"""What the camera's errors did to a run (mmrf_cli.loop.sensing_audit): a decision on a stale
estimate is noted as misread, a wait that began on one and ended by itself is counted, and a
camera run's record carries the counts."""

from __future__ import annotations

from dataclasses import replace

import pytest
from conftest import SCENARIOS

from mmrf_cli.components.state_evaluator import StateEvaluator
from mmrf_cli.loop.sensing_audit import SensingAudit
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.scenario.sensing import Sensing, SensingMode
from mmrf_cli.sim.world import World

pytest.importorskip("cv2", reason="camera sensing needs opencv-contrib-python-headless")


def _world() -> World:
    base = load_scenario(SCENARIOS / "stack_none.yaml")
    return World(replace(base, sensing=Sensing(mode=SensingMode.CAMERA)), seed=0)


def _decide(audit: SensingAudit, world: World) -> bool:
    measured = world.numeric_state()
    return audit.check(measured, audit.evaluator.evaluate(measured))


def test_a_decision_on_what_the_camera_sees_now_is_not_misread() -> None:
    with _world() as world:
        audit = SensingAudit(world, StateEvaluator())
        assert not _decide(audit, world)
        assert audit.stats()["decisions"] == 1 and audit.stats()["misread_decisions"] == 0


def test_a_block_moved_out_of_sight_makes_the_decisions_misread_until_it_is_seen() -> None:
    with _world() as world:
        audit = SensingAudit(world, StateEvaluator())
        _decide(audit, world)
        size = world.scenario.block("green").size
        world.set_block_pose("green", (2.0, 2.0, size / 2), (0, 0, 0, 1))  # off the camera's view
        assert _decide(audit, world)  # the estimate stays where green was
        audit.wait("planner", True)  # a wait begins on it ...
        audit.replanned()  # ... and a replan ends it: not by itself
        audit.wait("planner", False)
        audit.wait("scheduler", True)
        audit.started()
        audit.failed()
        world.set_block_pose("green", (0.45, 0.1, size / 2), (0, 0, 0, 1))
        world.run(1.2)  # a whole-image search finds it again
        assert not _decide(audit, world)
        audit.wait("scheduler", False)  # this wait ended by itself
        stats = audit.stats()
        assert stats["misread_decisions"] == 1 and stats["decisions"] == 3
        assert stats["replans_on_misread"] == 1 and stats["failures_on_misread"] == 1
        assert stats["subtasks_started_on_misread"] == 1
        assert stats["waits_on_misread"] == 2
        assert stats["waits_on_misread_ended_by_themselves"] == 1
