"""The stress suite: seeded scenes of the kinds where geometry, not logic, decides.

Run: python benchmarks/stress_scenes.py [--seeds N] [--write]

Without --write, prints the YAML of every scene; with it, rewrites ``scenarios/stress/``
(``mmrf compare --suite stress`` and ``bench_stress.py`` run them). Five kinds, ``--seeds``
scenes each (default 4), every number drawn from ``numpy.random.default_rng(seed)``:

- ``bin``: 2-4 blocks into a bin behind a 10-18 cm wall;
- ``pillar``: a tower of 2-3 built beside a 25-35 cm pillar the blocks stand around;
- ``crowd``: 6-8 blocks in two rows 6.5-8 cm apart, a tower of 4-5 of them;
- ``near``: a tower of 4-6 whose other blocks stand 9-11 cm from its base;
- ``edge``: 4-6 blocks into a 26 x 22 cm region 0.70-0.76 m from the robot base, 3 more into
  a region near it.

Plus the large tasks: ``tower12_near`` (a tower of 12 whose blocks stand 10 cm from its
base), ``edge16`` (16 blocks into two regions, 6 of them into a 26 x 22 cm one 0.75 m from the
base) and ``edge16_crowded`` (8 of them there: more than its part the arm reaches holds at
the samplers' clearances, though the reach bound cannot prove it).
Every scene is valid (``mmrf validate``); whether it is feasible is for the planner to say.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable
from pathlib import Path

import numpy as np
from scale_layouts import COLORS, TAIL
from scale_layouts import HEAD as SCALE_HEAD

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "scenarios" / "stress"
#: The scale scenarios' robot, table and limits, with the scene's own seed.
HEAD = SCALE_HEAD.replace("seed: 0\n", "seed: {seed}\n", 1)
#: Closest the generator puts two blocks' centres unless a kind says otherwise [m].
SPACING = 0.11


def _scene(name: str, seed: int, about: str, blocks: list[tuple[float, float]],
           goal: list[str], obstacles: list[str] = (), regions: list[str] = (),
           time: int = 300) -> str:
    lines = [f"name: {name}", f"description: {about}", HEAD.format(seed=seed).rstrip(), "blocks:"]
    for i, (x, y) in enumerate(blocks):
        lines.append(f"  b{i}: {{size: 0.05, color: {COLORS[i % len(COLORS)]}, "
                     f"position: [{x:.3f}, {y:.3f}], mass: 0.1}}")
    if obstacles:
        lines += ["obstacles:", *obstacles]
    if regions:
        lines += ["regions:", *regions]
    lines += ["goal:", *(f"  - {g}" for g in goal), TAIL.format(time=time).rstrip()]
    return "\n".join(lines) + "\n"


def _spread(rng: np.random.Generator, n: int, box: tuple[float, float, float, float],
            keep_out: Callable[[float, float], bool] = lambda x, y: False,
            spacing: float = SPACING) -> list[tuple[float, float]]:
    """``n`` points in ``box`` (x0, x1, y0, y1) at least ``spacing`` apart, outside
    ``keep_out``, within the arm's comfortable reach (0.32-0.68 m from the base)."""
    out: list[tuple[float, float]] = []
    for _ in range(20_000):
        x, y = float(rng.uniform(box[0], box[1])), float(rng.uniform(box[2], box[3]))
        if not 0.32 <= math.hypot(x, y) <= 0.68 or keep_out(x, y):
            continue
        if all(math.hypot(x - a, y - b) >= spacing for a, b in out):
            out.append((x, y))
            if len(out) == n:
                return out
    raise ValueError(f"{n} blocks do not fit in {box} at {spacing} m")


def _tower(n: int) -> list[str]:
    return [f"on b{i} b{i - 1}" for i in range(1, n)]


