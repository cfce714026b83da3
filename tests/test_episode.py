"""The MMRF loop end to end: real physics, real planners, the simulated clock."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from conftest import SCENARIOS, STACK_PLAN

from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.episode import Episode
from mmrf_cli.scenario import Clock
from mmrf_cli.scenario.loader import load_scenario

PAPER = [
    f"{d}_{lvl}" for d in ("stack", "rearrange") for lvl in ("none", "slight", "middle", "heavy")
]


def run(name: str, seed: int = 0, clock: Clock | None = None):
    scenario = load_scenario(SCENARIOS / f"{name}.yaml")
    thinking = ThinkingClock(clock, 1.0) if clock else None
    return Episode(scenario, seed=seed, clock=thinking).run()


def test_without_interference_the_nominal_plan_is_executed_in_order():
    result = run("stack_none")
    assert result.success, result.failure_reason
    assert result.executed == STACK_PLAN
    assert result.tamp_replans == 0
    assert 5.0 < result.completion_time < 60.0
    assert result.events[0].level == "tamp"  # the initial plan is logged first


def test_heavy_stack_replans_at_tamp_level_before_picking_green():
    result = run("stack_heavy")
    assert result.success, result.failure_reason
    assert result.tamp_replans >= 1
    details = [(e.level, e.detail) for e in result.events]
    replan = next(i for i, (lvl, d) in enumerate(details) if lvl == "tamp" and "replanned" in d)
    first_green = next(
        i for i, (lvl, d) in enumerate(details) if lvl == "execution" and d.startswith("pick green")
    )
    assert replan < first_green
    assert "pick green" not in result.executed[: result.executed.index("pick yellow")]


def test_middle_interference_backtracks_without_tamp_replanning():
    result = run("stack_middle")
    assert result.success, result.failure_reason
    assert result.tamp_replans == 0
    assert result.executed.count("place green red") == 2  # green re-picked and re-placed


def test_the_scheduler_repair_is_logged_once_per_nominal_plan():
    result = run("stack_heavy", clock=Clock.MODEL)
    assert result.success, result.failure_reason
    repairs = [e for e in result.events if "breaks with delete effects" in e.detail]
    assert 1 <= len(repairs) <= 1 + result.tamp_replans  # not on every cycle


def test_the_model_clock_repeats_a_run_exactly():
    a = run("stack_slight", seed=1, clock=Clock.MODEL)
    b = run("stack_slight", seed=1, clock=Clock.MODEL)
    assert a.success and b.success
    assert [e.to_dict() for e in a.events] == [e.to_dict() for e in b.events]
    assert a.completion_time == b.completion_time
    assert a.clock == "model"


def test_mmrf_run_cli_prints_events_and_writes_the_result(tmp_path):
    out = tmp_path / "run.json"
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "mmrf_cli.cli",
            "run",
            str(SCENARIOS / "stack_none.yaml"),
            "--clock",
            "model",
            "--json",
            str(out),
        ],
        capture_output=True,
        text=True,
        check=False,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "goal reached" in proc.stdout and "Traceback" not in proc.stderr
    record = json.loads(out.read_text())
    assert record["success"] and record["framework"] == "mmrf" and record["clock"] == "model"
    assert record["events"] and {"t", "level", "detail"} <= set(record["events"][0])


def test_a_run_that_cannot_reach_its_goal_exits_1_with_the_reason(tmp_path):
    bad = tmp_path / "crowded.yaml"
    bad.write_text(
        "blocks:\n"
        "  red:   {size: 0.05, color: red,   position: [0.45, -0.20]}\n"
        "  green: {size: 0.05, color: green, position: [0.55, -0.20]}\n"
        "regions:\n"
        "  small: {center: [0.45, 0.30], size: [0.07, 0.07]}\n"
        "goal:\n  - in red small\n  - in green small\n"
    )
    out = tmp_path / "r.json"
    proc = subprocess.run(
        [sys.executable, "-m", "mmrf_cli.cli", "run", str(bad), "--json", str(out)],
        capture_output=True,
        text=True,
        check=False,
        timeout=300,
    )
    assert proc.returncode == 1, proc.stdout + proc.stderr
    record = json.loads(out.read_text())
    assert not record["success"] and "small" in record["failure_reason"]
    assert "failed" in proc.stdout


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1, 2])
@pytest.mark.parametrize("name", PAPER)
def test_mmrf_reaches_the_goal_in_every_paper_scenario(name, seed):
    result = run(name, seed=seed)
    assert result.success, result.failure_reason


EXAMPLES = sorted(p.stem for p in SCENARIOS.glob("*.yaml") if p.stem not in PAPER)


@pytest.mark.slow
@pytest.mark.parametrize("name", EXAMPLES)
def test_every_example_scenario_reaches_its_goal(name):
    result = run(name, clock=Clock.MODEL)
    assert result.success, result.failure_reason


def test_the_time_limit_ends_a_run_with_the_reason():
    from dataclasses import replace

    scenario = load_scenario(SCENARIOS / "stack_none.yaml")
    short = replace(scenario, limits=replace(scenario.limits, time=3.0))
    result = Episode(short, clock=ThinkingClock(Clock.MODEL)).run()
    assert not result.success and result.completion_time is None
    assert result.failure_reason.startswith("time limit of 3 s reached")
    assert result.executed  # it was working when time ran out


OFF_THE_TABLE = """\
name: off_the_table
blocks:
  a: {position: [0.45, 0.0]}
  b: {position: [0.45, 0.15]}
