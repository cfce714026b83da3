"""Shared test fixtures and paths."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from mmrf_cli.core.primitives import primitive, rpy_quat

#: The paper's stack and rearrange tasks as fixtures (``stack``, ``rearrange``).
pytest_plugins = ["scheduler_tasks", "stack_plan"]

REPO_ROOT = Path(__file__).resolve().parent.parent
SCENARIOS = REPO_ROOT / "scenarios"
PDDL_DIR = REPO_ROOT / "pddl"
DATA = Path(__file__).resolve().parent / "data"
#: The IPC domains with their first problems (tests/data/ipc/README.md).
IPC_CORPUS = DATA / "ipc"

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


@pytest.fixture(scope="session")
def ipc_corpus() -> Path:
    """Path of the IPC corpus; the corpus tests need it and fail loudly without it."""
    if not IPC_CORPUS.is_dir():
        pytest.fail(f"IPC corpus not found at {IPC_CORPUS}")
    return IPC_CORPUS


@pytest.fixture(scope="session", autouse=True)
def compiled_kernels() -> None:
    """The sphere model's compiled kernels loaded (compiled on a fresh clone) before any test
    runs, so no test's planning budget pays for it."""
    from mmrf_cli.motion.sphere_search import warm_up

    warm_up()


@pytest.fixture(scope="module")
def kin():
    """Kinematics of a Panda (self-collision on) in a client of its own, one per module."""
    from mmrf_cli.scenario import Robot
    from mmrf_cli.sim.client import bullet, connect
    from mmrf_cli.sim.kinematics import Kinematics
    from mmrf_cli.sim.scene import add_robot

    cid = connect()
    robot = add_robot(cid, Robot(), self_collision=True)
    yield Kinematics(cid, robot, seed=0)
    bullet().disconnect(cid)


def random_solids(rng: np.random.Generator, n: int) -> list:
    """``n`` random boxes, cylinders and spheres at random poses about the robot."""
    out = []
    for i in range(n):
        kind = rng.choice(["box", "cylinder", "sphere"])
        pos = (rng.uniform(-0.7, 0.8), rng.uniform(-0.7, 0.7), rng.uniform(-0.1, 1.0))
        orn = rpy_quat(*rng.uniform(-np.pi, np.pi, 3))
        if kind == "box":
            dims = rng.uniform(0.01, 0.2, 3)
        elif kind == "cylinder":
            dims = (rng.uniform(0.01, 0.08), rng.uniform(0.02, 0.3))
        else:
            dims = (rng.uniform(0.01, 0.1),)
        out.append(primitive(f"o{i}", kind, dims, pos, orn))
    return out
