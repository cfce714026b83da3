"""RRT-Connect and path shortening compiled whole, on the sphere model.

The search never leaves compiled code: sampling, nearest neighbours (a linear scan, which
beats a tree at the few thousand nodes these problems grow), extension by ``step``, and every
motion checked on the sphere model coarse to fine at ``resolution``. It runs in slices of
``iterations`` so that Python can keep the wall-clock budget (numba has no clock); the trees
live in arrays between slices. Random numbers come from numba's own generator, seeded per
query: the same query gives the same path.

Shortening: the rope shortcut, as ``MotionPlanner`` has it for OMPL's paths (states every
0.25 rad, each joined to the farthest later one it reaches, forwards then backwards), every
new segment checked at ``resolution``.

Configurations the sphere model calls colliding count as colliding here: the model is
conservative, so a path found is free in pybullet too, and a problem whose start or goal
the model cannot clear is left to the exact planner (see ``MotionPlanner``).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from mmrf_cli.motion.sphere_clearance import segment_free
from mmrf_cli.motion.sphere_kernels import (
    N_LINKS,
    config_collides,
    frames_into,
    motion_steps,
    wrist_near,
)


@njit(cache=True, inline="always")
def _free(q, scene, scr) -> bool:
    chain, finger, spheres, starts, coarse, groups, gstarts, obstacles, pairs, table, grid = scene
    world, cw, gw, hit, ghit, fr, _, tally = scr
    tally[0] += 1
    if wrist_near(q, table, grid):
        return False
    frames_into(q, chain, finger[0], fr)
    return not config_collides(fr, spheres, starts, coarse, groups, gstarts, obstacles, pairs,
                               world, cw, gw, hit, ghit)


@njit(cache=True)
def scratch(scene, tally):
    """Scratch space of the checks: the world spheres (N, 4); the links' bounding spheres
    (12, 4); the groups' (G, 4); the obstacles a link meets and a group meets (K,) each; the
    12 frames (12, 4, 4); a configuration along an edge (7,); and ``tally`` (1,), the
    configurations checked, counted."""
    return (np.empty((scene[2].shape[0], 4)), np.empty((N_LINKS, 4)),
            np.empty((scene[5].shape[0], 4)), np.empty(scene[7].shape[0], dtype=np.int64),
            np.empty(scene[7].shape[0], dtype=np.int64), np.empty((N_LINKS, 4, 4)),
            np.empty(7), tally)


@njit(cache=True)
def edge_free(a, b, resolution, scene, scr) -> bool:
    """Whether the straight motion a -> b is free at every ``resolution`` step, b included
    (a is known to be free), coarse to fine."""
    return _free(b, scene, scr) and _between_free(a, b, resolution, scene, scr)


@njit(cache=True)
def _between_free(a, b, resolution, scene, scr) -> bool:
    """Whether the configurations strictly between a and b at every ``resolution`` step are
    free, coarse to fine."""
    n = motion_steps(a, b, resolution)
    stride = 1
    while stride * 2 < n:
        stride *= 2
    top = stride
    q = scr[6]
    while stride >= 1:
        for i in range(stride, n, stride):
            if stride != top and (i // stride) % 2 == 0:
                continue  # checked at a coarser stride
            for k in range(7):
                q[k] = a[k] + (b[k] - a[k]) * (i / n)
            if not _free(q, scene, scr):
                return False
        stride //= 2
    return True


@njit(cache=True)
def _nearest(nodes, count, q) -> int:
    best, bi = 1e300, 0
    for i in range(count):
        d = 0.0
        for k in range(7):
            e = nodes[i, k] - q[k]
            d += e * e
            if d >= best:
                break
        if d < best:
            best, bi = d, i
    return bi


@njit(cache=True)
def _toward(a, b, step, out) -> bool:
    """Writes into ``out`` the state ``step`` from ``a`` towards ``b`` (``b`` when it is
    nearer); whether that is ``b``. No temporaries: a search calls it thousands of times."""
    d = 0.0
    for k in range(7):
        e = b[k] - a[k]
        d += e * e
    d = np.sqrt(d)
    if d <= step:
        out[:] = b
        return True
    f = step / d
    for k in range(7):
        out[k] = a[k] + (b[k] - a[k]) * f
    return False


@njit(cache=True)
def rrt_connect(trees, parents, counts, lo, hi, step, resolution, iterations, seed, scene,
                tally):
    """Grows the two trees (``trees`` (2, N, 7), ``parents`` (2, N), ``counts`` (3,): the
    two sizes and the slice number) for up to ``iterations`` samples.

    Returns:
        (K, 7) path start to goal, or (0, 7) if not connected yet (or a tree is full).
    """
    np.random.seed(seed + 7919 * counts[2])
    counts[2] += 1
    scr = scratch(scene, tally)
    cap = trees.shape[1]
    q, new, nxt = np.empty(7), np.empty(7), np.empty(7)
    for it in range(iterations):
        a = (counts[2] + it) % 2
        b = 1 - a
        if counts[0] >= cap - 1 or counts[1] >= cap - 1:
            break
        for k in range(7):
            q[k] = lo[k] + np.random.random() * (hi[k] - lo[k])
        near = _nearest(trees[a], counts[a], q)
        _toward(trees[a, near], q, step, new)
        if not edge_free(trees[a, near], new, resolution, scene, scr):
            continue
        ia = _grow(trees, parents, counts, a, new, near)
        # Connect the other tree to the new state, one step at a time.
        cur = _nearest(trees[b], counts[b], new)
        while counts[b] < cap - 1:
            reached = _toward(trees[b, cur], new, step, nxt)
            if not edge_free(trees[b, cur], nxt, resolution, scene, scr):
                break
            cur = _grow(trees, parents, counts, b, nxt, cur)
            if reached:
                return _join(trees, parents, a, ia, b, cur)
    return np.zeros((0, 7))


@njit(cache=True)
def _grow(trees, parents, counts, t, state, parent) -> int:
    """Adds ``state`` to tree ``t`` under node ``parent``; its index."""
    i = counts[t]
    trees[t, i] = state
    parents[t, i] = parent
    counts[t] += 1
    return i


@njit(cache=True)
def _branch(tree, parents, i):
    out = []
    while i >= 0:
        out.append(tree[i].copy())
        i = parents[i]
    return out


@njit(cache=True)
def _join(trees, parents, a, ia, b, ib):
    """The path root 0 (start) ... root 1 (goal) through the meeting states."""
    pa = _branch(trees[a], parents[a], ia)
    pb = _branch(trees[b], parents[b], ib)
    start_side, goal_side = (pa, pb) if a == 0 else (pb, pa)
    n = len(start_side) + len(goal_side) - 1
    out = np.empty((n, 7))
    for i in range(len(start_side)):
        out[i] = start_side[len(start_side) - 1 - i]
    for j in range(1, len(goal_side)):
        out[len(start_side) - 1 + j] = goal_side[j]
    return out


@njit(cache=True)
def densify(path, delta):
    """The path's states and, on each segment (a, b), ceil(max|b - a| / delta) - 1 more
    between them, evenly (``interpolate``'s cut)."""
    n = path.shape[0]
    steps = np.empty(n - 1, dtype=np.int64)
    for i in range(n - 1):
        steps[i] = motion_steps(path[i], path[i + 1], delta)
    out = np.empty((int(steps.sum()) + 1, 7))
    k = 0
    for i in range(n - 1):
        for j in range(steps[i]):
            out[k] = path[i] + (path[i + 1] - path[i]) * (j / steps[i])
            k += 1
    out[k] = path[n - 1]
    return out


@njit(cache=True)
def _farthest(nodes, resolution, scene, scr):
    """Each state joined to the farthest later one it reaches straight: the kept states, or
    (0, 7) when a stretch of the path itself is not free at ``resolution``. Each state is
    checked once, however many joinings end at it (most joinings tried fail)."""
    keep = [0]
    n = nodes.shape[0]
    seen = np.zeros(n, dtype=np.int8)  # 0 unchecked, 1 free, 2 not
    while keep[-1] < n - 1:
        i = keep[-1]
        j = n - 1
        while j > i:
            if seen[j] == 0:
                seen[j] = 1 if _free(nodes[j], scene, scr) else 2
            if seen[j] == 1 and _between_free(nodes[i], nodes[j], resolution, scene, scr):
                break
            j -= 1
        if j == i:
            return np.zeros((0, 7))
        keep.append(j)
    out = np.empty((len(keep), 7))
    for k in range(len(keep)):
        out[k] = nodes[keep[k]]
    return out


@njit(cache=True)
def shorten(path, delta, resolution, scene, tally):
    """The rope shortcut: the path cut into states every ``delta``, each joined to the
    farthest later one it reaches, then the same backwards; every joining checked at
    ``resolution``. Few waypoints, taut: the arm stops at every waypoint, so fewer is faster.
    (0, 7) when a stretch of the path itself is not free at ``resolution``. One order only:
    starting backwards as well found paths 1-2 % shorter on MotionBenchMaker at a quarter
    more planning time (``benchmarks/bench_mbm.py``)."""
    scr = scratch(scene, tally)
    one = _farthest(densify(path, delta), resolution, scene, scr)
    if one.shape[0] == 0:
        return one
    two = _farthest(densify(one[::-1].copy(), delta), resolution, scene, scr)
    if two.shape[0] == 0:
        return one
    return two[::-1].copy()


@njit(cache=True)
def path_free(path, resolution, scene, tally) -> bool:
    """Whether every stretch of a (K, 7) path is free at ``resolution`` (its first state is
    taken as free): by clearance, many steps per evaluation where the arm is in the open
    (:func:`~mmrf_cli.motion.sphere_clearance.segment_free`, the same answer)."""
    for i in range(path.shape[0] - 1):
        if not segment_free(path[i], path[i + 1], resolution, scene, tally):
            return False
    return True
