"""Generated blocks of ``docs/results.md`` from stored benchmark results (``--json`` of the
scripts in ``benchmarks/``), and the one static source."""

from __future__ import annotations

import statistics
from collections.abc import Callable
from typing import Any

from results_format import label, span, table
from results_sources import load


def _r(name: str) -> dict[str, Any]:
    return load(name)["results"]


def _met(ok: bool | None) -> str:
    return "n/a" if ok is None else ("yes" if ok else "no")


def _opt(x: float | None, digits: int = 2, unit: str = "") -> str:
    return "n/a" if x is None else f"{x:.{digits}f}{unit}"


def paper_planner() -> str:
    r = _r("paper-planner")
    rows = [
        [
            g["scene"],
            g["group"],
            g["queries"],
            f"{g['ours_median_ms']:.1f}",
            f"{g['paper_median_ms']:.1f}",
            f"{g['ratio']:.1f}",
        ]
        for g in r["groups"]
    ]
    header = ["scene", "group", "queries", "ours, median [ms]", "paper's, median [ms]", "ratio"]
    return "\n".join(
        [
            table(header, rows),
            "",
            f"Over all {r['queries']} queries the medians are "
            f"{r['paper_median_ms']:.1f} ms against "
            f"{r['ours_median_ms']:.1f} ms: **R = {r['r']:.1f}**, rounded to the compute scale "
            f"{r['compute_scale']} used below.",
        ]
    )


def beside() -> str:
    r = _r("beside")
    base, other = r["base"], r["other"]
    groups: dict[tuple[str, float], list[dict[str, Any]]] = {}
    for c in r["cells"]:
        groups.setdefault((c["clock"], c["scale"]), []).append(c)
    rows = []
    for (clock, scale), cells in groups.items():
        ratios = [c["completion_ratio"] for c in cells if c["completion_ratio"] is not None]
        rows.append(
            [
                clock,
                f"{scale:g}",
                f"{sum(c['met'] for c in cells)} of {len(cells)}",
                span(ratios),
                f"{sum(c['base_pause_s'] for c in cells):.1f}",
                f"{sum(c['other_pause_s'] for c in cells):.1f}",
            ]
        )
    header = [
        "clock",
        "scale",
        "cells at target",
        f"{label(other)} / {label(base)} completion",
        f"{label(base)} pause, all cells [s]",
        f"{label(other)} pause, all cells [s]",
    ]
    missed = [
        [
            c["clock"],
            f"{c['scale']:g}",
            c["scenario"],
            _opt(c["completion_ratio"]),
            f"{c['other_pause_s']:.2f}",
            f"{c['base_pause_s']:.2f}",
        ]
        for c in r["cells"]
        if not c["met"]
    ]
    lines = [
        table(header, rows),
        "",
        f"{r['cells_total'] - r['cells_missed']} of the {r['cells_total']} cells meet the "
        f"target; {r['episodes']} episodes in {r['episodes_wall_s']:.0f} s. "
        f"`mmrf run` at scale 1 runs {_opt(r['real_time_factor_median'], 1)} times faster than "
        f"real time (median over the scenarios, model clock; target "
        f"{r['real_time_factor_target']:g}).",
    ]
    if missed:
        lines += [
            "",
            "The cells that miss it:",
            "",
            table(
                [
                    "clock",
                    "scale",
                    "scenario",
                    "completion ratio",
                    f"{label(other)} pause [s]",
                    f"{label(base)} pause [s]",
                ],
                missed,
            ),
        ]
    return "\n".join(lines)


def noise() -> str:
    r = _r("noise")
    rows = [
        [
            x["condition"],
            x["seed"],
            _opt(x["completion_s"], 1),
            f"{x['pause_s']:.2f}",
            x["searches"],
            x["targets"],
            x["rechecks"],
            x["kept"],
        ]
        for x in r["runs"]
    ]
    header = [
        "condition",
        "seed",
        "completion [s]",
        "pause [s]",
        "searches",
        "targets",
        "rechecks",
        "kept",
    ]
    return "\n".join(
        [
            table(header, rows),
            "",
            f"Median completion {r['median_completion_noise_s']:.1f} s with noise against "
            f"{r['median_completion_quiet_s']:.1f} s without: **{r['ratio']:.2f}** (target "
            f"<= {r['target_ratio']:g}; {'met' if r['met'] else 'missed'}).",
        ]
    )


