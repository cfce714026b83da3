"""Generated blocks of ``docs/motion.md``: MotionBenchMaker and the sphere model's check,
from stored benchmark results."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from results_format import table
from results_sources import load

from mmrf_cli.motion.planners import PLANNERS


def _r(name: str) -> dict[str, Any]:
    return load(name)["results"]


def _ms(v: float | None, digits: int = 1) -> str:
    return "-" if v is None else f"{v:.{digits}f}"


def _mbm_rows(r: dict[str, Any]) -> list[list[object]]:
    rows = []
    for name, s in [*r["scenes"].items(), ("all", r["total"])]:
        rows.append([
            name if name != "all" else "**all**", s["problems"], s["valid"],
            f"{s['solved']} ({100 * s['solved'] / max(1, s['valid']):.0f} %)",
            _ms(s["median_ms"], 2), _ms(s["p95_ms"]), _ms(s["median_length"], 2),
        ])
    return rows


def mbm(name: str = "mbm") -> str:
    r = _r(name)
    header = ["scene", "problems", "valid", "solved", "median [ms]", "p95 [ms]",
              "median length [rad]"]
    return "\n".join([
        table(header, _mbm_rows(r)),
        "",
        f"Planner `{r['planner']}`, budget {r['budget']:g} s, seed {r['seed']}, "
        f"{'the sphere model first' if r['spheres'] else 'exact checks only'}; time is "
        "planning plus shortening, an unsolved problem counted at the time it took"
        + (f"; per problem the median of {r['repeats']} plans, each packing the scene anew."
           if r.get("repeats", 1) > 1 else "."),
    ])


def mbm_exact() -> str:
    return mbm("mbm-exact")


def mbm_planners() -> str:
    rows = []
    for name in ("mbm", "mbm-exact", "mbm-step-1", "mbm-omplrrtconnect", "mbm-bkpiece",
                 "mbm-prm"):
        try:
            r = _r(name)
        except FileNotFoundError:
            continue
        t = r["total"]
        spec = PLANNERS[r["planner"]]
        compiled = r["spheres"] and spec.compiled  # without the model, OMPL's planner runs
        rows.append([
            f"`{r['planner']}`" + (" (OMPL's, on the exact check)"
                                   if spec.compiled and not r["spheres"] else ""),
            "sphere model first" if r["spheres"] else "exact only",
            f"{r['step']}" if compiled else "-",
            f"{t['solved']} of {t['valid']}", _ms(t["median_ms"], 2), _ms(t["p95_ms"]),
            _ms(t["median_length"], 2),
        ])
    header = ["planner", "checks", "step [rad]", "solved", "median [ms]", "p95 [ms]",
              "median length [rad]"]
    return table(header, rows)


def sphere_check() -> str:
    r = _r("sphere-check")
    return "\n".join([
        f"- `{r['scene']}`, {r['batch']} random configurations (seed {r['seed']}): compiled "
        f"kernels **{r['compiled_us']:.2f} us** per configuration, one call per batch.",
        f"- The same check in vectorised numpy: {r['numpy_us']:.1f} us "
        f"({r['numpy_us'] / r['compiled_us']:.0f}x); pybullet's exact check, one call per "
        f"configuration: {r['pybullet_us']:.1f} us ({r['pybullet_us'] / r['compiled_us']:.0f}x).",
        f"- Free: {r['free_model']} in the model, {r['free_exact']} in pybullet (the model is "
        "conservative: the others go to the exact check).",
    ])


def path_check() -> str:
    r = _r("path-check")
    ev = r["evaluated"]
    return "\n".join([
        f"- {r['paths']} final paths of the development subset (the first {r['limit']} "
        f"problems of each scene), best of {r['repeats']} per path, the two checks "
        "interleaved:",
        f"  by clearance **{r['clearance_us']:.0f} us** per path (median), every step "
        f"checked {r['sampled_us']:.0f} us: **{r['ratio']:.2f}**; {ev['clearance']} "
        f"configurations evaluated against {ev['sampled']}; answers that differ: "
        f"{r['disagree']}.",
    ])


BLOCKS: dict[str, Callable[[], str]] = {
    "mbm": mbm,
    "path-check": path_check,
    "mbm-exact": mbm_exact,
    "mbm-planners": mbm_planners,
    "sphere-check": sphere_check,
}
