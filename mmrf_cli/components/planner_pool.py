"""The Subtask Planner's worker processes: motions of one cycle planned at once (paper,
Section III-C: "plan multiple subtasks in parallel").

Each worker has a planning world, a motion planner and skills of its own. A cycle sends each
motion to a worker the moment its target is known, while the next targets are computed here,
and then waits once, for all the answers: never once per motion. The motions are dealt the same
way every cycle (transits, the costly ones, in turn; the straight picks and places in turn), so
each worker sees the same subtasks again, its remembered verdicts stay useful, and a seeded run
repeats exactly. The workers die with the process that started them and leave Ctrl-C to it
(:mod:`mmrf_cli.components.worker_lifetime`).
"""

from __future__ import annotations

import atexit
import multiprocessing
import os
import sys
from dataclasses import replace
from multiprocessing.connection import Connection
from multiprocessing.process import BaseProcess
from typing import TYPE_CHECKING, Any, NamedTuple

from mmrf_cli.components.worker_lifetime import bind_to_parent, starting_workers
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
#: How long a worker told to stop may take to exit before it is killed [s].
STOP_GRACE = 5.0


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
        shorten: rope-shorten searched transit paths (False: as found).
    """

    def __init__(
        self,
        scenario: Scenario,
        *,
        seed: int,
        planner: str,
        budget: float,
        workers: int,
        shorten: bool = True,
    ) -> None:
        if workers < 1:
            raise MmrfError(f"a planner pool needs >= 1 worker, got {workers}")
        ctx = multiprocessing.get_context("spawn")
        self._conns: list[Connection] = []
        self._procs: list[BaseProcess] = []
        self._pending: list[list[int]] = [[] for _ in range(workers)]
        try:
            for _ in range(workers):
                mine, theirs = ctx.Pipe()
                proc = ctx.Process(
                    target=_serve,
                    args=(theirs, os.getpid(), scenario, seed, planner, budget, shorten),
                    daemon=True,
                )
                self._conns.append(mine)
                self._procs.append(proc)
                with starting_workers():  # Ctrl-C is the parent's: see worker_lifetime
                    proc.start()
                theirs.close()
        except BaseException:
            self._stop(at_once=True)  # Ctrl-C while they start: nothing to wait for
            raise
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
        """Stops the workers: asked to exit, or terminated when the run is being abandoned.

        Jobs still pending, or an exception on its way out (Ctrl-C, an error; ``with`` blocks
        close while it propagates), mean that no answer is wanted any more, and a worker may be
        in a search of a whole budget or still starting: it is not waited for.
        """
        self._stop(at_once=any(self._pending) or sys.exc_info()[0] is not None)

    def _stop(self, *, at_once: bool) -> None:
        """Ends every started worker: asked to exit, or terminated; killed if it lingers."""
        started = [p for p in self._procs if p.pid is not None]
        for conn in self._conns:
            try:
                if not at_once:
                    conn.send(None)
                conn.close()
            except OSError:
                pass
        for proc in started:
            if at_once:
                proc.terminate()
            proc.join(timeout=STOP_GRACE)
            if proc.is_alive():
                proc.kill()
                proc.join()
        self._conns, self._procs, self._pending = [], [], []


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


def _serve(
    conn: Connection,
    parent: int,
    scenario: Scenario,
    seed: int,
    planner: str,
    budget: float,
    shorten: bool = True,
) -> None:
    bind_to_parent(parent)
    world = PlanningWorld(scenario, seed=seed)
    motion = MotionPlanner(world, seed=seed)
    skills = Skills(scenario, world, motion, planner=planner, budget=budget, shorten=shorten)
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
        try:
            conn.send((ticket, result, skills.meter.total - before))
        except OSError:  # the parent is gone or gave up on this cycle
            return
