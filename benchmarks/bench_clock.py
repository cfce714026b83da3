"""Calibration of the model clock: the price it charges per unit of thinking against the wall
time that thinking takes on this machine, over MMRF and RLDS episodes (measured clock, no
workers).

- Subtask Planner work, by kind (kept verdicts included), over the paper's six conditions: each
  kind's measured mean beside its price.
- Subtask Scheduler refines, over the paper's six and ``scenarios/scale/*.yaml`` (which search
  more): the mean wall time of a refine that gives its last answer again (``recall``) beside
  its price; each episode's total wall time of the other refines fitted as a price per refine
  plus one per search node expanded (least squares on the relative error, so that every
  episode counts alike and the many long searches at 16 blocks do not set the price of the
  paper's short refines), beside the model's two prices; and each scenario's total as measured
  and as the model charges it.

Run: python benchmarks/bench_clock.py [--trials N] [--frameworks mmrf rlds] [--no-scale]
    [--json FILE]
Target (issue 10): every price within +-30 % of what it stands for (a kind's measured mean;
the refine and node prices, the fit).
"""

from __future__ import annotations

import argparse
import time
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np
from bench_json import add_json_option, write_json

from mmrf_cli.components.subtask_scheduler import ScheduleResult, SubtaskScheduler
from mmrf_cli.loop.clock import MODEL_COSTS, ThinkingClock
from mmrf_cli.loop.episode import Episode
from mmrf_cli.scenario import Clock
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.skills.work import WORK_KINDS

ROOT = Path(__file__).resolve().parent.parent
PAPER = [f"{d}_{lvl}" for d in ("stack", "rearrange") for lvl in ("slight", "middle", "heavy")]
SCALE = sorted(p.stem for p in (ROOT / "scenarios" / "scale").glob("*.yaml"))
#: Every refine, by scenario.
REFINES: dict[str, list[ScheduleResult]] = defaultdict(list)
#: (refines, nodes, wall time [s]) of the refines of every episode that computed an answer.
EPISODES: list[tuple[int, int, float]] = []
TARGET = 0.30


def record_refines() -> list[ScheduleResult]:
    """Wraps ``SubtaskScheduler.refine`` to record each call; the list it appends to."""
    calls: list[ScheduleResult] = []
    inner = SubtaskScheduler.refine

    def refine(self: SubtaskScheduler, *args: Any, **kwargs: Any) -> ScheduleResult:
        out = inner(self, *args, **kwargs)
        calls.append(out)
        return out

    SubtaskScheduler.refine = refine  # type: ignore[method-assign]
    return calls


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=2)
    parser.add_argument("--frameworks", nargs="+", default=["mmrf", "rlds"])
    parser.add_argument("--no-scale", action="store_true", help="the paper's six only")
    add_json_option(parser)
    args = parser.parse_args()
    calls = record_refines()
    counts = dict.fromkeys(WORK_KINDS, 0)
    seconds = dict.fromkeys(WORK_KINDS, 0.0)
    t0 = time.perf_counter()
    runs = [("", n) for n in PAPER] + ([] if args.no_scale else [("scale/", n) for n in SCALE])
    episodes = 0
    for folder, name in runs:
        sc = load_scenario(ROOT / "scenarios" / f"{folder}{name}.yaml")
        for fw in args.frameworks:
            for trial in range(args.trials):
                ep = Episode(
                    sc, seed=sc.seed + trial, framework=fw, clock=ThinkingClock(Clock.MEASURED)
                )
                del calls[:]
                ep.run()
                episodes += 1
                REFINES[folder + name] += calls
                done = [c for c in calls if not c.remembered]
                EPISODES.append((len(done), sum(c.nodes for c in done), sum(c.time for c in done)))
                if folder:
                    continue  # the planner's prices stand for the paper's scenarios
                assert ep.rig is not None
                meter = ep.rig.planner.skills.meter
                for k in WORK_KINDS:
                    counts[k] += meter.total.counts()[k]
                    seconds[k] += meter.seconds[k]
    print(f"{episodes} episodes ({', '.join(args.frameworks)}) in {time.perf_counter() - t0:.0f} s")
    kinds = planner_table(counts, seconds)
    scheduler = scheduler_table()
    ratios = [r["ratio"] for r in kinds + scheduler["prices"] if r["ratio"] is not None]
    worst = max(abs(r - 1) for r in ratios)
    print(f"largest deviation of a price: {worst * 100:.0f} % (target <= {TARGET * 100:.0f} %)")
    results = {
        "episodes": episodes,
        "kinds": kinds,
        "scheduler": scheduler,
        "worst_deviation": round(worst, 3),
        "target_deviation": TARGET,
    }
    write_json(args.json, results, t0)


