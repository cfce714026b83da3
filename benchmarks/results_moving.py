"""Generated blocks of ``docs/results.md`` on the moving-obstacle suite (``mmrf compare
--suite moving``): per scenario and framework, success, completion, contacts, guard stops,
detours and retreats, the detours' decision times, and MMRF's completion against RLDS's."""

from __future__ import annotations

import statistics
from collections.abc import Callable

from results_format import label, mean_std, table
from results_more import _by_scenario, _cell, _frameworks, _scenarios
from results_sources import load

#: Frameworks in the order of the table, those the stored run has.
ORDER = ("rc", "rlds", "mmrf-timer", "mmrf-stop", "mmrf")


def _count(records: list[dict], key: str) -> int:
    return sum(int(r.get(key) or 0) for r in records)


def moving_runs() -> str:
    """Per scenario and framework: success, completion, contacts, guard stops, detours,
    retreats."""
    groups = _by_scenario("moving")
    frameworks = [f for f in ORDER if f in _frameworks("moving")]
    rows = []
    for sc in _scenarios("moving"):
        for f in frameworks:
            rs = groups.get((sc, f))
            if not rs:
                continue
            c = _cell(rs)
            rows.append([sc, label(f), f"{c.successes}/{c.trials}", mean_std(c), c.path,
                         c.obstacle_contacts, _count(rs, "guard_stops"),
                         _count(rs, "detours"), _count(rs, "retreats")])
    header = ["scenario", "framework", "success", "completion [s]", "path [rad]", "contacts",
              "guard stops", "detours", "retreats"]
    return table(header, rows)


def moving_ratios() -> str:
    """MMRF's mean completion over RLDS's, per scenario (target <= 0.85), and the totals."""
    groups = _by_scenario("moving")
    rows, worst = [], 0.0
    for sc in _scenarios("moving"):
        m, r = _cell(groups[(sc, "mmrf")]), _cell(groups[(sc, "rlds")])
        if m.completion_mean is None or r.completion_mean is None:
            rows.append([sc, "-", "-", "-"])
            continue
        q = m.completion_mean / r.completion_mean
        worst = max(worst, q)
        rows.append([sc, f"{m.completion_mean:.1f}", f"{r.completion_mean:.1f}", f"{q:.2f}"])
    lines = [table(["scenario", "mmrf [s]", "rlds [s]", "mmrf / rlds"], rows), ""]
    everything = [e for rs in groups.values() for e in rs]
    contacts = _count(everything, "obstacle_contacts")
    ok = sum(bool(e["success"]) for e in everything)
    lines.append(f"- {ok} of {len(everything)} episodes reached the goal; robot-obstacle "
                 f"contacts: {contacts}; the largest MMRF / RLDS ratio: {worst:.2f} "
                 "(target <= 0.85 on every scenario).")
    return "\n".join(lines)


def _decisions(records: list[dict]) -> list[float]:
    """The decision times [ms] of every detour of ``records``."""
    return [1e3 * float(t) for r in records for t in r.get("detour_decisions", ())]


def _detour_line(source: str) -> str:
    """The detours of a source's MMRF episodes: how many, decided how fast."""
    mmrf = [e for rs in _by_scenario(source).values() for e in rs if e["framework"] == "mmrf"]
    times = _decisions(mmrf)
    if not times:
        return "- MMRF took no detour."
    return (f"- MMRF took {len(times)} detours in {len(mmrf)} episodes, each decided in "
            f"{statistics.median(times):.0f} ms (median; largest {max(times):.0f} ms; target: "
            "a median of 50 ms).")


def moving_detours() -> str:
    """MMRF's detours on the moving suite and how fast they were decided."""
    return _detour_line("moving")


