"""The sphere model of the Panda: its chain and spheres, and scenes of primitives to check.

The model (``panda_spheres.json``, written by ``python -m mmrf_cli.sim.sphere_fit`` from
pybullet's collision meshes) covers every link, the fingers and a held block by spheres, so
that it is conservative: where the model is free, pybullet's meshes are free
(``tests/test_sphere_model.py`` samples every hull and random scenes). Obstacles are checked
as exact primitives. A :class:`SphereScene` is one scene's obstacles, packed for the kernels
of :mod:`mmrf_cli.motion.sphere_kernels`; its :meth:`SphereScene.free` checks many
configurations in one call.

Self-collision: the pairs of links that pybullet checks (all but parent and child) less those
whose meshes cannot meet within the joint limits (:data:`SELF_PAIRS`, found by sampling in
``tests/test_sphere_model.py``), and the held block against the base and links 1-7.
"""

from __future__ import annotations

import functools
import json
import math
from collections import OrderedDict
from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np

from mmrf_cli.core.primitives import Kind, Primitive, quat_matrix, rpy_quat
from mmrf_cli.errors import MmrfError

MODEL_FILE = Path(__file__).with_name("panda_spheres.json")
#: pybullet link index -> model link (see :mod:`mmrf_cli.motion.sphere_kernels`).
MODEL_LINK = {-1: 0, **{i: i + 1 for i in range(7)}, 8: 8, 9: 9, 10: 10}
HELD = 11
#: Link pairs checked against each other (model links). Pairs within two joints of each
#: other, and the wrist (link 7) against the hand, are left out: their meshes touch in no
#: configuration within the limits, or, for link 7 and the hand, in every one (pybullet's
#: checks skip that pair too).
SELF_PAIRS = ((0, 5), (0, 6), (0, 7), (0, 8), (0, 9), (0, 10), (1, 5), (1, 6), (1, 7),
              (1, 8), (1, 9), (1, 10), (2, 5), (2, 6), (2, 7), (2, 8), (2, 9), (2, 10),
              (3, 8), (3, 9), (3, 10), (4, 8), (4, 9), (4, 10))
#: A held block is covered by the spheres around the 27 cells of a 3 x 3 x 3 split of it.
HELD_SPLIT = 3
#: Added to each cell's sphere [m]: its corners lie on the sphere, not just inside.
HELD_PAD = 5e-4
#: Most spheres in a group of one link's (see :meth:`SphereModel.packed`).
GROUP_SIZE = 8
#: Packings of the model (with and without a held block) kept for reuse.
PACKINGS_KEPT = 8


def _transform(xyz: Sequence[float], rpy: Sequence[float]) -> np.ndarray:
    """(4, 4) transform of a URDF origin: ``xyz`` [m], fixed-axis ``rpy`` [rad]."""
    return pose_matrix(xyz, rpy_quat(*rpy))


def pose_matrix(position: Sequence[float], orientation: Sequence[float]) -> np.ndarray:
    """(4, 4) transform of a pose: (3,) position [m], (4,) quaternion (x, y, z, w)."""
    t = np.eye(4)
    t[:3, :3] = quat_matrix(orientation)
    t[:3, 3] = position
    return t


class SphereModel:
    """The Panda's chain and spheres, as arrays the kernels take."""

    def __init__(self, path: Path = MODEL_FILE) -> None:
        data = json.loads(path.read_text())
        ch = data["chain"]
        self.origins = np.array([_transform(j["xyz"], j["rpy"]) for j in ch["arm"]])
        self.hand = _transform(ch["flange"]["xyz"], ch["flange"]["rpy"]) @ _transform(
            ch["hand"]["xyz"], ch["hand"]["rpy"]
        )
        self.finger_origins = np.array([_transform(f["xyz"], f["rpy"]) for f in ch["fingers"]])
        self.finger_axes = np.array([f["axis"] for f in ch["fingers"]], dtype=float)
        self.grasp = _transform(ch["grasp"]["xyz"], ch["grasp"]["rpy"])
        per_link: dict[int, np.ndarray] = {
            MODEL_LINK[int(k)]: np.array(v, dtype=float) for k, v in data["spheres"].items()
        }
        self.link_spheres = per_link
        w = data["wrist"]
        table = np.array([[c == "1" for c in row] for row in w["rows"]], dtype=np.bool_)
        self.wrist = (table, np.array([*w["lo"], w["step"]], dtype=float))
        self._packings: OrderedDict[bytes, tuple[np.ndarray, ...]] = OrderedDict()

    @property
    def count(self) -> int:
        """Spheres on the arm and hand."""
        return sum(len(s) for s in self.link_spheres.values())

    def chain(self, base: np.ndarray) -> np.ndarray:
        """(13, 4, 4) the chain as :func:`~mmrf_cli.motion.sphere_kernels.frames` takes it."""
        axes = np.zeros((4, 4))
        axes[:2, :3] = self.finger_axes
        return np.array(
            [base, *self.origins, self.hand, *self.finger_origins, self.grasp, axes], dtype=float
        )

    def packed(self, held: np.ndarray | None = None) -> tuple[np.ndarray, ...]:
        """(local spheres (N, 4), start of each link's (13,), bounding sphere of each link
        (12, 4), radius -1 where a link has none, groups (G, 6), first group of each link
        (13,)) with ``held`` (H, 4) spheres in the grasp frame, or none. A link's spheres are
        split into groups of at most :data:`GROUP_SIZE` neighbours, each a row (bounding
        sphere (4), first sphere, end sphere), so a check near an obstacle tests a few groups
        and the spheres of those that meet it. Kept for the last few ``held`` (every scene of
        a query packs one)."""
        key = b"" if held is None else np.asarray(held, dtype=float).tobytes()
        hit = self._packings.get(key)
        if hit is None:
            hit = self._packings[key] = self._pack(held)
            if len(self._packings) > PACKINGS_KEPT:
                self._packings.popitem(last=False)
        else:
            self._packings.move_to_end(key)
        return hit

    def _pack(self, held: np.ndarray | None) -> tuple[np.ndarray, ...]:
        links = dict(self.link_spheres)
        if held is not None and len(held):
            links[HELD] = np.asarray(held, dtype=float)
        local, starts, groups, gstarts, n = [], [0], [], [0], 0
        coarse = np.zeros((HELD + 1, 4))
        coarse[:, 3] = -1.0
        for link in range(HELD + 1):
            s = links.get(link, np.zeros((0, 4)))
            if len(s):
                coarse[link] = _bounding(s)
                for part in _split(s):
                    groups.append([*_bounding(part), n, n + len(part)])
                    local.append(part)
                    n += len(part)
            starts.append(n)
            gstarts.append(len(groups))
        return (np.vstack(local), np.array(starts, dtype=np.int64), coarse,
                np.array(groups, dtype=float).reshape(-1, 6), np.array(gstarts, dtype=np.int64))


