"""The hand's straight retreat: the Jacobian, the straight line, the orientation, the limits."""

from __future__ import annotations

import numpy as np
import pytest

from mmrf_cli.core.panda import Q_LOWER, Q_UPPER
from mmrf_cli.motion.retreat import OFF_LINE, RETREAT_STEP, jacobian, retreat, retreat_directions
from mmrf_cli.motion.sphere_kernels import HELD, frames
from mmrf_cli.motion.sphere_model import SphereScene

CHAIN = SphereScene([]).kernel_scene()[0]
FINGER = 0.04


def _random_configs(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return Q_LOWER + 0.1 + rng.random((n, 7)) * (Q_UPPER - Q_LOWER - 0.2)


@pytest.mark.parametrize("q", list(_random_configs(10, 0)))
def test_the_jacobian_is_the_derivative_of_the_grasp_point(q: np.ndarray) -> None:
    jac, grasp = jacobian(q, CHAIN, FINGER)
    eps = 1e-6
    for j in range(7):
        dq = np.zeros(7)
        dq[j] = eps
        moved = frames(q + dq, CHAIN, FINGER)[HELD]
        assert (moved[:3, 3] - grasp[:3, 3]) / eps == pytest.approx(jac[:3, j], abs=1e-4)
        # the angular part: the rotation's derivative is [w]x R
        dr = (moved[:3, :3] - grasp[:3, :3]) / eps @ grasp[:3, :3].T
        w = np.array([dr[2, 1], dr[0, 2], dr[1, 0]])
        assert w == pytest.approx(jac[3:, j], abs=1e-4)


@pytest.mark.parametrize("q", list(_random_configs(10, 1)))
def test_a_retreat_is_a_straight_line_of_the_grasp_point_with_the_hand_kept(
    q: np.ndarray,
) -> None:
    for direction in retreat_directions(q, CHAIN, FINGER):
        way = retreat(q, direction, CHAIN, FINGER)
        assert np.all(way >= Q_LOWER) and np.all(way <= Q_UPPER)
        start = frames(q, CHAIN, FINGER)[HELD]
        last = 0.0
        for k, c in enumerate(way, 1):
            f = frames(c, CHAIN, FINGER)[HELD]
            off = f[:3, 3] - start[:3, 3]
            along = off @ direction
            # closed loop: on the line, near its k-th point, the hand turned by little
            assert np.linalg.norm(off - along * direction) <= OFF_LINE
            assert last < along <= k * RETREAT_STEP + OFF_LINE  # damped near a singularity
            assert np.abs(f[:3, :3] - start[:3, :3]).max() < 0.05
            last = along


def test_the_first_direction_draws_the_hand_back_along_its_approach() -> None:
    q = np.array([0.0, 0.3, 0.0, -2.0, 0.0, 2.3, 0.785])  # hand pointing down
    back, up, *_ = retreat_directions(q, CHAIN, FINGER)
    assert back == pytest.approx([0.0, 0.0, 1.0], abs=0.05)
    assert up == pytest.approx([0.0, 0.0, 1.0])
