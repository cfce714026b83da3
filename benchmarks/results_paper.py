"""Generated blocks of ``docs/results.md``: the paper's experiment (Table I, the cells behind
it, the ratios, the executed paths, Fig. 7, the ablations and the paper's computer)."""

from __future__ import annotations

from results_format import (
    DOMAINS,
    LEVELS,
    condition,
    label,
    mean_std,
    ratio,
    span,
    success_total,
    successes,
    summary,
    table,
)
from results_sources import ABLATIONS, SOURCES, load

from mmrf_cli.experiments.results_table import PAPER_TABLE_I, detail_rows, paper_ratio

PAPER = ("rc", "rlds", "mmrf")


def machine() -> str:
    """Where and with what the campaigns ran (the paper campaign's record of its machine)."""
    m = load("paper-measured")["machine"]
    p = m["packages"]
    return (
        f"- Machine: {m['cores']} cores of {m['cpu']}, {m['platform']}, Python {m['python']}, "
        f"pybullet {p['pybullet']}, ompl {p['ompl']}, up-fast-downward {p['up-fast-downward']}, "
        f"numpy {p['numpy']}."
    )


def campaigns() -> str:
    """Every stored measurement: its command, when it ran and how long it took."""
    rows = []
    for s in SOURCES.values():
        if s.kind == "static":
            data = load(s.name)
            rows.append([f"`{s.name}`", data["how"], data["date"], "-"])
            continue
        data = load(s.name)
        size = f"{len(data['episodes'])} episodes, " if s.kind == "compare" else ""
        rows.append(
            [f"`{s.name}`", f"`{s.command}`", data["date"], f"{size}{data['wall_time']:.0f} s"]
        )
    return table(["result", "command", "measured", "wall time"], rows)


def table_i() -> str:
    """Table I, here (measured clock) beside the paper's."""
    s = summary("paper-measured", PAPER)
    header = ["domain", "framework"]
    for lv in LEVELS:
        header += [f"{lv} (here)", f"{lv} (paper)"]
    rows = []
    for d in DOMAINS:
        for f in PAPER:
            row = [d, label(f)]
            for lv in LEVELS:
                theirs = PAPER_TABLE_I.get((d, f, lv))
                row += [
                    mean_std(s.cell(d, f, lv)),
                    "n/a" if theirs is None else f"{theirs[0]:.1f} ± {theirs[1]:.1f}",
                ]
            rows.append(row)
    lines = [table(header, rows), ""]
    lines += [f"- Success, {label(f)}: {successes(s, f)}." for f in PAPER]
    return "\n".join(lines)


def cells() -> str:
    """The means behind each cell of Table I."""
    s = summary("paper-measured", PAPER)
    return table(*detail_rows(s))


def ratios() -> str:
    """MMRF / RLDS completion per condition: measured clock, model clock, the paper."""
    measured = summary("paper-measured", PAPER)
    model = summary("paper-model")
    rows = []
    for d in DOMAINS:
        for lv in LEVELS:
            here = measured.ratio(d, lv)
            rows.append(
                [
                    condition(d, lv),
                    f"{here:.2f}" if here is not None else "n/a",
                    f"{model.ratio(d, lv):.2f}" if model.ratio(d, lv) is not None else "n/a",
                    f"{paper_ratio(d, lv):.2f}",
                ]
            )
    return table(["condition", "here, measured clock", "here, model clock", "paper"], rows)


def paths() -> str:
    """The executed path of MMRF and RLDS without interference and under heavy interference."""
    none = summary("none")
    heavy = summary("paper-measured", PAPER)
    rows = []
    for s, lv in ((none, "none"), (heavy, "heavy")):
        for d in DOMAINS:
            m, r = s.cell(d, "mmrf", lv), s.cell(d, "rlds", lv)
            if m is None or r is None:
                continue
            rows.append(
                [
                    condition(d, lv),
                    f"{m.path_length:.2f}",
                    f"{r.path_length:.2f}",
                    f"{m.ee_path_length:.2f}",
                    f"{r.ee_path_length:.2f}",
                ]
            )
    return table(["condition", "MMRF [rad]", "RLDS [rad]", "MMRF [m]", "RLDS [m]"], rows)


def fig7() -> str:
    """The two runs each figure shows, in numbers."""
    s = summary("fig7")
    lines = []
    for d in s.domains:
        m, r = s.cell(d, "mmrf", "heavy"), s.cell(d, "rlds", "heavy")
        if m is None or r is None:
            continue
        lines.append(
            f"- {condition(d, 'heavy')} (seed {min(e['seed'] for e in load('fig7')['episodes'])}): "
            f"MMRF ends at {m.completion_mean:.1f} s, RLDS at {r.completion_mean:.1f} s; the grasp "
            f"point travels {m.ee_path_length:.2f} m against {r.ee_path_length:.2f} m, the joints "
            f"{m.path_length:.2f} rad against {r.path_length:.2f} rad; "
            f"{m.subtasks_executed:.0f} subtasks against {r.subtasks_executed:.0f}."
        )
    return "\n".join(lines)


