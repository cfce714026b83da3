"""The episodes file of a results folder: one JSON record per line, appended as episodes end.

A hard stop (power, ``kill -9``) can cut the last line short, and a file can be damaged or
edited. Reading never glues onto such a tail and never raises on a bad line: every line that
is not a whole, well-formed record moves to ``episodes.jsonl.unreadable`` beside it (kept, for
a look), the file is rewritten with the good records only, and those episodes run again.
Appends write each record as one line and force it to disk before the next.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import IO, Any

from mmrf_cli.errors import MmrfError

#: Name of the episodes file in a results folder.
EPISODES_FILE = "episodes.jsonl"
#: Suffix of the side file that keeps the lines that could not be read.
UNREADABLE_SUFFIX = ".unreadable"


def load_records(path: Path) -> tuple[list[dict[str, Any]], int]:
    """The records of an episodes file, and how many of its lines could not be read.

    Unreadable lines (torn, not UTF-8, not JSON, not a record of the right shape) are moved to
    the side file, so that the next append starts on a clean line.

    Raises:
        MmrfError: the path is a folder, or cannot be read or rewritten.
    """
    if path.is_dir():
        raise MmrfError(f"{path} is a folder; the episodes file must be a file: move it away")
    if not path.exists():
        return [], 0
    try:
        data = path.read_bytes()
    except OSError as e:
        raise MmrfError(f"cannot read {path}: {e.strerror}") from None
    good: list[bytes] = []
    bad: list[bytes] = []
    records = []
    for raw in data.split(b"\n"):
        if not raw.strip():
            continue
        record = _record(raw)
        if record is None:
            bad.append(raw)
        else:
            good.append(raw)
            records.append(record)
    if bad or not data.endswith(b"\n"):
        _quarantine(path, good, bad)
    return records, len(bad)


def append(sink: IO[str], record: dict[str, Any]) -> None:
    """Writes ``record`` as one whole line of ``sink`` and forces it to disk."""
    sink.write(json.dumps(record) + "\n")  # one write per line: no torn neighbours
    sink.flush()
    os.fsync(sink.fileno())


def _record(raw: bytes) -> dict[str, Any] | None:
    """The record a line holds, or None when it holds no well-formed one."""
    try:
        record = json.loads(raw.decode("utf-8"))
    except (UnicodeDecodeError, ValueError):
        return None
    if not isinstance(record, dict):
        return None
    keys = {"scenario_digest": str, "framework": str, "seed": int, "clock": str}
    if any(not isinstance(record.get(k), t) for k, t in keys.items()):
        return None
    scale, done = record.get("compute_scale"), record.get("completion_time")
    if not _finite(scale) or not (done is None or _finite(done)):
        return None
    if not isinstance(record.get("success", False), bool):
        return None
    return record


def _finite(value: object) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def _quarantine(path: Path, good: list[bytes], bad: list[bytes]) -> None:
    """Moves ``bad`` lines to the side file and rewrites ``path`` with ``good`` ones."""
    try:
        if bad:
            with path.with_name(path.name + UNREADABLE_SUFFIX).open("ab") as side:
                side.write(b"".join(raw + b"\n" for raw in bad))
        fresh = path.with_name(path.name + ".tmp")
        fresh.write_bytes(b"".join(raw + b"\n" for raw in good))
        os.replace(fresh, path)
    except OSError as e:
        raise MmrfError(f"cannot set aside the unreadable lines of {path}: {e.strerror}") from None
