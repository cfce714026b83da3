"""The Subtask Planner's worker processes: motions of one cycle planned at once (paper,
Section III-C: "plan multiple subtasks in parallel").

Each worker has a planning world, a motion planner and skills of its own. A cycle sends each
motion to a worker the moment its target is known, while the next targets are computed here,
and then waits once, for all the answers: never once per motion. The motions are dealt the same
way every cycle (transits, the costly ones, in turn; the straight picks and places in turn), so
each worker sees the same subtasks again, its remembered verdicts stay useful, and a seeded run
repeats exactly.
"""

from __future__ import annotations

import atexit
import multiprocessing
from dataclasses import replace
from multiprocessing.connection import Connection
from typing import TYPE_CHECKING, Any, NamedTuple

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

    A cycle sends each motion (:meth:`send`) as soon as its target is known, the next targets
    being computed meanwhile, then gathers every answer at once (:meth:`gather`): the cycle
    waits once, not once per motion.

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
        self._pending: list[list[int]] = [[] for _ in range(workers)]
        self._dealt = {True: 0, False: 0}  # transits and others dealt this cycle
        self._tickets = 0

    @property
    def workers(self) -> int:
        """Number of worker processes."""
        return len(self._conns)

    def send(self, job: MotionJob) -> int:
        """Starts planning ``job`` in a worker; the ticket to find its answer by.

        Transits, the costly ones, are dealt to the workers in turn, and so are the others,
        so that the searches spread evenly and the same subtask goes to the same worker.
        """
        if not self._conns:
            raise MmrfError("the planner pool is closed")
        transit = skill_of(job.subtask).transit
        worker = (self._dealt[transit] + (0 if transit else 1)) % len(self._conns)
        self._dealt[transit] += 1
        ticket = self._tickets
        self._tickets += 1
        self._call(worker, "send", (ticket, job))
        self._pending[worker].append(ticket)
        return ticket

    def gather(self) -> tuple[dict[int, SkillResult], tuple[Work, ...]]:
        """Every answer to the jobs sent since the last gather, by ticket, and the work each
        busy worker did for them."""
        answers: dict[int, SkillResult] = {}
        work = []
        for worker, tickets in enumerate(self._pending):
            if not tickets:
                continue
            done = Work()
            for _ in tickets:
                ticket, result, spent = self._call(worker, "recv")
                answers[ticket] = result
                done = done + spent
            work.append(done)
        self._pending = [[] for _ in self._conns]
        self._dealt = {True: 0, False: 0}
        return answers, tuple(work)

    def _call(self, worker: int, what: str, message: object = None) -> Any:
        conn = self._conns[worker]
        try:
            if what == "send":
                conn.send(message)
                return None
            return conn.recv()
        except (EOFError, OSError) as e:
            code = self._procs[worker].exitcode
            raise MmrfError(
                f"Subtask Planner worker {worker} stopped (exit code {code}): {e!r}; "
                "run with --workers 0 to plan in this process"
            ) from None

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
            message = conn.recv()
        except EOFError:
            return
        if message is None:
            return
        ticket, job = message
        before = skills.meter.total
        result = skills.motion(*job)
        conn.send((ticket, result, skills.meter.total - before))
