"""Campaigns on a Ray cluster: each missing episode a Ray task, each finished record kept by the
driver, so ``episodes.jsonl`` is the file a local campaign writes.

The task carries its files (:mod:`mmrf_cli.experiments.portable_job`): a node needs only the
installed package. A worker or a node that dies takes its task along, and Ray runs the task
again (:data:`TASK_RETRIES` times): the driver keeps each task's one result, so a record is
written once, whoever ran it. Ctrl-C on the driver shuts its connection down, and Ray ends the
job's tasks still out with it (they are not cancelled one by one: Ray 2.61 aborts the driver
when a cancel crosses a task's reply, "Tried to complete task that was not pending"); the next
run resumes from the file.

Ray is an optional extra (``pip install -e '.[ray]'``), imported only when this back-end runs.
"""

from __future__ import annotations

import logging
import os
from collections.abc import Callable, Sequence
from typing import Any

from mmrf_cli.errors import MmrfError
from mmrf_cli.experiments import ray_auth
from mmrf_cli.experiments.jobs import Job
from mmrf_cli.experiments.worker_pool import WorkerDied

#: How often Ray runs a task again after its worker or node died.
TASK_RETRIES = 3
#: The install command the message of a missing Ray names.
INSTALL = "pip install -e '.[ray]'"


def ray_module() -> Any:
    """The ``ray`` package.

    Raises:
        MmrfError: Ray is not installed (the message says how to install it).
    """
    try:
        import ray
    except ImportError:
        raise MmrfError(
            f"--backend ray needs Ray, which is not installed; install it with: {INSTALL}"
        ) from None
    return ray


def run_on_ray(
    jobs: Sequence[Job],
    keep: Callable[[Job, dict[str, Any]], None],
    *,
    address: str | None,
    workers: int,
) -> None:
    """Runs ``jobs`` as Ray tasks and hands each record to ``keep`` here, as they finish.

    Args:
        jobs: the episodes to run.
        keep: called in this process with each job and its record.
        address: the cluster (``host:port`` of its head, or ``auto``); None starts a local
            Ray with ``workers`` CPUs for this campaign alone (Ray 2.61 then makes a token in
            ``~/.ray/auth_token`` if there is none).
        workers: CPUs of the local Ray (ignored with an address: the cluster has its own).

    Raises:
        MmrfError: Ray is missing, the cluster cannot be reached, or it refuses this driver's
            token (:mod:`mmrf_cli.experiments.ray_auth`).
        WorkerDied: a task failed on every retry (its worker died each time).
    """
    ray = ray_module()
    from mmrf_cli.experiments.portable_job import portable, run_portable

    # Ray's banner and the workers' log lines would run through the live table.
    os.environ.setdefault("RAY_DEDUP_LOGS", "0")
    options: dict[str, Any] = {
        "include_dashboard": False,
        "log_to_driver": False,
        "logging_level": logging.ERROR,
        "configure_logging": True,
    }
    if address is not None:
        _check_reachable(address)
        ray_auth.check_driver_token(ray, address)
    try:
        if address is None:
            ray.init(num_cpus=workers, **options)
        else:
            ray.init(address=address, **options)
    except (ConnectionError, RuntimeError, ValueError, ray.exceptions.RayError) as e:
        if address is not None and ray_auth.is_refusal(ray, e):
            raise ray_auth.refused(address, ray) from None
        where = f"the Ray cluster at {address}" if address else "a local Ray"
        hint = ray_auth.hint_for(address, ray) if address is not None else ""
        raise MmrfError(f"cannot start or reach {where}: {e}{hint}") from None
    try:
        task = ray.remote(num_cpus=1, max_retries=TASK_RETRIES)(run_portable)
        pending: dict[Any, Job] = {task.remote(portable(job)): job for job in jobs}
        while pending:
            done, _ = ray.wait(list(pending), num_returns=1)
            for ref in done:
                job = pending.pop(ref)
                try:
                    record = ray.get(ref)
                except ray.exceptions.RayError as e:
                    raise WorkerDied(
                        f"{job.scenario} {job.framework} seed {job.seed} failed on Ray "
                        f"after {TASK_RETRIES} retries: {type(e).__name__}"
                    ) from None
                keep(job, record)
    finally:
        ray.shutdown()


def _check_reachable(address: str, timeout: float = 5.0) -> None:
    """Fails at once when nothing listens at ``host:port`` (Ray itself retries for minutes)."""
    import socket

    host, sep, port = address.rpartition(":")
    if not sep or not port.isdigit():
        if address == "auto":
            return
        raise MmrfError(
            f"--address {address!r}: give the head's host:port (as `ray start --head` prints "
            "it), or auto"
        )
    try:
        with socket.create_connection((host or "127.0.0.1", int(port)), timeout=timeout):
            pass
    except OSError as e:
        raise MmrfError(
            f"cannot start or reach the Ray cluster at {address}: nothing answers there "
            f"({e.strerror or e}); start a head with `ray start --head` and give its address"
        ) from None
