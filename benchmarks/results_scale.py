"""Generated blocks of ``docs/results.md`` on scale, from stored benchmark results: initial
plans, the loop's components at 16 blocks, the State Evaluator, the Subtask Scheduler, and
PDDLStream (the one static source)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from results_bench import _met, _opt, _r
from results_format import span, table
from results_sources import load


def _plans() -> dict[tuple[str, int], dict[str, Any]]:
    return {(p["kind"], p["blocks"]): p for p in _r("scale-plans")["problems"]}


def scale_plans() -> str:
    r = _r("scale-plans")
    plans = _plans()
    sizes = sorted({n for kind, n in plans if kind != "paper"})

    def cells(kind: str, n: int) -> list[str]:
        p = plans.get((kind, n))
        if p is None:
            return ["", "", ""]
        return [f"{p['plan_s']:.3f}", f"{p['search_s']:.3f}", f"{p['length']} ({p['shortest']})"]

    rows = [[n, *cells("tower", n), *cells("rearrange", n)] for n in sizes]
    header = [
        "N",
        "tower: plan [s]",
        "search [s]",
        "length (shortest)",
        "rearrange: plan [s]",
        "search [s]",
        "length (shortest)",
    ]
    paper = plans.get(("paper", 4))
    lines = [table(header, rows), ""]
    if paper:
        lines.append(
            f"- The paper's stack: {paper['plan_s']:.3f} s, of which the symbolic search "
            f"{paper['search_s']:.3f} s."
        )
    lines.append(f"- Plan time grows as N^{_opt(r['tower_exponent'])} over the towers.")
    lines += [
        f"- Target: {t['name']} <= {t['target']:g}: {_opt(t['value'], 3)} ({_met(t['met'])})."
        for t in r["targets"]
    ]
    return "\n".join(lines)


def scale_loop() -> str:
    r = _r("scale-loop")
    rows = [
        [
            c["component"],
            c["calls"],
            f"{c['median_ms']:.1f} ms",
            f"{c['mean_ms']:.1f} ms",
            f"{c['max_ms']:.0f} ms",
        ]
        for c in r["components"]
    ]
    ok = sum(e["success"] for e in r["episodes"])
    return "\n".join(
        [
            table(["component", "calls", "median", "mean", "max"], rows),
            "",
            f"- {ok} of {len(r['episodes'])} episodes reached the goal, at "
            f"{span((e['completion_s'] for e in r['episodes'] if e['success']), 1, ' s')} "
            "simulated, "
            f"in {span((e['wall_s'] for e in r['episodes']), 1, ' s')} of wall time.",
            f"- {r['refines_searched']} of the {r['refines']} refines searched; "
            f"{r['refines_at_node_limit']} hit the node limit.",
        ]
    )


def state_evaluator() -> str:
    r = _r("state-evaluator")
    rows = [[s["blocks"], f"{s['median_ms']:.3f}", s["facts"]] for s in r["sizes"]]
    return "\n".join(
        [
            table(["blocks", "evaluate, median [ms]", "facts"], rows),
            "",
            f"Growth exponent {r['growth_exponent']:.2f} "
            f"(target <= {r['growth_exponent_target']:g}); "
            f"{r['at_20_ms']:.3f} ms at 20 blocks (target <= {r['at_20_target_ms']:g} ms).",
        ]
    )


def scheduler() -> str:
    r = _r("scheduler")
    rows = [
        [
            c["scheduler"],
            c["subtasks"],
            c["state"],
            f"{c['median_ms']:.2f}",
            "none" if c["plan_length"] is None else c["plan_length"],
            "-" if c["valid"] is None else ("yes" if c["valid"] else "no"),
            c["nodes"],
            "yes" if c["fallback"] else "no",
        ]
        for c in r["cases"]
    ]
    header = [
        "scheduler",
        "subtasks",
        "state",
        "refine, median [ms]",
        "plan",
        "valid",
        "nodes",
        "fallback",
    ]
    return "\n".join(
        [
            table(header, rows),
            "",
            f"Node limit {r['max_nodes']}. Algorithm 1 at 100 subtasks: {r['paper_100_ms']:.2f} ms "
            f"(target <= {r['paper_100_target_ms']:g} ms).",
        ]
    )


def pddlstream() -> str:
    data = load("pddlstream")
    plans = _plans()
    header = [
        "N",
        *(f"PDDLStream {c}" for c in data["columns"]),
        "mmrf tower / rearrange (initial plan)",
    ]
    rows = []
    for row in data["rows"]:
        cells = []
        for t, solved in zip(row["times_s"], row["solved"], strict=True):
            if solved is None:
                cells.append("-")
            elif solved == 0:
                cells.append(f"none in {data['limit_s']} s")
            else:
                part = "" if solved == data["seeds"] else f" ({solved} of {data['seeds']})"
                cells.append(f"{t:g} s{part}")
        ours = [plans.get((kind, row["n"])) for kind in ("tower", "rearrange")]
        mine = " / ".join("-" if p is None else f"{p['plan_s']:.2f}" for p in ours) + " s"
        rows.append([row["n"], *cells, mine])
    return table(header, rows)


BLOCKS: dict[str, Callable[[], str]] = {
    "scale-plans": scale_plans,
    "scale-loop": scale_loop,
    "state-evaluator": state_evaluator,
    "scheduler": scheduler,
    "pddlstream": pddlstream,
}
