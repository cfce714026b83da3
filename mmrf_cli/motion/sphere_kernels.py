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
box's half extents; a cylinder's radius and half length along its own z; a sphere's radius),
then the radius of a sphere about the centre that holds it, for a quick rejection.
Few arguments, each one array: a call from Python costs about 1 us before any work.
The small helpers of the inner loops (a sphere against an obstacle, two spheres, a sphere
moved by a frame, the wrist table) are inlined by numba (``inline="always"``): called as
functions, they made a MotionBenchMaker query about a sixth slower (measured side by side).
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import numpy as np
from numba import njit

N_LINKS = 12
HELD = 11
BOX, CYLINDER, SPHERE = 0, 1, 2
OBSTACLE_WIDTH = 18
#: Modules of compiled code that inline these kernels. numba checks a cached function
#: against its own file only, so a change here would leave the others' caches stale.
COMPILED_MODULES = ("sphere_kernels", "sphere_rrt", "retreat", "sphere_clearance")


def _drop_stale_caches() -> None:
    """Removes the cached machine code of :data:`COMPILED_MODULES` when any of their sources
    changed since it was written (before anything is loaded from it)."""
    here = Path(__file__).parent
    digest = hashlib.sha256()
    for name in COMPILED_MODULES:
        digest.update((here / f"{name}.py").read_bytes())
    cache, stamp = here / "__pycache__", here / "__pycache__" / "compiled-kernels.stamp"
    try:
        if stamp.is_file() and stamp.read_text() == digest.hexdigest():
            return
        for name in COMPILED_MODULES:
            for old in [*cache.glob(f"{name}.*.nbi"), *cache.glob(f"{name}.*.nbc")]:
                old.unlink()
        cache.mkdir(exist_ok=True)
        stamp.write_text(digest.hexdigest())
    except OSError:  # a read-only install: numba keeps its cache elsewhere
        pass


_drop_stale_caches()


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
    # The running transform lives in local variables: read back from ``out``, each product
    # would wait on the stores before it (the compiler cannot tell they do not overlap).
    r00, r01, r02, p0 = chain[0, 0, 0], chain[0, 0, 1], chain[0, 0, 2], chain[0, 0, 3]
    r10, r11, r12, p1 = chain[0, 1, 0], chain[0, 1, 1], chain[0, 1, 2], chain[0, 1, 3]
    r20, r21, r22, p2 = chain[0, 2, 0], chain[0, 2, 1], chain[0, 2, 2], chain[0, 2, 3]
    _store(out, 0, r00, r01, r02, p0, r10, r11, r12, p1, r20, r21, r22, p2)
    for j in range(7):
        s, c = _sincos(q[j])
        k = 1 + j
        # The joint's origin, then turned about its own z: columns 0 and 1 of C Rz(q).
        a00 = chain[k, 0, 0] * c + chain[k, 0, 1] * s
        a01 = chain[k, 0, 1] * c - chain[k, 0, 0] * s
        a10 = chain[k, 1, 0] * c + chain[k, 1, 1] * s
        a11 = chain[k, 1, 1] * c - chain[k, 1, 0] * s
        a20 = chain[k, 2, 0] * c + chain[k, 2, 1] * s
        a21 = chain[k, 2, 1] * c - chain[k, 2, 0] * s
        a02, a12, a22 = chain[k, 0, 2], chain[k, 1, 2], chain[k, 2, 2]
        (r00, r01, r02, p0, r10, r11, r12, p1, r20, r21, r22, p2) = _compose(
            r00, r01, r02, p0, r10, r11, r12, p1, r20, r21, r22, p2,
            a00, a01, a02, chain[k, 0, 3], a10, a11, a12, chain[k, 1, 3],
            a20, a21, a22, chain[k, 2, 3])
        _store(out, k, r00, r01, r02, p0, r10, r11, r12, p1, r20, r21, r22, p2)
    h = _times(r00, r01, r02, p0, r10, r11, r12, p1, r20, r21, r22, p2, chain, 8)
    _store(out, 8, *h)
    for f in range(2):
        g = _times(*h, chain, 9 + f)
        # The finger's own translation along its axis, in the hand frame.
        u0, u1, u2 = chain[12, f, 0], chain[12, f, 1], chain[12, f, 2]
        _store(out, 9 + f, g[0], g[1], g[2], g[3] + finger * (h[0] * u0 + h[1] * u1 + h[2] * u2),
               g[4], g[5], g[6], g[7] + finger * (h[4] * u0 + h[5] * u1 + h[6] * u2),
               g[8], g[9], g[10], g[11] + finger * (h[8] * u0 + h[9] * u1 + h[10] * u2))
    _store(out, HELD, *_times(*h, chain, 11))


