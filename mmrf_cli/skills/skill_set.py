"""f_target and pi_n of each subtask type (paper, Sections III-A and III-C).

``Skills.plan(subtask, start)`` computes a subtask's target from its object-centric params and
the start state chi_start (``f_target``), then its motion u_n and end state chi_end (``pi_n``):

- ``move_free b``: to the approach pose above b's grasp (collision-free motion, empty hand).
- ``pick b``: straight down to the grasp, close, straight back up holding b.
- ``move_hold b s``: to the approach pose above b's placement on s, carrying b.
- ``place b s``: straight down to the placement, open, straight back up; b stays there.

The robot returns along its descent after a grasp or a placement, as in the paper, so only the
handled block's pose differs between a pick's or a place's start and end states.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from enum import Enum
from typing import TYPE_CHECKING

import numpy as np

from mmrf_cli.core.geometry import Pose, compose_pose, quat_conjugate, quat_rotate
from mmrf_cli.core.subtask import (
    Grasp,
    GripperCommand,
    Motion,
    PlanState,
    Segment,
    Subtask,
    SubtaskType,
)
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.skills.samplers import PLACE_GAP, obstructions, placement_pose

if TYPE_CHECKING:
    from mmrf_cli.motion.motion_planner import MotionPlanner
    from mmrf_cli.scenario import Scenario

#: Height of the approach pose above a grasp or a placement [m].
APPROACH = 0.10
#: Joint step of the straight descents and ascents' collision checks [rad].
STRAIGHT_RESOLUTION = 0.01
#: Two configurations closer than this are the same for reuse [rad].
SAME_Q = 1e-3
#: Resolution at which two scenes count as the same for a verified motion [m, rad].
MEMO_RESOLUTION = 1e-4
#: Verified motions remembered at most.
MEMO_SIZE = 512


class SkillStatus(str, Enum):
    """Outcome of planning one subtask."""

    OK = "ok"
    NO_TARGET = "no-target"  # f_target found nothing: IK failed or the target collides
    OBSTRUCTED = "obstructed"  # another block is in the way (named in ``obstructing``)
    NO_MOTION = "no-motion"  # pi_n found no collision-free motion within its budget
    INVALID = "invalid"  # the subtask does not fit its start state (e.g. nothing held)


@dataclass(frozen=True, eq=False)
class Target:
    """chi_target of a subtask, as f_target gives it.

    Attributes:
        q: (7,) the configuration the subtask drives to (approach, grasp or placement) [rad].
        end: chi_end, the state the subtask leaves.
        placed: for place: the pose the block is released at.
    """

    q: np.ndarray
    end: PlanState
    placed: Pose | None = None


@dataclass(frozen=True, eq=False)
class SkillResult:
    """What planning one subtask gave.

    Attributes:
        status: the outcome.
        motion: u_n when OK.
        end: chi_end when OK.
        reason: for a failure, what went wrong, in words.
        obstructing: blocks found in the way (OBSTRUCTED).
        reused: the previous motion was still valid and was kept.
        time: wall time [s].
    """

    status: SkillStatus
    motion: Motion | None = None
    end: PlanState | None = None
    reason: str = ""
    obstructing: tuple[str, ...] = ()
    reused: bool = False
    time: float = 0.0

    @property
    def ok(self) -> bool:
        """Whether the subtask is feasible at motion level."""
        return self.status is SkillStatus.OK


class Skills:
    """Plans subtasks in a planning world.

    Args:
        scenario: the scene's geometry.
        world: the planning world (its block poses are set from each start state).
        motion: the motion planner on that world.
        planner: OMPL planner name for free and holding motions.
        budget: time budget of one motion [s].
    """

    def __init__(
        self,
        scenario: Scenario,
        world: PlanningWorld,
        motion: MotionPlanner,
        *,
        planner: str = "rrtconnect",
        budget: float = 1.0,
    ) -> None:
        self.scenario = scenario
        self.world = world
        self.motion_planner = motion
        self.planner = planner
        self.budget = budget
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
        problem = self._check(subtask, start)
        if problem:
            return SkillResult(SkillStatus.INVALID, reason=problem)
        self.set_scene(start)
        return self._target(subtask, start)

    def motion(
        self, subtask: Subtask, start: PlanState, target: Target, previous: Motion | None = None
    ) -> SkillResult:
        """pi_n: the motion from ``start`` to ``target`` (from :meth:`target`), reusing
        ``previous`` while it fits and stays collision-free."""
        problem = self._check(subtask, start)
        if problem:
            return SkillResult(SkillStatus.INVALID, reason=problem)
        return self._motion(subtask, start, target, previous, time.perf_counter())

    def _motion(
        self, st: Subtask, start: PlanState, target: Target, previous: Motion | None, t0: float
    ) -> SkillResult:
        # The same subtask from the same scene to the same target was verified before: the
        # verdict cannot have changed (the Subtask Planner asks this every cycle).
        key = _memo_key(st, start, target)
        known = self._verified.get(key)
        if known is not None:
            pinned = _pin(known.motion, np.asarray(start.q, dtype=float), target.q)
            return replace(
                known, motion=pinned, end=target.end, reused=True, time=time.perf_counter() - t0
            )
        result = self._plan_motion(st, start, target, previous, t0)
        if result.ok:
            if len(self._verified) >= MEMO_SIZE:
                self._verified.clear()
            self._verified[key] = result
        return result

    def _plan_motion(
        self, st: Subtask, start: PlanState, target: Target, previous: Motion | None, t0: float
    ) -> SkillResult:
        self.set_scene(start)
        if st.type in (SubtaskType.MOVE_FREE, SubtaskType.MOVE_HOLD):
            result = self._transit(st, start, target, previous)
        else:
            result = self._down_and_up(st, start, target)
        elapsed = time.perf_counter() - t0
        motion = result.motion
        if motion is not None:
            motion = Motion(motion.segments, planning_time=elapsed)
        return replace(result, motion=motion, time=elapsed)

    # -- checks ----------------------------------------------------------------------------

    @staticmethod
    def _check(subtask: Subtask, start: PlanState) -> str:
        block = subtask.args[0]
        if block not in start.poses:
            return f"{subtask}: unknown block {block!r}"
        if subtask.params.grasp is None:
            return f"{subtask}: no grasp bound"
        if subtask.type in (SubtaskType.MOVE_HOLD, SubtaskType.PLACE):
            if subtask.params.placement is None:
                return f"{subtask}: no placement bound"
            if start.held is None or start.held.block != block:
                held = start.held.block if start.held else "nothing"
                return f"{subtask}: the gripper holds {held}, not {block}"
        elif start.held is not None:
            return f"{subtask}: the gripper already holds {start.held.block}"
        return ""

    def set_scene(self, start: PlanState) -> None:
        """Puts the planning world's blocks where ``start`` has them (the held one travels)."""
        held = start.held.block if start.held is not None else None
        for name, (pos, orn) in start.poses.items():
            if name != held:
                self.world.set_block_pose(name, pos, orn)

    # -- targets of the four types ---------------------------------------------------------

    def _target(self, st: Subtask, start: PlanState) -> Target | SkillResult:
        block, grasp, placement = st.args[0], st.params.grasp, st.params.placement
        assert grasp is not None
        q0 = tuple(map(float, start.q))
        if st.type is SubtaskType.MOVE_FREE:
            q, why = self._ik_at(_gripper_pose(start.poses[block], grasp, APPROACH), start.q)
            if q is None:
                return SkillResult(SkillStatus.NO_TARGET, reason=f"{st}: approach pose {why}")
            blocked = self._blocking(q, None, ())
            if blocked is not None:
                return blocked
            return Target(q, PlanState(start.poses, tuple(map(float, q)), None))
        if st.type is SubtaskType.PICK:
            q, why = self._ik_at(_gripper_pose(start.poses[block], grasp, 0.0), start.q)
            if q is None:
                return SkillResult(SkillStatus.NO_TARGET, reason=f"{st}: grasp pose {why}")
            carried = _block_pose(self.world, np.asarray(q0), grasp)
            return Target(q, PlanState({**start.poses, block: carried}, q0, grasp))
        assert placement is not None
        pose = placement_pose(self.scenario, placement, start.poses)
        if st.type is SubtaskType.MOVE_HOLD:
            # Only the approach pose matters here: a block lying on the placement makes the
            # place infeasible, not the move above it (as in the paper's heavy interference).
            q, why = self._ik_at(_gripper_pose(pose, grasp, APPROACH), start.q)
            if q is None:
                return SkillResult(SkillStatus.NO_TARGET, reason=f"{st}: approach pose {why}")
            blocked = self._blocking(q, grasp, ())
            if blocked is not None:
                return blocked
            carried = _block_pose(self.world, q, grasp)
            return Target(
                q, PlanState({**start.poses, block: carried}, tuple(map(float, q)), grasp)
            )
        in_way = obstructions(self.scenario, block, placement, start.poses)
        if in_way:
            return _obstructed(st, in_way, "its placement")
        q, why = self._ik_at(_gripper_pose(pose, grasp, 0.0), start.q)
        if q is None:
            return SkillResult(SkillStatus.NO_TARGET, reason=f"{st}: placement pose {why}")
        # Released a hair above its support, the block drops onto it.
        (x, y, z), orn = pose
        rest = ((x, y, z - PLACE_GAP), orn)
        return Target(q, PlanState({**start.poses, block: rest}, q0, None), pose)

    # -- motions ---------------------------------------------------------------------------

    def _down_and_up(self, st: Subtask, start: PlanState, target: Target) -> SkillResult:
        """Pick and place: straight down to the target, the gripper command, straight back."""
        block, grasp = st.args[0], st.params.grasp
        q0, q = np.asarray(start.q, dtype=float), target.q
        if st.type is SubtaskType.PICK:
            down = self._straight(st, q0, q, None, (block,))
            if not isinstance(down, Segment):
                return down
            up = self._straight(st, q, q0, grasp, (), kind="retreat")
            if not isinstance(up, Segment):
                return up
            down = Segment(down.path, None, GripperCommand.CLOSE, "approach")
        else:
            down = self._straight(st, q0, q, grasp, ())
            if not isinstance(down, Segment):
                return down
            # The released block stays put: the retreating fingers may touch it, nothing else.
            assert target.placed is not None
            self.world.set_block_pose(block, *target.placed)
            up = self._straight(st, q, q0, None, (block,), kind="retreat")
            if not isinstance(up, Segment):
                return up
            down = Segment(down.path, grasp, GripperCommand.OPEN, "approach")
        return SkillResult(SkillStatus.OK, Motion((down, up)), target.end)

    # -- pieces ----------------------------------------------------------------------------

    def _ik_at(self, pose: Pose, seed: tuple[float, ...]) -> tuple[np.ndarray | None, str]:
        result = self.world.kinematics.ik(
            np.asarray(pose[0]), np.asarray(pose[1]), np.asarray(seed, dtype=float)
        )
        if not result.ok:
            return None, f"unreachable (IK error {result.error * 1e3:.1f} mm)"
        return np.asarray(result.q, dtype=float), ""

    def _blocking(
        self, q: np.ndarray, held: Grasp | None, allowed: tuple[str, ...]
    ) -> SkillResult | None:
        """None when ``q`` is free, else why not (naming the blocks in the way)."""
        if self.world.check(q, held, allowed):
            return None
        hits = self.world.collisions(q, held, allowed)
        blocks = sorted({c.b for c in hits if c.b in self.world.bodies.blocks} - {_name(held)})
        if blocks:
            return SkillResult(
                SkillStatus.OBSTRUCTED,
                reason=f"target configuration collides with {', '.join(blocks)}",
                obstructing=tuple(blocks),
            )
        what = ", ".join(sorted({f"{c.a}-{c.b}" for c in hits}))
        return SkillResult(SkillStatus.NO_TARGET, reason=f"target configuration collides ({what})")

    def _straight(
        self,
        st: Subtask,
        q_a: np.ndarray,
        q_b: np.ndarray,
        held: Grasp | None,
        allowed: tuple[str, ...],
        kind: str = "approach",
    ) -> Segment | SkillResult:
        """The straight joint-space line of a descent or an ascent, or why it collides."""
        n = max(1, int(np.ceil(np.max(np.abs(q_b - q_a)) / STRAIGHT_RESOLUTION)))
        for i in range(n + 1):
            q = q_a + (q_b - q_a) * (i / n)
            blocked = self._blocking(q, held, allowed)
            if blocked is not None:
                where = "descent" if kind == "approach" else "ascent"
                if blocked.status is SkillStatus.OBSTRUCTED:
                    return _obstructed(st, blocked.obstructing, f"its {where}")
                return SkillResult(blocked.status, reason=f"{st}: {where}: {blocked.reason}")
        return Segment(np.array([q_a, q_b]), held, None, kind)

    def _transit(
        self, st: Subtask, start: PlanState, target: Target, previous: Motion | None
    ) -> SkillResult:
        """A collision-free motion from start.q to the target, reusing ``previous`` if valid."""
        q0, q_goal, held = np.asarray(start.q, dtype=float), target.q, start.held
        path, reused = None, False
        if previous is not None and len(previous.segments) == 1:
            old = previous.segments[0].path
            fits = np.allclose(old[0], q0, atol=SAME_Q) and np.allclose(
                old[-1], q_goal, atol=SAME_Q
            )
            if fits:
                # Pinned to this start and target exactly, so the chain stays continuous.
                candidate = np.array(old, dtype=float)
                candidate[0], candidate[-1] = q0, q_goal
                if self.motion_planner.still_valid(candidate, held=held):
                    path, reused = candidate, True
        if path is None:
            result = self.motion_planner.plan(
                q0, q_goal, held=held, planner=self.planner, budget=self.budget
            )
            if result.path is None:
                return SkillResult(
                    SkillStatus.NO_MOTION,
                    reason=f"{st}: no collision-free motion ({result.status.value})",
                )
            path = result.path
        motion = Motion((Segment(path, held),))
        return SkillResult(SkillStatus.OK, motion, target.end, reused=reused)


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


