"""Episodes that carry their files: a job for a machine that has only the installed package.

A cluster node does not see the driver's folders. So a :class:`PortableJob` holds the scenario
file's text and the text of its PDDL domain. The node writes both into a temporary folder,
keeping the domain at the same path relative to the scenario, and runs the episode from there.
The record it returns names the driver's file, so the record is the one a local run writes.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Any, NamedTuple

from mmrf_cli.experiments.jobs import Job, run_job


class PortableJob(NamedTuple):
    """A job with its files.

    Attributes:
        job: the episode, as the driver names it.
        scenario_text: the scenario file's text.
        domain_path: the domain's path relative to the scenario's folder.
        domain_text: that domain's text.
    """

    job: Job
    scenario_text: str
    domain_path: str
    domain_text: str


def portable(job: Job) -> PortableJob:
    """``job`` with its scenario's text and, when it names one, its domain's."""
    from mmrf_cli.scenario.loader import load_scenario

    scenario_file = Path(job.path)
    scenario = load_scenario(scenario_file)
    text = scenario_file.read_text(encoding="utf-8")
    # Sent even when it is the default: the scenario may name it by a relative path.
    relative = os.path.relpath(scenario.domain, scenario_file.resolve().parent)
    return PortableJob(job, text, relative, Path(scenario.domain).read_text(encoding="utf-8"))


def run_portable(task: PortableJob) -> dict[str, Any]:
    """Runs ``task``'s episode from copies of its files; the record names the driver's file."""
    job = task.job
    with tempfile.TemporaryDirectory(prefix="mmrf-episode-") as tmp:
        # The scenario sits deep enough that a domain given as ../../x.pddl stays inside tmp.
        ups = Path(task.domain_path).parts.count("..")
        folder = Path(tmp, *(["s"] * (ups + 1)))
        folder.mkdir(parents=True)
        scenario_file = folder / Path(job.path).name
        scenario_file.write_text(task.scenario_text, encoding="utf-8")
        domain_file = (folder / task.domain_path).resolve()
        domain_file.parent.mkdir(parents=True, exist_ok=True)
        domain_file.write_text(task.domain_text, encoding="utf-8")
        record = run_job(job._replace(path=str(scenario_file)))
    record["scenario_path"] = job.path
    return record
