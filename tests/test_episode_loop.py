"""The loop as a template over a framework's policy (mmrf_cli.loop.episode_loop): a framework
written here runs an episode, and seeded model-clock runs give, field by field, the records
stored in ``tests/data/loop_records.jsonl`` (made before the loop's code was last rearranged,
and again when the motion layer changed, since motions shape the records, when the record
gained its retreats and MMRF began to follow moving obstacles, when it gained its detours
and MMRF began to re-route, and when a detour gave way to a quicker one (every other field the
same, but for MMRF on cross_move), and when the still arm's look-out came to look every look
period across holds (every other field the same, but for RLDS on cross_move, which now
retreats before it starts again): ``python
benchmarks/equivalence.py record FILE --only SCENARIO:FRAMEWORK ...`` makes them)."""

from __future__ import annotations

import json

import pytest
from conftest import REPO_ROOT, SCENARIOS

from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.episode import Episode
from mmrf_cli.loop.frameworks import FRAMEWORKS, Framework
from mmrf_cli.scenario import Clock
from mmrf_cli.scenario.loader import load_scenario

RECORDS = REPO_ROOT / "tests" / "data" / "loop_records.jsonl"
#: What depends on the wall clock, which no two runs share.
WALL_FIELDS = ("wall_time", "initial_planning_time", "detour_decisions")


def _run(name: str, framework: str):
    scenario = load_scenario(SCENARIOS / f"{name}.yaml")
    clock = ThinkingClock(Clock.MODEL, scenario.compute_scale)
    return Episode(scenario, framework=framework, clock=clock).run()


def test_a_framework_written_here_runs_an_episode(monkeypatch) -> None:
    class WholePlanFirst(Framework):
        """Before each subtask, the whole of P_a planned with the robot waiting (no
        look-ahead beside execution, but no subtask starts on a plan that cannot finish)."""

        name = "whole-plan-first"
        summary = "the whole actual plan verified with the robot waiting, before each subtask"

        def verdict(self, loop, actual, current):
            cycle = loop.rig.activity.blocking(actual, current)
            loop.pacer.pause(loop.rig.clock.cycle(cycle))
            loop.show(cycle)
            return cycle

    monkeypatch.setitem(FRAMEWORKS, WholePlanFirst.name, WholePlanFirst)
    result = _run("stack_heavy", "whole-plan-first")
    assert result.success, result.failure_reason
    assert result.framework == "whole-plan-first" and result.tamp_replans == 1
    # Like MMRF, it finds the place on red blocked before picking green: no detour.
    assert result.executed[:4] == ["move_free yellow", "pick yellow", "move_hold yellow table",
                                   "place yellow table"]  # fmt: skip


def _stored() -> list[dict]:
    return [json.loads(line) for line in RECORDS.read_text().splitlines()]


@pytest.mark.slow
@pytest.mark.parametrize("expected", _stored(), ids=lambda r: f"{r['scenario']}-{r['framework']}")
def test_a_seeded_model_clock_run_gives_its_stored_record(expected) -> None:
    result = _run(expected["scenario"], expected["framework"])
    # Through JSON, as the stored record went: tuples become lists.
    got = json.loads(json.dumps({"scenario": expected["scenario"], **result.to_dict()}))
    got["framework"] = expected["framework"]
    for key in WALL_FIELDS:
        got.pop(key), expected.pop(key)
    assert sorted(got) == sorted(expected)
    for key in expected:  # field by field, so that a difference names its field
        assert got[key] == expected[key], key


def test_a_block_moved_aside_goes_to_its_table_spot_not_back_where_it_was_lifted() -> None:
    # near_3 moves b5 out of the way onto the table. Right after the pick the hand is above
    # the spot b5 left; were that "on the table", Algorithm 1 would skip move_hold b5 table
    # and the place would aim at a spot the hand is not above.
    scenario = load_scenario(REPO_ROOT / "scenarios" / "stress" / "near_3.yaml")
    result = Episode(scenario, framework="rlds", seed=0,
                     clock=ThinkingClock(Clock.MODEL, scenario.compute_scale)).run()
    assert result.success, result.failure_reason
    assert not [e.detail for e in result.events if "from its placement" in e.detail]
    done = [e.detail.split(" done")[0] for e in result.events
            if e.level == "execution" and " done" in e.detail]
    placed = [i for i, d in enumerate(done) if d.startswith("place ") and d.endswith(" table")]
    assert placed, "near_3 no longer moves a block onto the table: pick another scene"
    for i in placed:
        block = done[i].split()[1]
        assert done[i - 1] == f"move_hold {block} table", done[max(0, i - 3): i + 1]