def _bounding(s: np.ndarray) -> np.ndarray:
    """(4,) a sphere around the spheres ``s`` (n, 4): centred between their extremes."""
    c = 0.5 * (s[:, :3].min(0) + s[:, :3].max(0))
    return np.array([*c, float(np.max(np.linalg.norm(s[:, :3] - c, axis=1) + s[:, 3]))])


def _split(s: np.ndarray) -> list[np.ndarray]:
    """``s`` (n, 4) in groups of at most :data:`GROUP_SIZE`: halved across the widest spread
    of the centres until small enough, so each group's spheres are neighbours."""
    if len(s) <= GROUP_SIZE:
        return [s]
    axis = int(np.argmax(np.ptp(s[:, :3], axis=0)))
    order = np.argsort(s[:, axis], kind="stable")
    half = len(s) // 2
    return [*_split(s[order[:half]]), *_split(s[order[half:]])]


@functools.cache
def panda_model() -> SphereModel:
    """The model of ``panda_spheres.json``, read once."""
    return SphereModel()


def block_spheres(
    half: float, position: Sequence[float], orientation: Sequence[float]
) -> np.ndarray:
    """(27, 4) spheres covering a cube of half size ``half`` [m] at a pose in the grasp frame
    (read-only: kept for the last few grasps)."""
    return _block_spheres(float(half), tuple(map(float, position)),
                          tuple(map(float, orientation)))


@functools.lru_cache(maxsize=PACKINGS_KEPT)
def _block_spheres(half: float, position: tuple, orientation: tuple) -> np.ndarray:
    n = HELD_SPLIT
    cell = 2 * half / n
    t = pose_matrix(position, orientation)
    out = []
    for i in range(n):
        for j in range(n):
            for k in range(n):
                c = np.array([i, j, k]) * cell - half + cell / 2
                out.append([*(t[:3, :3] @ c + t[:3, 3]), cell * math.sqrt(3) / 2 + HELD_PAD])
    spheres = np.array(out)
    spheres.flags.writeable = False
    return spheres


def pack(obstacles: Iterable[tuple[Primitive, int]]) -> np.ndarray:
    """(K, 18) obstacle rows (see :mod:`~mmrf_cli.motion.sphere_kernels`) of (primitive, bit
    mask of the model links it never collides with) pairs."""
    from mmrf_cli.motion.sphere_kernels import BOX, CYLINDER, OBSTACLE_WIDTH, SPHERE

    kinds = {Kind.BOX: BOX, Kind.CYLINDER: CYLINDER, Kind.SPHERE: SPHERE}
    rows = []
    for prim, mask in obstacles:
        dims = [*prim.dims, 0.0, 0.0][:3]
        reach = {Kind.BOX: math.sqrt(sum(d * d for d in dims)),
                 Kind.CYLINDER: math.hypot(dims[0], dims[1]), Kind.SPHERE: dims[0]}[prim.kind]
        rows.append([kinds[prim.kind], float(mask), *prim.position,
                     *prim.rotation().ravel(), *dims, reach])
    return np.array(rows, dtype=float).reshape(-1, OBSTACLE_WIDTH)


