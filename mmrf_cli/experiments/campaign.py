"""Campaigns: frameworks x scenarios x trials, run as independent episodes.

An episode is a pure job (:mod:`mmrf_cli.experiments.jobs`), (scenario, framework, seed) ->
result record. A campaign runs its jobs on a back-end (:mod:`mmrf_cli.experiments.backends`: a
local process pool or a Ray cluster) and appends each finished record as one JSON line to
``DIR/episodes.jsonl``; a campaign started again over the same directory runs only the episodes
it does not find there, so an interrupted one resumes where it stopped. A record matches a job
when the scenario file's content, the framework, the seed and the clock are the same: editing a
scenario or changing the clock runs its episodes again.

The scenario files come from :mod:`mmrf_cli.experiments.suites`.
"""

from __future__ import annotations

import hashlib
import os
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, NamedTuple

from mmrf_cli.errors import MmrfError, UnknownNameError
from mmrf_cli.experiments.backends import BACKENDS, DEFAULT_BACKEND, WorkerDied
from mmrf_cli.experiments.episodes_file import EPISODES_FILE, append, load_records
from mmrf_cli.experiments.folder_lock import folder_lock
from mmrf_cli.experiments.jobs import Job, record_key
from mmrf_cli.loop.frameworks import FRAMEWORKS
from mmrf_cli.scenario import Clock
from mmrf_cli.scenario.ranges import SEED

#: The frameworks of the paper's Table I.
PAPER_FRAMEWORKS: tuple[str, ...] = ("rc", "rlds", "mmrf")
#: Trials per cell in the paper.
PAPER_TRIALS = 5


@dataclass(frozen=True)
class Campaign:
    """Which episodes a comparison runs.

    Attributes:
        frameworks: framework keys, in the table's row order.
        scenarios: scenario files.
        trials: trials per (scenario, framework); trial i uses the scenario's seed + i (mod
            2^32, so that every trial's seed is one ``mmrf run --seed`` takes).
        clock: measured or model; None: each scenario's own.
        compute_scale: factor on the price of thinking; None: each scenario's own.
        seed: base seed instead of each scenario's.
        recordings: (format, directory) of the recordings each episode run writes
            (:mod:`mmrf_cli.experiments.replay`).
    """

    frameworks: tuple[str, ...] = PAPER_FRAMEWORKS
    scenarios: tuple[Path, ...] = ()
    trials: int = PAPER_TRIALS
    clock: str | None = None
    compute_scale: float | None = None
    seed: int | None = None
    recordings: tuple[tuple[str, str], ...] = ()

    def __post_init__(self) -> None:
        for name in self.frameworks:
            if name not in FRAMEWORKS:
                raise UnknownNameError("framework", name, FRAMEWORKS)
        if not self.frameworks:
            raise MmrfError("a campaign needs at least one framework")
        if not self.scenarios:
            raise MmrfError("a campaign needs at least one scenario")
        if self.trials < 1:
            raise MmrfError(f"trials must be >= 1, got {self.trials}")
        clocks = [c.value for c in Clock]
        if self.clock is not None and self.clock not in clocks:
            raise UnknownNameError("clock", str(self.clock), clocks)
        if self.compute_scale is not None and not self.compute_scale > 0:
            raise MmrfError(f"compute_scale must be > 0, got {self.compute_scale!r}")

    def jobs(self) -> list[Job]:
        """Every episode, scenario by scenario, trial by trial, framework by framework.

        Raises:
            ScenarioError: a scenario file is invalid (every finding named).
        """
        from mmrf_cli.scenario.loader import load_scenario

        jobs: list[Job] = []
        for path in self.scenarios:
            scenario = load_scenario(path)
            digest = hashlib.sha256(Path(path).read_bytes()).hexdigest()[:16]
            clock = self.clock or scenario.clock.value
            scale = scenario.compute_scale if self.compute_scale is None else self.compute_scale
            base = scenario.seed if self.seed is None else self.seed
            for trial in range(self.trials):
                for framework in self.frameworks:
                    jobs.append(
                        Job(
                            str(path),
                            digest,
                            scenario.name,
                            framework,
                            trial,
                            (base + trial) % (SEED[1] + 1),
                            clock,
                            float(scale),
                            self.recordings,
                        )
                    )
        return jobs


