"""State Evaluator time against the number of blocks, and the fitted growth exponent.

Run: python benchmarks/bench_state_evaluator.py [--repeats N] [--seed S] [--json FILE]
Target: under 1 ms at 20 blocks; growth exponent (slope of log time over log blocks) at most 2.
"""

from __future__ import annotations

import argparse
import time
from typing import Any

import numpy as np
from bench_json import add_json_option, write_json

from mmrf_cli.components.state_evaluator import StateEvaluator
from mmrf_cli.core.state import NumericState

SIZES = (5, 10, 20, 50, 100)
AT_20_MS = 1.0  # target: median evaluation at 20 blocks under this [ms]
EXPONENT = 2.0  # target: growth exponent at most this


def make_state(n: int, rng: np.random.Generator, regions: int = 4) -> NumericState:
    """n 5 cm cubes: about a third stacked on others, the rest on the table; one held."""
    size = 0.05
    pos = np.column_stack(
        [rng.uniform(0.2, 0.8, n), rng.uniform(-0.6, 0.6, n), np.full(n, size / 2)]
    )
    for i in range(1, n, 3):  # stack every third block on the one before
        pos[i] = pos[i - 1] + (0.0, 0.0, size)
    grip = pos[-1].copy()
    return NumericState(
        blocks=tuple(f"b{i}" for i in range(n)),
        positions=pos,
        orientations=np.tile([0.0, 0.0, 0.0, 1.0], (n, 1)),
        sizes=np.full(n, size),
        q=np.zeros(7),
        gripper_position=grip,
        gripper_orientation=np.array([1.0, 0.0, 0.0, 0.0]),
        gripper_width=size,
        regions=tuple(f"r{j}" for j in range(regions)),
        region_centers=rng.uniform([0.3, -0.5], [0.7, 0.5], (regions, 2)),
        region_sizes=np.full((regions, 2), 0.2),
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=200, help="evaluations per size")
    parser.add_argument("--seed", type=int, default=0)
    add_json_option(parser)
    args = parser.parse_args()
    started = time.perf_counter()
    rng = np.random.default_rng(args.seed)
    evaluator = StateEvaluator()
    print(f"State Evaluator, median over {args.repeats} evaluations, seed {args.seed}")
    print(f"{'blocks':>6}  {'median ms':>9}  {'facts':>5}")
    medians = []
    rows: list[dict[str, Any]] = []
    for n in SIZES:
        state = make_state(n, rng)
        evaluator.evaluate(state)  # warm-up
        times = []
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            logic = evaluator.evaluate(state)
            times.append(time.perf_counter() - t0)
        medians.append(float(np.median(times)))
        print(f"{n:>6}  {medians[-1] * 1e3:>9.3f}  {len(logic):>5}")
        rows.append({"blocks": n, "median_ms": medians[-1] * 1e3, "facts": len(logic)})
    slope = float(np.polyfit(np.log(SIZES), np.log(medians), 1)[0])
    at20 = medians[SIZES.index(20)] * 1e3
    print(
        f"growth exponent (fit of log t over log n, 5-100 blocks): {slope:.2f} "
        f"(target <= {EXPONENT:g})"
    )
    print(
        f"at 20 blocks: {at20:.3f} ms (target < {AT_20_MS:g} ms): "
        f"{'ok' if at20 < AT_20_MS else 'MISSED'}"
    )
    results = {
        "repeats": args.repeats,
        "seed": args.seed,
        "sizes": rows,
        "growth_exponent": slope,
        "growth_exponent_target": EXPONENT,
        "growth_exponent_met": slope <= EXPONENT,
        "at_20_ms": at20,
        "at_20_target_ms": AT_20_MS,
        "at_20_met": at20 < AT_20_MS,
    }
    write_json(args.json, results, started)


if __name__ == "__main__":
    main()
