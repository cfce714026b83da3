"""Regenerates ``tests/data/ipc_fd_verdicts.json``: Fast Downward's translator verdict per domain.

For each ``<corpus>/<year>/<domain>/domain.pddl`` with an ``instance-1.pddl`` beside it, runs
``fast-downward.py --translate domain instance`` (the driver shipped in ``up_fast_downward``) in a
temporary directory and records whether the translator accepted the pair, its exit code and the
tail of its output (the lines that say why it stopped). Domains without an instance get
``accepted: null``.

Usage:
    python benchmarks/ipc_fd_verdicts.py [--corpus DIR] [--out FILE] [--timeout S]
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parent.parent
DEFAULT_CORPUS = REPO_ROOT / "tests" / "data" / "ipc"
DEFAULT_OUT = REPO_ROOT / "tests" / "data" / "ipc_fd_verdicts.json"

#: Driver chatter that never explains a verdict.
_NOISE = ("INFO ", "Driver aborting", "translate exit code", "Expected: :strips")


def fast_downward_driver() -> Path:
    """Path of ``fast-downward.py`` inside the installed ``up_fast_downward`` package."""
    spec = importlib.util.find_spec("up_fast_downward")
    if spec is None or not spec.submodule_search_locations:
        raise SystemExit("up_fast_downward is not installed: pip install up-fast-downward")
    return Path(next(iter(spec.submodule_search_locations))) / "downward" / "fast-downward.py"


def _tail(output: str, n: int = 4, width: int = 200) -> list[str]:
    """The last ``n`` non-empty lines of translator output that are not driver chatter, each cut
    to ``width`` characters (the list of valid requirements is left out: it never changes)."""
    lines = [ln.rstrip()[:width] for ln in output.splitlines() if ln.strip()]
    return [ln for ln in lines if not ln.startswith(_NOISE)][-n:]


def verdict(
    driver: Path, domain: Path, instance: Path, timeout: float, corpus: Path
) -> dict[str, object]:
    """Runs the translator on one domain/instance pair.

    Args:
        driver: path of fast-downward.py.
        domain: domain file.
        instance: problem file.
        timeout: wall-clock limit [s].
        corpus: the corpus folder, cut from the paths in the output so the file is portable.

    Returns:
        {"accepted": bool | None, "rc": int, "tail": [str], "s": seconds}.
    """
    start = time.perf_counter()
    with tempfile.TemporaryDirectory() as tmp:
        try:
            run = subprocess.run(
                [sys.executable, str(driver), "--translate", str(domain), str(instance)],
                cwd=tmp,
                capture_output=True,
                text=True,
                timeout=timeout,
            )
        except subprocess.TimeoutExpired:
            return {"accepted": None, "note": "timeout", "s": timeout}
    return {
        "accepted": run.returncode == 0,
        "rc": run.returncode,
        "tail": _tail((run.stdout + run.stderr).replace(f"{corpus}/", "")),
        "s": round(time.perf_counter() - start, 2),
    }


def main() -> None:
    """Writes the verdict file."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--corpus", type=Path, default=DEFAULT_CORPUS)
    parser.add_argument("--out", type=Path, default=DEFAULT_OUT)
    parser.add_argument("--timeout", type=float, default=300.0)
    args = parser.parse_args()
    driver = fast_downward_driver()
    verdicts: dict[str, dict[str, object]] = {}
    for folder in sorted(p.parent for p in args.corpus.glob("*/*/domain.pddl")):
        key = folder.relative_to(args.corpus).as_posix()
        instance = folder / "instance-1.pddl"
        if not instance.exists():
            verdicts[key] = {"accepted": None, "note": "no instance"}
        else:
            verdicts[key] = verdict(
                driver, folder / "domain.pddl", instance, args.timeout, args.corpus
            )
        print(key, verdicts[key]["accepted"], flush=True)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(verdicts, indent=1, sort_keys=True) + "\n")
    accepted = sum(v["accepted"] is True for v in verdicts.values())
    rejected = sum(v["accepted"] is False for v in verdicts.values())
    print(f"{len(verdicts)} domains: {accepted} accepted, {rejected} rejected -> {args.out}")


if __name__ == "__main__":
    main()
