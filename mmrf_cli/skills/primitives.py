"""What every skill plans with: one planning world, its motion planner, and the pieces of
motion the subtask types share (IK at a pose, a collision verdict that names the blocks in the
way, straight descents and ascents, transit motions that reuse a still-valid path)."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from mmrf_cli.core.geometry import Pose, compose_pose, quat_conjugate, quat_rotate
from mmrf_cli.core.panda import HOME_Q
from mmrf_cli.core.subtask import Grasp, GripperCommand, Motion, PlanState, Segment, Subtask
from mmrf_cli.motion.sphere_filter import sphere_filter
from mmrf_cli.skills.skill_result import SkillResult, SkillStatus, Target, obstructed
from mmrf_cli.skills.work import WorkMeter

if TYPE_CHECKING:
    from mmrf_cli.motion.motion_planner import MotionPlanner
    from mmrf_cli.scenario import Scenario
    from mmrf_cli.sim.planning_world import PlanningWorld

#: Joint step of the straight descents and ascents' collision checks [rad].
STRAIGHT_RESOLUTION = 0.01
#: A pick's or place's descent turns no joint by more than this [rad]: a 10 cm descent needs
#: a few tenths; more means IK found the grasp or placement on another branch of the arm, and
#: the straight joint-space line between the branches is no descent at all.
DESCENT_LIMIT = 0.6
#: A kept transit path is re-aimed at new ends up to this far from its old ones, and then
#: checked again before it is kept [rad]: farther, a fresh search gives a better path.
RECONNECT = 0.2


class Carry(NamedTuple):
    """What a straight segment carries and may touch: the held block's grasp (or None) and the
    blocks it may touch."""

    held: Grasp | None
    allowed: tuple[str, ...]


class Primitives:
    """Plans pieces of subtask motions in a planning world.

    Args:
        scenario: the scene's geometry.
        world: the planning world (its block poses are set from each start state).
        motion: the motion planner on that world.
        planner: OMPL planner name for free and holding motions.
        budget: time budget of one motion [s].
        shorten: rope-shorten searched transit paths (False: RRT's paths as found).
    """

    def __init__(
        self,
        scenario: Scenario,
        world: PlanningWorld,
        motion: MotionPlanner,
        *,
        planner: str = "rrtconnect",
        budget: float = 1.0,
        shorten: bool = True,
    ) -> None:
        self.scenario = scenario
        self.world = world
        self.motion_planner = motion
        self.planner = planner
        self.budget = budget
        self.shorten = shorten
        self.meter = WorkMeter()
        #: Approach configurations found with another elbow (skills.clear_ik), by query.
        self.approach_memo: dict[tuple, np.ndarray | None] = {}

    def set_scene(self, start: PlanState) -> None:
        """Puts the planning world's blocks and obstacles where ``start`` has them (the held
        block travels)."""
        held = start.held.block if start.held is not None else None
        for name, (pos, orn) in start.poses.items():
            if name != held:
                self.world.set_block_pose(name, pos, orn)
        self.world.set_obstacles(start.obstacles)

    def ik_at(self, pose: Pose, seed: tuple[float, ...]) -> tuple[np.ndarray | None, str]:
        """(7,) configuration reaching a gripper pose, seeded at ``seed``; or None and why."""
        result = self.world.kinematics.ik(
            np.asarray(pose[0]), np.asarray(pose[1]), np.asarray(seed, dtype=float)
        )
        if not result:
            return None, f"unreachable (IK error {result.error * 1e3:.1f} mm)"
        return np.asarray(result.q, dtype=float), ""

    def ik_above(
        self, block_pose: Pose, grasp: Grasp, rise: float, seed: tuple[float, ...]
    ) -> tuple[np.ndarray | None, str]:
        """(7,) configuration ``rise`` [m] above a grasp (or placement) of a block at
        ``block_pose``, on a branch of the arm the straight descent to it stays on.

        IK from ``seed`` may land on a branch from which the descent meets a joint limit and
        the configuration down there lies on another branch (near the edge of the workspace a
        joint then turns by a radian over a few centimetres). Then the configuration down
        there is found first, from ``seed`` and else from home, and the one above seeded at it.
        """
        q, why = self.ik_at(gripper_pose(block_pose, grasp, rise), seed)
        if q is None:
            return q, why
        down, _ = self.ik_at(gripper_pose(block_pose, grasp, 0.0), tuple(map(float, q)))
        if down is None or _swing(q, down) <= DESCENT_LIMIT:
            return q, why
        for start in (seed, tuple(map(float, HOME_Q))):
            down, _ = self.ik_at(gripper_pose(block_pose, grasp, 0.0), start)
            if down is None:
                continue
            up, _ = self.ik_at(gripper_pose(block_pose, grasp, rise), tuple(map(float, down)))
            if up is not None and _swing(up, down) <= DESCENT_LIMIT:
                return up, ""
        return q, why

    def blocking(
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

    def straight(
        self,
        st: Subtask,
        q_a: np.ndarray,
        q_b: np.ndarray,
        held: Grasp | None,
        allowed: tuple[str, ...],
        kind: str = "approach",
    ) -> Segment | SkillResult:
        """The straight joint-space line of a descent or an ascent, or why it collides (the
        sphere model clears what it can first; the exact check judges the rest, in order)."""
        n = max(1, int(np.ceil(np.max(np.abs(q_b - q_a)) / STRAIGHT_RESOLUTION)))
        line = q_a + (q_b - q_a) * (np.arange(n + 1) / n)[:, None]
        fast = sphere_filter(self.world, held, allowed)
        cleared = fast.free(line) if fast is not None else np.zeros(n + 1, dtype=bool)
        for i in np.flatnonzero(~cleared).tolist():
            q = line[i]
            blocked = self.blocking(q, held, allowed)
            if blocked is not None:
                where = "descent" if kind == "approach" else "ascent"
                if blocked.status is SkillStatus.OBSTRUCTED:
                    return obstructed(st, blocked.obstructing, f"its {where}")
                return SkillResult(blocked.status, reason=f"{st}: {where}: {blocked.reason}")
        return Segment(np.array([q_a, q_b]), held, None, kind)

    def down_and_up(
        self,
        st: Subtask,
        start: PlanState,
        target: Target,
        down: Carry,
        up: Carry,
        gripper: GripperCommand,
    ) -> SkillResult:
        """A pick's or place's motion: straight down from ``start`` to the target, ``gripper``
        there, straight back up along the descent (a block released at ``target.placed``
        stays there meanwhile)."""
        q0, q = np.asarray(start.q, dtype=float), target.q
        swing = float(np.max(np.abs(q - q0)))
        if swing > DESCENT_LIMIT:
            return SkillResult(
                SkillStatus.NO_TARGET,
                reason=f"{st}: its descent would turn a joint by {swing:.2f} rad "
                f"(more than {DESCENT_LIMIT}): the target is on another branch of the arm",
            )
        with self.meter.measure("straight"):
            descent = self.straight(st, q0, q, down.held, down.allowed)
            if not isinstance(descent, Segment):
                return descent
            if target.placed is not None:
                self.world.set_block_pose(st.args[0], *target.placed)
            ascent = self.straight(st, q, q0, up.held, up.allowed, kind="retreat")
            if not isinstance(ascent, Segment):
                return ascent
        descent = Segment(descent.path, down.held, gripper, "approach")
        return SkillResult(SkillStatus.OK, Motion((descent, ascent)), target.end)

    def transit(
        self, st: Subtask, start: PlanState, target: Target, previous: Motion | None
    ) -> SkillResult:
        """A collision-free motion from start.q to the target, reusing ``previous`` if valid."""
        q0, q_goal, held = np.asarray(start.q, dtype=float), target.q, start.held
        path, reused = None, False
        if previous is not None and len(previous.segments) == 1:
            old = np.array(previous.segments[0].path, dtype=float)
            near = max(np.max(np.abs(old[0] - q0)), np.max(np.abs(old[-1] - q_goal)))
            if near <= RECONNECT:
                # Re-aimed at this start and target exactly, so the chain stays continuous;
                # the new first and last edges are checked with the rest.
                old[0], old[-1] = q0, q_goal
                with self.meter.measure("recheck"):
                    if self.motion_planner.still_valid(old, held=held):
                        path, reused = old, True
        if path is None:
            with self.meter.measure("search"):
                result = self.motion_planner.plan(
                    q0,
                    q_goal,
                    held=held,
                    planner=self.planner,
                    budget=self.budget,
                    shorten=self.shorten,
                )
            if result.path is None:
                return SkillResult(
                    SkillStatus.NO_MOTION,
                    reason=f"{st}: no collision-free motion ({result.status.value})",
                )
            path = result.path
        motion = Motion((Segment(path, held),))
        return SkillResult(SkillStatus.OK, motion, target.end, reused=reused)


def gripper_pose(block_pose: Pose, grasp: Grasp, lift: float) -> Pose:
    """Gripper pose that holds a block at ``block_pose`` by ``grasp``, raised by ``lift`` [m]."""
    inv_orn = quat_conjugate(np.asarray(grasp.orientation, dtype=float))
    inv_pos = -quat_rotate(inv_orn, np.asarray(grasp.position, dtype=float))
    pos, orn = compose_pose(np.asarray(block_pose[0]), np.asarray(block_pose[1]), inv_pos, inv_orn)
    pos = pos + np.array([0.0, 0.0, lift])
    return (tuple(map(float, pos)), tuple(map(float, orn)))  # type: ignore[return-value]


def held_block_pose(world: PlanningWorld, q: np.ndarray, grasp: Grasp) -> Pose:
    """Pose of a block held by ``grasp`` when the arm is at ``q``."""
    gpos, gorn = world.kinematics.fk(q)
    pos, orn = compose_pose(gpos, gorn, np.asarray(grasp.position), np.asarray(grasp.orientation))
    return (tuple(map(float, pos)), tuple(map(float, orn)))  # type: ignore[return-value]


def _name(held: Grasp | None) -> str:
    return held.block if held is not None else ""


def _swing(a: np.ndarray, b: np.ndarray | None) -> float:
    """The largest joint turn between two configurations [rad]."""
    return math.inf if b is None else float(np.max(np.abs(np.asarray(a) - np.asarray(b))))
