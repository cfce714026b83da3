"""Fits the sphere model of the Panda to pybullet's collision meshes, and reads its chain.

pybullet collides each link of the Panda as the convex hull of its collision mesh's vertices
(``pybullet_data/franka_panda/meshes/collision``). :func:`fit` covers every hull by spheres
that stick out of it little: a candidate sphere is centred at a point of the hull with the
radius of the largest ball inside the hull there plus :data:`BULGE`, and a greedy set cover
picks candidates until every point sampled on and inside the hull is held; denser samples
then grow the picked spheres until they hold those too, plus :data:`PAD`. :func:`chain` reads
the joint origins and axes from the URDF, so the model's forward kinematics uses the same
numbers as pybullet.

``python -m mmrf_cli.sim.sphere_fit`` writes ``mmrf_cli/motion/panda_spheres.json``, which the
motion layer reads (it never imports pybullet). ``tests/test_sphere_model.py`` checks that
every sampled point of every hull lies inside a sphere and that the model's frames are
pybullet's.
"""

from __future__ import annotations

import json
import math
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from mmrf_cli.core.primitives import quat_matrix, rpy_quat

#: Every sphere's radius exceeds its farthest sampled point by this [m]: room for the points
#: between the samples and for pybullet's collision margin.
PAD = 0.002
#: A sphere reaches at most this far [m] past the face of its hull nearest its centre. Less
#: bulge is a tighter model (fewer false collisions near contact) and more spheres: 8 mm
#: gives 485 spheres; 12 mm about 270; 20 mm about 120.
BULGE = 0.008
#: Directions over which the hull's support function is sampled to find how deep a point
#: lies: the depth's error is under 0.1 mm for these hulls.
DIRECTIONS = 3000
#: At most this many candidate centres per link, drawn from the fitting samples.
CANDIDATES = 20_000
#: pybullet's link index -> the URDF's link name.
LINK_NAMES = {
    -1: "panda_link0",
    **{i: f"panda_link{i + 1}" for i in range(7)},
    8: "panda_hand",
    9: "panda_leftfinger",
    10: "panda_rightfinger",
}
OUT = Path(__file__).resolve().parents[1] / "motion" / "panda_spheres.json"


def urdf_path() -> Path:
    """pybullet_data's Panda URDF."""
    import pybullet_data

    return Path(pybullet_data.getDataPath()) / "franka_panda" / "panda.urdf"


def _floats(text: str | None, default: str = "0 0 0") -> list[float]:
    return [float(v) for v in (text or default).split()]


def chain(urdf: Path | None = None) -> dict[str, object]:
    """The Panda's joints as the URDF gives them: per joint ``xyz``, ``rpy`` (its origin in
    its parent link's frame [m], [rad]) and ``axis``, for the seven arm joints, then the fixed
    joints to the hand and the grasp target and the two finger joints."""
    root = ET.parse(urdf or urdf_path()).getroot()
    joints = {j.get("name"): j for j in root.findall("joint")}

    def spec(name: str) -> dict[str, list[float]]:
        j = joints[name]
        o, a = j.find("origin"), j.find("axis")
        return {
            "xyz": _floats(o.get("xyz") if o is not None else None),
            "rpy": _floats(o.get("rpy") if o is not None else None),
            "axis": _floats(a.get("xyz") if a is not None else None, "0 0 1"),
        }

    return {
        "arm": [spec(f"panda_joint{i}") for i in range(1, 8)],
        "flange": spec("panda_joint8"),
        "hand": spec("panda_hand_joint"),
        "grasp": spec("panda_grasptarget_hand"),
        "fingers": [spec("panda_finger_joint1"), spec("panda_finger_joint2")],
    }


def link_mesh(link: int, urdf: Path | None = None) -> tuple[np.ndarray, np.ndarray]:
    """(V, 3) vertices [m] and (F, 3) triangles of link ``link``'s collision mesh, in the
    link's frame (the collision origin applied)."""
    path = urdf or urdf_path()
    root = ET.parse(path).getroot()
    node = next(n for n in root.findall("link") if n.get("name") == LINK_NAMES[link])
    col = node.find("collision")
    mesh = col.find("geometry/mesh").get("filename").replace("package://", "")
    o = col.find("origin")
    rot = quat_matrix(rpy_quat(*_floats(o.get("rpy") if o is not None else None)))
    off = np.array(_floats(o.get("xyz") if o is not None else None))
    verts, faces = [], []
    for line in (path.parent / mesh).read_text().splitlines():
        if line.startswith("v "):
            verts.append([float(v) for v in line.split()[1:4]])
        elif line.startswith("f "):
            faces.append([int(v.split("/")[0]) - 1 for v in line.split()[1:4]])
    return np.array(verts) @ rot.T + off, np.array(faces)


