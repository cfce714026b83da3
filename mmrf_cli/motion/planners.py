"""OMPL geometric planners by name: the registry ``--planner`` chooses from (no OMPL
import: the names and their properties only)."""

from __future__ import annotations

from typing import NamedTuple

DEFAULT_PLANNER = "rrtconnect"
#: The compiled RRT-Connect's extension step [rad] (``benchmarks/bench_mbm.py --step``).
COMPILED_STEP = 0.5


class PlannerSpec(NamedTuple):
    """An OMPL geometric planner: class name in ``ompl.geometric``, whether it improves its
    path until the budget is spent (so takes all of it), a line for help texts, and its
    extension range [rad] (None: OMPL's, a fifth of the joint box's diagonal, 2.6 rad), and
    whether it runs compiled on the sphere model where the world offers one
    (:mod:`~mmrf_cli.motion.sphere_search`; OMPL's class otherwise)."""

    ompl_class: str
    anytime: bool
    summary: str
    range: float | None = None
    compiled: bool = False


#: Planner name -> OMPL planner.
PLANNERS: dict[str, PlannerSpec] = {
    "rrtconnect": PlannerSpec(
        "RRTConnect", False, "bidirectional RRT, compiled on the sphere model", COMPILED_STEP,
        compiled=True,
    ),
    "omplrrtconnect": PlannerSpec("RRTConnect", False, "OMPL's bidirectional RRT"),
    # Single-tree RRTs fail most 2.6 rad steps in the arm's cluttered space: shorter ones.
    "rrt": PlannerSpec("RRT", False, "single-tree RRT with goal bias", 1.0),
    "kpiece": PlannerSpec("KPIECE1", False, "exploration on a projection grid"),
    "bkpiece": PlannerSpec("BKPIECE1", False, "bidirectional KPIECE"),
    "lbkpiece": PlannerSpec("LBKPIECE1", False, "bidirectional lazy KPIECE"),
    "prm": PlannerSpec("PRM", False, "probabilistic roadmap, stops at its first path"),
    "rrtstar": PlannerSpec("RRTstar", True, "asymptotically optimal RRT", 0.5),
    "informedrrtstar": PlannerSpec("InformedRRTstar", True, "RRT* in an informed set", 0.5),
    "bitstar": PlannerSpec("BITstar", True, "batch informed trees"),
    "aorrtc": PlannerSpec("AORRTC", True, "asymptotically optimal RRT-Connect"),
    "prmstar": PlannerSpec("PRMstar", True, "PRM with the optimal connection radius"),
}