def workers() -> str:
    r = _r("workers")
    rows = [
        [
            m["mode"],
            m["workers"],
            f"{m['median_ms']:.1f}",
            f"{m['rate_hz']:.0f}",
            m["searches"],
            m["rechecks"],
            m["kept"],
        ]
        for m in r["modes"]
    ]
    header = ["mode", "workers", "cycle, median [ms]", "rate [Hz]", "searches", "rechecks", "kept"]
    targets = [
        f"{t['name']}: {_opt(t['value'])} (target {t['target']:g}, {_met(t['met'])})"
        for t in r["targets"]
    ]
    return "\n".join([table(header, rows), "", *(f"- {t}" for t in targets)])


def _rtf(name: str) -> str:
    r = _r(name)
    rows = [
        [
            s["scenario"],
            f"{s['successes']}/{s['episodes']}",
            _opt(s["sim_median_s"], 1),
            f"{s['wall_median_s']:.1f}",
            _opt(s["real_time_factor_median"], 1),
        ]
        for s in r["scenarios"]
    ]
    header = [
        "scenario",
        "success",
        "completion, median [s]",
        "wall, median [s]",
        "real-time factor, median",
    ]
    factors = [s["real_time_factor_median"] for s in r["scenarios"]]
    return "\n".join(
        [
            table(header, rows),
            "",
            f"Median over the scenarios: {statistics.median(factors):.1f}x; "
            f"{r['below_target']} scenario(s) below the target of {r['target']:g}x.",
        ]
    )


def paper_rtf() -> str:
    return _rtf("paper-rtf")


def obstacles_rtf() -> str:
    return _rtf("obstacles-rtf")


def scale_rtf() -> str:
    return _rtf("scale-rtf")


def camera_rtf() -> str:
    return _rtf("camera-rtf")


def wall_motion() -> str:
    r = _r("wall-motion")
    return "\n".join(
        [
            f"- Solved {r['solved']} of {r['seeds']} seeds: median {r['median_ms']:.1f} ms (95th "
            f"percentile {r['p95_ms']:.1f} ms), including the shortcut.",
            f"- Median path {r['median_length_rad']:.2f} rad (raw RRT-Connect "
            f"{r['median_raw_length_rad']:.2f} rad); from {r['min_length_rad']:.2f} to "
            f"{r['max_length_rad']:.2f} rad; {r['touching']} path(s) touch anything when "
            "re-checked "
            f"every {r['fine_rad']:g} rad.",
            f"- The shortest of {r['star_seeds']} RRT* runs of {r['star_budget_s']:g} s: "
            f"{_opt(r['rrtstar_shortest_rad'])} rad; median shortened path over it: "
            f"{_opt(r['ratio_to_rrtstar'])}.",
        ]
    )


def backends() -> str:
    r = _r("backends")
    rows = [
        [f"`--backend {b['backend']}`", b["episodes"], f"{b['wall_s']:.1f} s"]
        for b in r["backends"]
    ]
    return "\n".join(
        [
            table(["back-end", "episodes", "wall time"], rows),
            "",
            f"Ray takes {r['ratio']:.2f} times local's time (target {r['target_ratio']:g}), an "
            f"overhead of {r['overhead_ms_per_episode']:.0f} ms per episode, Ray's start-up "
            "included.",
        ]
    )


def camera_pose() -> str:
    r = _r("camera-pose")
    return "\n".join(
        [
            f"- {r['blocks_seen']} of {r['blocks_shown']} blocks seen; median position error "
            f"{r['position_error_median_mm']:.2f} mm (90th percentile "
            f"{r['position_error_p90_mm']:.2f} "
            f"mm), yaw {r['yaw_error_median_deg']:.2f} degrees.",
            f"- A whole-image frame takes {r['frame_whole_median_ms']:.0f} ms; a frame looking in "
            "the "
            f"windows {r['frame_windows_median_ms']:.1f} ms "
            f"({100 * r['frame_windows_pixel_share']:.0f} % of the pixels).",
            f"- At {r['camera']['rate_hz']:g} Hz the camera costs "
            f"{r['camera_wall_s_per_sim_s']:.2f} s "
            f"of wall time per simulated second, the physics alone "
            f"{r['physics_wall_s_per_sim_s']:.3f} s.",
        ]
    )


