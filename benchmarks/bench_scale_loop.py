"""The loop's components at scale: time per call of the Subtask Scheduler's refine, the
Subtask Planner's verification cycle and anytime step, and the State Evaluator, over whole
episodes of a scenario (MMRF, model clock).

Run: python benchmarks/bench_scale_loop.py [SCENARIO] [--seeds N] [--json FILE]
Default scenario: scenarios/scale/rearrange_16.yaml (16 blocks, 64 subtasks).
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections import defaultdict
from pathlib import Path
from typing import Any

from bench_json import add_json_option, write_json

from mmrf_cli.components.state_evaluator import StateEvaluator
from mmrf_cli.components.subtask_planner import SubtaskPlanner
from mmrf_cli.components.subtask_scheduler import SubtaskScheduler
from mmrf_cli.loop.episode import Episode
from mmrf_cli.scenario.loader import load_scenario

ROOT = Path(__file__).resolve().parent.parent
CALLS: dict[str, list[float]] = defaultdict(list)
SEARCHED: list[bool] = []
FALLBACKS: list[bool] = []


def timed(cls: type, method: str, label: str) -> None:
    """Wraps ``cls.method`` to record its wall time under ``label``."""
    inner = getattr(cls, method)

    def wrapper(self, *args, **kwargs):
        t0 = time.perf_counter()
        out = inner(self, *args, **kwargs)
        CALLS[label].append(time.perf_counter() - t0)
        if cls is SubtaskScheduler:
            SEARCHED.append(out.nodes > 0)
            FALLBACKS.append(bool(out.fallback))
        return out

    setattr(cls, method, wrapper)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", nargs="?", default=ROOT / "scenarios/scale/rearrange_16.yaml")
    parser.add_argument("--seeds", type=int, default=2)
    add_json_option(parser)
    args = parser.parse_args()
    started = time.perf_counter()
    timed(SubtaskScheduler, "refine", "Subtask Scheduler refine")
    timed(SubtaskPlanner, "cycle", "Subtask Planner cycle")
    timed(SubtaskPlanner, "improve", "Subtask Planner anytime step")
    timed(StateEvaluator, "evaluate", "State Evaluator evaluate")
    scenario = load_scenario(Path(args.scenario))
    episodes: list[dict[str, Any]] = []
    for seed in range(args.seeds):
        t0 = time.perf_counter()
        result = Episode(scenario, seed=seed).run()
        wall = time.perf_counter() - t0
        outcome = "goal" if result.success else result.failure_reason
        simulated = result.completion_time or 0.0
        print(f"seed {seed}: {outcome}, {simulated:.1f} s simulated, wall {wall:.1f} s")
        episodes.append(
            {
                "seed": seed,
                "success": result.success,
                "outcome": outcome,
                "completion_s": result.completion_time,
                "wall_s": wall,
            }
        )
    print(f"{'component':32} {'calls':>6} {'median_ms':>10} {'mean_ms':>8} {'max_ms':>7}")
    components: list[dict[str, Any]] = []
    for label, times in CALLS.items():
        ms = [t * 1e3 for t in times]
        components.append(
            {
                "component": label,
                "calls": len(ms),
                "median_ms": statistics.median(ms),
                "mean_ms": statistics.mean(ms),
                "max_ms": max(ms),
            }
        )
        print(
            f"{label:32} {len(ms):6d} {statistics.median(ms):10.2f} "
            f"{statistics.mean(ms):8.2f} {max(ms):7.1f}"
        )
    print(
        f"refines that searched: {sum(SEARCHED)} of {len(SEARCHED)}; at the node limit: "
        f"{sum(FALLBACKS)}"
    )
    results = {
        "scenario": scenario.name,
        "seeds": args.seeds,
        "episodes": episodes,
        "components": components,
        "refines": len(SEARCHED),
        "refines_searched": sum(SEARCHED),
        "refines_at_node_limit": sum(FALLBACKS),
    }
    write_json(args.json, results, started)


if __name__ == "__main__":
    main()
