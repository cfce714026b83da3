"""What a recording costs (issue targets: <= 1.5x the wall time of an unrecorded run, stack
heavy, model clock; a stack heavy recording <= 20 MB).

Run: python benchmarks/bench_replay.py [--scenario FILE] [--runs N] [--json FILE]

Each run, in this process (one warm-up first): the episode unrecorded, then the episode with
the capture watching and each recording written after it (Rerun, then MCAP). Printed: the
median wall times, the ratios recorded / unrecorded per format, and each file's size.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

from bench_json import add_json_option, write_json

from mmrf_cli.experiments.replay import FORMATS, capture_for, write_recording
from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.episode import Episode
from mmrf_cli.scenario import Clock
from mmrf_cli.scenario.loader import load_scenario

ROOT = Path(__file__).resolve().parent.parent
#: The issue's targets.
MAX_RATIO = 1.5
MAX_MB = 20.0


def once(scenario, folder: Path) -> dict[str, float]:
    """Wall times [s] of one unrecorded run and of one recorded per format, and sizes [MB]."""
    def episode(watcher=None):
        return Episode(scenario, framework="mmrf", clock=ThinkingClock(Clock.MODEL),
                       watcher=watcher).run()  # fmt: skip

    t0 = time.perf_counter()
    plain = episode()
    out = {"plain": time.perf_counter() - t0}
    capture = capture_for(scenario)
    t0 = time.perf_counter()
    recorded = episode(capture)
    run = time.perf_counter() - t0
    if [e.detail for e in recorded.events] != [e.detail for e in plain.events]:
        raise SystemExit("a recorded run differs from an unrecorded one")
    log, record = capture.log(), recorded.to_dict()
    for kind, fmt in FORMATS.items():
        t0 = time.perf_counter()
        path = write_recording(kind, folder / f"run{fmt.suffix}", record, log, scenario)
        out[kind] = run + time.perf_counter() - t0
        out[f"{kind}_mb"] = path.stat().st_size / 1e6
    out["samples"] = len(log.times)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default=str(ROOT / "scenarios" / "stack_heavy.yaml"))
    parser.add_argument("--runs", type=int, default=5)
    add_json_option(parser)
    args = parser.parse_args()
    scenario = load_scenario(args.scenario)
    started = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        once(scenario, Path(tmp))  # warm-up: imports, compiled kernels
        runs = [once(scenario, Path(tmp)) for _ in range(args.runs)]
    median = {k: statistics.median(r[k] for r in runs) for k in runs[0]}
    print(f"{scenario.name}, model clock, {args.runs} runs (medians): unrecorded "
          f"{median['plain']:.2f} s, {int(median['samples'])} samples")  # fmt: skip
    results = {"scenario": scenario.name, "runs": args.runs, "median": median, "formats": {}}
    for kind in FORMATS:
        ratio = median[kind] / median["plain"]
        mb = median[f"{kind}_mb"]
        results["formats"][kind] = {"ratio": ratio, "mb": mb}
        print(f"  {kind:<6} recorded {median[kind]:.2f} s: {ratio:.2f}x (target <= {MAX_RATIO}, "
              f"{'yes' if ratio <= MAX_RATIO else 'no'}); {mb:.1f} MB (target <= {MAX_MB}, "
              f"{'yes' if mb <= MAX_MB else 'no'})")  # fmt: skip
    results["targets"] = {"ratio": MAX_RATIO, "mb": MAX_MB}
    write_json(args.json, results, started)


if __name__ == "__main__":
    main()
