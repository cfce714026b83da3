"""A straight motion on the sphere model checked by clearance: many steps per evaluation.

A configuration's clearance is how far each link's spheres are from every obstacle and from
the links it is paired with. Between two configurations of a straight motion, no point of
link ``l`` moves farther than ``sum_j |dq_j| R[j, l]``, where ``R[j, l]`` bounds the distance
from joint ``j``'s origin to any point of the link (the chain's offsets, added up). A step
that moves every link less than its clearance, and every pair less than theirs, is free:
the configurations it covers need no check of their own. Seen from the nearer link of a
self-collision pair, only the joints after it move the other, so pairs close slowly.

A distance costs about four yes-or-no tests (no early exit once a sphere is clear), so
where the arm passes close to something and an evaluation covers few steps, the next steps
get the plain test, more of them each time (:data:`WORTH`, :data:`MAX_PLAIN`); in the open
one evaluation covers up to :data:`MAX_ADVANCE` steps. :func:`segment_free` so says exactly
what checking every ``resolution`` step says (the same spheres and primitives, the same
wrist table at every step; only ties at zero distance may differ,
``tests/test_sphere_clearance.py``). It checks a path's final stretches
(:func:`~mmrf_cli.motion.sphere_rrt.path_free`); the search, whose motions mostly end at an
obstacle, keeps the plain test.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from mmrf_cli.motion.sphere_kernels import (
    HELD,
    N_LINKS,
    SPHERE,
    config_collides,
    frames_into,
    motion_steps,
    place,
    solid_distance2,
    wrist_near,
)

#: One evaluation certifies at most this many steps: the clearance is computed only up to
#: what that needs, so that far obstacles are dismissed by their bounding spheres.
MAX_ADVANCE = 16
#: An evaluation certifying fewer steps than this did not pay for its distances: the next
#: steps get plain tests, twice as many each time, up to MAX_PLAIN.
WORTH = 6
MAX_PLAIN = 32
#: A step is certified only with this much clearance to spare [m] (rounding).
SLACK = 1e-9


@njit(cache=True, fastmath=True, inline="always")
def _distance(x: float, y: float, z: float, obs: np.ndarray, i: int) -> float:
    """Distance [m] from the point (x, y, z) to the solid of obstacle row ``i`` (0 inside a
    box or a cylinder, negative inside a sphere): a sphere of radius r about the point meets
    the solid exactly when the distance is below r."""
    dx, dy, dz = x - obs[i, 2], y - obs[i, 3], z - obs[i, 4]
    if int(obs[i, 0]) == SPHERE:
        return np.sqrt(dx * dx + dy * dy + dz * dz) - obs[i, 17]
    return np.sqrt(solid_distance2(dx, dy, dz, obs, i))


@njit(cache=True, fastmath=True, inline="always")
def _gap(a: np.ndarray, i: int, b: np.ndarray, j: int) -> float:
    """Distance [m] between the surfaces of spheres a[i] and b[j] (negative: overlapping)."""
    ex, ey, ez = a[i, 0] - b[j, 0], a[i, 1] - b[j, 1], a[i, 2] - b[j, 2]
    return np.sqrt(ex * ex + ey * ey + ez * ez) - a[i, 3] - b[j, 3]


@njit(cache=True, fastmath=True)
def reach(chain: np.ndarray, coarse: np.ndarray, finger: float) -> np.ndarray:
    """(7, 12) bounds [m] on the distance from each arm joint's origin to any sphere centre
    of each model link it turns (0 where it turns none): the chain's offsets from the joint
    to the link, added up, plus the link's bounding sphere's offset and radius."""
    out = np.zeros((7, N_LINKS))
    off = np.zeros(N_LINKS)  # distance from link 1's origin to each link's, along the chain
    for k in range(2, 9):
        off[k] = off[k - 1] + np.sqrt(chain[k, 0, 3] ** 2 + chain[k, 1, 3] ** 2
                                      + chain[k, 2, 3] ** 2)
    for k in range(9, 12):  # the fingers (they slide by ``finger``) and the grasp frame
        off[k] = off[8] + np.sqrt(chain[k, 0, 3] ** 2 + chain[k, 1, 3] ** 2
                                  + chain[k, 2, 3] ** 2) + (finger if k < HELD else 0.0)
    for link in range(1, N_LINKS):
        if coarse[link, 3] < 0:
            continue
        local = np.sqrt(coarse[link, 0] ** 2 + coarse[link, 1] ** 2 + coarse[link, 2] ** 2)
        for j in range(min(link, 7)):  # joint j turns link j + 1 and all after it
            out[j, link] = off[link] - off[j + 1] + local + coarse[link, 3]
    return out


@njit(cache=True, fastmath=True)
def _link_clearance(
    fr: np.ndarray, link: int, best: float, spheres: np.ndarray, starts: np.ndarray,
    cw: np.ndarray, groups: np.ndarray, gstarts: np.ndarray, gw: np.ndarray,
    world: np.ndarray, obstacles: np.ndarray, placed: np.ndarray,
) -> float:
    """The smallest clearance [m] of ``link``'s spheres to the obstacles, or ``best`` if
    that is smaller (the search is cut there: bounding spheres dismiss what is farther)."""
    bit = 1 << link
    for k in range(obstacles.shape[0]):
        if int(obstacles[k, 1]) & bit:
            continue
        dx, dy, dz = cw[link, 0] - obstacles[k, 2], cw[link, 1] - obstacles[k, 3], \
            cw[link, 2] - obstacles[k, 4]
        if np.sqrt(dx * dx + dy * dy + dz * dz) - obstacles[k, 17] - cw[link, 3] >= best:
            continue
        if _distance(cw[link, 0], cw[link, 1], cw[link, 2], obstacles, k) - cw[link, 3] >= best:
            continue
        _place_link(fr, link, spheres, starts, groups, gstarts, world, gw, placed)
        for g in range(gstarts[link], gstarts[link + 1]):
            if _distance(gw[g, 0], gw[g, 1], gw[g, 2], obstacles, k) - gw[g, 3] >= best:
                continue
            for i in range(int(groups[g, 4]), int(groups[g, 5])):
                d = _distance(world[i, 0], world[i, 1], world[i, 2], obstacles, k) - world[i, 3]
                if d < best:
                    best = d
            if best < 0.0:
                return best
    return best


@njit(cache=True, fastmath=True)
def _pair_clearance(
    fr: np.ndarray, a: int, b: int, best: float, spheres: np.ndarray, starts: np.ndarray,
    cw: np.ndarray, groups: np.ndarray, gstarts: np.ndarray, gw: np.ndarray,
    world: np.ndarray, placed: np.ndarray,
) -> float:
    """The smallest gap [m] between the spheres of links ``a`` and ``b``, or ``best`` if that
    is smaller."""
    if _gap(cw, a, cw, b) >= best:
        return best
    _place_link(fr, a, spheres, starts, groups, gstarts, world, gw, placed)
    _place_link(fr, b, spheres, starts, groups, gstarts, world, gw, placed)
    for ga in range(gstarts[a], gstarts[a + 1]):
        if _gap(gw, ga, cw, b) >= best:
            continue
        for gb in range(gstarts[b], gstarts[b + 1]):
            if _gap(gw, ga, gw, gb) >= best:
                continue
            for i in range(int(groups[ga, 4]), int(groups[ga, 5])):
                for j in range(int(groups[gb, 4]), int(groups[gb, 5])):
                    d = _gap(world, i, world, j)
                    if d < best:
                        best = d
            if best < 0.0:
                return best
    return best


@njit(cache=True, fastmath=True, inline="always")
def _place_link(
    fr: np.ndarray, link: int, spheres: np.ndarray, starts: np.ndarray, groups: np.ndarray,
    gstarts: np.ndarray, world: np.ndarray, gw: np.ndarray, placed: np.ndarray,
) -> None:
    """Moves ``link``'s groups and spheres into the world frame, once per configuration."""
    if placed[link]:
        return
    placed[link] = True
    for g in range(gstarts[link], gstarts[link + 1]):
        place(fr, link, groups, g, gw, g)
    for i in range(starts[link], starts[link + 1]):
        place(fr, link, spheres, i, world, i)


