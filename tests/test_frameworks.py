"""The frameworks as policies over the shared loop: the paper's qualitative findings."""

from __future__ import annotations

import pytest
from conftest import SCENARIOS

from mmrf_cli.clock import ThinkingClock
from mmrf_cli.errors import UnknownNameError
from mmrf_cli.executive import Episode
from mmrf_cli.frameworks import FRAMEWORKS
from mmrf_cli.scenario import Clock
from mmrf_cli.scenario.loader import load_scenario


def run(name: str, framework: str, seed: int = 0):
    scenario = load_scenario(SCENARIOS / f"{name}.yaml")
    return Episode(scenario, seed=seed, framework=framework, clock=ThinkingClock(Clock.MODEL)).run()


def test_the_registry_holds_the_papers_frameworks_and_the_ablations():
    assert {"mmrf", "rlds", "rc", "mmrf-noopt", "mmrf-nolookahead", "rlds-shorten"} <= set(
        FRAMEWORKS
    )
    rc, rlds = FRAMEWORKS["rc"], FRAMEWORKS["rlds"]
    assert not rc.scheduler and not rc.tamp_replanning and not rc.look_ahead
    assert rlds.scheduler and rlds.tamp_replanning and not rlds.look_ahead
    with pytest.raises(UnknownNameError, match="did you mean 'rlds'"):
        Episode(load_scenario(SCENARIOS / "stack_none.yaml"), framework="rdls")


def test_rc_copes_with_slight_interference():
    result = run("stack_slight", "rc")
    assert result.success, result.failure_reason
    assert result.framework == "rc" and result.tamp_replans == 0


@pytest.mark.slow
def test_rc_fails_under_middle_interference():
    scenario = load_scenario(SCENARIOS / "stack_middle.yaml")
    from dataclasses import replace

    short = replace(scenario, limits=replace(scenario.limits, time=60.0))
    result = Episode(short, framework="rc", clock=ThinkingClock(Clock.MODEL)).run()
    assert not result.success
    assert result.failure_reason.startswith("time limit of 60 s reached")


@pytest.mark.slow
def test_under_heavy_interference_rlds_executes_more_subtasks_than_mmrf():
    """RLDS finds place green red infeasible only when it gets there, after picking green."""
    mmrf, rlds = run("stack_heavy", "mmrf"), run("stack_heavy", "rlds")
    assert mmrf.success and rlds.success
    assert rlds.subtasks_executed > mmrf.subtasks_executed
    before_replan = rlds.executed[: rlds.executed.index("pick yellow")]
    assert "pick green" in before_replan
    assert "pick green" not in mmrf.executed[: mmrf.executed.index("pick yellow")]