class SphereScene:
    """One scene for the sphere model: the robot base, obstacles, and what is held.

    Args:
        obstacles: (primitive, bit mask of model links exempt from it) pairs.
        base: (4, 4) pose of the robot base.
        model: the sphere model (default: the Panda's).
    """

    def __init__(
        self,
        obstacles: Iterable[tuple[Primitive, int]],
        base: np.ndarray | None = None,
        model: SphereModel | None = None,
    ) -> None:
        self.model = model or panda_model()
        self.base = np.eye(4) if base is None else np.asarray(base, dtype=float)
        self.obstacles = pack(obstacles)
        self._pairs_free = np.array(SELF_PAIRS, dtype=np.int64)
        self._pairs_held = np.array(
            [*SELF_PAIRS, *((HELD, link) for link in range(8))], dtype=np.int64
        )
        self._plain = self.model.packed()
        self._held_key: tuple | None = None
        self._held_packed: tuple[np.ndarray, ...] = self._plain

        self._chain = self.model.chain(self.base)
        self._culled: dict[tuple, np.ndarray] = {}  # (finger, held's bound) -> rows

    def free(
        self,
        qs: np.ndarray,
        *,
        finger: float = 0.04,
        held: tuple[float, Sequence[float], Sequence[float]] | None = None,
        stop_at_first: bool = False,
    ) -> np.ndarray:
        """(M,) whether each of (M, 7) configurations [rad] is free in the model.

        Args:
            qs: (M, 7) joint angles [rad] (one (7,) row is taken as M = 1).
            finger: each finger's opening [m].
            held: (half size [m], position, quaternion in the grasp frame) of a held cube,
                or None.
            stop_at_first: leave the rows after the first colliding one False, unchecked.
        """
        q = np.ascontiguousarray(np.atleast_2d(np.asarray(qs, dtype=float)))
        if q.ndim != 2 or q.shape[1] != 7:
            raise MmrfError(f"configurations must be (M, 7), got shape {q.shape}")
        return self._free(q, finger, held, stop_at_first)

    def _free(self, q: np.ndarray, finger: float, held: tuple | None, stop: bool) -> np.ndarray:
        from mmrf_cli.motion.sphere_kernels import batch_free

        return batch_free(q, *self.kernel_scene(finger, held), stop)

    def kernel_scene(
        self,
        finger: float = 0.04,
        held: tuple[float, Sequence[float], Sequence[float]] | None = None,
    ) -> tuple[np.ndarray, ...]:
        """The scene as :mod:`~mmrf_cli.motion.sphere_rrt` takes it: (chain, (1,) finger,
        spheres, starts, coarse, groups, group starts, obstacles, pairs, wrist table, wrist
        grid)."""
        model, pairs = self._packed(held)
        table, grid = self.model.wrist
        obstacles = self._out_of_reach(model[2], float(finger), held is not None)
        return (self._chain, np.array([float(finger)]), *model, obstacles, pairs, table, grid)

    def _out_of_reach(self, coarse: np.ndarray, finger: float, held: bool) -> np.ndarray:
        """The obstacle rows with, in their masks, the links that cannot reach them in any
        configuration: farther from joint 1 than the chain's offsets add up to (the links
        near the base never meet a shelf across the room, so their tests are skipped)."""
        key = (finger, coarse[HELD].tobytes() if held else b"")
        hit = self._culled.get(key)
        if hit is not None:
            return hit
        from mmrf_cli.motion.sphere_clearance import reach

        bound = reach(self._chain, coarse, finger)[0] + np.maximum(coarse[:, 3], 0.0)
        joint1 = (self._chain[0] @ self._chain[1])[:3, 3]
        far = (np.linalg.norm(self.obstacles[:, 2:5] - joint1, axis=1)
               - self.obstacles[:, 17])[:, None] >= bound[None, :]
        far[:, 0] = False  # the base: ``spares_base`` decides
        far &= coarse[:, 3][None, :] >= 0
        bits = (far * (1 << np.arange(len(bound)))).sum(axis=1)
        culled = self.obstacles.copy()
        culled[:, 1] = (self.obstacles[:, 1].astype(np.int64) | bits).astype(float)
        if len(self._culled) >= PACKINGS_KEPT:  # a loop alternates between a few
            self._culled.pop(next(iter(self._culled)))
        self._culled[key] = culled
        return culled

    def _packed(self, held: tuple | None) -> tuple[tuple[np.ndarray, ...], np.ndarray]:
        if held is None:
            return self._plain, self._pairs_free
        key = (float(held[0]), tuple(held[1]), tuple(held[2]))
        if key != self._held_key:
            self._held_key = key
            self._held_packed = self.model.packed(block_spheres(*key))
        return self._held_packed, self._pairs_held

    def world_spheres(self, q: Sequence[float], finger: float = 0.04) -> dict[int, np.ndarray]:
        """Model link -> (n, 4) its spheres in the world at ``q`` (for tests and views)."""
        from mmrf_cli.motion.sphere_kernels import frames

        m = self.model
        fr = frames(np.asarray(q, dtype=float), self._chain, float(finger))
        out = {}
        for link, s in m.link_spheres.items():
            w = s[:, :3] @ fr[link][:3, :3].T + fr[link][:3, 3]
            out[link] = np.hstack([w, s[:, 3:]])
        return out
