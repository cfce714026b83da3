"""How fast ``mmrf --help`` answers, and whether building it imports numpy, pybullet or ompl.

Runs the installed ``mmrf --help`` (the console script beside this Python, else the one on PATH)
as a subprocess several times and prints the median and minimum wall time, then builds the help
in a fresh Python and prints which of the heavy modules it imported (it should import none).

Usage:
    python benchmarks/bench_cli_help.py [--runs N]
"""

from __future__ import annotations

import argparse
import json
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parent.parent

#: Modules the help must not import.
HEAVY = ("numpy", "pybullet", "ompl")

#: Builds the help in the Python it runs in and prints the heavy modules then loaded, as JSON.
CHECK = f"""
import contextlib, io, json, sys
from mmrf_cli.cli import main
with contextlib.redirect_stdout(io.StringIO()) as text:
    main.main(["--help"], prog_name="mmrf", standalone_mode=False)
loaded = [m for m in {HEAVY!r} if m in sys.modules]
print(json.dumps({{"help": "Commands:" in text.getvalue(), "loaded": loaded}}))
"""


def mmrf_script() -> str:
    """Path of the installed ``mmrf`` console script."""
    beside = Path(sys.executable).parent / "mmrf"
    found = str(beside) if beside.is_file() else shutil.which("mmrf")
    if found is None:
        raise SystemExit("mmrf is not installed (pip install -e .)")
    return found


def main() -> None:
    """Prints the median and minimum time of ``mmrf --help`` and the heavy modules it imports."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=10)
    args = parser.parse_args()
    command = [mmrf_script(), "--help"]
    times: list[float] = []
    for _ in range(args.runs):
        start = time.perf_counter()
        run = subprocess.run(command, capture_output=True, text=True, cwd=REPO_ROOT)
        times.append(time.perf_counter() - start)
        if run.returncode != 0:
            raise SystemExit(f"mmrf --help failed (exit {run.returncode}):\n{run.stderr}")
    print(
        f"mmrf --help: median {statistics.median(times):.3f} s over {args.runs} runs "
        f"(min {min(times):.3f} s)"
    )
    check = subprocess.run(
        [sys.executable, "-c", CHECK], capture_output=True, text=True, cwd=REPO_ROOT, check=True
    )
    found = json.loads(check.stdout)
    if not found["help"]:
        raise SystemExit("the help lists no commands")
    imported = ", ".join(found["loaded"]) or "none"
    print(f"heavy modules imported by the help ({', '.join(HEAVY)}): {imported}")


if __name__ == "__main__":
    main()