def _name(held: Grasp | None) -> str:
    return held.block if held is not None else ""


def _obstructed(st: Subtask, blocks: tuple[str, ...], where: str) -> SkillResult:
    return SkillResult(
        SkillStatus.OBSTRUCTED,
        reason=f"{st}: {', '.join(blocks)} in the way of {where}",
        obstructing=tuple(blocks),
    )


def _gripper_pose(block_pose: Pose, grasp: Grasp, lift: float) -> Pose:
    """Gripper pose that holds a block at ``block_pose`` by ``grasp``, raised by ``lift`` [m]."""
    inv_orn = quat_conjugate(np.asarray(grasp.orientation, dtype=float))
    inv_pos = -quat_rotate(inv_orn, np.asarray(grasp.position, dtype=float))
    pos, orn = compose_pose(np.asarray(block_pose[0]), np.asarray(block_pose[1]), inv_pos, inv_orn)
    pos = pos + np.array([0.0, 0.0, lift])
    return (tuple(map(float, pos)), tuple(map(float, orn)))  # type: ignore[return-value]


def _block_pose(world: PlanningWorld, q: np.ndarray, grasp: Grasp) -> Pose:
    """Pose of a block held by ``grasp`` when the arm is at ``q``."""
    gpos, gorn = world.kinematics.fk(q)
    pos, orn = compose_pose(gpos, gorn, np.asarray(grasp.position), np.asarray(grasp.orientation))
    return (tuple(map(float, pos)), tuple(map(float, orn)))  # type: ignore[return-value]