def bin_scene(seed: int) -> str:
    rng = np.random.default_rng(seed)
    side = 1 if rng.random() < 0.5 else -1  # the bin to the robot's left or right
    height = float(rng.uniform(0.10, 0.18))
    length = float(rng.uniform(0.24, 0.30))
    bx, by = float(rng.uniform(0.40, 0.50)), float(rng.uniform(0.14, 0.18))
    wall_y = side * 0.25
    bin_y = wall_y + side * (0.01 + 0.005 + by / 2)
    x0 = float(rng.uniform(0.42, 0.50))
    n = int(rng.integers(2, 5)) if bx >= 0.22 else int(rng.integers(2, 4))
    blocks = _spread(rng, n, (0.30, 0.62, -side * 0.25, side * 0.12) if side > 0
                     else (0.30, 0.62, -0.12, 0.25))
    about = (f"Put {n} blocks into a {bx * 100:.0f} x {by * 100:.0f} cm bin behind a "
             f"{height * 100:.0f} cm wall (seed {seed}).")
    return _scene(
        f"bin_{seed}", seed, about, blocks, [f"in b{i} bin" for i in range(n)],
        [f"  wall: {{shape: box, size: [{length:.3f}, 0.02, {height:.3f}], "
         f"position: [{x0:.3f}, {wall_y:.3f}], color: gray}}"],
        [f"  bin: {{center: [{x0:.3f}, {bin_y:.3f}], size: [{bx:.3f}, {by:.3f}]}}"],
    )


def pillar_scene(seed: int) -> str:
    rng = np.random.default_rng(1000 + seed)
    px, py = float(rng.uniform(0.45, 0.52)), float(rng.uniform(-0.10, 0.10))
    radius, height = float(rng.uniform(0.03, 0.05)), float(rng.uniform(0.25, 0.35))
    n = int(rng.integers(3, 6))
    ring = float(rng.uniform(0.12, 0.15))
    start = float(rng.uniform(0, 2 * math.pi))
    blocks = [(px + ring * math.cos(start + 2 * math.pi * k / n),
               py + ring * math.sin(start + 2 * math.pi * k / n)) for k in range(n)]
    k = int(rng.integers(2, 4))
    about = (f"Build a tower of {k} from {n} blocks standing around a {height * 100:.0f} cm "
             f"pillar (seed {seed}).")
    return _scene(
        f"pillar_{seed}", seed, about, blocks, _tower(k),
        [f"  pillar: {{shape: cylinder, radius: {radius:.3f}, height: {height:.3f}, "
         f"position: [{px:.3f}, {py:.3f}], color: gray}}"],
    )


