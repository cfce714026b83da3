"""Table I from episode records: means, deviations, n/a, order, and files that agree with it."""

from __future__ import annotations

import csv
import io
import json
import statistics

from hypothesis import given
from hypothesis import strategies as st

from mmrf_cli.cli.compare_view import ratio_lines
from mmrf_cli.experiments.results_table import (
    CSV_COLUMNS,
    DETAIL_TITLE,
    PAPER_TABLE_I,
    detail_rows,
    markdown,
    paper_ratio,
    paper_rows,
    summarize,
    table_rows,
)


def record(
    scenario,
    framework,
    seed,
    time=None,
    subtasks=8,
    replans=0,
    pause=0.1,
    path=7.0,
    contacts=None,
):
    """A hand-made episode record; without ``contacts``, one written before the field."""
    extra = {} if contacts is None else {"obstacle_contacts": contacts, "guard_stops": 0}
    return {
        **extra,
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


def test_the_executed_path_is_a_mean_and_std_over_all_trials_and_contacts_a_total():
    records = [
        record("stack_wall_heavy", "rlds-raw", 0, 40.0, path=12.0, contacts=2),
        record("stack_wall_heavy", "rlds-raw", 1, None, path=9.0, contacts=0),
        record("stack_wall_heavy", "rlds-raw", 2, 44.0, path=15.0, contacts=3),
    ]
    cell = summarize(records).cell("stack_wall", "rlds-raw", "heavy")
    assert cell.path_length == 12.0  # the failed trial counts too
    assert cell.path_std == statistics.stdev([12.0, 9.0, 15.0])
    assert cell.path == "12.00 ± 3.00"
    assert cell.obstacle_contacts == 5
    row = cell.row()
    assert (row["path_length"], row["path_std"], row["obstacle_contacts"]) == (12.0, 3.0, 5)
    header, rows = detail_rows(summarize(records))
    assert header[-3:] == ["path [rad]", "grasp path [m]", "contacts"]
    assert rows[0][-3:] == ["12.00 ± 3.00", "4.00", "5"]


def test_records_without_the_contact_field_read_0():
    old = [record("stack_slight", "mmrf", 0, 15.0), record("stack_slight", "mmrf", 1, 16.0)]
    assert all("obstacle_contacts" not in r for r in old)
    cell = summarize([*old, record("stack_slight", "mmrf", 2, 17.0, contacts=4)]).cell(
        "stack", "mmrf", "slight"
    )
    assert cell.obstacle_contacts == 4
    one = summarize(old[:1]).cell("stack", "mmrf", "slight")
    assert (one.obstacle_contacts, one.path_std, one.path) == (0, 0.0, "7.00 ± 0.00")
    missing_path = {k: v for k, v in old[0].items() if k != "path_length"}
    assert summarize([missing_path]).cell("stack", "mmrf", "slight").path_length == 0.0


def test_the_new_columns_are_in_the_csv_json_and_markdown():
    s = summarize([record("cross_move", "mmrf", 0, 20.0, path=5.0, contacts=1)])
    row = next(csv.DictReader(io.StringIO(s.to_csv())))
    assert (row["path_std"], row["obstacle_contacts"]) == ("0.0", "1")
    cell = json.loads(json.dumps(s.to_dict()))["cells"][0]
    assert (cell["path_std"], cell["obstacle_contacts"]) == (0.0, 1)
    md = markdown(s, "clock model")
    assert DETAIL_TITLE in md and "| contacts |" in md and "| 5.00 ± 0.00 |" in md


def test_the_executed_path_ratio_beside_the_completion_time_ratio():
    s = summarize(
        [
            record("stack_heavy", "mmrf", 0, 30.0, path=9.0),
            record("stack_heavy", "rlds", 0, 40.0, path=12.0),
            record("cross_place", "mmrf", 0, 20.0, path=3.0),
            record("cross_place", "rlds", 0, None, path=6.0),
        ]
    )
    assert s.path_ratio("stack", "heavy") == 0.75 and s.path_ratio("cross_place", "") == 0.5
    assert s.to_dict()["mmrf_over_rlds_path"] == {"stack_heavy": 0.75, "cross_place": 0.5}
    assert ratio_lines(s) == [
        "MMRF / RLDS completion time, stack heavy: 0.75 (paper 0.69)",
        "MMRF / RLDS executed path, stack heavy: 0.75",
        "MMRF / RLDS executed path, cross_place: 0.50",  # RLDS never finished: no time ratio
    ]


def test_obstacle_scenarios_are_domains_of_their_own_in_the_campaigns_order():
    """Wall scenarios split into (stack_wall, level), crossing ones have no level; domains
    come in the records' order even when the scenarios' seeds would interleave them."""
    records = [
        record("stack_wall_heavy", "mmrf", 5, 30.0),
        record("stack_wall_none", "mmrf", 5, 20.0),
        record("rearrange_wall_slight", "mmrf", 3, 40.0),
        record("cross_move", "mmrf", 0, 10.0),
        record("stack_slight", "mmrf", 9, 15.0),
    ]
    s = summarize(records)
    assert s.domains == ("stack_wall", "rearrange_wall", "cross_move", "stack")
    assert s.levels == ("none", "slight", "heavy", "")
    header, rows = table_rows(s)
    assert header == ["domain", "framework", "none", "slight", "heavy", "-"]
    assert rows == [
        ["stack_wall", "mmrf", "20.0 ± 0.0", "", "30.0 ± 0.0", ""],
        ["rearrange_wall", "mmrf", "", "40.0 ± 0.0", "", ""],
        ["cross_move", "mmrf", "", "", "", "10.0 ± 0.0"],
        ["stack", "mmrf", "", "15.0 ± 0.0", "", ""],
    ]
    assert [r[:3] for r in detail_rows(s)[1]] == [
        ["stack_wall", "mmrf", "none"],
        ["stack_wall", "mmrf", "heavy"],
        ["rearrange_wall", "mmrf", "slight"],
        ["cross_move", "mmrf", "-"],
        ["stack", "mmrf", "slight"],
    ]
