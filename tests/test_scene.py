"""Tests of mmrf_cli.sim.scene: the shared scene construction and the quiet pybullet import."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from mmrf_cli.core.geometry import quaternion_yaw
from mmrf_cli.core.panda import FINGER_JOINTS, FINGER_OPEN, HOME_Q
from mmrf_cli.scenario import Block, Region, Scenario
from mmrf_cli.sim.client import bullet, connect
from mmrf_cli.sim.scene import TABLE_THICKNESS, build_scene, start_poses

SCENE = Scenario(
    name="s",
    domain=Path("blocks.pddl"),
    blocks=(
        Block("a", position=(0.5, 0.0), yaw=0.3),
        Block("b", on="a", size=0.04),
        Block("c", position=(0.3, 0.2), mass=0.3),
    ),
    regions=(Region("r", center=(0.4, -0.3), size=(0.2, 0.1)),),
    layout_jitter=0.01,
)


def _run(code: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, timeout=60
    )


def test_pybullet_imports_without_its_banner() -> None:
    out = _run("from mmrf_cli.sim.scene import bullet; p = bullet(); print(p.DIRECT)")
    assert "build time" not in out.stderr + out.stdout
    assert out.stderr == ""


def test_importing_the_worlds_does_not_load_pybullet() -> None:
    out = _run(
        "import sys, mmrf_cli.sim.world, mmrf_cli.sim.planning_world, mmrf_cli.sim.interference; "
        "print('pybullet' in sys.modules)"
    )
    assert out.stdout.strip() == "False"


def test_start_poses_resolve_stacks_and_jitter_only_the_table_blocks() -> None:
    nominal = start_poses(SCENE)
    assert nominal["a"][0] == (0.5, 0.0, 0.025)
    assert nominal["b"][0] == pytest.approx((0.5, 0.0, 0.07))
    assert quaternion_yaw(nominal["a"][1]) == pytest.approx(0.3)
    jittered = start_poses(SCENE, np.random.default_rng(0))
    da = np.subtract(jittered["a"][0], nominal["a"][0])
    db = np.subtract(jittered["b"][0], nominal["b"][0])
    assert np.any(da != 0) and np.allclose(da, db) and da[2] == 0


def test_physics_scene_has_dynamic_blocks_gear_and_flat_markers() -> None:
    p = bullet()
    cid = connect()
    try:
        bodies = build_scene(cid, SCENE, start_poses(SCENE), planning=False)
        assert p.getDynamicsInfo(bodies.blocks["c"], -1, physicsClientId=cid)[0] == 0.3
        assert bodies.gear is not None and p.getNumConstraints(physicsClientId=cid) == 1
        assert list(bodies.regions) == ["r"]
        lo, hi = p.getAABB(bodies.table, physicsClientId=cid)
        assert hi[2] == pytest.approx(0.0, abs=1e-3) and lo[2] == pytest.approx(
            -TABLE_THICKNESS, abs=1e-3
        )
        q = [s[0] for s in p.getJointStates(bodies.robot, range(7), physicsClientId=cid)]
        assert np.allclose(q, HOME_Q)
        fingers = p.getJointStates(bodies.robot, FINGER_JOINTS, physicsClientId=cid)
        assert [s[0] for s in fingers] == [FINGER_OPEN, FINGER_OPEN]
    finally:
        p.disconnect(cid)


def test_planning_scene_is_static_without_markers() -> None:
    p = bullet()
    cid = connect()
    try:
        bodies = build_scene(cid, SCENE, start_poses(SCENE), planning=True)
        assert all(
            p.getDynamicsInfo(b, -1, physicsClientId=cid)[0] == 0 for b in bodies.blocks.values()
        )
        assert bodies.gear is None and bodies.regions == {}
    finally:
        p.disconnect(cid)
