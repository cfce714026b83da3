"""The moving-stress suite: seeded scenes of people's arms moving through the arm's way.

Run: python benchmarks/moving_scenes.py [--seeds N] [--write]

Without --write, prints the YAML of every scene; with it, rewrites ``scenarios/moving_stress/``
(``mmrf compare --suite moving-stress`` runs them). Three kinds, ``--seeds`` scenes each
(default 4), every number drawn from ``numpy.random.default_rng(seed)``; each is a tower of 2
or 3 blocks spread over the table, the person setting off as the first ``move_hold`` starts:

- ``sweep``: a forearm (25-35 cm long) sweeping across the whole table along y, 0.45-0.62 m
  from the base, 14-28 cm above it, at 0.3-0.6 m/s, on to the far side where it stays;
- ``reach``: a hand (8-10 cm) reaching in from the far side toward a point of the table
  (0.5-0.6 m out, y within 0.2 m), 12-24 cm above it, at 0.2-0.5 m/s; it holds 0.5-3 s and
  goes back;
- ``cross``: a forearm crossing the table along x toward the base, through the middle of the
  blocks' y span, at 0.3-0.5 m/s, stopping 0.35-0.45 m from the base for 1-4 s, then back.

Every scene is valid (``mmrf validate``). None is written so that the person stops short of
the robot: it is the robot's to keep out of the way.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from stress_scenes import _scene, _spread, _tower, generate

ROOT = Path(__file__).resolve().parent.parent
OUT = ROOT / "scenarios" / "moving_stress"
#: The region the blocks stand in (x0, x1, y0, y1) [m].
TABLE = (0.35, 0.6, -0.3, 0.3)


def _blocks(rng: np.random.Generator) -> tuple[list[tuple[float, float]], list[str], str]:
    """2-3 blocks, the tower goal, and the trigger: the first move_hold."""
    n = int(rng.integers(2, 4))
    blocks = _spread(rng, n, TABLE, spacing=0.15)
    goal = _tower(n)
    trigger = f"move_hold {goal[0].split()[1]} {goal[0].split()[2]}"
    return blocks, goal, trigger


def sweep_scene(seed: int) -> str:
    rng = np.random.default_rng(seed)
    blocks, goal, trigger = _blocks(rng)
    x, z = rng.uniform(0.45, 0.62), rng.uniform(0.14, 0.28)
    length, width = rng.uniform(0.25, 0.35), rng.uniform(0.07, 0.09)
    side = 1 if rng.random() < 0.5 else -1
    speed = rng.uniform(0.3, 0.6)
    obstacle = (f"  arm: {{shape: box, size: [{length:.2f}, {width:.2f}, {width:.2f}], "
                f"position: [{x:.2f}, {0.62 * side:.2f}, {z:.2f}], color: pink}}")
    about = (f"A tower while a forearm sweeps across the table at {speed:.2f} m/s, "
             f"{z * 100:.0f} cm up, as the first block is carried.")
    text = _scene(f"sweep_{seed}", seed, about, blocks, goal, [obstacle])
    return text + _interference(trigger, f"move: arm, to: [{x:.2f}, {-0.62 * side:.2f}, "
                                f"{z:.2f}], speed: {speed:.2f}")


def reach_scene(seed: int) -> str:
    rng = np.random.default_rng(1000 + seed)
    blocks, goal, trigger = _blocks(rng)
    size = rng.uniform(0.08, 0.10)
    z = rng.uniform(0.12, 0.24)
    to = (rng.uniform(0.5, 0.6), rng.uniform(-0.2, 0.2), z)
    speed, hold = rng.uniform(0.2, 0.5), rng.uniform(0.5, 3.0)
    obstacle = (f"  hand: {{shape: box, size: [{size:.2f}, {size:.2f}, {size:.2f}], "
                f"position: [0.90, {to[1]:.2f}, {z:.2f}], color: pink}}")
    about = (f"A tower while a hand reaches in at {speed:.2f} m/s and holds {hold:.1f} s, "
             "as the first block is carried.")
    text = _scene(f"reach_{seed}", seed, about, blocks, goal, [obstacle])
    return text + _interference(trigger, f"reach: hand, to: [{to[0]:.2f}, {to[1]:.2f}, "
                                f"{to[2]:.2f}], speed: {speed:.2f}, hold: {hold:.1f}")


def cross_scene(seed: int) -> str:
    rng = np.random.default_rng(2000 + seed)
    blocks, goal, trigger = _blocks(rng)
    ys = [y for _, y in blocks]
    y = (min(ys) + max(ys)) / 2
    z = rng.uniform(0.16, 0.26)
    speed, hold = rng.uniform(0.3, 0.5), rng.uniform(1.0, 4.0)
    stop = rng.uniform(0.35, 0.45) + 0.15  # the forearm's centre; its near end 0.35-0.45 m out
    obstacle = (f"  arm: {{shape: box, size: [0.30, 0.08, 0.08], position: [0.84, {y:.2f}, "
                f"{z:.2f}], color: pink}}")
    about = (f"A tower while a forearm slides in along x at {speed:.2f} m/s through the blocks' "
             f"middle and holds {hold:.1f} s, as the first block is carried.")
    text = _scene(f"cross_{seed}", seed, about, blocks, goal, [obstacle])
    return text + _interference(trigger, f"reach: arm, to: [{stop:.2f}, {y:.2f}], "
                                f"speed: {speed:.2f}, hold: {hold:.1f}")


def _interference(trigger: str, do: str) -> str:
    return f"interference:\n  - when: {{before: {trigger}}}\n    do: {{{do}}}\n"


KINDS = {"sweep": sweep_scene, "reach": reach_scene, "cross": cross_scene}


def scenes(seeds: int) -> dict[str, str]:
    """File stem -> YAML of every scene."""
    return {f"{kind}_{seed}": make(seed) for kind, make in KINDS.items() for seed in range(seeds)}


def main() -> None:
    generate(__doc__.splitlines()[0], scenes, OUT)


if __name__ == "__main__":
    main()
