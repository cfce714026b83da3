"""Looking again after a miss: blocks nudged under the hovering hand, seen by a camera above.

Run: python benchmarks/bench_look_again.py [--seeds N] [--frameworks rlds mmrf] [--json FILE]

Each seed draws a scene from ``tests/data/camera/top_nudge.yaml``: the camera somewhere above
the table (x 0.35-0.55 m, y -0.15-0.15 m, 1.2-1.5 m high, looking straight down), and blue
nudged 3-5 cm in a random direction as its pick starts, when the hand hovers over it and hides
it. Printed per framework: runs that reached the goal, failed picks per run (target: at most
one), looks again, and how far the looks found blue from its stale estimate. Model clock.
"""

from __future__ import annotations

import argparse
import math
import re
import statistics
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
from bench_json import add_json_option, write_json

from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.episode import Episode
from mmrf_cli.scenario import Clock
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.scenario.sensing import CameraSpec

ROOT = Path(__file__).resolve().parent.parent
SCENE = ROOT / "tests" / "data" / "camera" / "top_nudge.yaml"
FOUND = re.compile(r"seen (\d+\.\d) cm from")


def scene(seed: int):
    """The seed's scene: the camera above the table, blue nudged under the hand."""
    rng = np.random.default_rng(seed)
    base = load_scenario(SCENE)
    x, y, z = rng.uniform(0.35, 0.55), rng.uniform(-0.15, 0.15), rng.uniform(1.2, 1.5)
    camera = CameraSpec(eye=(float(x), float(y), float(z)), target=(float(x), float(y), 0.0),
                        fov=55.0)  # fmt: skip
    angle, dist = rng.uniform(0, 2 * math.pi), rng.uniform(0.03, 0.05)
    event = base.interference[0]
    offset = (round(dist * math.cos(angle), 3), round(dist * math.sin(angle), 3), 0.0)
    events = (replace(event, do=replace(event.do, offset=offset)),)
    return replace(base, sensing=replace(base.sensing, camera=camera), interference=events)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--frameworks", nargs="+", default=["rlds", "mmrf"])
    add_json_option(parser)
    args = parser.parse_args()
    started = time.perf_counter()
    rows = {}
    for fw in args.frameworks:
        runs = []
        for seed in range(args.seeds):
            sc = scene(seed)
            result = Episode(sc, seed=seed, framework=fw, clock=ThinkingClock(Clock.MODEL)).run()
            details = [e.detail for e in result.events]
            runs.append({
                "seed": seed,
                "success": result.success,
                "completion": result.completion_time,
                "failed_picks": sum(d.startswith("pick blue failed:") for d in details),
                "looks": sum(d.startswith("look again") for d in details),
                "found_cm": [float(m[1]) for d in details if (m := FOUND.search(d))],
                "reason": result.failure_reason,
            })
        ok = sum(r["success"] for r in runs)
        worst = max(r["failed_picks"] for r in runs)
        found = [cm for r in runs for cm in r["found_cm"]]
        print(f"{fw}: {ok}/{len(runs)} reached the goal; failed picks per run at most {worst} "
              f"(target <= 1); {sum(r['looks'] for r in runs)} looks again, blue found "
              f"{statistics.median(found) if found else float('nan'):.1f} cm from its stale "
              "estimate (median)")  # fmt: skip
        for r in runs:
            if not r["success"]:
                print(f"  seed {r['seed']}: {r['reason']}")
        rows[fw] = runs
    write_json(args.json, {"seeds": args.seeds, "runs": rows}, started)


if __name__ == "__main__":
    main()
