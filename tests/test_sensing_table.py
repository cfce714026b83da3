"""The camera table of ``mmrf compare`` (mmrf_cli.experiments.sensing_table): a cell's camera
figures from its records, and the table only where a camera was used."""

from __future__ import annotations

from mmrf_cli.cli.compare_view import tables
from mmrf_cli.experiments.results_table import markdown, summarize
from mmrf_cli.experiments.sensing_table import camera_counts, camera_rows


def _record(seed: int, sensing: dict, scenario: str = "camera_stack_heavy") -> dict:
    return {
        "scenario": scenario,
        "framework": "mmrf",
        "seed": seed,
        "success": True,
        "completion_time": 30.0 + seed,
        "sensing": sensing,
    }


def _camera(error: float, misread: int, replans: int, on_misread: int) -> dict:
    return {
        "mode": "camera",
        "frames": 100,
        "missed": 10,
        "position_error_median_mm": error,
        "decisions": 50,
        "misread_decisions": misread,
        "subtasks_started_on_misread": misread // 2,
        "replans": replans,
        "replans_on_misread": on_misread,
        "failures_on_misread": 1,
        "waits_on_misread": 2,
        "waits_on_misread_ended_by_themselves": 1,
    }


def test_a_cells_camera_figures_are_summed_over_its_trials() -> None:
    counts = camera_counts([_record(0, _camera(1.5, 3, 1, 0)), _record(1, _camera(2.5, 1, 2, 1))])
    assert counts is not None
    assert counts.trials == 2 and counts.error_mm == 2.0
    assert (counts.decisions, counts.misread) == (100, 4)
    assert (counts.replans, counts.replans_misread, counts.failures_misread) == (3, 1, 2)
    assert counts.started_misread == 1
    assert counts.row() == ["2.0", "4 of 100 (4 %)", "1", "1 of 3", "2", "4 (2)"]


def test_runs_without_a_camera_have_no_camera_table() -> None:
    truth = [_record(s, {"mode": "truth"}, "stack_heavy") for s in range(2)]
    assert camera_counts(truth) is None
    assert camera_rows(summarize(truth).ordered())[1] == []
    assert "The camera" not in markdown(summarize(truth), "model clock")
    seen = [*truth, _record(0, _camera(1.8, 0, 1, 0))]
    text = markdown(summarize(seen), "model clock")
    assert "The camera" in text and "| camera_stack | mmrf | heavy | 1.8 | 0 of 50 (0 %)" in text


def test_mmrf_compare_prints_the_camera_table_only_for_camera_runs() -> None:
    truth = [_record(s, {"mode": "truth"}, "stack_heavy") for s in range(2)]
    seen = [*truth, _record(0, _camera(1.8, 0, 1, 0))]
    assert (
        len(tables(summarize(seen), "model clock"))
        == len(tables(summarize(truth), "model clock")) + 1
    )
