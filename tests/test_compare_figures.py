"""A comparison's figures (mmrf_cli.experiments.compare_figures), from real episodes' records: a
figure per condition, each framework's path and timeline in it, the seed drawn, records without
a trace, and the results folder that lists them."""

from __future__ import annotations

import copy

import numpy as np
import pytest
from conftest import SCENARIOS
from figure_text import overlapping, patches
from PIL import Image

from mmrf_cli.experiments.campaign import Campaign, CampaignRun
from mmrf_cli.experiments.compare_figures import (
    chosen_runs,
    compare_figure,
    figure_file,
    write_compare_figures,
)
from mmrf_cli.experiments.completion_plot import framework_colors
from mmrf_cli.experiments.jobs import run_job
from mmrf_cli.experiments.results_folder import PLOT_FILE, write_results
from mmrf_cli.experiments.results_table import summarize
from mmrf_cli.loop.trace import LANES, Trace

FRAMEWORKS = ("rc", "rlds", "mmrf")


@pytest.fixture(scope="module")
def records() -> list[dict]:
    """Real records, as a campaign writes them: RLDS and MMRF on the heavy stack task, and
    MMRF alone on the execution-failure one."""
    heavy = Campaign(("rlds", "mmrf"), (SCENARIOS / "stack_heavy.yaml",), 1, "model")
    failure = Campaign(("mmrf",), (SCENARIOS / "stack_execution_failure.yaml",), 1, "model")
    return [run_job(job) for job in [*heavy.jobs(), *failure.jobs()]]


def reseeded(record: dict, seed: int, **changes) -> dict:
    out = copy.deepcopy(record)
    out.update(seed=seed, **changes)
    return out


def test_each_condition_gets_a_figure_with_every_frameworks_path(records, tmp_path):
    written = write_compare_figures(records, tmp_path, FRAMEWORKS)
    assert written == [
        tmp_path / "figure_stack_heavy.png",
        tmp_path / "figure_stack_execution_failure.png",
    ]
    for path in written:
        with Image.open(path) as png:
            assert png.format == "PNG" and png.size[0] == 1440
    runs = chosen_runs(records, FRAMEWORKS)
    assert [r.framework for r in runs["stack_heavy"]] == ["rlds", "mmrf"]
    assert [r.framework for r in runs["stack_execution_failure"]] == ["mmrf"]
    colors = framework_colors(FRAMEWORKS)
    fig = compare_figure(runs["stack_heavy"], colors)
    *timelines, top, side, _key = fig.axes
    assert len(timelines) == 2
    for ax, run in zip(timelines, runs["stack_heavy"], strict=True):
        assert [t.get_text() for t in ax.get_yticklabels()] == list(LANES)
        assert ax.get_title(loc="left").startswith(f"{run.framework}: success in ")
        bars = {c.get_label(): c for c in ax.containers}
        assert len(bars["subtask"]) == run.subtasks_executed
    # One time axis: the longer run's.
    longest = max(r.completion_time for r in runs["stack_heavy"])
    for ax in timelines:
        assert ax.get_xlim() == pytest.approx((0, longest), abs=1e-3)
    for run in runs["stack_heavy"]:
        path = np.array(Trace.from_dict(run.trace).path)
        for ax, column in ((top, 2), (side, 3)):
            (line,) = [ln for ln in ax.lines if ln.get_gid() == f"path {run.framework}"]
            assert np.array_equal(line.get_xdata(), path[:, 1])
            assert np.array_equal(line.get_ydata(), path[:, column])
            assert line.get_color() == colors[run.framework]
        (end,) = patches(top, f"block end blue {run.framework}")
        assert end.get_center() == pytest.approx(
            next(b.end[:2] for b in Trace.from_dict(run.trace).scene if b.name == "blue")
        )
    assert len(patches(top, "block start blue")) == 1  # one seed: the starts drawn once
    assert overlapping(fig) == []


def test_the_lowest_seed_both_rlds_and_mmrf_ran_is_drawn(records):
    rlds, mmrf = records[0], records[1]
    assert (rlds["framework"], mmrf["framework"]) == ("rlds", "mmrf")
    mixed = [reseeded(rlds, 4), reseeded(rlds, 2), reseeded(mmrf, 1), reseeded(mmrf, 2)]
    mixed.append(reseeded(mmrf, 4))
    runs = chosen_runs(mixed, FRAMEWORKS)["stack_heavy"]
    assert [(r.framework, r.seed) for r in runs] == [("rlds", 2), ("mmrf", 2)]
    # Without the pair, the lowest seed of the frameworks there.
    runs = chosen_runs([reseeded(mmrf, 7), reseeded(mmrf, 3)], FRAMEWORKS)["stack_heavy"]
    assert [(r.framework, r.seed) for r in runs] == [("mmrf", 3)]
    # A framework outside the comparison's list still gets drawn, after the others.
    other = reseeded(rlds, 0, framework="other")
    runs = chosen_runs([other, rlds, mmrf], FRAMEWORKS)["stack_heavy"]
    assert [r.framework for r in runs] == ["rlds", "mmrf", "other"]


def test_records_without_a_trace_and_crashed_ones_are_skipped(records, tmp_path):
    old = [{k: v for k, v in r.items() if k != "trace"} for r in records]
    crashed = reseeded(records[0], 0, crashed=True, trace={})
    assert chosen_runs([*old, crashed]) == {}
    assert write_compare_figures([*old, crashed], tmp_path) == []
    # Mixed: the traced ones are drawn, at their seed.
    runs = chosen_runs([old[0], records[1]], FRAMEWORKS)
    assert [r.framework for r in runs["stack_heavy"]] == ["mmrf"]


def test_a_failed_run_much_longer_than_the_others_is_cut_and_says_so(records):
    rlds, mmrf = records[0], records[1]
    failed = copy.deepcopy(rlds)
    failed.update(framework="rc", success=False, completion_time=None)
    failed["failure_reason"] = "time limit of 300 s reached; last: place green red infeasible"
    end = failed["trace"]["spans"][-1][2]
    failed["trace"]["spans"].append(["hold", end, 300.0, "motion infeasible"])
    runs = chosen_runs([failed, rlds, mmrf], FRAMEWORKS)["stack_heavy"]
    fig = compare_figure(runs, framework_colors(FRAMEWORKS))
    timelines = fig.axes[:3]
    t_max = timelines[0].get_xlim()[1]
    assert rlds["completion_time"] < t_max < 2 * rlds["completion_time"]
    title = timelines[0].get_title(loc="left")
    assert title.startswith("rc: failed after 300.0 s: time limit of 300 s reached")
    assert title.endswith(f"(shown to {t_max:.0f} s)")
    assert overlapping(fig) == []


def test_figure_names_are_safe_file_names():
    assert figure_file("stack_wall_heavy") == "figure_stack_wall_heavy.png"
    assert figure_file("a b/c") == "figure_a_b_c.png"


def test_the_results_folder_lists_the_figures_beside_completion_times(records, tmp_path):
    campaign = Campaign(
        ("rlds", "mmrf"),
        (SCENARIOS / "stack_heavy.yaml", SCENARIOS / "stack_execution_failure.yaml"),
        1,
        "model",
    )
    run = CampaignRun(records, len(records), 0, len(records), 0, False, 1.0)
    written = write_results(tmp_path, campaign, run, summarize(records, campaign.frameworks))
    names = [p.name for p in written]
    assert names[3] == PLOT_FILE
    assert names[4:] == ["figure_stack_heavy.png", "figure_stack_execution_failure.png"]
    assert all(p.parent == tmp_path and p.stat().st_size > 10_000 for p in written[3:])
