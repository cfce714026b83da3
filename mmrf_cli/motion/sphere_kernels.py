"""Compiled kernels of the sphere model: forward kinematics and collision tests, batched.

numba compiles them on first use and caches the machine code beside this file
(``cache=True``), so a process pays the compilation once per installation, not per call.
Why numba and not numpy: a check is a few hundred tiny operations with early exits (a link's
bounding sphere first, a configuration's first hit ends it); numpy's per-call overhead
(about 1 us per operation) would cost more than the arithmetic, and vectorising a batch
without early exits does all the work every time (``benchmarks/bench_sphere_check.py``
measures both).

Model links: 0 the base, 1-7 the arm's links 1-7, 8 the hand, 9 and 10 the fingers, 11 the
held block (in the grasp frame). Obstacles are rows of :data:`OBSTACLE_WIDTH` numbers:
kind (:data:`BOX`, :data:`CYLINDER`, :data:`SPHERE`), a bit mask of the model links it never
collides with, the centre (3), the rotation matrix row by row (9) and the dimensions (3: a
box's half extents; a cylinder's radius and half length along its own z; a sphere's radius).
Few arguments, each one array: a call from Python costs about 1 us before any work.
"""

from __future__ import annotations

import numpy as np
from numba import njit

N_LINKS = 12
HELD = 11
BOX, CYLINDER, SPHERE = 0, 1, 2
OBSTACLE_WIDTH = 17


@njit(cache=True, fastmath=True)
def _mul3(a: np.ndarray, ia: int, b: np.ndarray, ib: int, out: np.ndarray, io: int) -> None:
    """out[io] = a[ia] @ b[ib] for (4, 4) rigid transforms stacked in 3-D arrays (indices,
    not views: no allocation; numba's @ needs a BLAS)."""
    for i in range(3):
        a0, a1, a2, a3 = a[ia, i, 0], a[ia, i, 1], a[ia, i, 2], a[ia, i, 3]
        for j in range(3):
            out[io, i, j] = a0 * b[ib, 0, j] + a1 * b[ib, 1, j] + a2 * b[ib, 2, j]
        out[io, i, 3] = a0 * b[ib, 0, 3] + a1 * b[ib, 1, 3] + a2 * b[ib, 2, 3] + a3
    out[io, 3, 0] = out[io, 3, 1] = out[io, 3, 2] = 0.0
    out[io, 3, 3] = 1.0


@njit(cache=True, fastmath=True)
def frames_into(q: np.ndarray, chain: np.ndarray, finger: float, out: np.ndarray) -> None:
    """Writes the (12, 4, 4) world frames of the model links at ``q`` into ``out``.

    Args:
        q: (7,) joint angles [rad].
        chain: (13, 4, 4): the robot base's pose; each arm joint's origin in its parent's
            frame (7; the axes are z); the hand in link 7's frame; the two finger joints'
            origins in the hand's; the grasp frame (where a held block sits) in the hand's;
            and the two finger axes, as rows 0 and 1 of the last.
        finger: each finger's opening [m].
        out: (12, 4, 4) written.
    """
    out[0] = chain[0]
    for j in range(7):
        _mul3(out, j, chain, 1 + j, out, j + 1)
        c, s = np.cos(q[j]), np.sin(q[j])
        for i in range(3):  # then turned about its own z
            x, y = out[j + 1, i, 0], out[j + 1, i, 1]
            out[j + 1, i, 0] = x * c + y * s
            out[j + 1, i, 1] = -x * s + y * c
    _mul3(out, 7, chain, 8, out, 8)
    for f in range(2):
        _mul3(out, 8, chain, 9 + f, out, 9 + f)
        for k in range(3):  # the finger's own translation along its axis, in the hand frame
            out[9 + f, k, 3] += finger * (out[8, k, 0] * chain[12, f, 0] + out[8, k, 1]
                                          * chain[12, f, 1] + out[8, k, 2] * chain[12, f, 2])
    _mul3(out, 8, chain, 11, out, HELD)


@njit(cache=True, fastmath=True)
def frames(q: np.ndarray, chain: np.ndarray, finger: float) -> np.ndarray:
    """(12, 4, 4) world frames of the model links at ``q`` (see :func:`frames_into`)."""
    out = np.empty((N_LINKS, 4, 4))
    frames_into(q, chain, finger, out)
    return out


@njit(cache=True, fastmath=True)
def _hits_obstacle(x: float, y: float, z: float, r: float, o: np.ndarray) -> bool:
    """Whether the sphere (x, y, z, r) meets the obstacle row ``o``."""
    dx, dy, dz = x - o[2], y - o[3], z - o[4]
    kind = int(o[0])
    if kind == SPHERE:
        rr = r + o[14]
        return dx * dx + dy * dy + dz * dz < rr * rr
    if kind == BOX:
        d2 = 0.0
        for k in range(3):
            u = o[5 + k] * dx + o[8 + k] * dy + o[11 + k] * dz
            e = abs(u) - o[14 + k]
            if e > 0.0:
                d2 += e * e
                if d2 >= r * r:
                    return False
        return d2 < r * r
    ax, ay, az = o[7], o[10], o[13]  # the cylinder's axis: its own z
    t = dx * ax + dy * ay + dz * az
    rx, ry, rz = dx - t * ax, dy - t * ay, dz - t * az
    rho = np.sqrt(rx * rx + ry * ry + rz * rz)
    ea, er = max(abs(t) - o[15], 0.0), max(rho - o[14], 0.0)
    return ea * ea + er * er < r * r


@njit(cache=True, fastmath=True)
def _hits_env(x: float, y: float, z: float, r: float, bit: int, obstacles: np.ndarray) -> bool:
    for i in range(obstacles.shape[0]):
        o = obstacles[i]
        if not (int(o[1]) & bit) and _hits_obstacle(x, y, z, r, o):
            return True
    return False