@njit(cache=True, fastmath=True)
def _advance(
    q: np.ndarray, scene: tuple, rates: np.ndarray, pair_rates: np.ndarray, most: int,
    fr: np.ndarray,
    cw: np.ndarray, gw: np.ndarray, world: np.ndarray, placed: np.ndarray,
) -> int:
    """How many steps after ``q`` are certified free by its clearance (at most ``most``;
    -1: ``q`` itself collides). ``rates`` (12,): how far each link may move per step [m];
    ``pair_rates`` (P,): how far the links of each pair may move towards each other."""
    chain, finger, spheres, starts, coarse, groups, gstarts, obstacles, pairs, _, _ = scene
    frames_into(q, chain, finger[0], fr)
    for link in range(N_LINKS):
        placed[link] = False
        if coarse[link, 3] >= 0:
            place(fr, link, coarse, link, cw, link)
    steps = most
    for link in range(N_LINKS - 1, 0, -1):  # the hand first: it moves most, and its
        # clearance then cuts the others' searches short
        if coarse[link, 3] < 0 or rates[link] <= 0.0:
            continue  # a link that does not move keeps the clearance it has at the start
        cap = rates[link] * (steps + 1)
        c = _link_clearance(fr, link, cap, spheres, starts, cw, groups, gstarts, gw, world,
                            obstacles, placed)
        if c < 0.0:
            return -1
        steps = min(steps, _steps(c, rates[link]))
    for k in range(pairs.shape[0]):
        a, b = pairs[k, 0], pairs[k, 1]
        rate = pair_rates[k]
        if coarse[a, 3] < 0 or coarse[b, 3] < 0 or rate <= 0.0:
            continue
        c = _pair_clearance(fr, a, b, rate * (steps + 1), spheres, starts, cw, groups,
                            gstarts, gw, world, placed)
        if c < 0.0:
            return -1
        steps = min(steps, _steps(c, rate))
    return steps


