"""Table I from episode records: means, deviations, n/a, order, and files that agree with it."""

from __future__ import annotations

import csv
import io
import json
import statistics

from hypothesis import given
from hypothesis import strategies as st

from mmrf_cli.experiments.results_table import (
    CSV_COLUMNS,
    PAPER_TABLE_I,
    detail_rows,
    paper_ratio,
    paper_rows,
    summarize,
    table_rows,
)


def record(scenario, framework, seed, time=None, subtasks=8, replans=0, pause=0.1, path=7.0):
    return {
        "scenario": scenario,
        "framework": framework,
        "seed": seed,
        "trial": seed,
        "success": time is not None,
        "completion_time": time,
        "subtasks_executed": subtasks,
        "tamp_replans": replans,
        "planning_pause": pause,
        "path_length": path,
        "ee_path_length": path / 3,
    }


RECORDS = [
    record("stack_slight", "rc", 0, 14.0),
    record("stack_slight", "rc", 1, 16.0),
    record("stack_heavy", "rc", 0, None, subtasks=3),
    record("stack_heavy", "rc", 1, None, subtasks=5),
    record("stack_slight", "mmrf", 0, 15.0),
    record("stack_slight", "mmrf", 1, None, subtasks=20),
    record("stack_heavy", "mmrf", 0, 30.0, replans=1),
    record("stack_heavy", "mmrf", 1, 34.0, replans=1),
    record("rearrange_middle", "mmrf", 0, 40.0),
]


def test_a_cell_is_the_mean_and_sample_std_of_its_successful_trials():
    s = summarize(RECORDS, ["rc", "mmrf"])
    heavy = s.cell("stack", "mmrf", "heavy")
    assert heavy.completion_mean == 32.0
    assert heavy.completion_std == statistics.stdev([30.0, 34.0])
    assert heavy.completion == "32.0 ± 2.8"
    one = s.cell("stack", "mmrf", "slight")
    assert (one.successes, one.trials, one.completion) == (1, 2, "15.0 ± 0.0")
    assert one.subtasks_executed == 14.0  # means over all trials, failed ones included


def test_a_cell_without_a_success_reads_n_a():
    s = summarize(RECORDS)
    rc_heavy = s.cell("stack", "rc", "heavy")
    assert rc_heavy.completion == "n/a" and rc_heavy.success_rate == 0.0
    assert rc_heavy.subtasks_executed == 4.0


def test_rows_are_domain_by_framework_and_columns_levels_in_the_papers_order():
    s = summarize(RECORDS, ["rc", "mmrf"])
    header, rows = table_rows(s)
    assert header == ["domain", "framework", "slight", "middle", "heavy"]
    assert [r[:2] for r in rows] == [["stack", "rc"], ["stack", "mmrf"], ["rearrange", "mmrf"]]
    assert rows[0][2:] == ["15.0 ± 1.4", "", "n/a"]
    assert rows[2][2:] == ["", "40.0 ± 0.0", ""]


def test_a_scenario_without_a_level_in_its_name_is_a_domain_of_its_own():
    s = summarize([record("stack_reverse_tower", "mmrf", 0, 20.0)])
    assert (s.domains, s.levels) == (("stack_reverse_tower",), ("",))
    assert table_rows(s)[0] == ["domain", "framework", "-"]


def test_csv_and_json_hold_what_the_tables_print():
    s = summarize(RECORDS, ["rc", "mmrf"])
    rows = list(csv.DictReader(io.StringIO(s.to_csv())))
    assert tuple(rows[0]) == CSV_COLUMNS
    data = json.loads(json.dumps(s.to_dict()))
    printed = {(r[0], r[1], r[2]): r for r in detail_rows(s)[1]}
    for row, cell in zip(rows, data["cells"], strict=True):
        key = (row["domain"], row["framework"], row["level"])
        assert key == (cell["domain"], cell["framework"], cell["level"])
        if row["completion_mean"]:
            expected = f"{float(row['completion_mean']):.1f} ± {float(row['completion_std']):.1f}"
        else:
            expected = "n/a"
        assert cell["completion"] == expected
        line = printed[key]
        assert line[3].startswith(f"{row['successes']}/{row['trials']}")
        assert line[4] == f"{float(row['subtasks_executed']):.1f}"
        assert line[6] == f"{float(row['planning_pause']):.2f}"
    assert data["mmrf_over_rlds"] == {}  # no rlds here


def test_the_papers_table_and_its_ratios():
    assert len(PAPER_TABLE_I) == 14  # 18 cells, RC's four middle and heavy ones n/a
    assert round(paper_ratio("stack", "heavy"), 2) == 0.69
    assert round(paper_ratio("rearrange", "slight"), 2) == 0.89
    s = summarize(RECORDS, ["rc", "mmrf"])
    rows = {tuple(r[:3]): r[3:] for r in paper_rows(s)[1]}
    assert rows[("stack", "rc", "heavy")] == ["n/a", "n/a"]
    assert rows[("stack", "mmrf", "heavy")] == ["32.0 ± 2.8", "95.2 ± 12.5"]


def test_mmrf_over_rlds_ratio_per_condition():
    s = summarize([record("stack_heavy", "mmrf", 0, 30.0), record("stack_heavy", "rlds", 0, 40.0)])
    assert s.ratio("stack", "heavy") == 0.75
    assert s.to_dict()["mmrf_over_rlds"] == {"stack_heavy": 0.75}
    assert s.ratio("stack", "slight") is None


@given(
    st.lists(st.one_of(st.none(), st.floats(1.0, 500.0, allow_nan=False)), min_size=1, max_size=12)
)
def test_a_cells_statistics_follow_from_its_trials(times):
    s = summarize([record("stack_middle", "rlds", i, t) for i, t in enumerate(times)])
    cell = s.cell("stack", "rlds", "middle")
    ok = [t for t in times if t is not None]
    assert (cell.trials, cell.successes) == (len(times), len(ok))
    if not ok:
        assert cell.completion_mean is None and cell.completion == "n/a"
    else:
        assert abs(cell.completion_mean - statistics.fmean(ok)) < 1e-9
        spread = statistics.stdev(ok) if len(ok) > 1 else 0.0
        assert abs(cell.completion_std - spread) < 1e-6 * max(1.0, spread)
        assert min(ok) - 1e-9 <= cell.completion_mean <= max(ok) + 1e-9
