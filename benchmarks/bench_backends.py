"""The paper's campaign on the two back-ends: ``mmrf compare`` with ``--backend ray`` (a local
Ray with 2 CPUs, started by the command) against ``--backend local`` (2 worker processes), each
in a fresh process and a fresh results folder, as a user runs it.

Run: python benchmarks/bench_backends.py [--trials N] [--clock measured|model] [--jobs J]
         [--json FILE]
Target: ray within 1.3x of local's wall time. Prints both, the ratio, and the overhead per
episode ((ray - local) / episodes).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench_json import add_json_option, write_json

TARGET = 1.3  # ray's wall time over local's


def campaign(backend: str, out: Path, trials: int, clock: str, jobs: int) -> float:
    """Wall seconds of one ``mmrf compare`` (the paper's suite) on ``backend`` [s]."""
    t0 = time.perf_counter()
    subprocess.run(
        [sys.executable, "-m", "mmrf_cli.cli", "compare", "--trials", str(trials),
         "--clock", clock, "--jobs", str(jobs), "--backend", backend, "--out", str(out)],
        check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )  # fmt: skip
    return time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=5)
    parser.add_argument("--clock", default="measured", choices=["measured", "model"])
    parser.add_argument("--jobs", type=int, default=2)
    add_json_option(parser)
    args = parser.parse_args()
    started = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        walls: dict[str, float] = {}
        counts: dict[str, int] = {}
        for backend in ("local", "ray"):
            out = Path(tmp) / backend
            walls[backend] = campaign(backend, out, args.trials, args.clock, args.jobs)
            summary = json.loads((out / "summary.json").read_text())
            episodes = counts[backend] = summary["episodes"]
            print(f"{backend:5}  {walls[backend]:7.1f} s  ({episodes} episodes)")
    ratio = walls["ray"] / walls["local"]
    overhead = (walls["ray"] - walls["local"]) / episodes
    print(
        f"ratio  {ratio:.2f}x (target <= {TARGET:g}x); "
        f"overhead {overhead * 1e3:+.0f} ms per episode"
    )
    results = {
        "trials": args.trials,
        "clock": args.clock,
        "jobs": args.jobs,
        "backends": [
            {"backend": b, "wall_s": walls[b], "episodes": counts[b]} for b in ("local", "ray")
        ],
        "ratio": ratio,
        "target_ratio": TARGET,
        "met": ratio <= TARGET,
        "overhead_ms_per_episode": overhead * 1e3,
    }
    write_json(args.json, results, started)


if __name__ == "__main__":
    main()
