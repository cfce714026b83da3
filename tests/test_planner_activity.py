"""The Subtask Planner's own timeline: verdicts known once their price has elapsed, idle on an
unchanged input, the paper's rule against the prefix ablation."""

from __future__ import annotations

import pytest
from conftest import SCENARIOS
from stack_plan import STACK, shifted

from mmrf_cli.components.subtask_planner import SubtaskPlanner
from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.planner_activity import PlannerActivity
from mmrf_cli.scenario import Clock
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.sim.planning_world import PlanningWorld

#: A slow computer, so that every price is well above a physics step.
CLOCK = ThinkingClock(Clock.MODEL, 30.0)


@pytest.fixture
def activity():
    with PlanningWorld(STACK) as pw, SubtaskPlanner(STACK, pw) as planner:
        yield PlannerActivity(planner, CLOCK, optimize=False, recheck=2.0)


def test_a_verdict_is_known_only_once_its_price_has_elapsed(planned_stack, activity):
    plan, current = planned_stack
    moved = shifted(current, "yellow", 0.04)  # beyond the tolerance: every subtask checked
    activity.want(plan, moved, 0.0)
    assert activity.usable(plan, moved, 0.0, prefix=False) is None
    ready = activity.next_ready
    assert ready is not None and ready > 0.1
    assert activity.usable(plan, moved, ready - 0.01, prefix=False) is None
    verdict = activity.usable(plan, moved, ready, prefix=False)
    assert verdict and [st.ref for st in verdict.plan] == [st.ref for st in plan]
    assert activity.busy >= ready  # and the anytime step it began next


def test_an_unchanged_input_costs_nothing(planned_stack, activity):
    plan, current = planned_stack
    activity.want(plan, current, 0.0)
    activity.poll(100.0)
    cycles, busy = activity.cycles, activity.busy
    # The same state within the tolerances: no cycle at all, the verdict stands.
    again = shifted(current, "yellow", 0.001)
    activity.want(plan, again, 200.0)
    assert activity.usable(plan, again, 200.0, prefix=False)
    assert (activity.cycles, activity.busy) == (cycles, busy)


def test_the_initial_plan_is_verified_for_free_from_the_state_it_was_made_from(
    planned_stack, activity
):
    plan, current = planned_stack
    activity.want(plan, current, 0.0)
    activity.poll(1.0)
    work = activity.work
    assert work.kept == len(plan)
    assert work.target == work.search == work.recheck == work.straight == 0
    assert activity.planner.skills.meter.seconds["kept"] > 0  # deciding so is timed
    assert work.sweep > 0  # the idle planner boxed what the kept motions sweep


def test_the_prefix_rule_starts_once_the_first_motion_is_verified(planned_stack, activity):
    plan, current = planned_stack
    moved = shifted(current, "yellow", 0.04)
    activity.want(plan, moved, 0.0)
    run = activity.running
    assert run is not None and 0 < run.first_ready < run.ready
    assert activity.usable(plan, moved, run.first_ready, prefix=False) is None
    early = activity.usable(plan, moved, run.first_ready, prefix=True)
    assert early is not None and early.plan[0].ref == plan[0].ref


def test_a_new_nominal_plan_drops_what_the_planner_was_doing(planned_stack, activity):
    plan, current = planned_stack
    activity.want(plan, shifted(current, "yellow", 0.04), 0.0)
    activity.reset(plan, 0.5)
    assert activity.running is None and activity.latest is None


# -- the planner beside execution, in whole episodes (model clock) ---------------------------

SCALE = 30.0
PAPER = [f"{d}_{lvl}" for d in ("stack", "rearrange") for lvl in ("slight", "middle", "heavy")]


def episode(scenario, framework: str, scale: float = SCALE):
    from mmrf_cli.loop.episode import Episode

    clock = ThinkingClock.of(scenario, Clock.MODEL, scale * scenario.compute_scale)
    return Episode(scenario, framework=framework, clock=clock).run()


@pytest.mark.slow
@pytest.mark.parametrize("name", PAPER)
def test_on_a_slow_computer_mmrf_pauses_no_longer_than_rlds(name):
    scenario = load_scenario(SCENARIOS / f"{name}.yaml")
    rlds, mmrf = episode(scenario, "rlds"), episode(scenario, "mmrf")
    assert rlds.success and mmrf.success, (rlds.failure_reason, mmrf.failure_reason)
    assert mmrf.planning_pause <= rlds.planning_pause, (mmrf.planning_pause, rlds.planning_pause)


@pytest.mark.slow
def test_sensor_noise_does_not_make_mmrf_plan_its_chain_again():
    from dataclasses import replace

    noisy = load_scenario(SCENARIOS / "rearrange_noisy.yaml")
    quiet = replace(noisy, sensing=replace(noisy.sensing, position_noise=0.0))
    with_noise, without = episode(noisy, "mmrf"), episode(quiet, "mmrf")
    assert with_noise.success and without.success
    # Motions searched and targets computed: noise adds a subtask's worth now and then, never
    # the chain (16 subtasks, 8 of them transits).
    searched = with_noise.planner_work["search"], without.planner_work["search"]
    assert searched[0] <= searched[1] + 1, searched
    targets = with_noise.planner_work["target"], without.planner_work["target"]
    assert targets[0] <= targets[1] + 8, targets
    assert with_noise.planning_pause <= without.planning_pause + 1.0


AWAY = """\
interference:
  - when: {at: 4.0}
    do: {put: yellow, at: [0.30, -0.45]}   # 10 cm further from everything the plan does
"""


@pytest.mark.slow
def test_an_interference_that_changes_nothing_on_the_rest_costs_mmrf_no_pause():
    from mmrf_cli.scenario.loader import parse_scenario

    text = (SCENARIOS / "stack_none.yaml").read_text()
    base = parse_scenario(text, SCENARIOS / "stack_none.yaml")
    moved = parse_scenario(text + AWAY, SCENARIOS / "stack_away.yaml")
    calm, pushed = episode(base, "mmrf"), episode(moved, "mmrf")
    assert calm.success and pushed.success
    assert any(e.level == "interference" for e in pushed.events)
    assert pushed.planning_pause <= calm.planning_pause + 0.01
    assert pushed.completion_time <= calm.completion_time + 0.01
