"""The frameworks the paper compares (Section IV-C), and ablations: short policies over the
same components, by name.

- ``rc``: no scheduler (P_n in order: the next subtask when its L_P holds, else the current one
  again), no TAMP replanning; each subtask's motion planned when it starts.
- ``rlds``: the scheduler and TAMP replanning; each subtask's motion planned once, when it
  starts, with no later optimization.
- ``mmrf``: the scheduler, the Subtask Planner over the whole P_a every cycle beside execution,
  optimizing; a subtask starts once a cycle over all of P_a has passed (the paper's rule).
- ``mmrf-prefix`` (ablation): a subtask starts as soon as its own motion is verified.
- ``rlds-raw`` (ablation): RLDS with RRT-Connect's paths as they come, not rope-shortened
  (the straight line when it is free, else the searched path as found): the raw RRT paths the
  paper's Fig. 7 sets against MMRF's optimized ones. Every other framework's motion planner
  rope-shortens a searched path before returning it.
- ``rlds-keep`` (ablation): RLDS keeping the motion a subtask already has (the TAMP Solver's,
  or its last attempt's) when it starts, re-verified from the current state as MMRF's Subtask
  Planner does (kept when nothing changed, its path checked again when the scene did, searched
  again only when that check fails) instead of planned afresh: what keeping motions alone is
  worth, without look-ahead.

The TAMP Solver's trigger is the same for every framework that has one, as in the paper's
experiment setting (Section IV-B): it replans when the scheduler finds no actual plan for 20 s or
motion planning finds no path for 10 s (the scenario's ``limits``), so that sensor noise does not
cause a replan. For RLDS the motion planning is that of the subtask about to start. The
``mmrf-eager`` and ``rlds-eager`` ablations replan the moment motion planning fails.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Framework:
    """A framework as the switches of the shared loop.

    Attributes:
        name: registry key.
        summary: one line for help texts.
        scheduler: the Subtask Scheduler rebuilds P_a (False: P_n runs in order, RC's rule).
        tamp_replanning: the TAMP Solver replans when the scheduler or planner is stuck.
        look_ahead: the Subtask Planner verifies the whole actual plan, beside execution
            (False: each subtask's motion is planned when it starts, the robot pausing).
        optimize: kept paths are shortened further every cycle (anytime).
        shorten_once: a path planned when its subtask starts is shortened once.
        replan_at_once: a motion-level failure replans at TAMP level without waiting out the
            planner's patience.
        prefix: the first subtask starts once its own motion is verified, while the rest of
            P_a is still being verified (False: once a cycle over all of P_a has passed).
        raw_paths: transit paths are executed as the OMPL planner found them, with no rope
            shortcut or other shortening (False: every searched path is rope-shortened).
        keep_motions: without look-ahead, a starting subtask's motion (the TAMP Solver's or
            its last attempt's) is re-verified from the current state and kept while it holds
            (False: planned afresh, what RC and RLDS do). Look-ahead always keeps them.
    """

    name: str
    summary: str
    scheduler: bool = True
    tamp_replanning: bool = True
    look_ahead: bool = True
    optimize: bool = True
    shorten_once: bool = False
    replan_at_once: bool = False
    prefix: bool = False
    raw_paths: bool = False
    keep_motions: bool = False


FRAMEWORKS: dict[str, Framework] = {
    f.name: f
    for f in (
        Framework("mmrf", "MMRF: scheduler, look-ahead planner with online optimization, TAMP"),
        Framework(
            "rlds",
            "RLDS + TAMP Solver: scheduler, each motion planned once when its subtask starts",
            look_ahead=False,
            optimize=False,
        ),
        Framework(
            "rc",
            "Reactive Control: the nominal plan in order, no scheduler, no TAMP replanning",
            scheduler=False,
            tamp_replanning=False,
            look_ahead=False,
            optimize=False,
        ),
        Framework("mmrf-noopt", "MMRF without path optimization", optimize=False),
        Framework(
            "mmrf-prefix",
            "MMRF starting a subtask once its own motion is verified, the rest still verifying",
            prefix=True,
        ),
        Framework(
            "mmrf-nolookahead",
            "MMRF without look-ahead: each motion planned when its subtask starts",
            look_ahead=False,
        ),
        Framework(
            "rlds-shorten",
            "RLDS with the one-shot path shortening MMRF's first cycle uses",
            look_ahead=False,
            optimize=False,
            shorten_once=True,
        ),
        Framework(
            "rlds-raw",
            "RLDS with RRT-Connect's paths as found: no shortening at all (the paper's baseline)",
            look_ahead=False,
            optimize=False,
            raw_paths=True,
        ),
        Framework(
            "rlds-keep",
            "RLDS keeping each subtask's planned motion while it still holds, re-verified",
            look_ahead=False,
            optimize=False,
            keep_motions=True,
        ),
        Framework(
            "mmrf-eager",
            "MMRF replanning at TAMP level the moment the Subtask Planner finds P_a infeasible",
            replan_at_once=True,
        ),
        Framework(
            "rlds-eager",
            "RLDS replanning at TAMP level the moment a subtask's motion planning fails",
            look_ahead=False,
            optimize=False,
            replan_at_once=True,
        ),
    )
}
DEFAULT_FRAMEWORK = "mmrf"
