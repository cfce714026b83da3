"""Generated blocks of ``docs/results.md`` on the stress suite: its initial plans
(``bench_stress.py``) and its runs with RLDS and MMRF (``mmrf compare --suite stress``)."""

from __future__ import annotations

from collections.abc import Callable

from results_bench import _r
from results_format import mean_std, table
from results_more import _by_scenario, _cell, _scenarios


def stress_plans() -> str:
    """Per scene: plans found over the seeds, median plan time, the first failure."""
    r = _r("stress-plans")
    rows = [
        [s["scene"], f"{s['solved']}/{s['seeds']}", f"{s['median_s']:.2f}",
         s["failure"][:140].replace("|", "/") or "-"]
        for s in r["scenes"]
    ]
    lines = [table(["scene", "planned", "median plan [s]", "first failure"], rows), ""]
    lines.append(
        f"- In all: {r['solved']}/{r['plans']} planned "
        f"({100 * r['solved'] / r['plans']:.0f} %); plan time median {r['median_s']:.2f} s "
        f"(target <= 5 s), 95th percentile {r['p95_s']:.2f} s (target <= 20 s)."
    )
    return "\n".join(lines)


def stress_runs() -> str:
    """Per scene and framework: success and completion time (model clock)."""
    groups = _by_scenario("stress")
    frameworks = [f for f in ("rlds", "mmrf") if any(k[1] == f for k in groups)]
    rows = []
    for sc in _scenarios("stress"):
        row = [sc]
        for f in frameworks:
            c = _cell(groups[(sc, f)])
            row += [f"{c.successes}/{c.trials}", mean_std(c)]
        rows.append(row)
    header = ["scenario"]
    for f in frameworks:
        header += [f"{f}: success", "completion [s]"]
    totals = {f: sum(_cell(groups[(sc, f)]).successes for sc in _scenarios("stress"))
              for f in frameworks}
    trials = {f: sum(_cell(groups[(sc, f)]).trials for sc in _scenarios("stress"))
              for f in frameworks}
    lines = [table(header, rows), ""]
    lines += [f"- {f}: {totals[f]}/{trials[f]} runs reached the goal." for f in frameworks]
    return "\n".join(lines)


BLOCKS: dict[str, Callable[[], str]] = {
    "stress-plans": stress_plans,
    "stress-runs": stress_runs,
}
