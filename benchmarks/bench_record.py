"""What recording a video costs: the wall time of ``mmrf run`` with ``--record`` against the same
run without, each in a fresh process as a user runs it (model clock, so both runs are the same
run, event for event).

Run: python benchmarks/bench_record.py [SCENARIO] [--repeats N] [--fps F] [--size WxH]
Target: at most 3x at 10 frames per second, 320x240 (the defaults), on stack_heavy.
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def wall(args: list[str]) -> float:
    """Wall seconds of one ``mmrf run`` with ``args`` [s]."""
    t0 = time.perf_counter()
    subprocess.run(
        [sys.executable, "-m", "mmrf_cli.cli", "run", *args],
        check=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    return time.perf_counter() - t0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", nargs="?", default=str(ROOT / "scenarios/stack_heavy.yaml"))
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--fps", default="10")
    parser.add_argument("--size", default="320x240")
    parser.add_argument("--format", default="mp4", choices=["mp4", "gif"])
    args = parser.parse_args()
    base = [args.scenario, "--clock", "model", "--seed", "0"]
    with tempfile.TemporaryDirectory() as tmp:
        video = str(Path(tmp) / f"run.{args.format}")
        plain, recorded = [], []
        for _ in range(args.repeats):
            plain.append(wall(base))
            recorded.append(
                wall([*base, "--record", video, "--fps", args.fps, "--size", args.size])
            )
        size_kb = Path(video).stat().st_size / 1e3
    p, r = statistics.median(plain), statistics.median(recorded)
    print(
        f"{Path(args.scenario).stem}, {args.fps} fps, {args.size}, {args.format}, "
        f"median of {args.repeats}"
    )
    print(f"unrecorded  {p:6.2f} s   (runs: {', '.join(f'{v:.2f}' for v in plain)})")
    print(f"recorded    {r:6.2f} s   (runs: {', '.join(f'{v:.2f}' for v in recorded)})")
    print(f"ratio       {r / p:6.2f}x  (target <= 3x); video {size_kb:.0f} kB")


if __name__ == "__main__":
    main()