def sample_hull(link: int, n: int, rng: np.random.Generator) -> np.ndarray:
    """(N', 3) points of link ``link``'s collision hull [m]: its vertices, ``n`` points on its
    faces (uniform by area), and ``n // 2`` inside it (a face point pulled toward another)."""
    v, f = link_mesh(link)
    tri = v[f]
    area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    pick = rng.choice(len(f), size=n, p=area / area.sum())
    a, b = rng.random((2, n, 1))
    flip = (a + b) > 1
    a, b = np.where(flip, 1 - a, a), np.where(flip, 1 - b, b)
    t = tri[pick]
    surface = t[:, 0] + a * (t[:, 1] - t[:, 0]) + b * (t[:, 2] - t[:, 0])
    other = surface[rng.permutation(n)[: n // 2]]
    inner = surface[: n // 2] + rng.random((n // 2, 1)) * (other - surface[: n // 2])
    return np.vstack([v, surface, inner])


def _directions(n: int) -> np.ndarray:
    """(n, 3) unit vectors spread evenly over the sphere (a Fibonacci lattice)."""
    i = np.arange(n) + 0.5
    z = 1.0 - 2.0 * i / n
    r = np.sqrt(1.0 - z * z)
    phi = i * math.pi * (3.0 - math.sqrt(5.0))
    return np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)


def depth(points: np.ndarray, vertices: np.ndarray, n: int = DIRECTIONS) -> np.ndarray:
    """(N,) how deep each of (N, 3) points lies in the convex hull of (V, 3) vertices [m]:
    the least, over ``n`` directions u, of the support h(u) = max_v u.v less u.p (negative
    outside the hull)."""
    u = _directions(n)
    support = (vertices @ u.T).max(axis=0)
    return (support[None, :] - points @ u.T).min(axis=1)


def _need(points: np.ndarray, spheres: np.ndarray) -> np.ndarray:
    """(S, N) how far [m] each of (N, 3) points lies outside each of (S, 4) spheres."""
    d2 = ((spheres[:, None, :3] - points[None, :, :]) ** 2).sum(axis=2)
    return np.sqrt(d2) - spheres[:, 3:4]


def _holds(points: np.ndarray, spheres: np.ndarray) -> np.ndarray:
    """(S, N) whether each of (S, 4) spheres holds each of (N, 3) points, a few spheres at a
    time (memory)."""
    return np.concatenate([_need(points, part) <= 0.0
                           for part in np.array_split(spheres, max(1, len(spheres) // 100))])


def _cover(points: np.ndarray, spheres: np.ndarray) -> np.ndarray:
    """(K,) indices of a greedy set cover of ``points`` (N, 3) by candidate ``spheres`` (C, 4):
    each round takes the sphere that holds the most points not yet held."""
    holds = _holds(points, spheres)
    left = np.ones(len(points), dtype=bool)
    picked: list[int] = []
    counts = holds.sum(axis=1)
    while left.any():
        best = int(np.argmax(counts))
        if counts[best] == 0:
            raise ValueError(f"{int(left.sum())} points lie in no candidate sphere")
        picked.append(best)
        newly = holds[best] & left
        left &= ~holds[best]
        counts -= holds[:, newly].sum(axis=1)
    return np.array(picked)


def fit_link(link: int, bulge: float = BULGE, seed: int = 0, samples: int = 6000) -> np.ndarray:
    """(K, 4) spheres (centre [m], radius [m]) covering link ``link``'s hull, each reaching at
    most about ``bulge`` [m] out of it (plus :data:`PAD`)."""
    rng = np.random.default_rng([seed, link + 1])
    vertices, _ = link_mesh(link)
    pts = sample_hull(link, samples, rng)
    centres = pts[rng.permutation(len(pts))[:CANDIDATES]]
    candidates = np.column_stack([centres, np.maximum(depth(centres, vertices), 0.0) + bulge])
    # A point no candidate holds (a sharp corner) is a candidate itself.
    alone = pts[~_holds(pts, candidates).any(axis=0)]
    if len(alone):
        candidates = np.vstack([candidates, np.column_stack(
            [alone, np.maximum(depth(alone, vertices), 0.0) + bulge])])
    spheres = candidates[_cover(pts, candidates)].copy()
    # Denser samples of the same hull: each one outside every sphere grows the sphere that
    # needs the least growth to hold it (the gaps between the fitting samples close).
    check = sample_hull(link, 10 * samples, np.random.default_rng([seed, link + 1, 1]))
    grow = np.zeros(len(spheres))
    for part in np.array_split(check, max(1, len(check) // 4000)):
        need = _need(part, spheres)
        best = np.argmin(need, axis=0)
        np.maximum.at(grow, best, need[best, np.arange(len(part))])
    spheres[:, 3] += grow
    spheres[:, 3] += PAD
    return spheres


#: The wrist table's step in joints 6 and 7 [rad], and the distance [m] under which a grid
#: point marks its cells: more than any point of the hand moves within a cell (0.31 m from
#: joint 6's axis at most, 0.01 rad in each joint: 6.2 mm).
WRIST_STEP = 0.02
WRIST_DELTA = 0.008
#: Link 5 (pybullet's 4) against link 7 (6), the hand (8) and the fingers (9, 10).
WRIST_PAIRS = ((4, 6), (4, 8), (4, 9), (4, 10))


def wrist_table(step: float = WRIST_STEP, delta: float = WRIST_DELTA) -> dict[str, object]:
    """Where link 5 may meet link 7, the hand or the fingers, as a grid over joints 6 and 7.

    Their relative pose depends on joints 6 and 7 (and the fingers) alone, so pybullet's
    exact distances on a grid decide it: a cell is marked when any of its corners has a pair
    nearer than ``delta`` [m], with the fingers open, half open or closed. Spheres cannot
    do this: link 5's and link 7's overlap in every configuration.
    """
    import pybullet as pb

    from mmrf_cli.core.panda import Q_LOWER, Q_UPPER

    cid = pb.connect(pb.DIRECT)
    try:
        robot = pb.loadURDF(str(urdf_path()), useFixedBase=True,
                            flags=pb.URDF_USE_SELF_COLLISION, physicsClientId=cid)
        lo, hi = (float(Q_LOWER[5]), float(Q_LOWER[6])), (float(Q_UPPER[5]), float(Q_UPPER[6]))
        n = [math.ceil((hi[k] - lo[k]) / step) + 1 for k in range(2)]
        near = np.zeros(n, dtype=bool)
        for i in range(n[0]):
            for j in range(n[1]):
                for finger in (0.0, 0.02, 0.04):
                    q = [0.0, 0.0, 0.0, -1.5, 0.0, lo[0] + i * step, lo[1] + j * step]
                    pb.resetJointStatesMultiDof(
                        robot, [0, 1, 2, 3, 4, 5, 6, 9, 10], [[v] for v in q] + [[finger]] * 2,
                        physicsClientId=cid)
                    if any(pb.getClosestPoints(robot, robot, delta, linkIndexA=a, linkIndexB=b,
                                               physicsClientId=cid) for a, b in WRIST_PAIRS):
                        near[i, j] = True
                        break
    finally:
        pb.disconnect(cid)
    cells = near[:-1, :-1] | near[1:, :-1] | near[:-1, 1:] | near[1:, 1:]
    return {"lo": list(lo), "step": step, "delta": delta,
            "rows": ["".join("1" if c else "0" for c in row) for row in cells]}


def fit(seed: int = 0) -> dict[str, object]:
    """The whole model: the chain, every link's spheres and the wrist table."""
    return {
        "wrist": wrist_table(),
        "source": "pybullet_data/franka_panda (collision meshes); mmrf_cli.sim.sphere_fit",
        "pad": PAD,
        "bulge": BULGE,
        "seed": seed,
        "chain": chain(),
        "spheres": {str(link): fit_link(link, seed=seed).round(5).tolist()
                    for link in LINK_NAMES},
    }


def main(argv: list[str]) -> int:
    """Writes the model to ``argv[0]`` (default :data:`OUT`)."""
    out = Path(argv[0]) if argv else OUT
    model = fit()
    out.write_text(json.dumps(model, indent=1) + "\n")
    n = sum(len(s) for s in model["spheres"].values())  # type: ignore[union-attr]
    print(f"{out}: {n} spheres")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
