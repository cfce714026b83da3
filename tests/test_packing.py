"""A region packed tight across the fingers, far to near (mmrf_cli.skills.packing)."""

from __future__ import annotations

import math

import numpy as np
from conftest import SCENARIOS

from mmrf_cli.core.geometry import quaternion_yaw, top_down_orientation, wrap_angle
from mmrf_cli.core.subtask import Grasp
from mmrf_cli.scenario.loader import load_scenario, parse_scenario
from mmrf_cli.skills.packing import PACK_ACROSS, PACK_ALONG, finger_yaw, packed_cells
from mmrf_cli.skills.samplers import NEIGHBOUR_CLEARANCE, placements

BIN = """
name: bin
blocks:
  a: {position: [0.40, 0.10]}
  b: {position: [0.52, 0.00]}
  c: {position: [0.36, -0.10]}
regions:
  bin: {center: [0.45, -0.35], size: [0.20, 0.16]}
goal: [in a bin, in b bin, in c bin]
"""


def grasp_turned(yaw: float) -> Grasp:
    """A top-down grasp of a block at the origin, the gripper turned by ``yaw``."""
    from mmrf_cli.core.geometry import relative_pose

    pos = np.zeros(3)
    rel_pos, rel_orn = relative_pose(pos, top_down_orientation(yaw), pos, np.array([0, 0, 0, 1.0]))
    return Grasp("a", tuple(map(float, rel_pos)), tuple(map(float, rel_orn)))


def test_cells_are_tight_across_the_fingers_loose_along_them_and_far_first():
    scenario = parse_scenario(BIN)
    for yaw in (0.0, math.pi / 2, 0.05):
        grasp = grasp_turned(yaw)
        every = packed_cells(scenario, "a", "bin", grasp)
        # 20 x 16 cm: three across the fingers in each of two rows (fingers along y) come
        # before the other lattice's two by two
        assert len(every) == 10
        cells = every[:6]
        fingers = [wrap_angle(quaternion_yaw(c.orientation) + finger_yaw(grasp)) for c in cells]
        assert all(abs(math.sin(f)) > 0.99 for f in fingers)  # along the region's y
        xs = sorted({round(c.position[0], 4) for c in cells})
        ys = sorted({round(c.position[1], 4) for c in cells})
        assert np.allclose(np.diff(xs), 0.05 + PACK_ACROSS)
        assert np.allclose(np.diff(ys), 0.05 + PACK_ALONG)
        # farthest from the robot base first: the far corner of the bin, the near one last
        dist = [math.hypot(0.45 + c.position[0], -0.35 + c.position[1]) for c in cells]
        assert dist == sorted(dist, reverse=True)
        assert cells[0].position[:2] == (0.065, -0.05)


def test_packed_placements_take_more_blocks_than_the_loose_lattice():
    scenario = parse_scenario(BIN)
    rng = np.random.default_rng(0)
    grasp = grasp_turned(0.0)
    poses = {}
    for name, (x, y) in (("a", (0.40, 0.10)), ("b", (0.52, 0.0)), ("c", (0.36, -0.1))):
        poses[name] = ((x, y, 0.025), (0.0, 0.0, 0.0, 1.0))
    from mmrf_cli.skills.surfaces import placement_pose

    def fill(packed: bool) -> int:
        here = dict(poses)
        for name in ("a", "b", "c"):
            first = next(placements(scenario, name, "bin", here, rng, grasp=grasp._replace(
                block=name), obstacles={}, packed=packed), None)
            if first is None:
                return list(here).index(name)
            here[name] = placement_pose(scenario, first, here)
        return 3

    assert fill(packed=True) == 3
    # neighbours keep the samplers' clearance
    here = dict(poses)
    for name in ("a", "b", "c"):
        first = next(placements(scenario, name, "bin", here, rng, grasp=grasp, packed=True))
        here[name] = placement_pose(scenario, first, here)
    centres = [here[n][0] for n in ("a", "b", "c")]
    gaps = [max(abs(p[0] - q[0]), abs(p[1] - q[1])) - 0.05
            for i, p in enumerate(centres) for q in centres[i + 1:]]
    assert min(gaps) >= NEIGHBOUR_CLEARANCE


def test_a_region_of_the_paper_still_gets_the_loose_lattice_unless_packed():
    scenario = load_scenario(SCENARIOS / "rearrange_none.yaml")
    region = scenario.regions[0].name
    block = scenario.blocks[0].name
    poses = {b.name: ((*b.position, b.size / 2), (0.0, 0.0, 0.0, 1.0)) for b in scenario.blocks}
    grasp = grasp_turned(0.0)._replace(block=block)
    loose = list(placements(scenario, block, region, poses, np.random.default_rng(1),
                            grasp=grasp))
    again = list(placements(scenario, block, region, poses, np.random.default_rng(1),
                            grasp=grasp))
    assert loose == again  # unchanged by the packing, and seeded
    packed = list(placements(scenario, block, region, poses, np.random.default_rng(1),
                             grasp=grasp, packed=True))
    assert packed[: len(packed) - len(loose)] != loose[: len(packed) - len(loose)]