class CampaignRun(NamedTuple):
    """What :func:`run_campaign` did.

    Attributes:
        records: the campaign's records, one per job (fewer when interrupted), in job order.
        total: the campaign's episodes, done or not.
        reused: episodes found in the episodes file and not run again.
        ran: episodes run now.
        unreadable: lines of the episodes file that could not be read.
        interrupted: whether Ctrl-C stopped the campaign.
        wall_time: wall seconds of this call [s].
        error: why the campaign stopped early otherwise (a worker process died), or None.
    """

    records: list[dict[str, Any]]
    total: int
    reused: int
    ran: int
    unreadable: int
    interrupted: bool
    wall_time: float
    error: str | None = None


OnRecord = Callable[[Job, dict[str, Any]], None]


def run_campaign(
    campaign: Campaign,
    out: Path,
    *,
    jobs: int | None = None,
    on_start: Callable[[int, int], None] | None = None,
    on_record: OnRecord | None = None,
    backend: str = DEFAULT_BACKEND,
    address: str | None = None,
) -> CampaignRun:
    """Runs the episodes of ``campaign`` that ``out/episodes.jsonl`` does not hold yet.

    Args:
        campaign: what to run.
        out: the results folder (made if missing).
        jobs: worker processes (default: the cores available; 1 runs here, in this process).
        on_start: called once with (episodes in all, episodes already done).
        on_record: called with each job and its record as it finishes.
        backend: where the episodes run, a key of
            :data:`~mmrf_cli.experiments.backends.BACKENDS`.
        address: the Ray cluster's address (``ray`` only; None starts a local Ray).

    Returns:
        The records and counts. Ctrl-C ends it early with ``interrupted`` set; every record
        finished by then is in the file.

    Raises:
        ScenarioError: a scenario file is invalid; found before anything runs or is written.
        UnknownNameError: an unknown back-end.
        MmrfError: the folder is in use by another campaign, or the back-end cannot start.
    """
    t0 = time.perf_counter()
    if backend not in BACKENDS:
        raise UnknownNameError("backend", backend, BACKENDS)
    workers = available_cores() if jobs is None else jobs
    if workers < 1:
        raise MmrfError(f"jobs must be >= 1, got {workers}")
    todo = campaign.jobs()
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise MmrfError(
            f"cannot make the results folder {out} ({e.strerror}); give --out a folder you "
            "can write"
        ) from None
    with folder_lock(out):
        return _run(campaign, out, todo, workers, t0, on_start, on_record, backend, address)


def _run(
    campaign: Campaign,
    out: Path,
    todo: list[Job],
    workers: int,
    t0: float,
    on_start: Callable[[int, int], None] | None,
    on_record: OnRecord | None,
    backend: str,
    address: str | None,
) -> CampaignRun:
    episodes = out / EPISODES_FILE
    stored, unreadable = load_records(episodes)
    done = {record_key(r): r for r in stored if not r.get("crashed")}
    missing = [job for job in todo if job.key not in done]
    if on_start is not None:
        on_start(len(todo), len(todo) - len(missing))
    fresh: dict[tuple[str, str, int, str, float], dict[str, Any]] = {}
    interrupted, error = False, None
    with episodes.open("a") as sink:

        def keep(job: Job, record: dict[str, Any]) -> None:
            if job.key in fresh:  # a task run twice (a retry whose first run did finish)
                return
            append(sink, record)
            fresh[job.key] = record
            if on_record is not None:
                on_record(job, record)

        try:
            BACKENDS[backend](missing, keep, workers=workers, address=address)
        except KeyboardInterrupt:  # SIGTERM too, where the command line makes it one
            interrupted = True
        except WorkerDied as e:
            # A worker killed from outside (out of memory, a signal) takes its episode along.
            error = f"a worker process died ({e}); the finished episodes are kept"
    everything = {**done, **fresh}
    if interrupted:
        # An interrupt between a record's write and its entry here would leave the count one
        # short of the file: what the file holds is the count.
        stored, _ = load_records(episodes)
        everything.update((record_key(r), r) for r in stored if not r.get("crashed"))
    records = [everything[job.key] for job in todo if job.key in everything]
    return CampaignRun(
        records,
        len(todo),
        len(todo) - len(missing),
        len(fresh),
        unreadable,
        interrupted,
        time.perf_counter() - t0,
        error,
    )


def available_cores() -> int:
    """Cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1
