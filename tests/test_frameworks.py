"""The frameworks as policies over the shared loop: the paper's qualitative findings."""

from __future__ import annotations

import pytest
from conftest import SCENARIOS

from mmrf_cli.errors import UnknownNameError
from mmrf_cli.experiments.campaign import Campaign, run_campaign
from mmrf_cli.experiments.results_table import summarize
from mmrf_cli.experiments.suites import paper_scenarios
from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.episode import Episode
from mmrf_cli.loop.frameworks import FRAMEWORKS
from mmrf_cli.scenario import Clock
from mmrf_cli.scenario.loader import load_scenario

LEVELS = ("slight", "middle", "heavy")
DOMAINS = ("stack", "rearrange")


def run(name: str, framework: str, seed: int = 0, compute_scale: float = 1.0):
    scenario = load_scenario(SCENARIOS / f"{name}.yaml")
    clock = ThinkingClock(Clock.MODEL, compute_scale)
    return Episode(scenario, seed=seed, framework=framework, clock=clock).run()


def test_the_registry_holds_the_papers_frameworks_and_the_ablations():
    ablations = {
        "mmrf-noopt",
        "mmrf-nolookahead",
        "mmrf-eager",
        "rlds-shorten",
        "rlds-eager",
        "rlds-keep",
        "mmrf-timer",
    }
    assert {"mmrf", "rlds", "rc"} | ablations <= set(FRAMEWORKS)
    assert all(name == f.name for name, f in FRAMEWORKS.items())
    rc, rlds, mmrf = FRAMEWORKS["rc"], FRAMEWORKS["rlds"], FRAMEWORKS["mmrf"]
    # RC is RLDS's way of planning motions without the scheduler and without replanning.
    assert issubclass(rc, rlds) and not issubclass(mmrf, rlds)
    for name, f in FRAMEWORKS.items():  # every ablation varies one of the paper's three
        assert name in ("rc", "rlds", "mmrf") or issubclass(f, (rlds, mmrf)), name
        assert f.__doc__ and f.summary
    # The TAMP Solver's trigger (the paper's 20 s and 10 s) is the same for RLDS as for MMRF.
    assert not rlds.eager and FRAMEWORKS["rlds-eager"].eager
    with pytest.raises(UnknownNameError, match="did you mean 'rlds'"):
        Episode(load_scenario(SCENARIOS / "stack_none.yaml"), framework="rdls")


def _changes(base: type, variant: type) -> set[str]:
    """What a variant class sets differently from its base: attributes and methods."""
    return {
        k
        for k in vars(variant)
        if not k.startswith("__") and getattr(base, k, None) != vars(variant)[k]
    }


def test_rlds_raw_is_rlds_with_paths_as_found():
    from mmrf_cli.cli.options import FRAMEWORK_NAMES

    rlds, raw = FRAMEWORKS["rlds"], FRAMEWORKS["rlds-raw"]
    assert issubclass(raw, rlds) and _changes(rlds, raw) == {"name", "summary", "raw_paths"}
    assert raw.raw_paths and not rlds.raw_paths
    assert not any(f.raw_paths for f in FRAMEWORKS.values() if f.name != "rlds-raw")
    assert "rlds-raw" in FRAMEWORK_NAMES


def test_the_switch_reaches_the_subtask_planners_skills():
    from mmrf_cli.components.subtask_planner import SubtaskPlanner
    from mmrf_cli.sim.planning_world import PlanningWorld

    scenario = load_scenario(SCENARIOS / "stack_none.yaml")
    with PlanningWorld(scenario) as pw:
        with SubtaskPlanner(scenario, pw, raw_paths=True) as raw:
            assert raw.skills.shorten is False
        with SubtaskPlanner(scenario, pw) as planner:
            assert planner.skills.shorten is True


def test_rlds_keep_is_rlds_keeping_its_motions():
    rlds, keep = FRAMEWORKS["rlds"], FRAMEWORKS["rlds-keep"]
    assert issubclass(keep, rlds) and _changes(rlds, keep) == {"name", "summary", "keep_motions"}
    assert [f.name for f in FRAMEWORKS.values() if getattr(f, "keep_motions", False)] == [
        "rlds-keep"
    ]


@pytest.mark.parametrize("name", ["rlds-raw", "rlds-keep"])
def test_the_ablations_appear_in_the_compare_help(name):
    from click.testing import CliRunner

    from mmrf_cli.cli.main import main

    out = CliRunner().invoke(main, ["compare", "--help"], terminal_width=200).output
    assert name in out


def test_rlds_keep_searches_only_where_the_tamp_motion_no_longer_holds():
    """stack slight at compute scale 30: RLDS searches a path for every transit it starts;
    RLDS keeping its motions searches one, to blue where it was pushed, and so pauses less and
    finishes no later, as MMRF does."""
    rlds = run("stack_slight", "rlds", compute_scale=30.0)
    keep = run("stack_slight", "rlds-keep", compute_scale=30.0)
    assert rlds.success and keep.success
    assert keep.executed == rlds.executed
    transits = sum(st.startswith("move_") for st in rlds.executed)
    assert rlds.planner_work["search"] == transits == 5
    assert keep.planner_work["search"] == 1
    assert keep.planner_work["kept"] >= 6  # the subtasks before blue is pushed
    assert keep.planning_pause < rlds.planning_pause - 0.5
    assert keep.completion_time <= rlds.completion_time


