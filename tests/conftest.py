"""Shared test fixtures and paths."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parent.parent
SCENARIOS = REPO_ROOT / "scenarios"
PDDL_DIR = REPO_ROOT / "pddl"
DATA = Path(__file__).resolve().parent / "data"


def _shared_dir() -> Path:
    """The shared/ folder beside the clone (CI lays a copy there); MMRF_SHARED overrides."""
    return Path(os.environ.get("MMRF_SHARED", REPO_ROOT.parent / "shared"))


#: The paper's stack plan: green onto red, then blue onto green, each in four subtasks.
STACK_PLAN = [
    "move_free green",
    "pick green",
    "move_hold green red",
    "place green red",
    "move_free blue",
    "pick blue",
    "move_hold blue green",
    "place blue green",
]

SHARED = _shared_dir()
IPC_CORPUS = SHARED / "corpus" / "ipc"


@pytest.fixture(scope="session")
def ipc_corpus() -> Path:
    """Path of the IPC corpus; the corpus tests need it and fail loudly without it."""
    if not IPC_CORPUS.is_dir():
        pytest.fail(f"IPC corpus not found at {IPC_CORPUS}; set MMRF_SHARED to the shared/ folder")
    return IPC_CORPUS
