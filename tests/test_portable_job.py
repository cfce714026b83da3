"""Episodes that carry their files (mmrf_cli.experiments.portable_job): run from copies, the
record naming the driver's file."""

from __future__ import annotations

import shutil

from conftest import SCENARIOS

from mmrf_cli.experiments.campaign import Campaign
from mmrf_cli.experiments.portable_job import portable, run_portable


def test_a_job_runs_from_copies_of_its_scenario_and_its_domain(tmp_path) -> None:
    # The scenario names its domain by a relative path (../pddl/push_blocks.pddl); a copy
    # of both elsewhere is deleted before the job runs, so only the texts it carries remain.
    (tmp_path / "scenarios").mkdir()
    (tmp_path / "pddl").mkdir()
    scenario = tmp_path / "scenarios" / "push_none.yaml"
    shutil.copy(SCENARIOS / "push_none.yaml", scenario)
    shutil.copy(SCENARIOS.parent / "pddl" / "push_blocks.pddl", tmp_path / "pddl")
    (job,) = Campaign(("mmrf",), (scenario,), 1, "model").jobs()
    task = portable(job)
    assert task.domain_path == "../pddl/push_blocks.pddl"
    assert "(define (domain mmrf-push)" in task.domain_text
    shutil.rmtree(tmp_path)
    record = run_portable(task)
    assert record["success"], record["failure_reason"]
    assert record["executed"] == ["push crate left"]
    assert record["scenario_path"] == str(scenario)  # the driver's name for it
    assert record["scenario_digest"] == job.digest


def test_a_scenario_on_the_default_domain_carries_it_too() -> None:
    (job,) = Campaign(("rc",), (SCENARIOS / "stack_none.yaml",), 1, "model").jobs()
    task = portable(job)
    assert task.domain_path.endswith("pddl/blocks.pddl")
    assert "(define (domain mmrf-blocks)" in task.domain_text
