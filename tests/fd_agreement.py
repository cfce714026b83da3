"""Compare ``mmrf validate`` verdicts with Fast Downward's translator on the IPC corpus.

The verdicts are ``tests/data/ipc_fd_verdicts.json`` (written by
``benchmarks/ipc_fd_verdicts.py``): per domain folder, whether the translator accepted
``domain.pddl`` with ``instance-1.pddl`` and the tail of its output. A domain agrees when FD
accepted it and both files are valid, or FD rejected it and one of the two files has an error
naming the reason FD gave. Reports are the JSON form of :class:`mmrf_cli.validation.FileReport`.
"""

from __future__ import annotations

import json
import re
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path

VERDICTS = Path(__file__).resolve().parent / "data" / "ipc_fd_verdicts.json"

FindingDict = Mapping[str, object]


def load_verdicts() -> dict[str, dict]:
    """Domain folder (e.g. "ipc-2000/blocks-strips-typed") -> FD's verdict."""
    return json.loads(VERDICTS.read_text())


def fd_reason(tail: Iterable[str]) -> tuple[str, Callable[[FindingDict], bool]]:
    """Why FD rejected a pair, and a test for an error finding that names the same reason."""
    text = "\n".join(tail)
    found = re.search(r"Invalid requirement\. Got: (\S+)", text)
    if found:
        requirement = found.group(1)
        return f"requirement {requirement}", lambda f: requirement in str(f["message"])
    if 'declaration of type "number"' in text:
        return "type 'number' declared", lambda f: f["code"] == "reserved-type"
    if "Tokens remaining after parsing" in text:
        return "text outside the (define ...)", lambda f: "outside the (define" in str(f["message"])
    found = re.search(r"Got: (\S+)", text)
    if found:
        token = found.group(1)
        return f"unexpected {token}", lambda f: token in str(f["message"])
    return "unknown reason", lambda f: True


def disagreements(verdicts: Mapping[str, dict], reports: Iterable[Mapping]) -> list[str]:
    """Every domain folder where the reports do not agree with FD, explained.

    Args:
        verdicts: from :func:`load_verdicts`.
        reports: file reports as dicts, with paths ending in ``<year>/<domain>/<file>``.

    Returns:
        One line per disagreement (empty when all agree).
    """
    by_folder: dict[str, list[Mapping]] = {}
    for r in reports:
        parts = Path(str(r["path"])).parts
        by_folder.setdefault("/".join(parts[-3:-1]), []).append(r)
    out: list[str] = []
    for key, verdict in sorted(verdicts.items()):
        if verdict["accepted"] is None:
            continue
        files = [
            r
            for r in by_folder.get(key, [])
            if Path(str(r["path"])).name in ("domain.pddl", "instance-1.pddl")
        ]
        if len(files) != 2:
            out.append(
                f"{key}: expected reports on domain.pddl and instance-1.pddl, got "
                f"{[r['path'] for r in files]}"
            )
            continue
        errors = [f for r in files for f in r["findings"] if f["severity"] == "error"]
        if verdict["accepted"]:
            if errors:
                shown = "; ".join(f"{f['line']}:{f['column']} {f['message']}" for f in errors[:3])
                out.append(f"{key}: FD accepts it but mmrf reports errors: {shown}")
            continue
        reason, names_it = fd_reason(verdict.get("tail", []))
        if not errors:
            out.append(f"{key}: FD rejects it ({reason}) but mmrf finds it valid")
        elif not any(names_it(f) for f in errors):
            shown = "; ".join(str(f["message"]) for f in errors[:3])
            out.append(f"{key}: FD rejects it for {reason}; mmrf says instead: {shown}")
    return out


def agreement_counts(verdicts: Mapping[str, dict], reports: Iterable[Mapping]) -> dict[str, int]:
    """How many accepted/rejected domains there are and how many of each agree."""
    reports = list(reports)
    wrong = {line.split(":", 1)[0] for line in disagreements(verdicts, reports)}
    counts = {"accepted": 0, "accepted_agree": 0, "rejected": 0, "rejected_agree": 0}
    for key, verdict in verdicts.items():
        if verdict["accepted"] is None:
            continue
        kind = "accepted" if verdict["accepted"] else "rejected"
        counts[kind] += 1
        counts[f"{kind}_agree"] += key not in wrong
    return counts