# fdlibm's kernels: sin on [-pi/4, pi/4] as r + r^3 S(r^2), cos as 1 - r^2/2 + r^4 C(r^2)
# (within 1 ulp there), after the angle is brought there by quarter turns (pi/2 in two parts).
_S = (-1.66666666666666324348e-01, 8.33333333332248946124e-03, -1.98412698298579493134e-04,
      2.75573137070700676789e-06, -2.50507602534068634195e-08, 1.58969099521155010221e-10)
_C = (4.16666666666666019037e-02, -1.38888888888741095749e-03, 2.48015872894767294178e-05,
      -2.75573143513906633035e-07, 2.08757232129817482790e-09, -1.13596475577881948265e-11)
_PIO2_HI, _PIO2_LO, _TWO_OVER_PI = 1.57079632673412561417, 6.07710050650619224932e-11, \
    0.63661977236758134308


@njit(cache=True, fastmath=True, inline="always")
def _sincos(x: float) -> tuple[float, float]:
    """(sin x, cos x) as libm's to rounding (2.2e-16 apart at most, measured; tested to
    4.5e-16), without a branch: libm's two calls cost about half of the forward kinematics."""
    k = np.floor(x * _TWO_OVER_PI + 0.5)
    r = (x - k * _PIO2_HI) - k * _PIO2_LO
    z = r * r
    s = r + r * z * (_S[0] + z * (_S[1] + z * (_S[2] + z * (_S[3] + z * (_S[4] + z * _S[5])))))
    c = 1.0 - 0.5 * z + z * z * (_C[0] + z * (_C[1] + z * (_C[2] + z * (_C[3] + z * (
        _C[4] + z * _C[5])))))
    n = int(k)
    odd = n & 1  # an odd quarter turn swaps them; the signs follow the quadrant
    a, b = (c, s) if odd else (s, c)
    return a * (1 - 2 * ((n >> 1) & 1)), b * (1 - 2 * (((n + 1) >> 1) & 1))


@njit(cache=True, fastmath=True)
def _times(
    r00: float, r01: float, r02: float, p0: float, r10: float, r11: float, r12: float,
    p1: float, r20: float, r21: float, r22: float, p2: float, chain: np.ndarray, k: int,
) -> tuple:
    """The rigid transform (rotation rows r0*, r1*, r2*; translation p) times chain[k], as
    the same 12 numbers."""
    return _compose(r00, r01, r02, p0, r10, r11, r12, p1, r20, r21, r22, p2,
                    chain[k, 0, 0], chain[k, 0, 1], chain[k, 0, 2], chain[k, 0, 3],
                    chain[k, 1, 0], chain[k, 1, 1], chain[k, 1, 2], chain[k, 1, 3],
                    chain[k, 2, 0], chain[k, 2, 1], chain[k, 2, 2], chain[k, 2, 3])


@njit(cache=True, fastmath=True)
def _compose(
    r00: float, r01: float, r02: float, p0: float, r10: float, r11: float, r12: float,
    p1: float, r20: float, r21: float, r22: float, p2: float, a00: float, a01: float,
    a02: float, t0: float, a10: float, a11: float, a12: float, t1: float, a20: float,
    a21: float, a22: float, t2: float,
) -> tuple:
    """The product of two rigid transforms given by their top three rows (r, p) and (a, t),
    as the same 12 numbers."""
    return (r00 * a00 + r01 * a10 + r02 * a20, r00 * a01 + r01 * a11 + r02 * a21,
            r00 * a02 + r01 * a12 + r02 * a22, r00 * t0 + r01 * t1 + r02 * t2 + p0,
            r10 * a00 + r11 * a10 + r12 * a20, r10 * a01 + r11 * a11 + r12 * a21,
            r10 * a02 + r11 * a12 + r12 * a22, r10 * t0 + r11 * t1 + r12 * t2 + p1,
            r20 * a00 + r21 * a10 + r22 * a20, r20 * a01 + r21 * a11 + r22 * a21,
            r20 * a02 + r21 * a12 + r22 * a22, r20 * t0 + r21 * t1 + r22 * t2 + p2)


@njit(cache=True, fastmath=True)
def _store(
    out: np.ndarray, i: int, r00: float, r01: float, r02: float, p0: float, r10: float,
    r11: float, r12: float, p1: float, r20: float, r21: float, r22: float, p2: float,
) -> None:
    """out[i] = the rigid transform with rotation rows (r0*, r1*, r2*) and translation p."""
    out[i, 0, 0], out[i, 0, 1], out[i, 0, 2], out[i, 0, 3] = r00, r01, r02, p0
    out[i, 1, 0], out[i, 1, 1], out[i, 1, 2], out[i, 1, 3] = r10, r11, r12, p1
    out[i, 2, 0], out[i, 2, 1], out[i, 2, 2], out[i, 2, 3] = r20, r21, r22, p2
    out[i, 3, 0], out[i, 3, 1], out[i, 3, 2], out[i, 3, 3] = 0.0, 0.0, 0.0, 1.0


