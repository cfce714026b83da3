"""After an obstacle leaves: how soon each framework starts moving again (issue target: MMRF no
later than RLDS, on every moving-obstacle scenario).

Run: python benchmarks/bench_resume.py [--seeds N] [--frameworks rlds mmrf] [--json FILE]

Each scenario of ``mmrf compare --suite moving`` runs at the model clock, seeds 0..N-1. From the
run's trace: the moments each obstacle comes to rest for good (its last sample that moved) or
for a while (a sample after which it stays put for :data:`STILL` or more), and the robot's
subtask spans. For each such moment the delay is the time until the next subtask starts, 0
when the robot is executing one then. Printed per
scenario: the mean delay per framework, and MMRF's against RLDS's.
"""

from __future__ import annotations

import argparse
import itertools
import statistics
import time
from pathlib import Path

from bench_json import add_json_option, write_json

from mmrf_cli.experiments.suites import SUITES
from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.episode import Episode
from mmrf_cli.scenario import Clock
from mmrf_cli.scenario.loader import load_scenario

ROOT = Path(__file__).resolve().parent.parent
#: An obstacle still for this long after a sample has come to rest there [s].
STILL = 0.5


def rests(path: list[list[float]]) -> list[float]:
    """The moments [s] an obstacle's sampled path ((t, x, y, z) rows) comes to rest."""
    times = [row[0] for row in path]
    out = [t for t, later in itertools.pairwise(times) if later - t >= STILL]
    return [*out, times[-1]] if len(times) > 1 else out


def delays(trace: dict) -> list[float]:
    """Per rest of an obstacle while the robot waits: the time to its next subtask [s]."""
    spans = sorted((s[1], s[2]) for s in trace["spans"] if s[0] == "subtask")
    out = []
    for path in trace.get("obstacles", {}).values():
        for t in rests(path):
            if any(a <= t < b for a, b in spans):
                out.append(0.0)  # moving already
                continue
            nxt = [a for a, _ in spans if a >= t]
            if nxt:
                out.append(min(nxt) - t)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--frameworks", nargs="+", default=["rlds", "mmrf"])
    add_json_option(parser)
    args = parser.parse_args()
    started = time.perf_counter()
    rows = []
    for path in SUITES["moving"].files(ROOT / "scenarios"):
        sc = load_scenario(path)
        row = {"scenario": sc.name}
        for fw in args.frameworks:
            found = []
            for seed in range(args.seeds):
                clock = ThinkingClock(Clock.MODEL, sc.compute_scale)
                result = Episode(sc, seed=sc.seed + seed, framework=fw, clock=clock).run()
                found += delays(result.trace)
            row[fw] = {"delays": found, "mean": statistics.fmean(found) if found else None}
        rows.append(row)
        means = "  ".join(
            f"{fw} {row[fw]['mean']:.2f} s ({len(row[fw]['delays'])})" if row[fw]["mean"] is not
            None else f"{fw} -" for fw in args.frameworks
        )
        print(f"{sc.name:<14} mean delay after an obstacle comes to rest: {means}")
    write_json(args.json, {"seeds": args.seeds, "frameworks": args.frameworks, "scenarios": rows,
                           "still_s": STILL}, started)  # fmt: skip


if __name__ == "__main__":
    main()
