"""Layouts of the scale scenarios: towers of N blocks and N blocks rearranged into two regions.

Run: python benchmarks/scale_layouts.py [--write]

Without --write, prints the YAML of every scale scenario; with it, rewrites
``scenarios/scale/{tower_8,tower_10,tower_12,rearrange_8,rearrange_12,rearrange_16}.yaml``.
``bench_scale.py`` builds the other sizes (towers of 3-12, rearranging 4-16) from the same
functions, without interference.
"""

from __future__ import annotations

import argparse
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
COLORS = ("red", "green", "blue", "yellow", "purple", "orange", "cyan", "magenta", "white")
HEAD = """seed: 0
robot:
  model: panda
  base: [0.0, 0.0]
  speed: 0.3
table:
  size: [1.2, 1.6]
  center: [0.4, 0.0]
"""
TAIL = """layout_jitter: 0.005
limits:
  time: {time}
  scheduler_patience: 20
  planner_patience: 10
"""
#: Spacing of the blocks' start grid [m]: wide enough for open fingers between neighbours.
PITCH = 0.11


def _block(i: int, x: float, y: float) -> str:
    color = COLORS[i % len(COLORS)]
    return f"  b{i}: {{size: 0.05, color: {color}, position: [{x:.3f}, {y:.3f}], mass: 0.1}}"


def tower(n: int, interference: bool = True) -> str:
    """A tower of ``n``: b0 at (0.42, 0.28), the others on a grid at least 20 cm from it; with
    ``interference``, the tower's top is put back where it started as the robot is about to
    grasp the block after it (middle)."""
    grid = [(0.35 + PITCH * c, -0.27 + PITCH * r) for r in range(3) for c in range(4)]
    if n - 1 > len(grid):
        raise ValueError(f"a tower of at most {len(grid) + 1} blocks fits this layout")
    k = n // 2
    what = (
        f"; when the robot is about to grasp b{k + 1}, b{k}, the tower's top then, is put back "
        "where it started (middle)"
        if interference
        else ""
    )
    lines = [
        f"name: tower_{n}",
        f"description: Stack b1 on b0, b2 on b1, ... up to b{n - 1}, a tower of {n} 5 cm "
        f"blocks{what}.",
        HEAD.rstrip(),
        "blocks:",
        _block(0, 0.42, 0.28),
    ]
    lines += [_block(i + 1, x, y) for i, (x, y) in enumerate(grid[: n - 1])]
    lines += ["goal:", *(f"  - on b{i + 1} b{i}" for i in range(n - 1))]
    if interference:
        lines += [
            "interference:",
            f"  - when: {{before: pick b{k + 1}}}",
            f"    do: {{restore: b{k}}}",
        ]
    lines.append(TAIL.format(time=60 * n).rstrip())
    return "\n".join(lines) + "\n"


def rearrange(n: int, interference: bool = True) -> str:
    """``n`` blocks on a 4-column grid, the even ones into left, the odd ones into right; with
    ``interference``, the last is put onto b0 at the start (heavy)."""
    if n > 16:
        raise ValueError("at most 16 blocks fit this layout")
    side, cy = (0.20, 0.34) if n <= 8 else (0.26, 0.37)
    what = f"; b{n - 1} is put onto b0 at the start (heavy)" if interference else ""
    lines = [
        f"name: rearrange_{n}",
        f"description: Put the even blocks into left and the odd ones into right, {n} blocks "
        f"in all{what}.",
        HEAD.rstrip(),
        "blocks:",
    ]
    lines += [_block(i, 0.34 + PITCH * (i // 4), -0.165 + PITCH * (i % 4)) for i in range(n)]
    lines += [
        "regions:",
        f"  left:  {{center: [0.38,  {cy:.2f}], size: [{side:.2f}, {side:.2f}]}}",
        f"  right: {{center: [0.38, -{cy:.2f}], size: [{side:.2f}, {side:.2f}]}}",
        "goal:",
        *(f"  - in b{i} {'left' if i % 2 == 0 else 'right'}" for i in range(n)),
    ]
    if interference:
        lines += ["interference:", "  - when: start", f"    do: {{put: b{n - 1}, on: b0}}"]
    lines.append(TAIL.format(time=40 * n).rstrip())
    return "\n".join(lines) + "\n"


SCENARIOS = {
    **{f"tower_{n}": tower(n) for n in (8, 10, 12)},
    **{f"rearrange_{n}": rearrange(n) for n in (8, 12, 16)},
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--write", action="store_true", help="rewrite scenarios/scale/")
    args = parser.parse_args()
    for name, text in SCENARIOS.items():
        if args.write:
            path = ROOT / "scenarios" / "scale" / f"{name}.yaml"
            path.write_text(text)
            print(f"wrote {path}")
        else:
            print(f"# {name}.yaml\n{text}")


if __name__ == "__main__":
    main()
