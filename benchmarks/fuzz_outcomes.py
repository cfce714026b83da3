"""Random valid scenarios with random interference, as the fuzz suite draws them, run with the
model clock: how many reach their goal, fail with a reason, loop, disagree with the physics or
raise, and the most common reasons.

Run: python benchmarks/fuzz_outcomes.py [--examples 150] [--seed 1] [--out runs.jsonl]
The suite itself (tests/test_fuzz_scenarios.py) asserts the properties; this counts outcomes
over more scenarios than CI has time for. Each scenario, its seed and outcome go to ``--out``.
"""

from __future__ import annotations

import argparse
import collections
import json
import re
import sys
import tempfile
import time
import traceback
from pathlib import Path

from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import seed as hypothesis_seed

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

from fuzz_strategies import FuzzScenario, fuzz_scenarios
from test_fuzz_scenarios import run_scenario, violations

from mmrf_cli.scenario.loader import load_scenario


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--examples", type=int, default=150)
    parser.add_argument("--seed", type=int, default=1, help="hypothesis seed of the draw")
    parser.add_argument("--out", type=Path, default=None, help="JSON lines, one per scenario")
    args = parser.parse_args()
    counts: collections.Counter[str] = collections.Counter()
    reasons: collections.Counter[str] = collections.Counter()
    out = args.out.open("a") if args.out else None
    folder = Path(tempfile.mkdtemp(prefix="mmrf-fuzz-"))
    t0 = time.perf_counter()

    @hypothesis_seed(args.seed)
    @settings(
        max_examples=args.examples,
        deadline=None,
        phases=(Phase.generate,),
        database=None,
        suppress_health_check=list(HealthCheck),
    )
    @given(fuzz_scenarios())
    def one(fuzz: FuzzScenario) -> None:
        path = folder / f"s{sum(counts.values())}.yaml"
        path.write_text(fuzz.yaml())
        record: dict[str, object] = {"seed": fuzz.seed, "yaml": fuzz.yaml()}
        try:
            scenario = load_scenario(path)
            outcome = run_scenario(scenario, fuzz.seed)
            broken = violations(scenario, outcome)
            result = outcome.result
            kind = "success" if result.success else "named failure"
            if any(b.startswith("the run raised") for b in broken):
                kind = "traceback"  # caught by the loop and turned into its failure reason
            elif any(b.startswith("livelock") for b in broken):
                kind = "livelock"
            elif broken:
                kind = "property broken"
            record.update(outcome=kind, reason=result.failure_reason, violations=broken)
            if result.failure_reason:
                reasons[re.sub(r"\d+(\.\d+)?", "N", result.failure_reason)[:100]] += 1
        except Exception:  # counted, not raised: the point is the tally
            kind = "traceback"
            record.update(outcome=kind, traceback=traceback.format_exc())
        counts[kind] += 1
        if out is not None:
            out.write(json.dumps(record) + "\n")
            out.flush()

    one()
    total = sum(counts.values())
    print(f"{total} scenarios (hypothesis seed {args.seed}) in {time.perf_counter() - t0:.0f} s")
    for kind in ("success", "named failure", "livelock", "property broken", "traceback"):
        print(f"  {kind:16s} {counts[kind]:5d}")
    print("most common reasons:")
    for reason, n in reasons.most_common(8):
        print(f"  {n:4d}  {reason}")


if __name__ == "__main__":
    main()