@njit(cache=True, fastmath=True)
def _steps(clearance: float, rate: float) -> int:
    """The most whole steps of ``rate`` [m] each that stay below ``clearance`` [m]."""
    n = int(np.ceil((clearance - SLACK) / rate)) - 1
    return max(n, 0)


@njit(cache=True)
def segment_free(a, b, resolution, scene, tally) -> bool:
    """Whether every configuration of the straight motion a -> b at each ``resolution``
    step (as :func:`~mmrf_cli.motion.sphere_rrt.edge_free` cuts it, b included) is free in
    the model, ``a`` taken as free: clearance evaluations, each certifying the steps after
    it that it can (every one of them still looked up in the wrist table)."""
    chain, finger, spheres, starts, coarse, groups, gstarts, obstacles, pairs, table, grid = (
        scene)
    backoff = 1
    n = motion_steps(a, b, resolution)
    bound = reach(chain, coarse, finger[0])
    rates, pair_rates = np.zeros(N_LINKS), np.zeros(pairs.shape[0])
    for j in range(7):
        dq = abs(b[j] - a[j]) / n
        for link in range(N_LINKS):
            rates[link] += dq * bound[j, link]
        for k in range(pairs.shape[0]):
            # Seen from the nearer link of a pair, only the joints after it move the other.
            near, far = min(pairs[k, 0], pairs[k, 1]), max(pairs[k, 0], pairs[k, 1])
            if j >= near:
                pair_rates[k] += dq * bound[j, far]
    fr = np.empty((N_LINKS, 4, 4))
    cw, gw = np.empty((N_LINKS, 4)), np.empty((groups.shape[0], 4))
    world, placed = np.empty((spheres.shape[0], 4)), np.zeros(N_LINKS, dtype=np.bool_)
    hit, ghit = np.empty(obstacles.shape[0], np.int64), np.empty(obstacles.shape[0], np.int64)
    q = np.empty(7)
    i, plain = 0, 0  # the next step to evaluate (all before it free); plain checks due
    while i <= n:
        for k in range(7):
            q[k] = a[k] + (b[k] - a[k]) * (i / n)
        if i > 0 and wrist_near(q, table, grid):
            return False
        tally[0] += 1
        if plain > 0:  # near an obstacle: one yes-or-no test is cheaper than a distance
            frames_into(q, chain, finger[0], fr)
            if i > 0 and config_collides(fr, spheres, starts, coarse, groups, gstarts,
                                         obstacles, pairs, world, cw, gw, hit, ghit):
                return False
            plain -= 1
            i += 1
            continue
        steps = _advance(q, scene, rates, pair_rates, min(MAX_ADVANCE, n - i), fr, cw, gw,
                         world, placed)
        if steps < 0:
            if i > 0:
                return False
            steps = 0  # ``a`` is taken as free, as the sampled check takes it
        if steps < WORTH:  # the distance did not pay: plain tests for a while, then again
            backoff = min(2 * backoff, MAX_PLAIN)
            plain = backoff
        else:
            backoff = 1
        for s in range(i + 1, i + steps + 1):  # certified: only the wrist table is left
            for k in range(7):
                q[k] = a[k] + (b[k] - a[k]) * (s / n)
            if wrist_near(q, table, grid):
                return False
        i += steps + 1
    return True
