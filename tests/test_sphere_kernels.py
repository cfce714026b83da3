"""The compiled kernels' own arithmetic: the sine and cosine of the forward kinematics."""

from __future__ import annotations

import numpy as np
from numba import njit

from mmrf_cli.core.panda import Q_LOWER, Q_UPPER
from mmrf_cli.motion.sphere_kernels import _sincos, frames
from mmrf_cli.motion.sphere_model import panda_model
from mmrf_cli.motion.sphere_reference import _frames


@njit(cache=False)
def _table(x: np.ndarray) -> np.ndarray:
    out = np.empty((x.shape[0], 2))
    for i in range(x.shape[0]):
        out[i, 0], out[i, 1] = _sincos(x[i])
    return out


def test_sine_and_cosine_match_libm_over_every_quadrant() -> None:
    # Twice the joints' range, and the quarter turns themselves, where the quadrant flips.
    quarters = np.arange(-8, 9) * (np.pi / 2)
    x = np.concatenate([np.linspace(-7.0, 7.0, 200_001), quarters,
                        np.nextafter(quarters, np.inf), np.nextafter(quarters, -np.inf)])
    got = _table(x)
    assert np.abs(got[:, 0] - np.sin(x)).max() <= 4.5e-16
    assert np.abs(got[:, 1] - np.cos(x)).max() <= 4.5e-16


def test_the_compiled_frames_are_the_numpy_reference() -> None:
    chain = panda_model().chain(np.eye(4))
    qs = np.random.default_rng(3).uniform(Q_LOWER, Q_UPPER, (200, 7))
    want = _frames(qs, chain, 0.04)
    for q, ref in zip(qs, want, strict=True):
        assert np.abs(frames(q, chain, 0.04) - ref).max() < 1e-14
