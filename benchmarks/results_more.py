"""Generated blocks of ``docs/results.md`` beyond the paper's experiment, from stored
``mmrf compare`` campaigns: obstacles, scale runs, push, the camera."""

from __future__ import annotations

from collections import defaultdict
from typing import Any

from results_format import DOMAINS, LEVELS, condition, episodes, label, mean_std, ratio, span, table
from results_format import summary as stored_summary

from mmrf_cli.experiments.results_table import summarize
from mmrf_cli.experiments.sensing_table import camera_rows


def _by_scenario(name: str) -> dict[tuple[str, str], list[dict[str, Any]]]:
    groups: dict[tuple[str, str], list[dict[str, Any]]] = defaultdict(list)
    for e in episodes(name):
        groups[(e["scenario"], e["framework"])].append(e)
    return groups


def _scenarios(name: str) -> list[str]:
    return list(dict.fromkeys(e["scenario"] for e in episodes(name)))


def _frameworks(name: str) -> list[str]:
    return list(dict.fromkeys(e["framework"] for e in episodes(name)))


def _cell(records: list[dict[str, Any]]):
    """The one cell of a scenario's records."""
    return next(iter(summarize(records).cells.values()))


def obstacles() -> str:
    """Per scenario and framework: success, completion, path, contacts, guard stops."""
    groups = _by_scenario("obstacles")
    rows = []
    for sc in _scenarios("obstacles"):
        for f in ("rlds-raw", "rlds", "mmrf"):
            rs = groups.get((sc, f))
            if not rs:
                continue
            c = _cell(rs)
            stops = sum(int(r.get("guard_stops") or 0) for r in rs)
            rows.append(
                [
                    sc,
                    label(f),
                    f"{c.successes}/{c.trials}",
                    mean_std(c),
                    c.path,
                    c.obstacle_contacts,
                    stops,
                ]
            )
    header = [
        "scenario",
        "framework",
        "success",
        "completion [s]",
        "path [rad]",
        "contacts",
        "guard stops",
    ]
    return table(header, rows)


def obstacles_ratios() -> str:
    """MMRF against RLDS and against RLDS-raw, per obstacle scenario."""
    groups = _by_scenario("obstacles")
    rows = []
    for sc in _scenarios("obstacles"):
        m, r, raw = (_cell(groups[(sc, f)]) for f in ("mmrf", "rlds", "rlds-raw"))
        rows.append(
            [
                sc,
                ratio(m.completion_mean, r.completion_mean),
                ratio(m.path_length, r.path_length),
                ratio(m.completion_mean, raw.completion_mean),
                ratio(m.path_length, raw.path_length),
            ]
        )
    header = [
        "scenario",
        "MMRF / RLDS completion",
        "MMRF / RLDS path",
        "MMRF / RLDS-raw completion",
        "MMRF / RLDS-raw path",
    ]
    return table(header, rows)


def obstacles_totals() -> str:
    """Success and contacts over the whole obstacle campaign."""
    es = episodes("obstacles")
    ok = sum(bool(e.get("success")) for e in es)
    contacts = sum(int(e.get("obstacle_contacts") or 0) for e in es)
    cross = [e for e in es if e["scenario"].startswith("cross_")]
    stops = [int(e.get("guard_stops") or 0) for e in cross]
    return (
        f"- Success: {ok} of {len(es)} episodes; robot-obstacle contacts: {contacts}.\n"
        f"- Guard stops on the crossing scenarios: {sum(stops)} in {len(cross)} episodes."
    )


def scale_runs() -> str:
    """The scale scenarios run with MMRF: success, completion, initial plan, real-time factor,
    planner cycle."""
    groups = _by_scenario("scale-runs")
    rows = []
    for sc in _scenarios("scale-runs"):
        rs = groups[(sc, "mmrf")]
        c = _cell(rs)
        plan = sum(float(r["initial_planning_time"] or 0) for r in rs) / len(rs)
        rtf = sum(
            float(r["completion_time"] or 0) / float(r["wall_time"]) for r in rs if r.get("success")
        ) / max(c.successes, 1)
        cycles = sum(float(r.get("planner_busy") or 0) for r in rs)
        n = sum(int(r.get("planner_cycles") or 0) for r in rs)
        rows.append(
            [
                sc,
                f"{c.successes}/{c.trials}",
                mean_std(c),
                f"{plan:.2f}",
                f"{rtf:.1f}",
                f"{1000 * cycles / n:.1f}" if n else "n/a",
            ]
        )
    header = [
        "scenario",
        "success",
        "completion [s]",
        "initial plan [s]",
        "real-time factor",
        "planner cycle [ms]",
    ]
    return table(header, rows)


