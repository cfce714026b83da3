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
    assert a.scheduler_time == b.scheduler_time


def test_the_scheduler_s_refines_are_charged_and_recorded():
    """The robot holds while the Subtask Scheduler refines P_a, as for any planning call."""
    result = run("stack_slight", clock=Clock.MODEL)
    assert result.success, result.failure_reason
    assert 0 < result.scheduler_time < result.planning_pause
    assert result.to_dict()["scheduler_time"] == round(result.scheduler_time, 4)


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


def test_the_grasp_retry_livelock_reaches_its_goal_without_repeating_a_subtask():
    from mmrf_cli.loop.failure_streak import GIVE_UP_AFTER
    from mmrf_cli.scenario.loader import parse_scenario

    scenario = parse_scenario(LIVELOCK, SCENARIOS / "livelock.yaml")
    result = Episode(scenario, clock=ThinkingClock(Clock.MODEL)).run()
    assert result.success, result.failure_reason
    assert _longest_repeat(result.executed) < GIVE_UP_AFTER


def _longest_repeat(executed: list[str]) -> int:
    longest, run = 0, 0
    for i, name in enumerate(executed):
        run = run + 1 if i and executed[i - 1] == name else 1
        longest = max(longest, run)
    return longest


# Each is a layout reached by interference that, written as a start layout, is solved: so
# replanning from it must reach the goal too.
TOWER_PUT_ON_THE_BLOCK_TO_PICK = """name: tower_put
blocks: {a: {position: [0.45, 0.0]}, b: {position: [0.45, 0.15]}, c: {position: [0.55, -0.15]}}
goal: [on a b]
interference: [{when: start, do: {put: b, on: a}}, {when: start, do: {put: c, on: b}}]
"""

HAND_OVER_A_TOWER = """name: knocked_over
seed: 84
blocks: {yellow: {position: [0.624, -0.144]}, red: {position: [0.401, 0.353], yaw: 0.39},
         blue: {position: [0.57, -0.336], yaw: 0.205}}
goal: [on red blue, on yellow red, hand-empty]
interference: [{when: {before: pick yellow}, do: {block: blue, for: 3.4}}]
"""


def test_a_tower_put_on_the_block_to_pick_is_taken_apart_and_the_goal_reached():
    from mmrf_cli.scenario.loader import parse_scenario

    scenario = parse_scenario(TOWER_PUT_ON_THE_BLOCK_TO_PICK, SCENARIOS / "tower_put.yaml")
    result = Episode(scenario, clock=ThinkingClock(Clock.MODEL)).run()
    assert result.success, result.failure_reason
    # c and b come off a before a is picked, in that order.
    picks = [s for s in result.executed if s.startswith("pick")]
    assert picks[:3] == ["pick c", "pick b", "pick a"]


def test_a_hand_over_the_bottom_of_a_tower_leaves_it_standing_and_the_goal_is_reached():
    from mmrf_cli.scenario.loader import parse_scenario

    scenario = parse_scenario(HAND_OVER_A_TOWER, SCENARIOS / "knocked_over.yaml")
    result = Episode(scenario, clock=ThinkingClock(Clock.MODEL)).run()
    assert result.success, result.failure_reason
    assert result.executed.count("place red blue") == 1  # red was never knocked off blue


TOUCHING = """\
name: touching
blocks: {a: {position: [0.45, 0.0]}, b: {position: [0.50, 0.0]}}
goal: [on a b]
"""

# a touches b on one side and c on another: no grasp fits until one of them is moved.
HEMMED_IN = """\
name: hemmed_in
blocks: {a: {position: [0.45, 0.0]}, b: {position: [0.50, 0.0]}, c: {position: [0.45, 0.05]},
         d: {position: [0.55, -0.2]}}
goal: [on a d]
"""


def test_a_block_touching_another_is_grasped_from_its_free_sides():
    from mmrf_cli.scenario.loader import parse_scenario

    scenario = parse_scenario(TOUCHING, SCENARIOS / "touching.yaml")
    result = Episode(scenario, clock=ThinkingClock(Clock.MODEL)).run()
    assert result.success, result.failure_reason
    assert result.executed == ["move_free a", "pick a", "move_hold a b", "place a b"]


def test_a_block_hemmed_in_is_freed_first_and_the_scheduler_keeps_that_order():
    from mmrf_cli.scenario.loader import parse_scenario

    scenario = parse_scenario(HEMMED_IN, SCENARIOS / "hemmed_in.yaml")
    result = Episode(scenario, clock=ThinkingClock(Clock.MODEL)).run()
    assert result.success, result.failure_reason
    picks = [s for s in result.executed if s.startswith("pick")]
    assert picks[-1] == "pick a" and len(picks) >= 2
    assert result.tamp_replans == 0  # no shortcut past the freeing subtasks was tried


