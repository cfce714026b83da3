"""Which blocks stand on others, for the binder (:mod:`mmrf_cli.skills.binding`): a block on
the one a subtask grasps or builds on, and the blocks on a placement's surface, are in the way
of every sample."""

from __future__ import annotations

from typing import TYPE_CHECKING

from mmrf_cli.core.subtask import PlanState, Subtask
from mmrf_cli.errors import MmrfError
from mmrf_cli.skills.registry import skill_of

if TYPE_CHECKING:
    from mmrf_cli.scenario import Scenario

#: A block reaches this far over another's edge at least to stand on it [m].
STANDS_OVER = 0.002


def on_top(
    scenario: Scenario, st: Subtask, state: PlanState, obstructing: tuple[str, ...]
) -> tuple[str, str] | None:
    """(top, below) when something is in the way and a block stands on the block ``st``
    grasps (a pick) or on the block it places on (a place), else None; ``top`` is the
    lowest such block."""
    skill = skill_of(st)
    if skill.grasps:
        below = st.args[0]
    elif skill.releases and st.args[-1] in state.poses:
        below = st.args[-1]
    else:
        return None
    under = state.poses[below][0]
    above = [
        top
        for top in (state.poses if obstructing else ())
        if top not in st.args and stands_on(scenario, state.poses[top][0], under, top, below)
    ]
    # The lowest is the one standing on it; those above it go with it or after it.
    return (min(above, key=lambda b: state.poses[b][0][2]), below) if above else None


def on_surface(
    scenario: Scenario, st: Subtask, state: PlanState, kind: str
) -> tuple[tuple[str, ...], str]:
    """Blocks standing on a placement's surface when no placement fits there, and the
    surface; ``((), "")`` for a grasp (``kind``)."""
    if kind != "placement":
        return (), ""
    surface = st.args[1]
    if surface in state.poses:
        below = state.poses[surface][0]
        on_it = tuple(
            n
            for n, (p, _) in state.poses.items()
            if n not in (surface, st.args[0]) and stands_on(scenario, p, below, n, surface)
        )
        return on_it, surface
    try:
        region = scenario.region(surface)
    except MmrfError:
        return (), surface
    inside = tuple(
        n for n, (p, _) in state.poses.items() if n != st.args[0] and region.contains(p[0], p[1])
    )
    return inside, surface


def stands_on(
    scenario: Scenario, p: tuple[float, ...], q: tuple[float, ...], top: str, bottom: str
) -> bool:
    """Whether block ``top``, centred at ``p`` [m], stands on block ``bottom``, centred at
    ``q`` [m]."""
    reach = (scenario.block(top).size + scenario.block(bottom).size) / 2
    # Over it by more than a touch, and above by more than half a block: a block touching it
    # from the side, or standing on its neighbour, is not on it.
    over = reach - STANDS_OVER
    return abs(p[0] - q[0]) < over and abs(p[1] - q[1]) < over and p[2] - q[2] > reach / 2
