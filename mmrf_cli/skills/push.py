"""``push b r``: slide block b across the table into region r with the open gripper (paper,
Section III-C, Fig. 3b), for blocks too large to grasp.

f_target samples where b goes in r (a placement, as a place's) and derives the relative contact
pose from it: the gripper pointing down, its open fingers across the push line, a little behind
b at a third of b's height. pi_n is a transit to above that contact pose, a straight descent, the
push itself (IK waypoints every :data:`PUSH_STEP` along the straight line, so the gripper goes
straight in Cartesian space), and a retreat back and up. chi_end has b at its placement with
its yaw unchanged. Executed at :data:`PUSH_SPEED` of the arm's limits; a push that leaves b
more than :data:`PUSH_TOLERANCE` from its placement is an execution failure.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Collection, Iterator
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from mmrf_cli.core.geometry import top_down_orientation
from mmrf_cli.core.subtask import Motion, PlanState, Segment, Subtask, SubtaskType
from mmrf_cli.skills.execution import ExecutionFailure, off_placement
from mmrf_cli.skills.skill import Skill
from mmrf_cli.skills.skill_result import SkillResult, SkillStatus, Target, obstructed
from mmrf_cli.skills.surfaces import placement_pose

if TYPE_CHECKING:
    from mmrf_cli.core.geometry import Pose
    from mmrf_cli.skills.execution import Executor
    from mmrf_cli.skills.primitives import Primitives

#: Gap between the block's face and the fingers at the contact pose [m] (finger half width
#: and a margin).
CONTACT_GAP = 0.015
#: The gripper starts the push this far behind the contact pose, and retreats as far [m].
RUN_UP = 0.04
#: Height of the approach above the contact pose [m].
RISE = 0.12
#: Contact height as a fraction of the block's size: low enough not to tip it over, the hand
#: kept above its top (measured here: at half height a 10 cm block turns by 15 deg).
CONTACT_HEIGHT = 0.35
#: Lowest contact height [m]: the fingertips stay off the table.
MIN_CONTACT_HEIGHT = 0.02
#: Cartesian step between the push's IK waypoints [m].
PUSH_STEP = 0.02
#: Fraction of the joint velocity and acceleration limits the push runs at (a few cm/s).
PUSH_SPEED = 0.1
#: A pushed block rests within this of its placement, horizontally [m].
PUSH_TOLERANCE = 0.03
#: A push shorter than this has nothing to do [m].
MIN_PUSH = 0.01


class Push(Skill):
    """Slide a block on the table into a region with the open gripper."""

    type = SubtaskType.PUSH
    uses_grasp = False
    uses_placement = True

    def target(self, tools: Primitives, st: Subtask, start: PlanState) -> Target | SkillResult:
        block = st.args[0]
        line = _line_of(tools, st, start)
        if isinstance(line, SkillResult):
            return line
        in_way = swept_blocks(tools, block, start, line.goal_xy)
        if in_way:
            return obstructed(st, in_way, "its push")
        q_end, why = tools.ik_at(line.pose_at(line.run_up + line.length), start.q)
        if q_end is None:
            return SkillResult(SkillStatus.NO_TARGET, reason=f"{st}: push end {why}")
        q_up, why = tools.ik_at(line.retreat_pose(), tuple(map(float, q_end)))
        if q_up is None:
            return SkillResult(SkillStatus.NO_TARGET, reason=f"{st}: retreat {why}")
        (_, _, z), orn = start.poses[block]
        moved = ((float(line.goal_xy[0]), float(line.goal_xy[1]), z), orn)
        end = replace(start, poses={**start.poses, block: moved}, q=tuple(map(float, q_up)))
        return Target(q_up, end, moved)

    def motion(
        self, tools: Primitives, st: Subtask, start: PlanState, target: Target, prior: Motion | None
    ) -> SkillResult:
        block = st.args[0]
        line = _line_of(tools, st, start)
        if isinstance(line, SkillResult):
            return line
        q = tuple(map(float, start.q))
        q_pre, why = tools.ik_at(line.pose_at(0.0, RISE), q)
        if q_pre is None:
            return SkillResult(SkillStatus.NO_TARGET, reason=f"{st}: above the contact {why}")
        chain = [q_pre]
        travel = line.run_up + line.length  # from the run-up start to the push's end
        steps = max(1, math.ceil(travel / PUSH_STEP))
        for k in range(steps + 1):
            s = travel * k / steps
            qk, why = tools.ik_at(line.pose_at(s), tuple(map(float, chain[-1])))
            if qk is None:
                return SkillResult(SkillStatus.NO_TARGET, reason=f"{st}: push line {why}")
            chain.append(qk)
        prior_transit = Motion(prior.segments[:1]) if prior is not None else None
        transit = tools.transit(st, start, Target(q_pre, start), prior_transit)
        if not transit:
            return transit
        assert transit.motion is not None
        with tools.meter.measure("straight"):
            descent = tools.straight(st, q_pre, chain[1], None, ())
            if not isinstance(descent, Segment):
                return descent
            for a, b in itertools.pairwise(chain[1:]):
                part = tools.straight(st, a, b, None, (block,), kind="push")
                if not isinstance(part, Segment):
                    return part
            ascent = tools.straight(st, chain[-1], target.q, None, (block,), kind="retreat")
            if not isinstance(ascent, Segment):
                return ascent
        segments = (
            transit.motion.segments[0],
            Segment(np.array([q_pre, chain[1]]), None, None, "approach"),
            Segment(np.array(chain[1:]), None, None, "push"),
            Segment(np.array([chain[-1], target.q]), None, None, "retreat"),
        )
        return SkillResult(SkillStatus.OK, Motion(segments), target.end, reused=transit.reused)

    def check_executable(self, st: Subtask) -> str:
        if st.params.placement is None:
            return f"{st}: no placement bound; a push needs one"
        if st.motion is not None and len(st.motion.segments) != 4:
            n = len(st.motion.segments)
            return f"{st}: a push's motion is a transit, a descent, the push and a retreat, got {n}"
        return ""

    def execute(self, ctl: Executor, st: Subtask) -> Iterator[None]:
        assert st.motion is not None
        transit, descent, push, retreat = st.motion.segments
        path = np.array(transit.path, dtype=float)
        ctl.check_start(path[0])
        yield from ctl.open_gripper()
        yield from ctl.follow(path, "transit", "on its way")
        yield from ctl.follow(np.array(descent.path, dtype=float), "approach", "on the way down")
        speed = ctl.tracker.speed
        ctl.tracker.speed = min(speed, PUSH_SPEED)
        try:
            yield from ctl.follow(np.array(push.path, dtype=float), "push", "while pushing")
        finally:
            ctl.tracker.speed = speed
        yield from ctl.follow(np.array(retreat.path, dtype=float), "retreat", "on the way up")
        self._check_pushed(ctl, st)

    def may_touch(self, st: Subtask, blocks: Collection[str]) -> frozenset[str]:
        return frozenset(a for a in st.args[:1] if a in blocks)

    @staticmethod
    def _check_pushed(ctl: Executor, st: Subtask) -> None:
        block, placement = st.args[0], st.params.placement
        assert placement is not None
        dx, dy, _ = off_placement(ctl, st)
        off = math.hypot(dx, dy)
        if off > PUSH_TOLERANCE:
            raise ExecutionFailure(
                f"{block} came to rest {off * 100:.1f} cm from where the push was to leave it "
                f"in {placement.surface}",
                None,
                False,
            )


class PushLine:
    """The straight line of a push: where the gripper touches the block and which way it goes.

    Attributes:
        start_xy: (2,) the block's centre now [m].
        goal_xy: (2,) where the push leaves it [m].
        direction: (2,) unit vector of the push.
        length: distance the block travels [m].
        contact_xy: (2,) the grasp point at first contact [m].
        height: the grasp point's height along the push [m].
        orientation: (4,) the gripper's orientation (down, fingers across the line).
        run_up: how far behind the contact the push starts [m].
    """

    def __init__(self, start: np.ndarray, goal: np.ndarray, size: float) -> None:
        self.start_xy, self.goal_xy = start, goal
        delta = goal - start
        self.length = float(np.linalg.norm(delta))
        self.direction = delta / self.length
        self.contact_xy = start - self.direction * (size / 2 + CONTACT_GAP)
        self.height = max(MIN_CONTACT_HEIGHT, CONTACT_HEIGHT * size)
        yaw = math.atan2(self.direction[1], self.direction[0])
        self.orientation = top_down_orientation(yaw)
        self.run_up = RUN_UP

    def pose_at(self, s: float, rise: float = 0.0) -> Pose:
        """Gripper pose ``s`` [m] along the push from its run-up start, raised by ``rise``."""
        xy = self.contact_xy + self.direction * (s - self.run_up)
        return ((float(xy[0]), float(xy[1]), self.height + rise), tuple(self.orientation))

    def retreat_pose(self) -> Pose:
        """Where the gripper ends: backed off the pushed block, raised."""
        return self.pose_at(self.length, RISE)


def push_line(
    tools: Primitives, block: str, goal: Pose, start: PlanState
) -> PushLine | SkillResult:
    """The push of ``block`` from where ``start`` has it to the centre of ``goal``."""
    here = np.asarray(start.poses[block][0][:2], dtype=float)
    there = np.asarray(goal[0][:2], dtype=float)
    if float(np.linalg.norm(there - here)) < MIN_PUSH:
        return SkillResult(
            SkillStatus.NO_TARGET, reason=f"push {block}: it is there already (under 1 cm)"
        )
    return PushLine(here, there, tools.scenario.block(block).size)


def _line_of(tools: Primitives, st: Subtask, start: PlanState) -> PushLine | SkillResult:
    """The push line of ``st`` from ``start``: its block to its bound placement."""
    placement = st.params.placement
    assert placement is not None
    goal = placement_pose(tools.scenario, placement, start.poses)
    return push_line(tools, st.args[0], goal, start)


def swept_blocks(
    tools: Primitives, block: str, start: PlanState, goal_xy: np.ndarray
) -> tuple[str, ...]:
    """The other blocks on the table the pushed block would run into on its way to
    ``goal_xy``: those whose centre comes nearer the line than the two blocks' half diagonals
    (a conservative test: the pushed block keeps its yaw only roughly)."""
    size = tools.scenario.block(block).size
    a = np.asarray(start.poses[block][0][:2], dtype=float)
    b = np.asarray(goal_xy, dtype=float)
    ab = b - a
    out = []
    for name, (pos, _) in start.poses.items():
        if name == block:
            continue
        other = tools.scenario.block(name).size
        if pos[2] - other / 2 > size:  # standing higher than the pushed block's top
            continue
        p = np.asarray(pos[:2], dtype=float)
        t = float(np.clip(np.dot(p - a, ab) / float(np.dot(ab, ab)), 0.0, 1.0))
        if float(np.linalg.norm(a + t * ab - p)) < (size + other) / 2 * math.sqrt(2) * 0.9:
            out.append(name)
    return tuple(sorted(out))
