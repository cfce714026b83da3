"""The ``--json FILE`` option every benchmark script shares: its figures, stored as results.

``docs/results.md`` is generated from such files (``python benchmarks/results.py``), so every
figure a benchmark prints is also in its JSON, under ``results``, beside how and where it was
measured:

    {"benchmark": "bench_clock", "command": "python benchmarks/bench_clock.py --trials 2",
     "date": "2026-12-21", "machine": {...}, "wall_time": 123.4, "results": {...}}
"""

from __future__ import annotations

import argparse
import datetime
import json
import shlex
import sys
import time
from pathlib import Path
from typing import Any


def add_json_option(parser: argparse.ArgumentParser) -> None:
    """Adds ``--json FILE``: where the figures go as well (``-`` for standard output)."""
    parser.add_argument(
        "--json",
        metavar="FILE",
        default=None,
        help="also write the figures, the command and the machine to FILE as JSON",
    )


def write_json(path: str | None, results: dict[str, Any], started: float) -> None:
    """Writes the benchmark's figures to ``path`` (nothing when None).

    Args:
        path: the ``--json`` argument.
        results: every figure the script printed, JSON-ready.
        started: ``time.perf_counter()`` when the measurement began [s].
    """
    if path is None:
        return
    from mmrf_cli.experiments.results_folder import machine

    script = Path(sys.argv[0]).stem
    argv = [a for i, a in enumerate(sys.argv[1:]) if not _is_json_arg(sys.argv[1:], i)]
    report = {
        "benchmark": script,
        "command": shlex.join(["python", f"benchmarks/{script}.py", *argv]),
        "date": datetime.date.today().isoformat(),
        "machine": machine(),
        "wall_time": round(time.perf_counter() - started, 1),
        "results": results,
    }
    text = json.dumps(report, indent=1) + "\n"
    if path == "-":
        sys.stdout.write(text)
    else:
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        Path(path).write_text(text)


def _is_json_arg(argv: list[str], i: int) -> bool:
    """Whether ``argv[i]`` is the ``--json`` option or its value (left out of the command)."""
    return (
        argv[i] == "--json" or argv[i].startswith("--json=") or (i > 0 and argv[i - 1] == "--json")
    )