def marker_pixels() -> str:
    r = _r("marker-pixels")
    rows = [[f"{b['from_px']:.0f}-{b['to_px']:.0f}" if b["to_px"] is not None
             else f"{b['from_px']:.0f} and more", b["markers"], f"{100 * b['rate']:.0f} %"]
            for b in r["bins"]]  # fmt: skip
    seen = sum(b["markers"] for b in r["bins"])
    return "\n".join([
        table(["apparent marker side [px]", "markers", "detected"], rows),
        "",
        f"- {seen} markers wholly in the image, of {r['views']} random cameras (seed "
        f"{r['seed']}); detected in at least {100 * r['min_detection']:.0f} % of the frames from "
        f"{r['threshold_px']:g} px on. `mmrf validate` warns below {r['validator_px']:g} px.",
    ])


def look_again() -> str:
    r = _r("look-again")
    lines = []
    for fw, runs in r["runs"].items():
        ok = sum(x["success"] for x in runs)
        worst = max(x["failed_picks"] for x in runs)
        found = sorted(cm for x in runs for cm in x["found_cm"])
        where = f"{found[len(found) // 2]:.1f} cm (median)" if found else "-"
        lines.append(f"- {label(fw)}: {ok} of {len(runs)} runs reach the goal, at most {worst} "
                     f"failed pick{'s' if worst != 1 else ''} in a run (target: 1); "
                     f"{sum(x['looks'] for x in runs)} looks again, each finding blue away from "
                     f"its stale estimate by {where}.")  # fmt: skip
    return "\n".join(lines)


def clock() -> str:
    r = _r("clock")
    rows = [
        [k["kind"], k["units"], _opt(k["measured_ms"], 3), f"{k['model_ms']:.3f}", _opt(k["ratio"])]
        for k in r["kinds"]
    ]
    sched = r["scheduler"]
    rows += [
        [f"{p['price']} (scheduler, {p['how']})", "", _opt(p["measured_ms"], 3),
         f"{p['model_ms']:.3f}", _opt(p["ratio"])]
        for p in sched["prices"]
    ]  # fmt: skip
    header = ["kind", "units", "measured [ms]", "model [ms]", "model / measured"]
    return "\n".join(
        [
            table(header, rows),
            "",
            f"- Subtask Scheduler: {sched['refines']} refines, {sched['recalled']} of them the "
            f"last answer again; {sched['searched']} searched ({sched['nodes']} nodes); mean "
            f"{sched['mean_ms']:.2f} ms, max {sched['max_ms']:.1f} ms per refine.",
            f"- Largest deviation of a price: {100 * r['worst_deviation']:.0f} % (target <= "
            f"{100 * r['target_deviation']:.0f} %), over {r['episodes']} episodes.",
        ]
    )


def replay() -> str:
    r = _r("replay")
    m, t = r["median"], r["targets"]
    lines = [f"- {r['scenario']}, model clock, {r['runs']} runs (medians): unrecorded "
             f"{m['plain']:.2f} s of wall time, {int(m['samples'])} samples."]  # fmt: skip
    for kind, f in r["formats"].items():
        lines.append(f"- {kind}: {f['ratio']:.2f}x the wall time (target <= {t['ratio']}, "
                     f"{_met(f['ratio'] <= t['ratio'])}), {f['mb']:.1f} MB (target <= "
                     f"{t['mb']:g}, {_met(f['mb'] <= t['mb'])}).")  # fmt: skip
    return "\n".join(lines)


BLOCKS: dict[str, Callable[[], str]] = {
    "replay": replay,
    "paper-planner": paper_planner,
    "beside": beside,
    "noise": noise,
    "clock": clock,
    "workers": workers,
    "paper-rtf": paper_rtf,
    "obstacles-rtf": obstacles_rtf,
    "wall-motion": wall_motion,
    "scale-rtf": scale_rtf,
    "backends": backends,
    "camera-pose": camera_pose,
    "camera-rtf": camera_rtf,
    "marker-pixels": marker_pixels,
    "look-again": look_again,
}
