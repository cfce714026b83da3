"""The Subtask Planner beside execution: MMRF's planning pause and completion time against
RLDS's, in every scenario of ``scenarios/``, at several compute scales and with both clocks.

Run: python benchmarks/bench_beside.py [--scales 1 10 30 100] [--clocks model measured]
         [--frameworks rlds mmrf] [--scenarios GLOB] [--trials N] [--jobs N]
Targets (issue 10): MMRF's pause <= RLDS's and MMRF / RLDS completion <= 1.00 everywhere.
Each episode runs with seed = the scenario's seed + trial; medians over trials are printed.
"""

from __future__ import annotations

import argparse
import statistics
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def run_one(job: tuple[str, str, str, float, int]) -> dict[str, object]:
    from mmrf_cli.loop.clock import ThinkingClock
    from mmrf_cli.loop.episode import Episode
    from mmrf_cli.scenario import Clock
    from mmrf_cli.scenario.loader import load_scenario

    path, framework, clock, scale, trial = job
    sc = load_scenario(Path(path))
    ep = Episode(
        sc,
        seed=sc.seed + trial,
        framework=framework,
        clock=ThinkingClock(Clock(clock), scale * sc.compute_scale),
    )
    r = ep.run()
    return {
        "scenario": sc.name,
        "framework": framework,
        "clock": clock,
        "scale": scale,
        "trial": trial,
        "success": r.success,
        "completion": r.completion_time if r.success else float("nan"),
        "pause": r.planning_pause,
        "subtasks": r.subtasks_executed,
        "searches": r.planner_work.get("search", 0),
        "wall": r.wall_time,
        "sim": ep.t,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scales", type=float, nargs="+", default=[1, 10, 30, 100])
    parser.add_argument("--clocks", nargs="+", default=["model", "measured"])
    parser.add_argument("--frameworks", nargs="+", default=["rlds", "mmrf"])
    parser.add_argument("--scenarios", default="*.yaml")
    parser.add_argument("--trials", type=int, default=1)
    parser.add_argument("--jobs", type=int, default=2)
    args = parser.parse_args()
    paths = sorted(str(p) for p in (ROOT / "scenarios").glob(args.scenarios))
    jobs = [
        (p, fw, c, s, t)
        for c in args.clocks
        for s in args.scales
        for p in paths
        for fw in args.frameworks
        for t in range(args.trials)
    ]
    t0 = time.perf_counter()
    with ProcessPoolExecutor(args.jobs) as pool:
        rows = list(pool.map(run_one, jobs))
    base, other = args.frameworks[0], args.frameworks[-1]
    print(
        f"{len(rows)} episodes in {time.perf_counter() - t0:.0f} s; "
        f"medians over {args.trials} trial(s); scale multiplies each scenario's own"
    )
    print(
        "compute_scale is the scenario's times the scale below; ratio = "
        f"{other} / {base}; pause in simulated s"
    )
    head = f"{'clock':<9}{'scale':>6}  {'scenario':<26}"
    head += f"{'pause ' + base:>12}{'pause ' + other:>12}{'ratio':>7}{'ok':>4}"
    print(head)
    worst: dict[tuple[str, float], float] = {}
    misses = 0
    for c in args.clocks:
        for s in args.scales:
            for p in paths:
                name = Path(p).stem

                def med(fw: str, key: str, name: str = name, c: str = c, s: float = s) -> float:
                    vals = [
                        float(r[key])  # type: ignore[arg-type]
                        for r in rows
                        if r["scenario"] == name
                        and r["framework"] == fw
                        and r["clock"] == c
                        and r["scale"] == s
                    ]
                    return statistics.median(vals)

                pb, po = med(base, "pause"), med(other, "pause")
                ratio = med(other, "completion") / med(base, "completion")
                ok = pb + 1e-9 >= po and ratio <= 1.0 + 1e-9
                misses += not ok
                worst[(c, s)] = max(worst.get((c, s), 0.0), ratio)
                print(
                    f"{c:<9}{s:>6g}  {name:<26}{pb:>12.2f}{po:>12.2f}{ratio:>7.3f}"
                    f"{'yes' if ok else 'NO':>4}"
                )
    print(
        f"cells missing the target: {misses} of {len(args.clocks) * len(args.scales) * len(paths)}"
    )
    rtf = [
        float(r["sim"]) / float(r["wall"])
        for r in rows
        if r["framework"] == other and r["scale"] == 1 and r["clock"] == "model"
    ]
    if rtf:
        print(
            f"real-time factor of {other} at scale 1 (model clock): "
            f"median {statistics.median(rtf):.1f}x (target >= 10x)"
        )


if __name__ == "__main__":
    main()
