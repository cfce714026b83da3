"""Tests of mmrf_cli.core.snapshot: snapshots are frozen, picklable values."""

from __future__ import annotations

import dataclasses
import pickle
from pathlib import Path

import pytest

from mmrf_cli.core.snapshot import Hand, WorldSnapshot
from mmrf_cli.errors import UnknownNameError
from mmrf_cli.scenario import Block, Scenario
from mmrf_cli.sim.world import World

SCENE = Scenario(name="s", domain=Path("blocks.pddl"), blocks=(Block("a", position=(0.5, 0.0)),))


@pytest.fixture(scope="module")
def snap() -> WorldSnapshot:
    with World(SCENE) as world:
        world.add_hand("a", (0.5, 0.0, 0.1), duration=1.0)
        world.step(5)
        return world.snapshot(exact=False)


def test_snapshot_is_frozen_and_complete(snap: WorldSnapshot) -> None:
    with pytest.raises(dataclasses.FrozenInstanceError):
        snap.time = 1.0  # type: ignore[misc]
    assert snap.steps == 5 and snap.time == pytest.approx(5 / 240)
    assert len(snap.joint_positions) == len(snap.joint_velocities) == 9
    assert snap.gripper_width == pytest.approx(sum(snap.joint_positions[7:]))
    assert [o for _, o in snap.hands] == [
        Hand("a", (0.5, 0.0, 0.1), snap.hands[0][1].half_extents, 1.0)
    ]
    assert snap.state_id == -1


def test_snapshot_pickles_and_names_its_blocks(snap: WorldSnapshot) -> None:
    again = pickle.loads(pickle.dumps(snap))
    assert again.block_pose("a") == snap.block_pose("a")
    assert snap.block_pose("a")[0] == pytest.approx((0.5, 0.0, 0.025), abs=1e-4)
    with pytest.raises(UnknownNameError, match="valid: a"):
        snap.block_pose("b")


def test_a_copy_restores_by_value_after_the_original_is_gone() -> None:
    with World(SCENE) as world:
        world.move_to([0.2, -0.5, 0.0, -2.0, 0.0, 1.6, 0.8], 0.3)
        original = world.snapshot()
        copy = pickle.loads(pickle.dumps(original))
        assert original.state_id >= 0 and copy.state_id == -1
        q = world.q
        del original  # frees pybullet's saved state
        world.move_to([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785], 0.3)
        world.restore(copy)
        assert world.q == pytest.approx(q, abs=1e-12)