@njit(cache=True, fastmath=True)
def frames(q: np.ndarray, chain: np.ndarray, finger: float) -> np.ndarray:
    """(12, 4, 4) world frames of the model links at ``q`` (see :func:`frames_into`)."""
    out = np.empty((N_LINKS, 4, 4))
    frames_into(q, chain, finger, out)
    return out


@njit(cache=True, fastmath=True, inline="always")
def _hits_obstacle(x: float, y: float, z: float, r: float, obs: np.ndarray, i: int) -> bool:
    """Whether the sphere (x, y, z, r) meets obstacle row ``i`` of ``obs`` (indexed, not
    sliced: a row view in a hot loop costs a reference count each time)."""
    dx, dy, dz = x - obs[i, 2], y - obs[i, 3], z - obs[i, 4]
    rr = r + obs[i, 17]
    if dx * dx + dy * dy + dz * dz >= rr * rr:  # beyond the obstacle's bounding sphere:
        return False  # most tests end here
    if int(obs[i, 0]) == SPHERE:
        return True
    return solid_distance2(dx, dy, dz, obs, i) < r * r


@njit(cache=True, fastmath=True, inline="always")
def solid_distance2(dx: float, dy: float, dz: float, obs: np.ndarray, i: int) -> float:
    """Squared distance [m^2] from the point at (dx, dy, dz) from the centre of obstacle row
    ``i``, a box or a cylinder, to its solid (0 inside). Inlined by numba itself: called
    through LLVM instead, it doubled the cost of a check near obstacles (measured)."""
    if int(obs[i, 0]) == BOX:
        d2 = 0.0
        for k in range(3):
            u = obs[i, 5 + k] * dx + obs[i, 8 + k] * dy + obs[i, 11 + k] * dz
            e = abs(u) - obs[i, 14 + k]
            if e > 0.0:
                d2 += e * e
        return d2
    ax, ay, az = obs[i, 7], obs[i, 10], obs[i, 13]  # the cylinder's axis: its own z
    t = dx * ax + dy * ay + dz * az
    rx, ry, rz = dx - t * ax, dy - t * ay, dz - t * az
    rho = np.sqrt(rx * rx + ry * ry + rz * rz)
    ea, er = max(abs(t) - obs[i, 15], 0.0), max(rho - obs[i, 14], 0.0)
    return ea * ea + er * er


@njit(cache=True, fastmath=True, inline="always")
def place(fr: np.ndarray, link: int, s: np.ndarray, i: int, out: np.ndarray, io: int) -> None:
    """Writes the local sphere ``s[i]`` moved by the frame ``fr[link]`` into ``out[io]``
    (indices, not row views: see :func:`_hits_obstacle`)."""
    for k in range(3):
        out[io, k] = (fr[link, k, 0] * s[i, 0] + fr[link, k, 1] * s[i, 1]
                      + fr[link, k, 2] * s[i, 2] + fr[link, k, 3])
    out[io, 3] = s[i, 3]


@njit(cache=True, inline="always")  # no fastmath: the cut must be numpy's, to the last tie
def motion_steps(a: np.ndarray, b: np.ndarray, resolution: float) -> int:
    """How many equal steps cut the straight motion a -> b so that no joint turns more than
    ``resolution`` [rad] in one (at least one): the cut every check of a motion makes, as
    :func:`~mmrf_cli.motion.path_sampling.interpolate` makes it."""
    d = 0.0
    for k in range(7):
        d = max(d, abs(b[k] - a[k]))
    return max(1, int(np.ceil(d / resolution)))