def moving_stress() -> str:
    """Per seeded scene and framework: success, completion, contacts, guard stops, detours,
    retreats; then the totals."""
    groups = _by_scenario("moving-stress")
    frameworks = [f for f in ORDER if f in _frameworks("moving-stress")]
    rows = []
    for sc in _scenarios("moving-stress"):
        cells = []
        for f in frameworks:
            rs = groups.get((sc, f), [])
            c = _cell(rs) if rs else None
            if c is None:
                cells.append("-")
                continue
            done = f"{c.completion_mean:.1f} s" if c.completion_mean is not None else "failed"
            cells.append(f"{done}, {c.obstacle_contacts} / {_count(rs, 'guard_stops')} / "
                         f"{_count(rs, 'detours')}")
        rows.append([sc, *cells])
    header = ["scene", *(f"{label(f)}: completion, contacts / stops / detours"
                         for f in frameworks)]
    lines = [table(header, rows), ""]
    for f in frameworks:
        rs = [e for (_, g), es in groups.items() if g == f for e in es]
        lines.append(f"- {label(f)}: {sum(bool(e['success']) for e in rs)} of {len(rs)} reached "
                     f"the goal; contacts {_count(rs, 'obstacle_contacts')}, guard stops "
                     f"{_count(rs, 'guard_stops')}, detours {_count(rs, 'detours')}.")
    lines.append(_detour_line("moving-stress"))
    return "\n".join(lines)


def detour_runs() -> str:
    """The runs of the detour figures: per scenario, RLDS's and MMRF's completion, guard
    stops, detours and contacts."""
    groups = _by_scenario("detour")
    rows = []
    for sc in _scenarios("detour"):
        for f in ("rlds", "mmrf"):
            rs = groups.get((sc, f), [])
            if rs:
                c = _cell(rs)
                rows.append([sc, label(f), mean_std(c), _count(rs, "guard_stops"),
                             _count(rs, "detours"), c.obstacle_contacts])
    return table(["scenario", "framework", "completion [s]", "guard stops", "detours",
                  "contacts"], rows)


def moving_resume() -> str:
    """How soon RLDS and MMRF move again once an obstacle has come to rest (target: MMRF no
    later than RLDS on every scenario)."""
    r = load("moving-resume")["results"]
    rows, later = [], []
    for row in r["scenarios"]:
        cells = [row["scenario"]]
        for fw in ("rlds", "mmrf"):
            d = row[fw]
            cells.append("-" if d["mean"] is None else f"{d['mean']:.2f} ({len(d['delays'])})")
        m, g = row["mmrf"]["mean"], row["rlds"]["mean"]
        if m is not None and g is not None and m > g + 1e-9:
            later.append(row["scenario"])
        rows.append(cells)
    header = ["scenario", "rlds: mean delay [s] (rests)", "mmrf: mean delay [s] (rests)"]
    verdict = ("MMRF starts no later than RLDS on every scenario" if not later
               else f"MMRF starts later than RLDS on {', '.join(later)}")  # fmt: skip
    return "\n".join([table(header, rows), "",
                      f"- Seeds 0-{r['seeds'] - 1}, model clock: {verdict}."])  # fmt: skip


def moving_bound() -> str:
    """The best MMRF / RLDS ratio any framework could reach per scenario: the task's time with
    the people gone over RLDS's with them."""
    r = load("moving-bound")["results"]
    rows, out = [], []
    for row in r["scenarios"]:
        floor = min(row["rlds_unobstructed"], row["mmrf_unobstructed"])
        won = "-" if row["won_back"] is None else f"{row['won_back']:.0%}"
        rows.append([row["scenario"], f"{floor:.2f}", f"{row['rlds']:.2f}", f"{row['mmrf']:.2f}",
                     f"{row['bound']:.2f}", f"{row['ratio']:.2f}", won])
        if row["bound"] > r["target"]:
            out.append(row["scenario"])
    header = ["scenario", "no people [s]", "rlds [s]", "mmrf [s]", "best ratio", "mmrf / rlds",
              "delay won back"]
    verdict = (f"no framework can reach {r['target']} on {', '.join(out)}: the people cost RLDS "
               f"less than {1 - r['target']:.0%} of the task there" if out
               else f"every scenario leaves room for {r['target']}")  # fmt: skip
    return "\n".join([table(header, rows), "",
                      f"- Seeds 0-{r['seeds'] - 1}, model clock: {verdict}."])  # fmt: skip


BLOCKS: dict[str, Callable[[], str]] = {
    "moving-runs": moving_runs,
    "moving-ratios": moving_ratios,
    "moving-detours": moving_detours,
    "moving-stress": moving_stress,
    "detour": detour_runs,
    "moving-resume": moving_resume,
    "moving-bound": moving_bound,
}