def _ratio(price: float, measured: float) -> float | None:
    return round(price / measured, 3) if measured > 0 else None


def planner_table(counts: dict[str, int], seconds: dict[str, float]) -> list[dict[str, Any]]:
    """Prints each kind's measured mean beside its price; the rows, JSON-ready."""
    print("Subtask Planner work, the paper's six conditions")
    print(f"{'kind':<10}{'units':>8}{'measured ms':>13}{'model ms':>10}{'model/measured':>16}")
    rows = []
    for k in WORK_KINDS:
        price = MODEL_COSTS[k] * 1e3
        mean = seconds[k] / counts[k] if counts[k] else None
        ratio = _ratio(MODEL_COSTS[k], mean) if mean is not None else None
        rows.append(
            {
                "kind": k,
                "units": counts[k],
                "measured_ms": None if mean is None else round(mean * 1e3, 4),
                "model_ms": price,
                "ratio": ratio,
            }
        )
        if mean is None:
            print(f"{k:<10}{0:>8}{'-':>13}{price:>10.4f}{'-':>16}")
        else:
            shown = f"{ratio:.2f}" if ratio is not None else "-"
            print(f"{k:<10}{counts[k]:>8}{mean * 1e3:>13.4f}{price:>10.4f}{shown:>16}")
    return rows


def scheduler_table() -> dict[str, Any]:
    """Prints what a remembered answer measures and the fit of the other refines' wall time
    against nodes beside the three prices, and each scenario's total; the figures,
    JSON-ready."""
    every = [c for calls in REFINES.values() for c in calls]
    recalled = np.array([c.time for c in every if c.remembered])
    done = [c for c in every if not c.remembered]
    wall = np.array([c.time for c in done])
    nodes = np.array([c.nodes for c in done], dtype=float)
    units = np.array([(r, n) for r, n, _ in EPISODES], dtype=float)
    total = np.array([w for _, _, w in EPISODES])
    (per_refine, per_node), *_ = np.linalg.lstsq(
        units / total[:, None], np.ones_like(total), rcond=None
    )
    plain = wall[nodes == 0]
    out: dict[str, Any] = {
        "refines": len(every),
        "recalled": len(recalled),
        "searched": int((nodes > 0).sum()),
        "nodes": int(nodes.sum()),
        "mean_ms": round(float(wall.mean()) * 1e3, 3),
        "max_ms": round(float(wall.max()) * 1e3, 1),
        "unsearched_mean_ms": round(float(plain.mean()) * 1e3, 3),
    }
    print(
        f"Subtask Scheduler refines, {len(REFINES)} scenarios: {out['refines']} refines, "
        f"{out['recalled']} of them the last answer again; of the others {out['searched']} "
        f"searched, {out['nodes']} nodes; wall time per refine: mean {out['mean_ms']:.2f} ms, "
        f"max {out['max_ms']:.1f} ms; without search: mean {out['unsearched_mean_ms']:.2f} ms"
    )
    print(f"{'price':<10}{'measured ms':>13}{'model ms':>10}{'model/measured':>16}")
    stand_for = [("recall", "mean", float(recalled.mean()) if len(recalled) else 0.0)]
    stand_for += [("refine", "fit", float(per_refine)), ("node", "fit", float(per_node))]
    out["prices"] = []
    for k, how, measured in stand_for:
        ratio = _ratio(MODEL_COSTS[k], measured)
        shown = f"{ratio:.2f}" if ratio is not None else "-"
        print(f"{k:<10}{measured * 1e3:>13.4f}{MODEL_COSTS[k] * 1e3:>10.4f}{shown:>16}")
        out["prices"].append(
            {
                "price": k,
                "how": how,
                "measured_ms": round(measured * 1e3, 4),
                "model_ms": MODEL_COSTS[k] * 1e3,
                "ratio": ratio,
            }
        )
    print("(recall: the mean; refine and node: the fit)")
    clock = ThinkingClock(Clock.MODEL)
    print(f"{'scenario':<20}{'refines':>8}{'nodes':>8}{'measured s':>12}{'model s':>9}{'ratio':>7}")
    out["scenarios"] = []
    for name, calls in REFINES.items():
        measured = sum(c.time for c in calls)
        n = sum(c.nodes for c in calls)
        model = sum(map(clock.schedule, calls))
        ratio = _ratio(model, measured)
        shown = f"{ratio:.2f}" if ratio is not None else "-"
        print(f"{name:<20}{len(calls):>8}{n:>8}{measured:>12.4f}{model:>9.4f}{shown:>7}")
        out["scenarios"].append(
            {
                "scenario": name,
                "refines": len(calls),
                "nodes": n,
                "measured_s": round(measured, 4),
                "model_s": round(model, 4),
                "ratio": ratio,
            }
        )
    return out


if __name__ == "__main__":
    main()
