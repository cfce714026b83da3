"""The loop's memory of P_n's subtasks (mmrf_cli/loop/plan_memory.py): a subtask that occurs
twice in the nominal plan keeps two records."""

from __future__ import annotations

from dataclasses import replace

from conftest import REPO_ROOT

from mmrf_cli.core.predicates import Fact
from mmrf_cli.core.subtask import Grasp, Subtask, SubtaskParams, SubtaskType
from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.episode import Episode
from mmrf_cli.loop.plan_memory import PlanMemory
from mmrf_cli.scenario import Clock
from mmrf_cli.scenario.loader import load_scenario


def _pick(block: str, turn: float) -> Subtask:
    grasp = Grasp(block, (0.0, 0.0, 0.0), (turn, 1.0, 0.0, 0.0))
    return Subtask(SubtaskType.PICK, (block,), "pick", frozenset({Fact("hand-empty", ())}),
                   params=SubtaskParams(grasp=grasp))


def test_the_same_subtask_twice_in_the_plan_keeps_two_records():
    aside, to_goal, other = _pick("b3", 0.0), _pick("b3", 1.0), _pick("b4", 0.0)
    memory = PlanMemory((aside, other, to_goal))
    assert memory.slots((aside, to_goal)) == (0, 2)
    verified = replace(aside, params=SubtaskParams(grasp=Grasp("b3", (0.0, 0.0, 0.01),
                                                               (0.0, 1.0, 0.0, 0.0))))
    memory.put((aside, other), (verified,))  # a cycle's feasible prefix: its first only
    assert memory.get(aside) is verified
    assert memory.get(to_goal) is to_goal
    assert memory.chain((to_goal, other)) == (to_goal, other)
    stray = _pick("b3", 0.0)  # not drawn from P_n: itself, known by its written form
    assert memory.get(stray) is stray
    assert memory.slots((stray,)) == (stray.ref,)


def test_rlds_builds_a_tower_whose_blocks_are_first_moved_aside_without_replanning():
    # near_0 moves b2..b5 onto the table before it builds the tower from them: each of those
    # blocks is picked twice in P_n, for two scenes. Verified with the record of the second
    # pick (the grasp bound beside the grown tower), the first pick found its neighbour in the
    # way and the TAMP Solver replanned the same way again until the time limit.
    scenario = load_scenario(REPO_ROOT / "scenarios" / "stress" / "near_0.yaml")
    result = Episode(scenario, framework="rlds", seed=0,
                     clock=ThinkingClock(Clock.MODEL, scenario.compute_scale)).run()
    assert result.success, result.failure_reason
    picks = [e.detail for e in result.events if e.detail.startswith("pick ")]
    assert not [p for p in picks if "infeasible" in p]
    assert result.tamp_replans == 0
