"""Presenting a nominal plan: a rich table for the terminal and a JSON record.

Nothing here prints; the CLI does.
"""

from __future__ import annotations

from typing import Any

from rich.table import Table

from mmrf_cli.components.scenario_plan import ScenarioPlan
from mmrf_cli.core.subtask import Subtask


def _facts(facts: frozenset[Any]) -> str:
    return ", ".join(sorted(map(str, facts)))


def plan_table(plan: ScenarioPlan, title: str) -> Table:
    """The nominal plan: index, subtask, L_P, L_E, path length, planning time, and totals."""
    result = plan.result
    table = Table(title=title, title_justify="left")
    table.add_column("#", justify="right")
    table.add_column("subtask")
    table.add_column("L_P")
    table.add_column("L_E")
    table.add_column("path (rad)", justify="right")
    table.add_column("planning (ms)", justify="right")
    for i, st in enumerate(result.plan, 1):
        motion = st.motion
        table.add_row(
            str(i),
            str(st),
            _facts(st.pre),
            _facts(st.eff),
            f"{motion.length:.2f}" if motion else "-",
            f"{motion.planning_time * 1e3:.1f}" if motion else "-",
        )
    total_length = sum(st.motion.length for st in result.plan if st.motion)
    table.add_section()
    table.add_row(
        "",
        f"{len(result.plan)} subtasks",
        "",
        "",
        f"{total_length:.2f}",
        f"{result.time * 1e3:.0f} total",
    )
    return table


def plan_summary(plan: ScenarioPlan) -> list[str]:
    """Lines under the table: status, times, searches, what the geometry found in the way."""
    r = plan.result
    lines = [
        f"status: {r.status.value}" + (f": {r.reason}" if r.reason else ""),
        f"planning time {r.time:.3f} s (symbolic search {r.search_time:.3f} s, "
        f"{r.searches} search{'es' if r.searches != 1 else ''}), seed {plan.seed}",
    ]
    if r.solver_facts:
        lines.append("found in the way: " + _facts(r.solver_facts))
    if plan.events:
        lines.append("interference before planning: " + "; ".join(plan.events))
    return lines


def _subtask_json(index: int, st: Subtask) -> dict[str, Any]:
    motion = st.motion
    params = st.params
    return {
        "index": index,
        "subtask": str(st),
        "type": st.type.value,
        "args": list(st.args),
        "action": st.action,
        "pre": sorted(map(str, st.pre)),
        "eff": sorted(map(str, st.eff)),
        "grasp": None
        if params.grasp is None
        else {
            "position": list(params.grasp.position),
            "orientation": list(params.grasp.orientation),
        },
        "placement": None
        if params.placement is None
        else {
            "surface": params.placement.surface,
            "position": list(params.placement.position),
            "orientation": list(params.placement.orientation),
        },
        "path_length": motion.length if motion else None,
        "planning_time": motion.planning_time if motion else None,
        "segments": []
        if motion is None
        else [
            {
                "kind": seg.kind,
                "held": seg.held.block if seg.held else None,
                "gripper": seg.gripper.value if seg.gripper else None,
                "path": [[round(float(v), 6) for v in q] for q in seg.path],
            }
            for seg in motion.segments
        ],
    }


def plan_json(plan: ScenarioPlan, scenario_name: str) -> dict[str, Any]:
    """The plan as JSON-ready data."""
    r = plan.result
    return {
        "scenario": scenario_name,
        "seed": plan.seed,
        "status": r.status.value,
        "success": bool(r),
        "reason": r.reason or None,
        "planning_time": r.time,
        "search_time": r.search_time,
        "searches": r.searches,
        "solver_facts": sorted(map(str, r.solver_facts)),
        "start_logic": sorted(map(str, plan.logic)),
        "interference_before_planning": list(plan.events),
        "plan": [_subtask_json(i, st) for i, st in enumerate(r.plan, 1)],
    }