@njit(cache=True, fastmath=True, inline="always")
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
    groups: np.ndarray, gstarts: np.ndarray, obstacles: np.ndarray, pairs: np.ndarray,
    world: np.ndarray, cw: np.ndarray, gw: np.ndarray, hit: np.ndarray, ghit: np.ndarray,
) -> bool:
    """Whether the model at frames ``fr`` (12, 4, 4) meets an obstacle, or two links of a
    pair meet: a link's bounding sphere first (``coarse``, radius < 0: no such link), then
    its groups' (``groups`` (G, 6), a link's from ``gstarts``), then the spheres of a group
    that meets something. ``world`` (N, 4), ``cw`` (12, 4), ``gw`` (G, 4), ``hit`` and
    ``ghit`` (K,) are scratch space."""
    for link in range(N_LINKS):
        if coarse[link, 3] < 0:
            continue
        place(fr, link, coarse, link, cw, link)
    placed = 0  # bit mask of the links whose groups are in ``gw``
    for link in range(N_LINKS):
        if coarse[link, 3] < 0:
            continue
        bit = 1 << link
        # The obstacles the link's bounding sphere meets; its groups are tested on those.
        n = 0
        for k in range(obstacles.shape[0]):
            if not (int(obstacles[k, 1]) & bit) and _hits_obstacle(
                    cw[link, 0], cw[link, 1], cw[link, 2], cw[link, 3], obstacles, k):
                hit[n] = k
                n += 1
        if n == 0:
            continue
        placed |= bit
        for g in range(gstarts[link], gstarts[link + 1]):
            place(fr, link, groups, g, gw, g)
            m = 0
            for k in range(n):
                if _hits_obstacle(gw[g, 0], gw[g, 1], gw[g, 2], gw[g, 3], obstacles, hit[k]):
                    ghit[m] = hit[k]
                    m += 1
            if m == 0:
                continue
            for i in range(int(groups[g, 4]), int(groups[g, 5])):
                place(fr, link, spheres, i, world, i)
                for k in range(m):
                    if _hits_obstacle(world[i, 0], world[i, 1], world[i, 2], world[i, 3],
                                      obstacles, ghit[k]):
                        return True
    done = 0  # bit mask of the links whose spheres are all in ``world``
    for k in range(pairs.shape[0]):
        a, b = pairs[k, 0], pairs[k, 1]
        if coarse[a, 3] < 0 or coarse[b, 3] < 0:
            continue
        if not _meet(cw, a, cw, b):
            continue
        for link in (a, b):
            if not (placed >> link) & 1:
                for g in range(gstarts[link], gstarts[link + 1]):
                    place(fr, link, groups, g, gw, g)
                placed |= 1 << link
        for ga in range(gstarts[a], gstarts[a + 1]):
            if not _meet(gw, ga, cw, b):
                continue
            for gb in range(gstarts[b], gstarts[b + 1]):
                if not _meet(gw, ga, gw, gb):
                    continue
                for link in (a, b):
                    if not (done >> link) & 1:
                        for i in range(starts[link], starts[link + 1]):
                            place(fr, link, spheres, i, world, i)
                        done |= 1 << link
                for i in range(int(groups[ga, 4]), int(groups[ga, 5])):
                    if not _meet(world, i, gw, gb):
                        continue
                    for j in range(int(groups[gb, 4]), int(groups[gb, 5])):
                        if _meet(world, i, world, j):
                            return True
    return False


@njit(cache=True, fastmath=True, inline="always")
def _meet(a: np.ndarray, i: int, b: np.ndarray, j: int) -> bool:
    """Whether spheres a[i] and b[j] (rows x, y, z, r) overlap."""
    ex, ey, ez = a[i, 0] - b[j, 0], a[i, 1] - b[j, 1], a[i, 2] - b[j, 2]
    rr = a[i, 3] + b[j, 3]
    return ex * ex + ey * ey + ez * ez < rr * rr


@njit(cache=True, fastmath=True)
def batch_free(
    qs: np.ndarray, chain: np.ndarray, finger: np.ndarray, spheres: np.ndarray,
    starts: np.ndarray, coarse: np.ndarray, groups: np.ndarray, gstarts: np.ndarray,
    obstacles: np.ndarray, pairs: np.ndarray, table: np.ndarray, grid: np.ndarray,
    stop_at_first: bool,
) -> np.ndarray:
    """(M,) whether each of (M, 7) configurations is free in the sphere model.

    Args:
        qs: (M, 7) joint angles [rad].
        chain: (13, 4, 4), as :func:`frames` takes it.
        finger: (1,) each finger's opening [m].
        spheres, starts, coarse: the model's spheres (N, 4) grouped by link (13,) starts,
            and each link's bounding sphere (12, 4).
        groups, gstarts: the groups of each link's spheres (G, 6) and each link's first
            (13,) (see ``SphereModel.packed``).
        obstacles: (K, 18) rows (see the module docstring).
        pairs: (P, 2) model links checked against each other.
        table, grid: the wrist table and its (lo6, lo7, step).
        stop_at_first: leave the rows after the first colliding one False, unchecked.
    """
    out = np.zeros(qs.shape[0], dtype=np.bool_)
    world = np.empty_like(spheres)
    cw = np.empty((N_LINKS, 4))
    fr = np.empty((N_LINKS, 4, 4))
    gw = np.empty((groups.shape[0], 4))
    hit = np.empty(obstacles.shape[0], dtype=np.int64)
    ghit = np.empty(obstacles.shape[0], dtype=np.int64)
    for m in range(qs.shape[0]):
        q = qs[m]
        if wrist_near(q, table, grid):
            if stop_at_first:
                break
            continue
        frames_into(q, chain, finger[0], fr)
        out[m] = not config_collides(fr, spheres, starts, coarse, groups, gstarts, obstacles,
                                     pairs, world, cw, gw, hit, ghit)
        if stop_at_first and not out[m]:
            break
    return out
