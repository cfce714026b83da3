"""Where a campaign's episodes run, by name: ``local`` (a process pool on this machine) or
``ray`` (tasks on a Ray cluster). Every back-end hands each finished record to the driver, which
alone writes ``episodes.jsonl``, so resuming, tables and figures do not depend on the back-end."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, Protocol

from mmrf_cli.experiments.jobs import Job, run_job
from mmrf_cli.experiments.worker_pool import WorkerDied, run_in_workers

__all__ = ["BACKENDS", "DEFAULT_BACKEND", "Backend", "WorkerDied"]

Keep = Callable[[Job, dict[str, Any]], None]


class Backend(Protocol):
    """Runs jobs and hands each record to ``keep`` in the calling process as it finishes.

    Raises:
        WorkerDied: a job's worker died (and, on Ray, on every retry).
        KeyboardInterrupt: Ctrl-C; the records kept so far stay kept.
    """

    def __call__(
        self, jobs: Sequence[Job], keep: Keep, *, workers: int, address: str | None
    ) -> None: ...


def _local(jobs: Sequence[Job], keep: Keep, *, workers: int, address: str | None) -> None:
    if address is not None:
        from mmrf_cli.errors import MmrfError

        raise MmrfError("--address is for --backend ray; the local back-end runs here")
    if workers == 1 or len(jobs) <= 1:
        for job in jobs:
            keep(job, run_job(job))
    else:
        run_in_workers(run_job, jobs, min(workers, len(jobs)), keep)


def _ray(jobs: Sequence[Job], keep: Keep, *, workers: int, address: str | None) -> None:
    from mmrf_cli.experiments.ray_backend import run_on_ray

    run_on_ray(jobs, keep, address=address, workers=workers)


#: Back-end name -> implementation (``mmrf compare --backend``).
BACKENDS: dict[str, Backend] = {"local": _local, "ray": _ray}
DEFAULT_BACKEND = "local"
