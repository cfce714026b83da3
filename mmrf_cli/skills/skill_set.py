"""The skills of one planning world: f_target and pi_n of any subtask (paper, Sections III-A
and III-C), with the verdicts it has already reached remembered.

``Skills.plan(subtask, start)`` computes a subtask's target from its object-centric params and
the start state chi_start (``f_target``), then its motion u_n and end state chi_end (``pi_n``),
each by the skill of the subtask's type (:data:`mmrf_cli.skills.registry.SKILLS`):

- ``move_free b``: to the approach pose above b's grasp (collision-free motion, empty hand).
- ``pick b``: straight down to the grasp, close, straight back up holding b.
- ``move_hold b s``: to the approach pose above b's placement on s, carrying b.
- ``place b s``: straight down to the placement, open, straight back up; b stays there.
"""

from __future__ import annotations

import time
from dataclasses import replace
from typing import Any

import numpy as np

from mmrf_cli.core.subtask import Motion, PlanState, Subtask
from mmrf_cli.skills.primitives import Primitives
from mmrf_cli.skills.registry import skill_of
from mmrf_cli.skills.skill_result import SkillResult, SkillStatus, Target

#: Resolution at which two scenes count as the same for a verified motion [m, rad].
MEMO_RESOLUTION = 1e-4
#: Verified motions remembered at most.
MEMO_SIZE = 512


class Skills(Primitives):
    """Plans subtasks in a planning world, each by its type's skill, remembering the motions
    it verified (arguments as :class:`~mmrf_cli.skills.primitives.Primitives`)."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._verified: dict[tuple[object, ...], SkillResult] = {}

    def plan(
        self, subtask: Subtask, start: PlanState, previous: Motion | None = None
    ) -> SkillResult:
        """Target, motion and end state of ``subtask`` from ``start``: :meth:`target`, then
        :meth:`motion`.

        Args:
            subtask: the subtask, its params bound (a grasp; a placement for move_hold, place).
            start: chi_start.
            previous: the subtask's previous u_n; kept when it still fits and is valid.

        Returns:
            The result; a failure names why (and which blocks are in the way, if any).
        """
        t0 = time.perf_counter()
        target = self.target(subtask, start)
        if isinstance(target, SkillResult):
            return replace(target, time=time.perf_counter() - t0)
        return self._motion(subtask, start, target, previous, t0)

    def target(self, subtask: Subtask, start: PlanState) -> Target | SkillResult:
        """f_target: the configuration the subtask drives to and the state it leaves.

        Both follow from the params and the start state alone (the motion between does not
        change them), so the next subtask's start is known before this motion is planned.

        Returns:
            The target, or a failed result saying why there is none.
        """
        skill = skill_of(subtask)
        problem = skill.check_start(subtask, start)
        if problem:
            return SkillResult(SkillStatus.INVALID, reason=problem)
        with self.meter.measure("target"):
            self.set_scene(start)
            return skill.target(self, subtask, start)

    def motion(
        self, subtask: Subtask, start: PlanState, target: Target, previous: Motion | None = None
    ) -> SkillResult:
        """pi_n: the motion from ``start`` to ``target`` (from :meth:`target`), reusing
        ``previous`` while it fits and stays collision-free."""
        problem = skill_of(subtask).check_start(subtask, start)
        if problem:
            return SkillResult(SkillStatus.INVALID, reason=problem)
        return self._motion(subtask, start, target, previous, time.perf_counter())

    def _motion(
        self, st: Subtask, start: PlanState, target: Target, previous: Motion | None, t0: float
    ) -> SkillResult:
        # The same subtask from the same scene to the same target was verified before: the
        # verdict cannot have changed (the Subtask Planner asks this every cycle).
        looked_up = time.perf_counter()
        key = _memo_key(st, start, target)
        known = self._verified.get(key)
        if known is not None:
            pinned = _pin(known.motion, np.asarray(start.q, dtype=float), target.q)
            # The lookup and the pinning are what a kept verdict costs: timed, as any work.
            self.meter.add("kept", time.perf_counter() - looked_up)
            return replace(
                known, motion=pinned, end=target.end, reused=True, time=time.perf_counter() - t0
            )
        result = self._plan_motion(st, start, target, previous, t0)
        if result:
            if len(self._verified) >= MEMO_SIZE:
                self._verified.clear()
            self._verified[key] = result
        return result

    def _plan_motion(
        self, st: Subtask, start: PlanState, target: Target, previous: Motion | None, t0: float
    ) -> SkillResult:
        self.set_scene(start)
        result = skill_of(st).motion(self, st, start, target, previous)
        elapsed = time.perf_counter() - t0
        motion = result.motion
        if motion is not None:
            motion = Motion(motion.segments, planning_time=elapsed)
        return replace(result, motion=motion, time=elapsed)

    def sweep(self, motion: Motion) -> Motion:
        """``motion`` with the boxes around what each of its segments sweeps (computed for the
        segments that have none yet)."""
        if all(seg.sweep is not None for seg in motion.segments):
            return motion
        segments = []
        for seg in motion.segments:
            if seg.sweep is None:
                with self.meter.measure("sweep"):
                    seg = replace(seg, sweep=self.motion_planner.sweep(seg.path, held=seg.held))
            segments.append(seg)
        return Motion(tuple(segments), motion.planning_time)


def _memo_key(st: Subtask, start: PlanState, target: Target) -> tuple[object, ...]:
    def r(values: object) -> tuple[int, ...]:
        return tuple(
            np.round(np.asarray(values, dtype=float).ravel() / MEMO_RESOLUTION).astype(int)
        )

    scene = tuple((n, r(p[0]), r(p[1])) for n, p in sorted(start.poses.items()))
    held = start.held.block if start.held is not None else ""
    return (st.type, st.args, st.params, scene, held, r(start.q), r(target.q))


def _pin(motion: Motion | None, q0: np.ndarray, q: np.ndarray) -> Motion | None:
    """A remembered motion with its ends set exactly to this start and target."""
    if motion is None:
        return None
    segments = []
    for i, seg in enumerate(motion.segments):
        path = np.array(seg.path, dtype=float)
        if i == 0:  # a transit, or the descent of a pick or place
            path[0], path[-1] = q0, q
        else:  # the ascent, back along the descent
            path[0], path[-1] = q, q0
        segments.append(replace(seg, path=path))
    return Motion(tuple(segments), motion.planning_time)
