"""Work counted by kind, and its price on the model clock."""

from __future__ import annotations

import pytest

from mmrf_cli.components.subtask_planner import CycleResult, CycleStatus
from mmrf_cli.errors import UnknownNameError
from mmrf_cli.loop.clock import MODEL_COSTS, ThinkingClock
from mmrf_cli.scenario import Clock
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
    assert MODEL_COSTS["kept"] < MODEL_COSTS["target"] / 50  # a lookup, nearly free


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
