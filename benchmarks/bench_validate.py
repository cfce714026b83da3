"""How fast ``mmrf validate`` checks the IPC corpus, and how often it agrees with Fast Downward.

Runs ``mmrf validate --json - <corpus>`` as a subprocess several times (the whole command: start-up,
reading, parsing, checking, printing) and prints the median wall time, then compares the verdicts
with ``tests/data/ipc_fd_verdicts.json`` (Fast Downward's translator on each domain and its first
instance; regenerate with ``benchmarks/ipc_fd_verdicts.py``).

Usage:
    python benchmarks/bench_validate.py [--corpus DIR] [--runs N]
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO_ROOT / "tests"))

from fd_agreement import agreement_counts, disagreements, load_verdicts  # noqa: E402

DEFAULT_CORPUS = REPO_ROOT / "tests" / "data" / "ipc"


def main() -> None:
    """Prints the median time over the runs and the agreement with Fast Downward."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--corpus", type=Path, default=DEFAULT_CORPUS)
    parser.add_argument("--runs", type=int, default=5)
    args = parser.parse_args()
    command = [sys.executable, "-m", "mmrf_cli.cli", "validate", "--json", "-", str(args.corpus)]
    times: list[float] = []
    output = ""
    for _ in range(args.runs):
        start = time.perf_counter()
        run = subprocess.run(command, capture_output=True, text=True, cwd=REPO_ROOT)
        times.append(time.perf_counter() - start)
        if run.returncode not in (0, 1):
            raise SystemExit(f"mmrf validate failed (exit {run.returncode}):\n{run.stderr}")
        output = run.stdout
    files = json.loads(output)["files"]
    print(f"mmrf validate {args.corpus}: {len(files)} files")
    print(
        f"median {statistics.median(times):.2f} s over {args.runs} runs "
        f"(min {min(times):.2f} s, max {max(times):.2f} s)"
    )
    verdicts = load_verdicts()
    counts = agreement_counts(verdicts, files)
    print(
        f"agreement with Fast Downward: {counts['accepted_agree']}/{counts['accepted']} accepted "
        f"valid, {counts['rejected_agree']}/{counts['rejected']} rejected reported with the "
        "reason FD gives"
    )
    for line in disagreements(verdicts, files):
        print(f"  disagrees: {line}")


if __name__ == "__main__":
    main()
