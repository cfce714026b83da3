"""Campaigns: which episodes, resumed where they stopped, Ctrl-C, and the command's files."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import pytest
from click.testing import CliRunner
from conftest import REPO_ROOT, SCENARIOS

from mmrf_cli.cli import main
from mmrf_cli.errors import MmrfError, ScenarioError, UnknownNameError
from mmrf_cli.experiments.campaign import Campaign, run_campaign
from mmrf_cli.experiments.episodes_file import EPISODES_FILE, load_records
from mmrf_cli.experiments.jobs import condition_of, run_job
from mmrf_cli.experiments.suites import (
    OBSTACLE_CONDITIONS,
    PAPER_CONDITIONS,
    SUITES,
    Suite,
    campaign_scenarios,
    paper_scenarios,
)

SLIGHT = SCENARIOS / "stack_slight.yaml"
LEVELS_AND_NONE = ("none", "slight", "middle", "heavy")


def test_the_default_campaign_is_the_papers_experiment():
    c = Campaign(scenarios=paper_scenarios())
    jobs = c.jobs()
    assert c.frameworks == ("rc", "rlds", "mmrf") and c.trials == 5
    assert len(jobs) == 90
    assert {j.scenario for j in jobs} == set(PAPER_CONDITIONS)
    assert {condition_of(j.scenario) for j in jobs} == {
        (d, lv) for d in ("stack", "rearrange") for lv in ("slight", "middle", "heavy")
    }
    assert sorted({j.seed for j in jobs}) == [0, 1, 2, 3, 4]  # the scenarios' seed 0, plus i


def test_the_suites_paper_obstacles_and_all():
    assert list(SUITES) == [
        "paper", "obstacles", "all", "push", "camera", "scale", "moving", "moving-stress",
        "stress",
    ]
    assert SUITES["paper"].files() == paper_scenarios()
    assert campaign_scenarios() == paper_scenarios()  # the default
    assert set(OBSTACLE_CONDITIONS) == {
        *(f"{d}_wall_{lv}" for d in ("stack", "rearrange") for lv in LEVELS_AND_NONE),
        "cross_move",
        "cross_place",
    }
    assert SUITES["all"].names == PAPER_CONDITIONS + OBSTACLE_CONDITIONS
    assert [p.stem for p in SUITES["push"].files()] == [
        "push_none",
        "push_slight",
        "push_middle",
        "push_heavy",
        "push_and_place_none",
    ]
    camera = [
        p.relative_to(SUITES["camera"].files()[0].parents[1]) for p in SUITES["camera"].files()
    ]
    assert [str(p) for p in camera] == [f"camera/{c}.yaml" for c in PAPER_CONDITIONS]
    moving = [p.relative_to(SUITES["moving"].files()[0].parent) for p in SUITES["moving"].files()]
    assert [str(p) for p in moving[:2]] == ["cross_move.yaml", "cross_place.yaml"]
    assert len(moving) >= 6 and all(str(p).startswith("moving/") for p in moving[2:])
    generated = {p.stem for p in SUITES["moving-stress"].files()}
    assert generated == {f"{k}_{s}" for k in ("cross", "reach", "sweep") for s in range(4)}


def test_a_suite_with_files_missing_names_every_one(tmp_path):
    (tmp_path / "stack_wall_none.yaml").write_text("")
    with pytest.raises(MmrfError, match="the obstacles suite's scenario files are missing") as e:
        SUITES["obstacles"].files(tmp_path)
    missing = str(e.value)
    assert str(tmp_path / "cross_move.yaml") in missing
    assert str(tmp_path / "rearrange_wall_heavy.yaml") in missing
    assert str(tmp_path / "stack_wall_none.yaml") not in missing


def test_a_suites_globs_add_further_files_after_its_names(tmp_path):
    for name in (*OBSTACLE_CONDITIONS, "stack_wall_extra", "cross_zigzag", "stack_slight"):
        (tmp_path / f"{name}.yaml").write_text("")
    files = SUITES["obstacles"].files(tmp_path)
    assert [p.stem for p in files] == [*OBSTACLE_CONDITIONS, "stack_wall_extra", "cross_zigzag"]


def test_a_suite_and_globs_together_are_their_union_in_order(tmp_path):
    for name in (*PAPER_CONDITIONS, "stack_none"):
        (tmp_path / f"{name}.yaml").write_text("")
    paths = campaign_scenarios(
        ("paper",),
        [str(tmp_path / "stack_*.yaml"), str(tmp_path / "stack_none.yaml")],
        folder=tmp_path,
    )
    stems = [p.stem for p in paths]
    assert stems == [*PAPER_CONDITIONS, "stack_none"]  # each once, the suite's first
    with pytest.raises(UnknownNameError, match="did you mean 'paper'"):
        campaign_scenarios(("papr",), folder=tmp_path)


def test_condition_of_splits_the_level_off_obstacle_scenarios():
    assert condition_of("stack_wall_heavy") == ("stack_wall", "heavy")
    assert condition_of("rearrange_wall_none") == ("rearrange_wall", "none")
    assert condition_of("cross_move") == ("cross_move", "")
    assert condition_of("stack_slight") == ("stack", "slight")


def test_the_suite_option_is_in_the_help_and_a_missing_file_exits_2(monkeypatch):
    r = CliRunner().invoke(main, ["compare", "--help"], terminal_width=200)
    suites = "--suite [paper|obstacles|all|push|camera|scale|moving|moving-stress|stress]"
    assert r.exit_code == 0 and suites in r.output
    gone = Suite("obstacles", "test", ("stack_wall_nowhere", "cross_nowhere"))
    monkeypatch.setitem(SUITES, "obstacles", gone)
    r = CliRunner().invoke(main, ["compare", "rc", "--suite", "obstacles"])
    assert r.exit_code == 2, r.output
    assert "stack_wall_nowhere.yaml" in r.output and "cross_nowhere.yaml" in r.output
    r = CliRunner().invoke(main, ["compare", "rc", "--suite", "walls"])
    assert r.exit_code == 2 and "'walls' is not one of" in r.output


def test_trial_i_uses_the_base_seed_plus_i():
    jobs = Campaign(("mmrf",), (SLIGHT,), trials=3, seed=10).jobs()
    assert [(j.trial, j.seed) for j in jobs] == [(0, 10), (1, 11), (2, 12)]
    # every trial's seed is one `mmrf run --seed` takes, to repeat it
    jobs = Campaign(("mmrf",), (SLIGHT,), trials=2, seed=2**32 - 1).jobs()
    assert [j.seed for j in jobs] == [2**32 - 1, 0]


def test_bad_campaigns_name_the_bad_value():
    with pytest.raises(UnknownNameError, match="did you mean 'rlds'"):
        Campaign(("rdls",), (SLIGHT,))
    with pytest.raises(MmrfError, match="trials must be >= 1, got 0"):
        Campaign(("mmrf",), (SLIGHT,), trials=0)
    with pytest.raises(MmrfError, match="at least one scenario"):
        Campaign(("mmrf",), ())


def test_an_edited_scenario_or_another_clock_is_another_episode(tmp_path):
    path = tmp_path / "stack_slight.yaml"
    path.write_text(SLIGHT.read_text())
    before = Campaign(("mmrf",), (path,), trials=1).jobs()[0]
    path.write_text(SLIGHT.read_text().replace("seed: 0", "seed: 0  # same seed"))
    assert Campaign(("mmrf",), (path,), trials=1).jobs()[0].key != before.key
    model = Campaign(("mmrf",), (path,), trials=1, clock="model").jobs()[0]
    assert model.clock == "model" and model.key != before.key


def test_a_torn_last_line_is_skipped(tmp_path):
    f = tmp_path / EPISODES_FILE
    good = {
        "scenario": "s",
        "framework": "mmrf",
        "seed": 0,
        "clock": "model",
        "compute_scale": 1.0,
        "scenario_digest": "ab",
    }
    f.write_text(json.dumps(good) + "\n" + json.dumps(good)[:20])
    records, bad = load_records(f)
    assert records == [good] and bad == 1


def test_resume_runs_only_the_missing_episodes(tmp_path):
    campaign = Campaign(("rc",), (SLIGHT,), trials=2, clock="model")
    first = run_campaign(campaign, tmp_path, jobs=1)
    assert (first.ran, first.reused, len(first.records)) == (2, 0, 2)
    lines = (tmp_path / EPISODES_FILE).read_text().splitlines()
    (tmp_path / EPISODES_FILE).write_text(lines[0] + "\n")  # as if stopped after one
    ran = []
    second = run_campaign(campaign, tmp_path, jobs=1, on_record=lambda job, r: ran.append(job))
    assert [j.seed for j in ran] == [1]
    assert (second.ran, second.reused) == (1, 1)
    assert [r["seed"] for r in second.records] == [0, 1]
    assert second.records[0] == json.loads(lines[0])
    assert all(r["success"] for r in second.records)
    third = run_campaign(campaign, tmp_path, jobs=1)
    assert (third.ran, third.reused) == (0, 2)


def test_an_episode_that_raises_is_recorded_as_crashed_and_runs_again(tmp_path):
    campaign = Campaign(("rc",), (SLIGHT,), trials=1, clock="model")
    job = campaign.jobs()[0]
    crashed = run_job(job._replace(path=str(tmp_path / "gone.yaml")))
    assert crashed["crashed"] and not crashed["success"]
    assert crashed["failure_reason"].startswith("crashed: ScenarioError")
    assert crashed["completion_time"] is None and crashed["subtasks_executed"] == 0
    (tmp_path / EPISODES_FILE).write_text(json.dumps(crashed) + "\n")
    done = run_campaign(campaign, tmp_path, jobs=1)
    assert (done.ran, done.reused, done.total) == (1, 0, 1)
    assert done.records[0]["success"] and "crashed" not in done.records[0]


def compare_cli(*args: str) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "mmrf_cli.cli", "compare", *args],
        cwd=REPO_ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,  # Ctrl-C goes to the whole group, as in a terminal
    )


@pytest.mark.slow
def test_ctrl_c_stops_cleanly_and_the_same_command_resumes(tmp_path):
    args = ["rc", "--scenarios", str(SLIGHT), "--trials", "6", "--jobs", "2", "--clock", "model"]
    args += ["--out", str(tmp_path)]
    proc = compare_cli(*args)
    episodes = tmp_path / EPISODES_FILE
    deadline = time.monotonic() + 120
    while not (episodes.is_file() and episodes.read_text().count("\n") >= 1):
        assert time.monotonic() < deadline and proc.poll() is None, proc.communicate()
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, (out, err)
    assert "interrupted:" in err and "run the same command again to resume" in err
    assert "Traceback" not in err
    kept, bad = load_records(episodes)
    assert bad == 0 and 1 <= len(kept) < 6
    again = compare_cli(*args)
    out, err = again.communicate(timeout=300)
    assert again.returncode == 0, err
    assert f"resuming: {len(kept)} of 6 episodes" in err
    assert f"({6 - len(kept)} run now, {len(kept)} resumed)" in out
    records, _ = load_records(episodes)
    assert sorted(r["seed"] for r in records) == [0, 1, 2, 3, 4, 5]


def test_bad_input_exits_2_with_the_reason(tmp_path):
    runner = CliRunner()
    r = runner.invoke(main, ["compare", "--scenarios", str(tmp_path / "none*.yaml")])
    assert r.exit_code == 2 and "matches no file" in r.output
    bad = tmp_path / "bad.yaml"
    bad.write_text(SLIGHT.read_text().replace("color: green", "colour: green"))
    r = runner.invoke(main, ["compare", "--scenarios", str(bad), "--out", str(tmp_path)])
    assert r.exit_code == 2
    assert f"{bad}:" in r.output and "unknown key 'colour'" in r.output
    assert not (tmp_path / EPISODES_FILE).exists()  # nothing ran
    r = runner.invoke(main, ["compare", "rdls"])
    assert r.exit_code == 2 and "'rdls' is not one of" in r.output


@pytest.mark.parametrize(
    ("option", "says"),
    [
        (["--seed", "-5"], "-5 is not in the range"),
        (["--compute-scale", "inf"], "inf is not in the range"),
        (["--out", ""], "give a folder for the results"),
        (["--out", "/dev/null"], "cannot make the results folder /dev/null"),
        (["--jobs", "100000"], "100000 is not in the range 1<=x<=64"),
    ],
)
def test_every_bad_option_exits_2_before_anything_runs(option, says):
    r = CliRunner().invoke(main, ["compare", "rc", "--scenarios", str(SLIGHT), *option])
    assert r.exit_code == 2 and says in r.output, r.output
    assert "Traceback" not in r.output


def test_an_invalid_scenario_is_found_before_anything_runs(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\n")
    with pytest.raises(ScenarioError):
        Campaign(("mmrf",), (SLIGHT, bad)).jobs()


def parse_table(text: str, title: str) -> list[list[str]]:
    """The body rows of the rich table printed under ``title``."""
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith(title))
    rows = []
    for line in lines[start + 1 :]:
        if line.startswith("└"):
            break
        if line.startswith("│"):
            rows.append([cell.strip() for cell in line.strip("│").split("│")])
    return rows


def test_the_printed_tables_agree_with_the_csv_markdown_and_json_files(tmp_path):
    args = ["compare", "rc", "mmrf", "--scenarios", str(SLIGHT), "--trials", "2"]
    args += ["--clock", "model"]
    args += ["--jobs", "1", "--out", str(tmp_path)]
    r = CliRunner().invoke(main, args)
    assert r.exit_code == 0, r.output
    table = parse_table(r.output, "Completion time")
    details = parse_table(r.output, "Per cell")
    summary = json.loads((tmp_path / "summary.json").read_text())
    csv_rows = (tmp_path / "table.csv").read_text().splitlines()[1:]
    assert [row[:2] for row in table] == [["stack", "rc"], ["stack", "mmrf"]]
    for row, cell, line in zip(table, summary["cells"], csv_rows, strict=True):
        assert row[2] == cell["completion"]
        fields = line.split(",")
        assert fields[:3] == [cell["domain"], cell["framework"], cell["level"]]
        assert f"{float(fields[6]):.1f} ± {float(fields[7]):.1f}" == row[2]
    for row, cell in zip(details, summary["cells"], strict=True):
        assert row[3].startswith(f"{cell['successes']}/{cell['trials']}")
        assert row[4] == f"{cell['subtasks_executed']:.1f}"
        assert row[7] == f"{cell['path_length']:.2f} ± {cell['path_std']:.2f}"
        assert row[9] == str(cell["obstacle_contacts"])
    assert summary["campaign"]["clock"] == ["model"] and summary["episodes"] == 4
    assert summary["machine"]["cores"] >= 1
    md = (tmp_path / "table.md").read_text().splitlines()
    assert [[c.strip() for c in line.strip("|").split("|")] for line in md[4:6]] == table
    png = (tmp_path / "completion_times.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 5000


@pytest.mark.slow
def test_a_worker_killed_from_outside_ends_the_campaign_with_its_episodes_kept(tmp_path):
    import multiprocessing

    campaign = Campaign(("rc",), (SLIGHT,), trials=6, clock="model")

    def kill_workers(job, record):
        for child in multiprocessing.active_children():
            os.kill(child.pid, signal.SIGKILL)

    done = run_campaign(campaign, tmp_path, jobs=2, on_record=kill_workers)
    assert done.error is not None and "worker process died" in done.error
    assert not done.interrupted and 1 <= len(done.records) < 6
    kept, bad = load_records(tmp_path / EPISODES_FILE)
    assert bad == 0 and len(kept) == len(done.records)
    again = run_campaign(campaign, tmp_path, jobs=2)
    assert again.error is None and again.ran == 6 - len(kept) and len(again.records) == 6