def findings() -> str:
    """What the paper campaign shows, condition by condition, in numbers."""
    s = summary("paper-measured", PAPER)
    lines = []
    for d in DOMAINS:
        m, r = s.cell(d, "mmrf", "heavy"), s.cell(d, "rlds", "heavy")
        lines.append(
            f"- {condition(d, 'heavy')}: MMRF / RLDS {ratio(m.completion_mean, r.completion_mean)} "
            f"(paper {paper_ratio(d, 'heavy'):.2f}); subtasks executed {m.subtasks_executed:.1f} "
            f"against {r.subtasks_executed:.1f}; pause {m.planning_pause:.2f} s against "
            f"{r.planning_pause:.2f} s."
        )
    slight_middle = [s.ratio(d, lv) for d in DOMAINS for lv in ("slight", "middle")]
    lines.append(
        f"- Slight and middle: MMRF / RLDS {span(x for x in slight_middle if x is not None)} "
        f"(paper {span(paper_ratio(d, lv) for d in DOMAINS for lv in ('slight', 'middle'))})."
    )
    pauses = [s.cell(d, f, lv).planning_pause for d in DOMAINS for lv in LEVELS for f in ("rlds",)]
    mm = [s.cell(d, "mmrf", lv).planning_pause for d in DOMAINS for lv in LEVELS]
    lines.append(
        f"- Planning pause over a run: RLDS {span(pauses, unit=' s')}, MMRF {span(mm, unit=' s')}."
    )
    spread = [
        c.completion_std
        for c in s.cells.values()
        if c.completion_std is not None and c.framework != "rc"
    ]
    lines.append(f"- Standard deviations of RLDS and MMRF cells: {span(spread, 1, ' s')}.")
    rc = [s.cell(d, "rc", "slight") for d in DOMAINS]
    rl = [s.cell(d, "rlds", "slight") for d in DOMAINS]
    lines.append(
        "- RC under slight: "
        + "; ".join(
            f"{d} {a.completion_mean:.1f} s against RLDS {b.completion_mean:.1f} s, "
            f"{a.subtasks_executed:.0f} subtasks against {b.subtasks_executed:.0f}"
            for d, a, b in zip(DOMAINS, rc, rl, strict=True)
        )
        + "."
    )
    ok, n = success_total(s, ("rlds", "mmrf"))
    lines.append(f"- RLDS and MMRF reach the goal in {ok} of {n} episodes.")
    return "\n".join(lines)


def _ablation_table(name: str) -> str:
    s = summary(name, ABLATIONS)
    header = ["framework", *(condition(d, lv) for d in DOMAINS for lv in LEVELS)]
    rows = []
    for f in s.frameworks:
        row = [label(f)]
        for d in DOMAINS:
            for lv in LEVELS:
                c = s.cell(d, f, lv)
                fails = (
                    "" if c is None or c.successes == c.trials else f" ({c.successes}/{c.trials})"
                )
                row.append(mean_std(c) + fails)
        rows.append(row)
    return table(header, rows)


def ablations() -> str:
    """Every ablation at compute scale 1 (model clock)."""
    return _ablation_table("ablations")


def ablations_30() -> str:
    """Every ablation at compute scale 30 (model clock)."""
    return _ablation_table("ablations-30")


def attribution() -> str:
    """Which mechanism gives which gain: RLDS -> RLDS keeping the solver's motions -> MMRF."""
    rows = []
    for name, scale in (("ablations", "1"), ("ablations-30", "30")):
        s = summary(name)
        for d in DOMAINS:
            for lv in LEVELS:
                r, k, m = (s.cell(d, f, lv) for f in ("rlds", "rlds-keep", "mmrf"))
                if None in (r, k, m) or None in (
                    r.completion_mean,
                    k.completion_mean,
                    m.completion_mean,
                ):
                    continue
                rows.append(
                    [
                        scale,
                        condition(d, lv),
                        f"{r.completion_mean:.2f}",
                        f"{k.completion_mean:.2f}",
                        f"{m.completion_mean:.2f}",
                        f"{r.completion_mean - k.completion_mean:+.2f}",
                        f"{k.completion_mean - m.completion_mean:+.2f}",
                    ]
                )
    header = [
        "scale",
        "condition",
        "RLDS [s]",
        "`rlds-keep` [s]",
        "MMRF [s]",
        "gain of keeping [s]",
        "gain of look-ahead [s]",
    ]
    return table(header, rows)


def scale_2() -> str:
    """Table I's RLDS and MMRF cells at compute scale 1 and at the paper's R = 2."""
    one, two = summary("paper-measured", PAPER), summary("scale-2", PAPER)
    rows = []
    for d in DOMAINS:
        for lv in LEVELS:
            r1, m1 = one.cell(d, "rlds", lv), one.cell(d, "mmrf", lv)
            r2, m2 = two.cell(d, "rlds", lv), two.cell(d, "mmrf", lv)
            rows.append(
                [
                    condition(d, lv),
                    mean_std(r1),
                    mean_std(m1),
                    ratio(m1.completion_mean, r1.completion_mean),
                    mean_std(r2),
                    mean_std(m2),
                    ratio(m2.completion_mean, r2.completion_mean),
                    f"{paper_ratio(d, lv):.2f}",
                ]
            )
    header = [
        "condition",
        "RLDS, scale 1",
        "MMRF, scale 1",
        "ratio",
        "RLDS, scale 2",
        "MMRF, scale 2",
        "ratio",
        "paper",
    ]
    pauses = [two.cell(d, "rlds", lv).planning_pause for d in DOMAINS for lv in LEVELS]
    lines = [table(header, rows), ""]
    lines.append(
        f"Success at scale 2: {'; '.join(f'{label(f)} {successes(two, f)}' for f in PAPER)}."
    )
    lines.append(f"An RLDS run pauses {span(pauses, unit=' s')} in all at scale 2.")
    return "\n".join(lines)
