"""Initial plans of the stress suite: solved, plan time, and why the others were not.

Run: python benchmarks/bench_stress.py [--seeds N] [--budget S] [--only GLOB] [--json FILE]

For every scene of ``scenarios/stress/`` (``stress_scenes.py`` writes them) and every seed
0..N-1: the TAMP Solver's initial plan, as ``mmrf plan`` makes it (the solve's own time:
symbolic search, binding with its backtracking, motions, the plan check). Prints per scene the
plans found, the median plan time and the first failure's reason; then over all scenes the
solved fraction and the median and 95th percentile plan time (an unsolved plan counts with the
time it took to give up).

Targets (issue 29): every feasible scene planned; plan time median <= 5 s, p95 <= 20 s.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path
from typing import Any

import numpy as np
from bench_json import add_json_option, write_json

from mmrf_cli.components.scenario_plan import plan_scenario
from mmrf_cli.scenario.loader import load_scenario

ROOT = Path(__file__).resolve().parent.parent
STRESS = ROOT / "scenarios" / "stress"
MEDIAN_S, P95_S = 5.0, 20.0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--budget", type=float, default=None,
                    help="planning budget [s] (default: the solver's)")
    ap.add_argument("--only", default="*", help="scene file glob within scenarios/stress")
    add_json_option(ap)
    args = ap.parse_args()
    started = time.perf_counter()
    files = sorted(STRESS.glob(f"{args.only}.yaml"))
    if not files:
        raise SystemExit(f"no stress scene matches {args.only!r} in {STRESS}")
    print(f"initial plans of {len(files)} stress scenes, seeds 0-{args.seeds - 1}")
    print(f"{'scene':<16}{'solved':>8}{'median s':>10}  first failure")
    rows: list[dict[str, Any]] = []
    times: list[float] = []
    for path in files:
        scenario = load_scenario(path)
        solved, ts, why = 0, [], ""
        for seed in range(args.seeds):
            kw = {} if args.budget is None else {"budget": args.budget}
            result = plan_scenario(scenario, seed=seed, **kw).result
            ts.append(result.time)
            solved += bool(result)
            if not result and not why:
                why = f"seed {seed}: {result.status.value}: {result.reason}"
        times += ts
        print(f"{path.stem:<16}{solved:>5}/{args.seeds:<2}{statistics.median(ts):>10.2f}  "
              f"{why[:110]}")
        rows.append({"scene": path.stem, "solved": solved, "seeds": args.seeds,
                     "median_s": round(statistics.median(ts), 3),
                     "times_s": [round(t, 3) for t in ts], "failure": why})
    n = sum(r["seeds"] for r in rows)
    ok = sum(r["solved"] for r in rows)
    med, p95 = statistics.median(times), float(np.percentile(times, 95))
    print(f"\nsolved {ok}/{n} ({100 * ok / n:.0f} %); plan time median {med:.2f} s "
          f"(target <= {MEDIAN_S:g}), p95 {p95:.2f} s (target <= {P95_S:g})")
    write_json(args.json, {"scenes": rows, "solved": ok, "plans": n, "median_s": round(med, 3),
                           "p95_s": round(p95, 3)}, started)


if __name__ == "__main__":
    main()
