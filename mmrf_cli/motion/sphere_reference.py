"""The sphere model's check written plainly in numpy, vectorised over a batch.

The same arithmetic as :mod:`~mmrf_cli.motion.sphere_kernels` (every sphere against every
obstacle and every pair, no coarse pass, no early exit), for two uses: the tests compare the
compiled kernels with it, and ``benchmarks/bench_sphere_check.py`` times both, which is why
the kernels are compiled (numpy pays for every sphere of every configuration).
"""

from __future__ import annotations

import numpy as np

from mmrf_cli.motion.sphere_kernels import BOX, CYLINDER, SPHERE
from mmrf_cli.motion.sphere_model import SphereScene


def _frames(qs: np.ndarray, chain: np.ndarray, finger: float) -> np.ndarray:
    """(M, 12, 4, 4) link frames of (M, 7) configurations."""
    m = len(qs)
    out = np.empty((m, 12, 4, 4))
    t = np.broadcast_to(chain[0], (m, 4, 4)).copy()
    out[:, 0] = t
    for j in range(7):
        c, s = np.cos(qs[:, j]), np.sin(qs[:, j])
        rz = np.zeros((m, 4, 4))
        rz[:, 0, 0], rz[:, 0, 1], rz[:, 1, 0], rz[:, 1, 1] = c, -s, s, c
        rz[:, 2, 2] = rz[:, 3, 3] = 1.0
        t = t @ chain[1 + j] @ rz
        out[:, j + 1] = t
    hand = t @ chain[8]
    out[:, 8] = hand
    for f in range(2):
        fo = chain[9 + f].copy()
        fo[:3, 3] += chain[12][f, :3] * finger
        out[:, 9 + f] = hand @ fo
    out[:, 11] = hand @ chain[11]
    return out


def reference_free(scene: SphereScene, qs: np.ndarray, finger: float = 0.04,
                   held: tuple | None = None) -> np.ndarray:
    """(M,) whether each of (M, 7) configurations is free, as the kernels decide."""
    from mmrf_cli.motion.sphere_kernels import wrist_near

    chain, fingers, spheres, starts, coarse, _, _, obstacles, pairs, table, grid = \
        scene.kernel_scene(finger, held)
    qs = np.atleast_2d(np.asarray(qs, dtype=float))
    fr = _frames(qs, chain, float(fingers[0]))
    link_of = np.repeat(np.arange(12), np.diff(starts))
    per_sphere = fr[:, link_of]  # (M, N, 4, 4)
    centres = np.einsum("mnij,nj->mni", per_sphere[..., :3, :3], spheres[:, :3]) \
        + per_sphere[..., :3, 3]  # (M, N, 3)
    radii = spheres[:, 3]
    hit = np.zeros(len(qs), dtype=bool)
    for o in obstacles:
        exempt = (int(o[1]) >> link_of) & 1 == 1
        d = centres - o[2:5]
        rot = o[5:14].reshape(3, 3)
        kind = int(o[0])
        if kind == SPHERE:
            close = np.linalg.norm(d, axis=2) < radii + o[14]
        elif kind == BOX:
            local = np.abs(d @ rot) - o[14:17]
            close = np.sum(np.maximum(local, 0.0) ** 2, axis=2) < radii**2
        else:
            assert kind == CYLINDER
            axis = rot[:, 2]
            t = d @ axis
            rho = np.linalg.norm(d - t[..., None] * axis, axis=2)
            ea, er = np.maximum(np.abs(t) - o[15], 0), np.maximum(rho - o[14], 0)
            close = ea**2 + er**2 < radii**2
        hit |= np.any(close & ~exempt, axis=1)
    for a, b in pairs:
        if coarse[a, 3] < 0 or coarse[b, 3] < 0:
            continue
        ca, cb = centres[:, starts[a]:starts[a + 1]], centres[:, starts[b]:starts[b + 1]]
        ra, rb = radii[starts[a]:starts[a + 1]], radii[starts[b]:starts[b + 1]]
        dist = np.linalg.norm(ca[:, :, None] - cb[:, None], axis=3)
        hit |= np.any(dist < ra[:, None] + rb[None], axis=(1, 2))
    wrist = np.array([wrist_near(q, table, grid) for q in qs], dtype=bool)
    return ~(hit | wrist)