goal: [on a b]
interference:
  - when: start
    do: {displace: a, by: [-1.0, 0.0]}
limits: {time: 60}
"""


def test_a_block_pushed_off_the_table_fails_the_run_at_once_naming_it():
    from mmrf_cli.scenario.loader import parse_scenario

    scenario = parse_scenario(OFF_THE_TABLE, SCENARIOS / "off_the_table.yaml")
    result = Episode(scenario, clock=ThinkingClock(Clock.MODEL)).run()
    assert not result.success
    assert result.failure_reason.startswith("a left the table")
    assert result.events[-1].t < 2.0 and result.subtasks_executed == 0


TAKEN_FROM_THE_HAND = """\
name: taken_from_the_hand
blocks: {a: {position: [0.45, 0.0]}, b: {position: [0.45, 0.15]}, c: {position: [0.55, -0.15]}}
goal: [on a b]
interference: [{when: {after: pick a}, do: {put: a, on: c}}]
limits: {time: 120}
"""


def test_a_block_taken_from_the_hand_is_grasped_again_with_the_gripper_opened():
    from mmrf_cli.scenario.loader import parse_scenario

    scenario = parse_scenario(TAKEN_FROM_THE_HAND, SCENARIOS / "taken.yaml")
    result = Episode(scenario, clock=ThinkingClock(Clock.MODEL)).run()
    assert result.success, result.failure_reason
    assert result.executed.count("pick a") == 2  # once, and once more after a was taken


LIVELOCK = """\
name: livelock
seed: 97
blocks: {blue: {position: [0.398, -0.024]}, yellow: {position: [0.288, -0.206]},
         cyan: {position: [0.412, -0.181]}, green: {position: [0.562, -0.123]}}
goal: [on green cyan, on blue green]
interference: [{when: {at: 9.22}, do: {displace: cyan, by: [0.009, 0.02, 0.478]}},
               {when: {after: pick blue}, do: {displace: green, by: [-0.031, -0.021]}}]
layout_jitter: 0.005
"""


def test_a_pick_that_fails_the_same_way_escalates_instead_of_looping():
    from mmrf_cli.loop.failure_streak import GIVE_UP_AFTER
    from mmrf_cli.scenario.loader import parse_scenario

    scenario = parse_scenario(LIVELOCK, SCENARIOS / "livelock.yaml")
    result = Episode(scenario, clock=ThinkingClock(Clock.MODEL)).run()
    if not result.success:  # a named failure long before the 300 s limit, never a loop
        assert f"failed {GIVE_UP_AFTER} times in a row" in result.failure_reason
        assert result.events[-1].t < 120.0
    assert result.tamp_replans >= 1
