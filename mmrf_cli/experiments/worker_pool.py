"""A campaign's worker processes: each runs one job at a time and answers through a pipe of its own.

Every worker and every pipe end belongs to this module alone, which is what lets a campaign stop
at any moment without leaving a process behind: no queue feeder or manager thread can be caught
half-way, and a worker whose parent is gone finds out at once
(:mod:`mmrf_cli.components.worker_lifetime`), or at the latest when it reads its next job or
writes its answer.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import signal
from collections.abc import Callable, Iterator, Sequence
from multiprocessing.connection import Connection, wait
from multiprocessing.process import BaseProcess
from typing import Generic, TypeVar

from mmrf_cli.components.worker_lifetime import bind_to_parent, starting_workers
from mmrf_cli.errors import MmrfError

J = TypeVar("J")
R = TypeVar("R")

#: How long a worker told to stop may take to exit before it is killed [s].
STOP_GRACE = 5.0
#: How long a terminated worker may take to exit before it is killed [s].
TERMINATE_GRACE = 1.0


class WorkerDied(MmrfError):
    """A worker process ended while it had a job (killed from outside, out of memory)."""


class _Worker(Generic[J]):
    """One worker process, its end of the pipe and the job it runs, if any."""

    def __init__(self, proc: BaseProcess, conn: Connection) -> None:
        self.proc = proc
        self.conn = conn
        self.job: J | None = None

    def died(self) -> WorkerDied:
        """The error naming how this worker ended."""
        self.proc.join(TERMINATE_GRACE)
        code = self.proc.exitcode
        if code is None:
            how = "its pipe closed"
        elif code < 0:
            try:
                how = f"killed by {signal.Signals(-code).name}"
            except ValueError:  # a signal without a name here
                how = f"killed by signal {-code}"
        else:
            how = f"exit code {code}"
        return WorkerDied(f"worker {self.proc.pid}: {how}")


def run_in_workers(
    fn: Callable[[J], R], jobs: Sequence[J], workers: int, keep: Callable[[J, R], None]
) -> None:
    """Runs ``fn`` on every job in ``workers`` processes and hands each result to ``keep`` here.

    Each worker has one job at a time; ``keep`` is called in this process, in the order the
    jobs end. On return every worker has exited; on an exception (Ctrl-C included) every
    worker is terminated first, its job abandoned.

    Args:
        fn: a module-level function (workers import it by name).
        jobs: what to run.
        workers: processes (>= 1); start them from a thread that outlives them.
        keep: called with each job and its result.

    Raises:
        WorkerDied: a worker ended while it had a job; the results kept so far stay kept.
    """
    ctx = multiprocessing.get_context("spawn")  # each worker starts pybullet and OMPL afresh
    pool: list[_Worker[J]] = []
    queue = iter(jobs)
    try:
        for _ in range(workers):
            _start(ctx, fn, pool)
        for worker in pool:
            _give(worker, queue)
        while any(w.job is not None for w in pool):
            _collect(pool, queue, keep)
    except BaseException:
        _stop(pool, at_once=True)  # an episode can take minutes; its partial run is worthless
        raise
    _stop(pool, at_once=False)


def _start(
    ctx: multiprocessing.context.BaseContext, fn: Callable[[J], R], pool: list[_Worker[J]]
) -> None:
    """Starts one more worker, in ``pool`` before it starts so that a stop finds it."""
    mine, theirs = ctx.Pipe()
    proc = ctx.Process(target=_serve, args=(theirs, os.getpid(), fn), daemon=True)
    pool.append(_Worker(proc, mine))
    with starting_workers():
        proc.start()
    theirs.close()  # the worker's end is the worker's alone: its death is an EOF here


def _give(worker: _Worker[J], queue: Iterator[J]) -> None:
    """Sends ``worker`` the next job, if there is one."""
    job = next(queue, None)
    if job is None:
        return
    worker.job = job
    try:
        worker.conn.send(job)
    except OSError:
        raise worker.died() from None


def _collect(pool: list[_Worker[J]], queue: Iterator[J], keep: Callable[[J, R], None]) -> None:
    """Waits for at least one busy worker to answer or die; keeps answers, gives next jobs."""
    busy = [w for w in pool if w.job is not None]
    ready = set(wait([w.conn for w in busy] + [w.proc.sentinel for w in busy]))
    for worker in busy:
        if worker.conn not in ready:
            continue
        try:
            result = worker.conn.recv()
        except (EOFError, OSError):
            raise worker.died() from None
        job, worker.job = worker.job, None
        keep(job, result)
        _give(worker, queue)
    for worker in busy:
        # A worker that answered and then died is seen at its next job.
        if worker.job is not None and worker.conn not in ready and worker.proc.sentinel in ready:
            raise worker.died()


def _stop(pool: list[_Worker[J]], *, at_once: bool) -> None:
    """Ends every worker: asked to exit, or terminated; killed if it takes longer."""
    started = [w for w in pool if w.proc.pid is not None]
    for worker in started:
        with contextlib.suppress(OSError):
            if at_once:
                worker.proc.terminate()
            else:
                worker.conn.send(None)
    for worker in started:
        worker.proc.join(TERMINATE_GRACE if at_once else STOP_GRACE)
        if worker.proc.is_alive():
            worker.proc.kill()
            worker.proc.join()
    for worker in pool:
        worker.conn.close()


def _serve(conn: Connection, parent: int, fn: Callable[[J], R]) -> None:
    """A worker's life: jobs in, results out, until told to stop or the parent is gone."""
    bind_to_parent(parent)
    while True:
        try:
            job = conn.recv()
        except EOFError:
            return
        if job is None:
            return
        result = fn(job)
        try:
            conn.send(result)
        except OSError:  # nobody left to read it
            return