@njit(cache=True, fastmath=True)
def _place(t: np.ndarray, s: np.ndarray, out: np.ndarray) -> None:
    """Writes the local sphere ``s`` moved by transform ``t`` into ``out`` (4,)."""
    for k in range(3):
        out[k] = t[k, 0] * s[0] + t[k, 1] * s[1] + t[k, 2] * s[2] + t[k, 3]
    out[3] = s[3]


@njit(cache=True, fastmath=True)
def wrist_near(q: np.ndarray, table: np.ndarray, grid: np.ndarray) -> bool:
    """Whether the wrist table marks joints 6 and 7 of ``q``; ``grid`` is (lo6, lo7, step)
    (outside the table: marked)."""
    i = int(np.floor((q[5] - grid[0]) / grid[2]))
    j = int(np.floor((q[6] - grid[1]) / grid[2]))
    if i < 0 or j < 0 or i >= table.shape[0] or j >= table.shape[1]:
        return True
    return table[i, j]


@njit(cache=True, fastmath=True)
def config_collides(
    fr: np.ndarray, spheres: np.ndarray, starts: np.ndarray, coarse: np.ndarray,
    obstacles: np.ndarray, pairs: np.ndarray, world: np.ndarray, cw: np.ndarray,
    hit: np.ndarray,
) -> bool:
    """Whether the model at frames ``fr`` (12, 4, 4) meets an obstacle, or two links of a
    pair meet: a link's bounding sphere first (``coarse``, radius < 0: no such link), then
    its spheres. ``world`` (N, 4), ``cw`` (12, 4) and ``hit`` (K,) are scratch space."""
    for link in range(N_LINKS):
        if coarse[link, 3] < 0:
            continue
        _place(fr[link], coarse[link], cw[link])
    done = 0  # bit mask of the links whose spheres are in ``world``
    for link in range(N_LINKS):
        if coarse[link, 3] < 0:
            continue
        bit = 1 << link
        # The obstacles the link's bounding sphere meets; its spheres are tested on those.
        n = 0
        for k in range(obstacles.shape[0]):
            o = obstacles[k]
            if not (int(o[1]) & bit) and _hits_obstacle(cw[link, 0], cw[link, 1], cw[link, 2],
                                                       cw[link, 3], o):
                hit[n] = k
                n += 1
        if n == 0:
            continue
        for i in range(starts[link], starts[link + 1]):
            _place(fr[link], spheres[i], world[i])
            for k in range(n):
                if _hits_obstacle(world[i, 0], world[i, 1], world[i, 2], world[i, 3],
                                  obstacles[hit[k]]):
                    return True
        done |= bit
    for k in range(pairs.shape[0]):
        a, b = pairs[k, 0], pairs[k, 1]
        if coarse[a, 3] < 0 or coarse[b, 3] < 0:
            continue
        ex, ey, ez = cw[a, 0] - cw[b, 0], cw[a, 1] - cw[b, 1], cw[a, 2] - cw[b, 2]
        rr = cw[a, 3] + cw[b, 3]
        if ex * ex + ey * ey + ez * ez >= rr * rr:
            continue
        for link in (a, b):
            if not (done >> link) & 1:
                for i in range(starts[link], starts[link + 1]):
                    _place(fr[link], spheres[i], world[i])
                done |= 1 << link
        for i in range(starts[a], starts[a + 1]):
            # Sphere i against link b's bounding sphere first.
            ex, ey, ez = world[i, 0] - cw[b, 0], world[i, 1] - cw[b, 1], world[i, 2] - cw[b, 2]
            rr = world[i, 3] + cw[b, 3]
            if ex * ex + ey * ey + ez * ez >= rr * rr:
                continue
            for j in range(starts[b], starts[b + 1]):
                ex = world[i, 0] - world[j, 0]
                ey = world[i, 1] - world[j, 1]
                ez = world[i, 2] - world[j, 2]
                rr = world[i, 3] + world[j, 3]
                if ex * ex + ey * ey + ez * ez < rr * rr:
                    return True
    return False


@njit(cache=True, fastmath=True)
def batch_free(
    qs: np.ndarray, chain: np.ndarray, finger: np.ndarray, spheres: np.ndarray,
    starts: np.ndarray, coarse: np.ndarray, obstacles: np.ndarray, pairs: np.ndarray,
    table: np.ndarray, grid: np.ndarray, stop_at_first: bool,
) -> np.ndarray:
    """(M,) whether each of (M, 7) configurations is free in the sphere model.

    Args:
        qs: (M, 7) joint angles [rad].
        chain: (13, 4, 4), as :func:`frames` takes it.
        finger: (1,) each finger's opening [m].
        spheres, starts, coarse: the model's spheres (N, 4) grouped by link (13,) starts,
            and each link's bounding sphere (12, 4).
        obstacles: (K, 17) rows (see the module docstring).
        pairs: (P, 2) model links checked against each other.
        table, grid: the wrist table and its (lo6, lo7, step).
        stop_at_first: leave the rows after the first colliding one False, unchecked.
    """
    out = np.zeros(qs.shape[0], dtype=np.bool_)
    world = np.empty_like(spheres)
    cw = np.empty((N_LINKS, 4))
    fr = np.empty((N_LINKS, 4, 4))
    hit = np.empty(obstacles.shape[0], dtype=np.int64)
    for m in range(qs.shape[0]):
        q = qs[m]
        if wrist_near(q, table, grid):
            if stop_at_first:
                break
            continue
        frames_into(q, chain, finger[0], fr)
        out[m] = not config_collides(fr, spheres, starts, coarse, obstacles, pairs, world, cw, hit)
        if stop_at_first and not out[m]:
            break
    return out
