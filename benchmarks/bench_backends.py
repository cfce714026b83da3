"""The paper's campaign on the two back-ends: ``mmrf compare`` with ``--backend ray`` (a local
Ray with 2 CPUs, started by the command) against ``--backend local`` (2 worker processes), each
in a fresh process and a fresh results folder, as a user runs it.

Run: python benchmarks/bench_backends.py [--trials N] [--clock measured|model] [--jobs J]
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
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        walls = {}
        for backend in ("local", "ray"):
            out = Path(tmp) / backend
            walls[backend] = campaign(backend, out, args.trials, args.clock, args.jobs)
            summary = json.loads((out / "summary.json").read_text())
            episodes = summary["episodes"]
            print(f"{backend:5}  {walls[backend]:7.1f} s  ({episodes} episodes)")
    ratio = walls["ray"] / walls["local"]
    overhead = (walls["ray"] - walls["local"]) / episodes
    print(f"ratio  {ratio:.2f}x (target <= 1.3x); overhead {overhead * 1e3:+.0f} ms per episode")


if __name__ == "__main__":
    main()