# Near the table's corner IK from above lands on another branch of the arm, and a place that
# cannot release alternates with the move_hold before it.
CORNER_TOWER = """\
name: corner_tower
seed: 5734
blocks:
  yellow: {size: 0.05, position: [0.41, 0.17], yaw: 1.092}
  blue: {size: 0.04, position: [0.27, 0.36]}
  red: {size: 0.05, on: blue, yaw: -1.026}
goal: [hand-empty, on blue yellow, on red blue]
limits: {time: 150}
"""


def test_a_tower_built_from_the_corner_reaches_its_goal_without_a_loop():
    from mmrf_cli.loop.failure_streak import GIVE_UP_AFTER
    from mmrf_cli.scenario.loader import parse_scenario

    scenario = parse_scenario(CORNER_TOWER, SCENARIOS / "corner_tower.yaml")
    result = Episode(scenario, clock=ThinkingClock(Clock.MODEL)).run()
    assert result.success, result.failure_reason
    assert max(result.executed.count(s) for s in set(result.executed)) < 2 * GIVE_UP_AFTER


# IK from the arm's pose after the first tower lands above yellow on a branch its descent
# cannot stay on; the approach is found from below instead.
TWO_TOWERS_AT_THE_EDGE = """\
name: two_towers
blocks:
  blue: {size: 0.05, position: [0.30, -0.37], yaw: -1.375}
  yellow: {size: 0.04, position: [0.35, -0.13], yaw: -0.442}
  red: {size: 0.05, position: [0.49, 0.21], yaw: -1.571}
  green: {size: 0.05, position: [0.41, -0.28]}
goal: [on red green, on yellow blue]
limits: {time: 150}
"""


def test_a_pick_near_the_edge_of_the_workspace_descends_on_one_branch_of_the_arm():
    from mmrf_cli.scenario.loader import parse_scenario

    scenario = parse_scenario(TWO_TOWERS_AT_THE_EDGE, SCENARIOS / "two_towers.yaml")
    result = Episode(scenario, clock=ThinkingClock(Clock.MODEL)).run()
    assert result.success, result.failure_reason


def test_a_fault_of_the_program_mid_run_fails_the_run_and_its_json_is_written(
    tmp_path, monkeypatch
):
    from click.testing import CliRunner

    from mmrf_cli.cli import main
    from mmrf_cli.loop.subtask_run import SubtaskRunner

    def broken(self, subtask, rest):
        raise RuntimeError("a bug")

    monkeypatch.setattr(SubtaskRunner, "execute", broken)
    out = tmp_path / "run.json"
    scenario = str(SCENARIOS / "stack_none.yaml")
    ran = CliRunner().invoke(main, ["run", scenario, "--clock", "model", "--json", str(out)])
    assert ran.exit_code == 1 and "Traceback" not in ran.output
    record = json.loads(out.read_text())
    assert not record["success"]
    assert record["failure_reason"].startswith("internal error after ")
    assert "RuntimeError('a bug')" in record["failure_reason"]
    assert record["events"]  # the initial plan, at least


# A held block carried with the wrist turned by half a turn: pybullet keeps stale finger contacts
# whose normals then pin the opening fingers, unless they are dropped first.
TURNED_IN_THE_HAND = """\
name: turned_in_the_hand
seed: 65536
blocks:
  blue: {size: 0.05, position: [0.48, 0.10], yaw: -0.837}
  red: {size: 0.06, position: [0.57, -0.29]}
  green: {size: 0.05, position: [0.27, 0.39], yaw: 1.312}
  yellow: {size: 0.06, on: blue}
goal: [on red yellow, on-table blue, on-table yellow, on green blue]
interference:
  - {when: start, do: {put: yellow, at: [0.30, -0.20]}}
  - {when: {at: 12.3}, do: {restore: green}}
  - {when: {at: 16.5}, do: {restore: green}}
layout_jitter: 0.005
limits: {time: 150}
"""


def test_a_block_turned_with_the_wrist_is_released_where_it_is_placed():
    from mmrf_cli.scenario.loader import parse_scenario

    scenario = parse_scenario(TURNED_IN_THE_HAND, SCENARIOS / "turned.yaml")
    result = Episode(scenario, clock=ThinkingClock(Clock.MODEL)).run()
    assert result.success, result.failure_reason
    assert not any("did not open" in e.detail for e in result.events)