def crowd_scene(seed: int) -> str:
    rng = np.random.default_rng(2000 + seed)
    n = int(rng.integers(6, 9))
    pitch = float(rng.uniform(0.065, 0.08))
    per_row = (n + 1) // 2
    x0, y0 = float(rng.uniform(0.36, 0.42)), float(rng.uniform(-0.10, 0.0))
    blocks = [(x0 + 0.12 * (i // per_row), y0 + pitch * (i % per_row)) for i in range(n)]
    k = int(rng.integers(4, 6))
    about = (f"Build a tower of {k} from {n} blocks standing in two rows "
             f"{pitch * 100:.1f} cm apart (seed {seed}).")
    return _scene(f"crowd_{seed}", seed, about, blocks, _tower(k))


def near_scene(seed: int, n: int | None = None, name: str | None = None) -> str:
    rng = np.random.default_rng(3000 + seed)
    n = n or int(rng.integers(4, 7))
    base = (float(rng.uniform(0.45, 0.52)), float(rng.uniform(-0.08, 0.08)))
    gap = float(rng.uniform(0.09, 0.11)) if name is None else 0.10
    others = []
    ring = 1
    while len(others) < n - 1:  # rings of blocks around the base, ``gap`` apart
        count = 6 * ring
        start = float(rng.uniform(0, 2 * math.pi))
        for k in range(count):
            a = start + 2 * math.pi * k / count
            x, y = base[0] + ring * gap * math.cos(a), base[1] + ring * gap * math.sin(a)
            if 0.30 <= math.hypot(x, y) <= 0.70 and len(others) < n - 1:
                others.append((x, y))
        ring += 1
    about = (f"Build a tower of {n} whose other blocks stand {gap * 100:.0f} cm from its "
             f"base and each other (seed {seed}).")
    return _scene(name or f"near_{seed}", seed, about, [base, *others], _tower(n),
                  time=600 if n > 8 else 300)


def edge_scene(seed: int, n_far: int | None = None, n_near: int = 3,
               name: str | None = None) -> str:
    rng = np.random.default_rng(4000 + seed)
    n_far = n_far or int(rng.integers(4, 7))
    dist = float(rng.uniform(0.70, 0.76)) if name is None else 0.75
    angle = float(rng.uniform(-0.35, 0.35))
    fx, fy = dist * math.cos(angle), dist * math.sin(angle)
    near = (0.38, -0.37 if fy > 0 else 0.37)
    n = n_far + n_near
    blocks = _spread(rng, n, (0.30, 0.62, -0.26, 0.26), spacing=0.085) if n <= 10 else [
        (0.34 + 0.09 * (i // 4), -0.15 + 0.10 * (i % 4)) for i in range(n)]
    about = (f"Put {n_far} blocks into a region {dist:.2f} m from the robot base and {n_near} "
             f"into one near it (seed {seed}).")
    goal = [f"in b{i} far" for i in range(n_far)] + [f"in b{i} near" for i in range(n_far, n)]
    return _scene(
        name or f"edge_{seed}", seed, about, blocks, goal,
        regions=[f"  far: {{center: [{fx:.3f}, {fy:.3f}], size: [0.26, 0.22]}}",
                 f"  near: {{center: [{near[0]:.3f}, {near[1]:.3f}], size: [0.26, 0.26]}}"],
        time=600 if n > 10 else 300,
    )


KINDS: dict[str, Callable[[int], str]] = {
    "bin": bin_scene, "pillar": pillar_scene, "crowd": crowd_scene, "near": near_scene,
    "edge": edge_scene,
}


def scenes(seeds: int) -> dict[str, str]:
    """File stem -> YAML of every stress scene."""
    out = {f"{kind}_{s}": make(s) for kind, make in KINDS.items() for s in range(seeds)}
    out["tower12_near"] = near_scene(0, n=12, name="tower12_near")
    out["edge16"] = edge_scene(0, n_far=6, n_near=10, name="edge16")
    out["edge16_crowded"] = edge_scene(0, n_far=8, n_near=8, name="edge16_crowded")
    return out


def generate(description: str, scenes: Callable[[int], dict[str, str]], out: Path) -> None:
    """The command line of a seeded scene generator: ``--seeds N`` scenes of each kind
    (default 4), printed, or with ``--write`` written to ``out`` in place of its YAML files.

    Args:
        description: the help text's first line.
        scenes: seeds -> file stem -> YAML.
        out: the scenario folder the scenes are kept in.
    """
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--seeds", type=int, default=4, help="scenes of each kind (default 4)")
    parser.add_argument("--write", action="store_true", help=f"rewrite {out.relative_to(ROOT)}/")
    args = parser.parse_args()
    found = scenes(args.seeds)
    if not args.write:
        for stem, text in found.items():
            print(f"# {stem}.yaml\n{text}")
        return
    out.mkdir(exist_ok=True)
    for old in out.glob("*.yaml"):
        old.unlink()
    for stem, text in found.items():
        (out / f"{stem}.yaml").write_text(text)
    print(f"wrote {len(found)} scenes to {out.relative_to(ROOT)}/")


def main() -> None:
    generate(__doc__.splitlines()[0], scenes, OUT)


if __name__ == "__main__":
    main()