def push() -> str:
    """RC, RLDS and MMRF on the push scenarios (model clock)."""
    groups = _by_scenario("push")
    rows = []
    for sc in _scenarios("push"):
        cs = {f: _cell(groups[(sc, f)]) for f in ("rc", "rlds", "mmrf") if (sc, f) in groups}
        row = [sc.replace("_", " ")]
        for f in ("rc", "rlds", "mmrf"):
            c = cs.get(f)
            row.append("" if c is None else f"{mean_std(c)} ({c.successes}/{c.trials})")
        m, r = cs.get("mmrf"), cs.get("rlds")
        row.append(ratio(m.completion_mean, r.completion_mean) if m and r else "n/a")
        rows.append(row)
    return table(["condition", "RC", "RLDS", "MMRF", "MMRF / RLDS"], rows)


def push_measured() -> str:
    """The push scenarios with the measured clock, against the model clock's."""
    model, measured = _by_scenario("push"), _by_scenario("push-measured")
    diffs, ok, n = [], 0, 0
    for (sc, f), rs in measured.items():
        c = _cell(rs)
        ok, n = ok + c.successes, n + c.trials
        base = _cell(model[(sc, f)])
        if c.completion_mean is not None and base.completion_mean is not None:
            diffs.append(abs(c.completion_mean - base.completion_mean))
    contacts = sum(int(e.get("obstacle_contacts") or 0) for e in episodes("push"))
    contacts += sum(int(e.get("obstacle_contacts") or 0) for e in episodes("push-measured"))
    return (
        f"- Measured clock: {ok} of {n} episodes reach the goal; every mean is within "
        f"{max(diffs):.1f} s of the model clock's.\n"
        f"- Robot-obstacle contacts in both campaigns: {contacts}."
    )


def camera() -> str:
    """RLDS and MMRF with the camera against the ground truth (model clock, same seeds)."""
    truth, cam = stored_summary("paper-model"), stored_summary("camera")
    rows = []
    for d in DOMAINS:
        for lv in LEVELS:
            cells = [
                truth.cell(d, "rlds", lv),
                cam.cell(f"camera_{d}", "rlds", lv),
                truth.cell(d, "mmrf", lv),
                cam.cell(f"camera_{d}", "mmrf", lv),
            ]
            rm, rc = cells[3], cells[1]
            rows.append(
                [
                    condition(d, lv),
                    *(mean_std(c) for c in cells),
                    ratio(rm.completion_mean, rc.completion_mean),
                ]
            )
    header = [
        "condition",
        "RLDS, truth",
        "RLDS, camera",
        "MMRF, truth",
        "MMRF, camera",
        "MMRF / RLDS, camera",
    ]
    ok = sum(c.successes for c in cam.cells.values())
    n = sum(c.trials for c in cam.cells.values())
    contacts = sum(c.obstacle_contacts for c in cam.cells.values())
    extra = [
        f"Camera campaign: {ok} of {n} episodes reach the goal "
        f"({', '.join(map(label, cam.frameworks))}), "
        f"with {contacts} contacts.",
        "",
        "The eager ablations with the camera:",
        "",
    ]
    eager = []
    for d in DOMAINS:
        for lv in ("heavy",):
            eager.append(
                [condition(d, lv)]
                + [
                    mean_std(cam.cell(f"camera_{d}", f, lv))
                    for f in ("rlds", "rlds-eager", "mmrf", "mmrf-eager")
                ]
            )
    return "\n".join(
        [
            table(header, rows),
            "",
            *extra,
            table(["condition", "RLDS", "`rlds-eager`", "MMRF", "`mmrf-eager`"], eager),
        ]
    )


def camera_misreads() -> str:
    """What the camera's misreads caused, per cell (sums over its trials)."""
    cam = stored_summary("camera", ("rlds", "mmrf"))
    header, rows = camera_rows([c for c in cam.ordered() if c.framework in ("rlds", "mmrf")])
    return table(header, rows)


def camera_measured() -> str:
    """The camera campaign with the measured clock, against the model clock's."""
    model, measured = stored_summary("camera"), stored_summary("camera-measured")
    diffs, ok, n = [], 0, 0
    for key, c in measured.cells.items():
        ok, n = ok + c.successes, n + c.trials
        base = model.cells.get(key)
        if base and c.completion_mean is not None and base.completion_mean is not None:
            diffs.append(abs(c.completion_mean - base.completion_mean))
    pose = [
        c.camera.error_mm
        for c in measured.cells.values()
        if c.camera and c.camera.error_mm is not None
    ]
    return (
        f"- Measured clock: {ok} of {n} episodes reach the goal; every mean is within "
        f"{max(diffs):.1f} s of the model clock's; median pose error per cell "
        f"{span(pose, 1, ' mm')}."
    )
