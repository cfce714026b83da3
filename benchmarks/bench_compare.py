"""The paper's comparison (Table I): wall time of the whole campaign, MMRF / RLDS completion-time
ratio per condition beside the paper's, and the executed path length of MMRF against RLDS.

Run: python benchmarks/bench_compare.py [--trials 5] [--jobs 2] [--clock measured|model]
     [--compute-scale 1] [--frameworks rc,rlds,mmrf] [--out DIR] [--json FILE]
Target: the default campaign (90 episodes) in under 10 minutes wall with --jobs 2.
A fresh temporary folder is used unless --out names one (then finished episodes are reused and
the wall time no longer measures the campaign).
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path
from typing import Any

from bench_json import add_json_option, write_json

from mmrf_cli.experiments.campaign import Campaign, run_campaign
from mmrf_cli.experiments.results_table import Summary, paper_ratio, summarize
from mmrf_cli.experiments.suites import paper_scenarios

TARGET = 600.0  # [s]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=5)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--clock", choices=("measured", "model"), default=None)
    parser.add_argument("--compute-scale", type=float, default=None)
    parser.add_argument("--frameworks", default="rc,rlds,mmrf")
    parser.add_argument("--out", type=Path, default=None)
    add_json_option(parser)
    args = parser.parse_args()
    started = time.perf_counter()
    frameworks = tuple(args.frameworks.split(","))
    campaign = Campaign(frameworks, paper_scenarios(), args.trials, args.clock, args.compute_scale)
    with tempfile.TemporaryDirectory() as tmp:
        out = args.out or Path(tmp)
        done = run_campaign(campaign, out, jobs=args.jobs)
    s = summarize(done.records, frameworks)
    clock = args.clock or "each scenario's"
    scale = args.compute_scale or "each scenario's"
    print(
        f"{len(done.records)} episodes ({done.ran} run, {done.reused} reused), jobs {args.jobs}, "
        f"clock {clock}, compute scale {scale}"
    )
    verdict = "met" if done.wall_time < TARGET else "MISSED"
    print(f"wall time {done.wall_time:.0f} s (target < {TARGET:.0f} s: {verdict})")
    conditions = ratio_table(s) if "mmrf" in frameworks and "rlds" in frameworks else []
    results = {
        "trials": args.trials,
        "jobs": args.jobs,
        "clock": args.clock,
        "compute_scale": args.compute_scale,
        "frameworks": list(frameworks),
        "episodes": len(done.records),
        "ran": done.ran,
        "reused": done.reused,
        "wall_s": done.wall_time,
        "target_wall_s": TARGET,
        "met": done.wall_time < TARGET,
        "conditions": conditions,
        "summary": s.to_dict(),
    }
    write_json(args.json, results, started)


def ratio_table(s: Summary) -> list[dict[str, Any]]:
    """Prints the MMRF / RLDS table; its rows."""
    print(
        f"\n{'condition':<18}{'MMRF s':>9}{'RLDS s':>9}{'ratio':>7}{'paper':>7}"
        f"{'MMRF rad':>10}{'RLDS rad':>10}{'MMRF m':>8}{'RLDS m':>8}"
    )
    rows: list[dict[str, Any]] = []
    for domain, level in s.compared():
        m, r = s.cell(domain, "mmrf", level), s.cell(domain, "rlds", level)
        assert m is not None and r is not None
        ratio = s.ratio(domain, level)
        theirs = paper_ratio(domain, level)
        name = f"{domain} {level}"
        print(
            f"{name:<18}{_num(m.completion_mean):>9}{_num(r.completion_mean):>9}"
            f"{_num(ratio, 2):>7}{_num(theirs, 2):>7}"
            f"{m.path_length:>10.2f}{r.path_length:>10.2f}"
            f"{m.ee_path_length:>8.2f}{r.ee_path_length:>8.2f}"
        )
        rows.append(
            {
                "domain": domain,
                "level": level,
                "mmrf_completion_mean_s": m.completion_mean,
                "rlds_completion_mean_s": r.completion_mean,
                "ratio": ratio,
                "paper_ratio": theirs,
                "mmrf_path_rad": m.path_length,
                "rlds_path_rad": r.path_length,
                "mmrf_ee_path_m": m.ee_path_length,
                "rlds_ee_path_m": r.ee_path_length,
            }
        )
    return rows


def _num(x: float | None, digits: int = 1) -> str:
    return "n/a" if x is None else f"{x:.{digits}f}"


if __name__ == "__main__":
    main()
