"""One episode of a campaign as a pure job: (scenario file, framework, seed, clock, compute
scale) -> its result record. Shared by the campaign and its back-ends
(:mod:`mmrf_cli.experiments.backends`)."""

from __future__ import annotations

import time
from typing import Any, NamedTuple

from mmrf_cli.experiments.suites import LEVELS


class Job(NamedTuple):
    """One episode to run.

    Attributes:
        path: the scenario file.
        digest: the first 16 hex digits of the file's SHA-256.
        scenario: the scenario's name.
        framework: a key of :data:`~mmrf_cli.loop.frameworks.FRAMEWORKS`.
        trial: 0-based trial number.
        seed: the scenario's seed plus ``trial``, mod 2^32.
        clock: measured or model.
        compute_scale: factor on the price of thinking.
        recordings: (format, directory) of each recording of the episode to write
            (:mod:`mmrf_cli.experiments.replay`); none by default.
    """

    path: str
    digest: str
    scenario: str
    framework: str
    trial: int
    seed: int
    clock: str
    compute_scale: float
    recordings: tuple[tuple[str, str], ...] = ()

    @property
    def key(self) -> tuple[str, str, int, str, float]:
        """What a stored record must agree on to stand for this job."""
        return (self.digest, self.framework, self.seed, self.clock, self.compute_scale)


def record_key(record: dict[str, Any]) -> tuple[str, str, int, str, float]:
    """The :attr:`Job.key` a stored record was made for."""
    return (
        record["scenario_digest"],
        record["framework"],
        record["seed"],
        record["clock"],
        record["compute_scale"],
    )


def condition_of(scenario: str) -> tuple[str, str]:
    """(domain, interference level) of a scenario named ``<domain>_<level>``.

    A name without one of :data:`LEVELS` as its last part is a domain of its own, level "".
    """
    domain, _, level = scenario.rpartition("_")
    return (domain, level) if domain and level in LEVELS else (scenario, "")


def run_job(job: Job) -> dict[str, Any]:
    """Runs one episode and returns its record (the result plus the job's identity).

    An episode that raises is recorded as crashed, with the error, so the campaign goes on and
    a later one runs it again.
    """
    from mmrf_cli.loop.clock import ThinkingClock
    from mmrf_cli.loop.episode import Episode
    from mmrf_cli.loop.episode_record import EpisodeResult
    from mmrf_cli.scenario.loader import load_scenario

    identity = {
        "scenario_path": job.path,
        "scenario_digest": job.digest,
        "trial": job.trial,
        "compute_scale": job.compute_scale,
    }
    t0 = time.perf_counter()
    capture = None
    try:
        scenario = load_scenario(job.path)
        clock = ThinkingClock.of(scenario, job.clock, job.compute_scale)
        if job.recordings:
            from mmrf_cli.experiments.replay import capture_for

            capture = capture_for(scenario)
        result = Episode(
            scenario, seed=job.seed, framework=job.framework, clock=clock, watcher=capture
        ).run()
    except Exception as e:  # a bug, not an outcome: recorded, reported, run again next time
        result = EpisodeResult(
            job.scenario,
            job.framework,
            job.seed,
            failure_reason=f"crashed: {type(e).__name__}: {e}",
            wall_time=time.perf_counter() - t0,
            clock=job.clock,
        )
        identity["crashed"] = True
        capture = None
    record = result.to_dict()
    if capture is not None:
        _write_recordings(job, scenario, record, capture.log())
    record.update(identity)
    return record


def _write_recordings(job: Job, scenario: Any, record: dict[str, Any], log: Any) -> None:
    """Writes the episode's recordings into their directories, named by
    :func:`~mmrf_cli.experiments.replay.episode_name`; a failure is recorded in
    ``record["recording_error"]``, the episode's result stands."""
    from pathlib import Path

    from mmrf_cli.experiments.replay import FORMATS, episode_name, write_recording

    for kind, folder in job.recordings:
        path = Path(folder) / f"{episode_name(record)}{FORMATS[kind].suffix}"
        try:
            write_recording(kind, path, record, log, scenario)
        except Exception as e:
            record["recording_error"] = f"{kind} {path}: {type(e).__name__}: {e}"
