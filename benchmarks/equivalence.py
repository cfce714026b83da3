"""Behaviour kept through a change of the loop's code: every framework on the 11 scenarios of
``scenarios/`` beside the paper's conditions' own and on the obstacle suite, seeded, model
clock, each record stored; then two such files compared field by field.

Run (before and after a change, e.g. the old commit in a clone and the new one here):
    python benchmarks/equivalence.py record OUT.jsonl [--frameworks rc rlds mmrf] [--jobs N]
        [--only SCENARIO:FRAMEWORK ...]
    python benchmarks/equivalence.py compare OLD.jsonl NEW.jsonl

Only what depends on the wall clock is left out of the comparison (:data:`WALL_FIELDS`); the
events, the completion times, the executed paths, the trace and every count must be equal.
"""

from __future__ import annotations

import argparse
import json
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
LEVELS = ("none", "slight", "middle", "heavy")
#: The top-level scenarios that are not obstacle or push scenarios, and the obstacle suite.
SCENARIOS = (
    *(f"{d}_{lv}" for d in ("stack", "rearrange") for lv in LEVELS),
    "rearrange_noisy",
    "stack_execution_failure",
    "stack_reverse_tower",
    *(f"{d}_wall_{lv}" for d in ("stack", "rearrange") for lv in LEVELS),
    "cross_move",
    "cross_place",
)
#: Fields measured on the wall clock, which no two runs share.
WALL_FIELDS = frozenset({"wall_time", "initial_planning_time", "detour_decisions"})


def run_one(job: tuple[str, str]) -> dict[str, Any]:
    from mmrf_cli.loop.clock import ThinkingClock
    from mmrf_cli.loop.episode import Episode
    from mmrf_cli.scenario import Clock
    from mmrf_cli.scenario.loader import load_scenario

    name, framework = job
    sc = load_scenario(ROOT / "scenarios" / f"{name}.yaml")
    clock = ThinkingClock(Clock.MODEL, sc.compute_scale)
    result = Episode(sc, framework=framework, clock=clock).run()
    return {"scenario": name, "framework": framework, **result.to_dict()}


def record(out: Path, frameworks: list[str], jobs: int, only: list[str] | None = None) -> None:
    todo = [(name, fw) for name in SCENARIOS for fw in frameworks]
    if only:  # scenario:framework pairs, in their order
        todo = [tuple(pair.split(":", 1)) for pair in only]  # type: ignore[misc]
    with ProcessPoolExecutor(max_workers=jobs) as pool, out.open("w") as f:
        for rec in pool.map(run_one, todo):
            f.write(json.dumps(rec) + "\n")
            print(f"{rec['scenario']:<26} {rec['framework']:<17} {rec['success']} "
                  f"{rec['completion_time']}", flush=True)  # fmt: skip


def _diff(a: Any, b: Any, where: str, out: list[str]) -> None:
    if isinstance(a, dict) and isinstance(b, dict):
        for k in sorted(set(a) | set(b)):
            if k not in WALL_FIELDS:
                _diff(a.get(k), b.get(k), f"{where}.{k}", out)
    elif isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _diff(x, y, f"{where}[{i}]", out)
    elif a != b:
        out.append(f"{where}: {str(a)[:80]} != {str(b)[:80]}")


def compare(old: Path, new: Path) -> int:
    def load(path: Path) -> dict[tuple[str, str], dict[str, Any]]:
        recs = [json.loads(line) for line in path.read_text().splitlines()]
        return {(r["scenario"], r["framework"]): r for r in recs}

    a, b = load(old), load(new)
    differ = []
    for key in sorted(set(a) | set(b)):
        if key not in a or key not in b:
            differ.append(f"{key}: only in {'the new' if key in b else 'the old'} file")
            continue
        found: list[str] = []
        _diff(a[key], b[key], f"{key[0]} {key[1]}", found)
        differ += found[:5]
    print(f"{len(set(a) & set(b))} episodes in both; {len(differ)} differences")
    for line in differ[:40]:
        print("  " + line)
    return 1 if differ else 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    rec = sub.add_parser("record", help="run every episode and store its record")
    rec.add_argument("out", type=Path)
    rec.add_argument("--frameworks", nargs="+", default=None, help="[default: all]")
    rec.add_argument("--jobs", type=int, default=2)
    rec.add_argument("--only", nargs="+", metavar="SCENARIO:FRAMEWORK", default=None,
                     help="these episodes only, in this order")
    cmp = sub.add_parser("compare", help="compare two stored files field by field")
    cmp.add_argument("old", type=Path)
    cmp.add_argument("new", type=Path)
    args = parser.parse_args()
    if args.command == "compare":
        return compare(args.old, args.new)
    from mmrf_cli.loop.frameworks import FRAMEWORKS

    record(args.out, args.frameworks or list(FRAMEWORKS), args.jobs, args.only)
    return 0


if __name__ == "__main__":
    sys.exit(main())