@pytest.mark.slow
def test_rlds_keep_replans_under_heavy_interference_and_still_finishes():
    """yellow put on red: place green red is infeasible with kept motions too, and the TAMP
    Solver replans; every motion run is then the TAMP Solver's, re-verified, none searched."""
    rlds = run("stack_heavy", "rlds", compute_scale=30.0)
    keep = run("stack_heavy", "rlds-keep", compute_scale=30.0)
    assert keep.success, keep.failure_reason
    assert keep.tamp_replans == rlds.tamp_replans == 1
    assert keep.executed == rlds.executed
    assert keep.planner_work["search"] == 0 < rlds.planner_work["search"]
    assert keep.completion_time <= rlds.completion_time


def test_rc_copes_with_slight_interference():
    result = run("stack_slight", "rc")
    assert result.success, result.failure_reason
    assert result.framework == "rc" and result.tamp_replans == 0
    assert result.scheduler_time == 0  # no scheduler, nothing charged for one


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


@pytest.fixture(scope="module")
def paper_experiment(tmp_path_factory):
    """The paper's experiment with the model clock: 6 conditions x rc, rlds, mmrf x 3 trials."""
    campaign = Campaign(("rc", "rlds", "mmrf"), paper_scenarios(), trials=3, clock="model")
    done = run_campaign(campaign, tmp_path_factory.mktemp("paper"), jobs=2)
    assert len(done.records) == 54 and not any(r.get("crashed") for r in done.records)
    return summarize(done.records, campaign.frameworks)


@pytest.mark.slow
def test_rc_succeeds_under_slight_and_fails_under_middle_and_heavy(paper_experiment):
    for domain in DOMAINS:
        assert paper_experiment.cell(domain, "rc", "slight").success_rate == 1.0
        for level in ("middle", "heavy"):
            assert paper_experiment.cell(domain, "rc", level).completion == "n/a"


@pytest.mark.slow
def test_rlds_and_mmrf_succeed_in_all_six_conditions(paper_experiment):
    for domain in DOMAINS:
        for level in LEVELS:
            for framework in ("rlds", "mmrf"):
                cell = paper_experiment.cell(domain, framework, level)
                assert cell.success_rate == 1.0, (domain, level, framework)


@pytest.mark.slow
def test_in_stack_heavy_mmrf_is_faster_and_executes_fewer_subtasks(paper_experiment):
    """MMRF sees the infeasible place green red before picking green (the paper's Fig. 6)."""
    mmrf = paper_experiment.cell("stack", "mmrf", "heavy")
    rlds = paper_experiment.cell("stack", "rlds", "heavy")
    assert mmrf.subtasks_executed < rlds.subtasks_executed
    assert max(mmrf.completion_times) < min(rlds.completion_times)
    assert paper_experiment.ratio("stack", "heavy") < 0.85  # the paper: 0.69
    assert mmrf.path_length < rlds.path_length


@pytest.mark.slow
def test_elsewhere_mmrf_is_never_slower_than_rlds_by_more_than_3_percent(paper_experiment):
    """Not the paper's finding (MMRF faster everywhere): here planning a motion takes
    milliseconds and the straight line is free for nearly every subtask, so RLDS's pauses and
    paths cost it little; docs/results.md has the numbers."""
    for domain in DOMAINS:
        for level in LEVELS:
            ratio = paper_experiment.ratio(domain, level)
            assert ratio is not None and ratio < 1.03, (domain, level, ratio)
            mmrf = paper_experiment.cell(domain, "mmrf", level)
            rlds = paper_experiment.cell(domain, "rlds", level)
            assert mmrf.path_length <= rlds.path_length * 1.03, (domain, level)


def _started(result, subtask: str) -> float:
    """When ``subtask`` last started [s]."""
    return max(s[1] for s in result.trace["spans"] if s[0] == "subtask" and s[3] == subtask)


def test_mmrf_follows_a_hand_over_the_target_and_goes_on_the_moment_it_has_gone():
    """A hand comes over red as green sets off and stays 3 s. The paper's rule (mmrf-timer)
    keeps the arm still while the place is infeasible and looks again every 2 s; MMRF moves
    green over red once the way there is clear, verifies again as the hand withdraws, and
    places before it, and no later than RLDS, which looks again on its timer. (Without
    re-routing, mmrf-stop: MMRF itself goes around the hand instead of stopping for it.)"""
    scenario = load_scenario(SCENARIOS / "moving" / "hand_tower.yaml")
    got = {}
    for framework in ("mmrf", "mmrf-stop", "mmrf-timer", "rlds"):
        clock = ThinkingClock(Clock.MODEL, scenario.compute_scale)
        result = Episode(scenario, seed=0, framework=framework, clock=clock).run()
        assert result.success and result.obstacle_contacts == 0, framework
        got[framework] = result
    place = {fw: _started(r, "place green red") for fw, r in got.items()}
    assert place["mmrf-stop"] <= place["rlds"] and place["mmrf-stop"] < place["mmrf-timer"]
    assert place["mmrf"] <= place["mmrf-stop"]
    assert any("while hand is about" in e.detail for e in got["mmrf-stop"].events)
    assert not any("while hand is about" in e.detail for e in got["mmrf-timer"].events)
