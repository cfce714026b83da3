"""Work counted by kind, and its price on the model clock."""

from __future__ import annotations

from dataclasses import replace

import pytest
from conftest import SCENARIOS

from mmrf_cli.components.subtask_planner import CycleResult, CycleStatus
from mmrf_cli.errors import UnknownNameError
from mmrf_cli.loop.clock import MODEL_COSTS, ThinkingClock
from mmrf_cli.scenario import Clock
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.skills.work import WORK_KINDS, Work, WorkMeter


def test_work_adds_and_subtracts_by_kind():
    a, b = Work(target=2, search=1, wall=0.5), Work(target=1, kept=3, wall=0.25)
    assert (a + b).counts() == {**dict.fromkeys(WORK_KINDS, 0), "target": 3, "search": 1, "kept": 3}
    assert (a + b - b) == a
    assert (a + b).geometric == 4  # kept verdicts compute no geometry


def test_the_meter_counts_and_times_each_unit():
    meter = WorkMeter()
    with meter.measure("search"):
        pass
    meter.add("kept")
    assert meter.total.search == 1 and meter.total.kept == 1
    assert meter.seconds["search"] >= 0.0 and meter.total.wall == pytest.approx(
        meter.seconds["search"]
    )


def test_every_kind_has_a_model_price():
    assert set(WORK_KINDS) <= set(MODEL_COSTS)
    # A kept verdict computes no geometry: it costs less than any unit that does.
    assert all(MODEL_COSTS["kept"] < MODEL_COSTS[k] for k in WORK_KINDS if k != "kept")


def test_the_meter_times_a_kept_verdict():
    meter = WorkMeter()
    meter.add("kept", 0.0001)
    assert meter.total.kept == 1 and meter.seconds["kept"] == meter.total.wall == 0.0001


def test_a_refine_is_charged_per_refine_and_per_node():
    from mmrf_cli.components.subtask_scheduler import ScheduleResult, ScheduleStatus

    refine = ScheduleResult(ScheduleStatus.FOUND, (), time=0.004, scheduler="optimal", nodes=20)
    expected = 30.0 * (MODEL_COSTS["refine"] + 20 * MODEL_COSTS["node"])
    assert ThinkingClock(Clock.MODEL, 30.0).schedule(refine) == pytest.approx(expected)
    assert ThinkingClock(Clock.MEASURED, 30.0).schedule(refine) == pytest.approx(0.12)
    # The last answer given again computes nothing: a lookup's price, far below a refine's.
    again = replace(refine, nodes=0, remembered=True)
    assert ThinkingClock(Clock.MODEL).schedule(again) == MODEL_COSTS["recall"]
    assert MODEL_COSTS["recall"] < MODEL_COSTS["refine"] / 10


def test_a_parallel_cycle_is_charged_its_critical_path():
    clock = ThinkingClock(Clock.MODEL, 10.0)
    serial, w1, w2 = Work(target=4), Work(search=3), Work(search=1, straight=2)
    cycle = CycleResult(CycleStatus.FEASIBLE, (), work=serial, parallel=(w1, w2))
    expected = 10.0 * (4 * MODEL_COSTS["target"] + 3 * MODEL_COSTS["search"])
    assert clock.cycle(cycle) == pytest.approx(expected)
    measured = ThinkingClock(Clock.MEASURED, 10.0)
    assert measured.cycle(CycleResult(CycleStatus.FEASIBLE, (), time=0.02)) == pytest.approx(0.2)


def test_an_unknown_kind_is_named():
    with pytest.raises(UnknownNameError, match="teleport"):
        ThinkingClock(Clock.MODEL).cost(0.0, teleport=1)


def test_the_clock_is_the_scenarios_unless_given():
    scenario = replace(
        load_scenario(SCENARIOS / "stack_heavy.yaml"), clock=Clock.MODEL, compute_scale=3.0
    )
    assert ThinkingClock.of(scenario) == ThinkingClock(Clock.MODEL, 3.0)
    assert ThinkingClock.of(scenario, "measured") == ThinkingClock(Clock.MEASURED, 3.0)
    # A compute scale given stands in place of the scenario's, as a campaign's does.
    assert ThinkingClock.of(scenario, Clock.MEASURED, 30.0) == ThinkingClock(Clock.MEASURED, 30.0)
    assert ThinkingClock.of(scenario, None, 0.5) == ThinkingClock(Clock.MODEL, 0.5)
