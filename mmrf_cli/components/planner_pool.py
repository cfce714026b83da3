"""The Subtask Planner's worker processes: motions of one cycle planned at once (paper,
Section III-C: "plan multiple subtasks in parallel").

Each worker has a planning world, a motion planner and skills of its own. A cycle sends each
worker its share of the motions in one message and takes back their results and the work they
did in one: one round trip per worker per cycle, however many motions. The shares are dealt
the same way every cycle (transits, the costly ones, dealt in turn first; then the straight
picks and places), so each worker sees the same subtasks again, its remembered verdicts stay
useful, and a seeded run repeats exactly.
"""

from __future__ import annotations

import atexit
import multiprocessing
from collections.abc import Sequence
from dataclasses import replace
from multiprocessing.connection import Connection
from typing import TYPE_CHECKING, NamedTuple

from mmrf_cli.core.closing import Closing
from mmrf_cli.core.subtask import Motion, PlanState, Segment, Subtask
from mmrf_cli.errors import MmrfError
from mmrf_cli.motion.motion_planner import MotionPlanner
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.skills.registry import skill_of
from mmrf_cli.skills.skill_result import SkillResult, Target
from mmrf_cli.skills.skill_set import Skills
from mmrf_cli.skills.work import Work

if TYPE_CHECKING:
    from mmrf_cli.scenario import Scenario

#: Time spent shortening each kept path per optimization step [s].
SHORTEN_BUDGET = 0.005


class MotionJob(NamedTuple):
    """One motion to plan: the subtask (params bound), its start, target and previous motion."""

    subtask: Subtask
    start: PlanState
    target: Target
    previous: Motion | None


class PlannerPool(Closing):
    """Worker processes that plan motions, each in a planning world of its own.

    Args:
        scenario: the scene's geometry.
        seed: seed of every worker's motion planner.
        planner: OMPL planner name.
        budget: time budget of one motion [s].
        workers: number of processes (>= 1).
    """

    def __init__(
        self, scenario: Scenario, *, seed: int, planner: str, budget: float, workers: int
    ) -> None:
        if workers < 1:
            raise MmrfError(f"a planner pool needs >= 1 worker, got {workers}")
        ctx = multiprocessing.get_context("spawn")
        self._conns: list[Connection] = []
        self._procs = []
        for _ in range(workers):
            mine, theirs = ctx.Pipe()
            proc = ctx.Process(
                target=_serve, args=(theirs, scenario, seed, planner, budget), daemon=True
            )
            proc.start()
            theirs.close()
            self._conns.append(mine)
            self._procs.append(proc)

    @property
    def workers(self) -> int:
        """Number of worker processes."""
        return len(self._conns)

    def plan(self, jobs: Sequence[MotionJob]) -> tuple[list[SkillResult], tuple[Work, ...]]:
        """Plans ``jobs`` in the workers, one message to and from each.

        Returns:
            The results in the order of ``jobs``, and the work each worker did.
        """
        if not self._conns:
            raise MmrfError("the planner pool is closed")
        shares = deal(jobs, len(self._conns))
        busy = [(conn, share) for conn, share in zip(self._conns, shares, strict=True) if share]
        for conn, share in busy:
            conn.send([jobs[i] for i in share])
        out: list[SkillResult | None] = [None] * len(jobs)
        work = []
        for conn, share in busy:
            planned, done = conn.recv()
            work.append(done)
            for i, p in zip(share, planned, strict=True):
                out[i] = p
        return [p for p in out if p is not None], tuple(work)

    def close(self) -> None:
        """Stops the workers."""
        for conn in self._conns:
            try:
                conn.send(None)
                conn.close()
            except OSError:
                pass
        for proc in self._procs:
            proc.join(timeout=5)
            if proc.is_alive():
                proc.terminate()
        self._conns, self._procs = [], []


def deal(jobs: Sequence[MotionJob], workers: int) -> list[list[int]]:
    """Indices of ``jobs`` for each worker: transits dealt in turn, then the rest, so that
    the costly searches spread evenly and the same subtask goes to the same worker."""
    shares: list[list[int]] = [[] for _ in range(workers)]
    transits = [i for i, j in enumerate(jobs) if skill_of(j.subtask).transit]
    others = [i for i, j in enumerate(jobs) if not skill_of(j.subtask).transit]
    for k, i in enumerate(transits + others):
        shares[k % workers].append(i)
    for share in shares:
        share.sort()
    return shares


def anytime(
    skills: Skills, st: Subtask, start: PlanState, motion: Motion | None
) -> tuple[Motion | None, float]:
    """A kept transit path shortened a little more (never made invalid); the length saved."""
    if motion is None or not skill_of(st).transit or len(motion.segments) != 1:
        return motion, 0.0
    seg = motion.segments[0]
    if len(seg.path) <= 2:
        return motion, 0.0  # a straight line is as short as it gets
    with skills.meter.measure("shorten"):
        skills.set_scene(start)
        shorter = skills.motion_planner.shorten(seg.path, held=seg.held, budget=SHORTEN_BUDGET)
    gain = seg.length - Segment(shorter).length
    if gain <= 1e-9:
        return motion, 0.0
    return Motion((replace(seg, path=shorter, sweep=None),), motion.planning_time), gain


def _serve(conn: Connection, scenario: Scenario, seed: int, planner: str, budget: float) -> None:
    world = PlanningWorld(scenario, seed=seed)
    skills = Skills(
        scenario, world, MotionPlanner(world, seed=seed), planner=planner, budget=budget
    )
    # OMPL objects alive at interpreter exit make nanobind complain: drop them first.
    atexit.register(lambda: skills.__dict__.clear())
    while True:
        try:
            jobs = conn.recv()
        except EOFError:
            return
        if jobs is None:
            return
        before = skills.meter.total
        planned = [skills.motion(*job) for job in jobs]
        conn.send((planned, skills.meter.total - before))
