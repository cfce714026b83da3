"""The clearance check of a straight motion: the answer of checking every step, fewer
evaluations; and the reach bounds it rests on hold."""

from __future__ import annotations

import numpy as np
import pytest

from mmrf_cli.core.panda import Q_LOWER, Q_UPPER
from mmrf_cli.motion.sphere_clearance import reach, segment_free
from mmrf_cli.motion.sphere_filter import sphere_scene
from mmrf_cli.motion.sphere_kernels import frames
from mmrf_cli.motion.sphere_model import SphereScene
from mmrf_cli.motion.sphere_rrt import edge_free, scratch
from mmrf_cli.sim.primitive_world import PrimitiveWorld
from tests.conftest import random_solids

HELD = (0.025, (0.0, 0.0, 0.01), (0.0, 0.0, 0.3826834, 0.9238795))
HOME = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])


def _sampled(a: np.ndarray, b: np.ndarray, res: float, args: tuple) -> bool:
    return bool(edge_free(a, b, res, args, scratch(args, np.zeros(1, dtype=np.int64))))


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("held", [False, True])
def test_the_clearance_check_says_what_checking_every_step_says(seed: int, held: bool) -> None:
    rng = np.random.default_rng([seed, held])
    # Nothing through the robot's column: there every configuration collides.
    solids = [s for s in random_solids(rng, 12) if np.hypot(*s.position[:2]) > 0.3][:8]
    with PrimitiveWorld(solids) as world:
        scene = sphere_scene(world.collision_scene())
    args = scene.kernel_scene(0.025 if held else 0.04, HELD if held else None)
    outcomes = []
    for _ in range(150):
        a = np.clip(HOME + rng.normal(0, 0.8, 7), Q_LOWER, Q_UPPER)
        if not scene.free(a, finger=args[1][0], held=HELD if held else None)[0]:
            continue
        b = np.clip(a + rng.normal(size=7) * rng.choice([0.02, 0.2, 0.8]), Q_LOWER, Q_UPPER)
        tally = np.zeros(1, dtype=np.int64)
        answer = bool(segment_free(a, b, 0.005, args, tally))
        assert answer == _sampled(a, b, 0.005, args), (a.tolist(), b.tolist())
        outcomes.append(answer)
    assert any(outcomes) and not all(outcomes)  # both answers were put to the test


def test_in_the_open_one_evaluation_covers_many_steps() -> None:
    args = SphereScene([]).kernel_scene()
    a, b = HOME, HOME + np.array([0.6, 0.2, -0.3, 0.3, 0.0, 0.2, 0.4])
    tally = np.zeros(1, dtype=np.int64)
    assert segment_free(a, b, 0.005, args, tally)
    assert tally[0] * 5 < 0.6 / 0.005


@pytest.mark.parametrize("held", [False, True])
def test_no_sphere_moves_farther_than_its_reach_bounds(held: bool) -> None:
    """Over a small motion dq, every sphere of link l moves at most sum_j |dq_j| R[j, l]."""
    rng = np.random.default_rng(5)
    scene = SphereScene([])
    finger = 0.03
    args = scene.kernel_scene(finger, HELD if held else None)
    bound = reach(args[0], args[4], finger)
    spheres, starts = args[2], args[3]
    for _ in range(200):
        q = rng.uniform(Q_LOWER, Q_UPPER)
        dq = rng.normal(0, 0.02, 7)
        f0, f1 = frames(q, args[0], finger), frames(q + dq, args[0], finger)
        for link in range(1, len(starts) - 1):
            local = spheres[starts[link]:starts[link + 1], :3]
            if not len(local):
                continue
            moved = np.linalg.norm((local @ f1[link][:3, :3].T + f1[link][:3, 3])
                                   - (local @ f0[link][:3, :3].T + f0[link][:3, 3]), axis=1)
            assert moved.max() <= np.abs(dq) @ bound[:, link] + 1e-12, link
