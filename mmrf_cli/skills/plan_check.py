"""Checking a plan independently of the planner that made it: logic level, then motion level.

Symbolic replay: from the start logic state, every subtask's L_P (as the domain gives it for the
subtask's action, not as the subtask records it) must hold in the cumulative state, which each
subtask advances by its action's full PDDL effects (deletes, conditional and quantified effects);
the goal must hold at the end. The replay stops at the first subtask whose L_P fails.

Motion replay (given a planning world and the start state): the planning world starts at the
start poses; for each subtask in order, each segment must start where the previous one ended
(within :data:`CONTINUITY` rad; the first at ``start.q``), stay within the joint limits, carry
the block the gripper holds there, and be collision-free at ``resolution`` with its held block.
Touching is allowed only where it is the point of the segment: the block being grasped during a
pick's approach and retreat, the block being placed and the block it is placed on during a
place's approach and retreat (never the table: a block resting on it stays within the held
block's touching tolerance). After a place's gripper opens, the placed block is put at its pose
in the subtask's end state. Between subtasks the world takes every block pose of the subtask's
end state. Each end state must agree with the subtask: ``end.q`` where the motion ends; a pick
or move_hold holding its block, a move_free or place with the gripper empty; a place leaves its
block resting on its surface (centre height within :data:`REST_TOLERANCE` of the
surface top plus half the block's size, and over the surface: within a block surface's half
size, inside a region, on the table). Subtasks without a motion are skipped (a plan planned only
in part); the next motion's start is then checked against their end state, if they have one.
"""

from __future__ import annotations

import math
from collections.abc import Collection, Iterable, Sequence
from dataclasses import dataclass
from enum import Enum
from typing import TYPE_CHECKING

import numpy as np

from mmrf_cli.core.panda import within_limits
from mmrf_cli.core.predicates import Fact, normalize_predicate
from mmrf_cli.core.subtask import GripperCommand, PlanState, Segment, Subtask
from mmrf_cli.errors import MmrfError
from mmrf_cli.logic.subtask_logic import SymbolicReplay, infer_objects, subtask_of
from mmrf_cli.logic.symbolic import GroundAction
from mmrf_cli.pddl.model import Domain
from mmrf_cli.skills.registry import skill_of

if TYPE_CHECKING:
    from mmrf_cli.sim.planning_world import PlanningWorld

#: Largest joint jump between consecutive segments that still counts as continuous [rad].
CONTINUITY = 1e-6
#: Largest error of a placed block's centre height from resting on its surface [m].
REST_TOLERANCE = 0.002
#: Segment kinds during which the manipulated objects may be touched.
_CONTACT_KINDS = frozenset({"approach", "push", "retreat"})


class CheckStatus(str, Enum):
    """The verdict on a plan."""

    VALID = "valid"  # no problem found
    INVALID = "invalid"  # see the problems


@dataclass(frozen=True)
class PlanCheck:
    """The verdict on a plan.

    Attributes:
        status: VALID when no problem was found.
        problems: one line per problem, each naming the subtask (1-based index and written
            form) and what failed.
        motions_checked: how many subtasks had their motion replayed.
    """

    status: CheckStatus
    problems: tuple[str, ...] = ()
    motions_checked: int = 0

    def __bool__(self) -> bool:
        """Whether the plan passed the check."""
        return self.status is CheckStatus.VALID


def check_plan(
    domain: Domain,
    plan: Sequence[Subtask],
    start_logic: frozenset[Fact],
    goal: Iterable[Fact],
    *,
    world: PlanningWorld | None = None,
    start: PlanState | None = None,
    resolution: float = 0.005,
) -> PlanCheck:
    """Checks a plan at the logic level and, given ``world`` and ``start``, the motion level.

    Args:
        domain: the parsed domain the plan's actions come from.
        plan: the subtasks, in order.
        start_logic: the logic state the plan starts from (solver facts may be included).
        goal: the facts that must hold at the end.
        world: the planning world to replay motions in (its block poses are restored after).
        start: the numeric state the plan starts from.
        resolution: largest joint step between collision-checked configurations [rad].

    Returns:
        The verdict; a bad plan is a verdict, not an exception.

    Raises:
        MmrfError: only one of ``world`` and ``start`` is given, or ``resolution`` <= 0.
    """
    if (world is None) != (start is None):
        raise MmrfError("the motion replay needs both a planning world and a start state")
    if not resolution > 0:
        raise MmrfError(f"resolution must be > 0 rad, got {resolution!r}")
    goal_facts = tuple(_canonical(goal))
    problems = _symbolic(domain, tuple(plan), frozenset(_canonical(start_logic)), goal_facts, world)
    checked = 0
    if world is not None and start is not None:
        saved = {b.name: world.block_pose(b.name) for b in world.scenario.blocks}
        obstacles = {o.name: world.obstacle_pose(o.name) for o in world.scenario.obstacles}
        try:
            motion_problems, checked = _MotionReplay(world, resolution).run(tuple(plan), start)
        finally:
            for name, (position, orientation) in saved.items():
                world.set_block_pose(name, position, orientation)
            world.set_obstacles(obstacles)
        problems += motion_problems
    status = CheckStatus.INVALID if problems else CheckStatus.VALID
    return PlanCheck(status, tuple(problems), checked)


def _canonical(facts: Iterable[Fact]) -> Iterable[Fact]:
    return (Fact(normalize_predicate(f.predicate), tuple(f.args)) for f in facts)


def _name(i: int, subtask: Subtask) -> str:
    return f"subtask {i + 1} ({subtask})"


def _facts(facts: Iterable[Fact]) -> str:
    return ", ".join(sorted(str(f) for f in facts))


def _symbolic(
    domain: Domain,
    plan: tuple[Subtask, ...],
    start_logic: frozenset[Fact],
    goal: tuple[Fact, ...],
    world: PlanningWorld | None,
) -> list[str]:
    actions = [GroundAction(s.action, tuple(s.args)) for s in plan]
    objects = world.scenario.object_types() if world is not None else {}
    try:
        inferred = infer_objects(domain, (*start_logic, *goal), actions)
        objects = {**inferred, **objects}
        replay = SymbolicReplay(domain, objects)
    except MmrfError as e:
        return [f"the plan's objects are inconsistent: {e}"]
    state = replay.to_atoms(start_logic)
    spell = replay.vocab.spelling
    problems: list[str] = []
    for i, (subtask, action) in enumerate(zip(plan, actions, strict=True)):
        try:
            expected = subtask_of(domain, action)
        except MmrfError as e:
            problems.append(f"{_name(i, subtask)}: {e}")
            return problems
        # A recorded L_P may hold more than the action's own: what the rest of the plan needs
        # from before the subtask (subtask_logic.regress_preconditions); all of it must hold.
        if not subtask.pre >= expected.pre or subtask.eff != expected.eff:
            problems.append(
                f"{_name(i, subtask)}: records L_P {{{_facts(subtask.pre)}}}, L_E "
                f"{{{_facts(subtask.eff)}}} but the domain's {action.name} gives L_P "
                f"{{{_facts(expected.pre)}}}, L_E {{{_facts(expected.eff)}}}"
            )
        required = subtask.pre | expected.pre
        missing = [f for f in required if (spell.get(f.predicate), *f.args) not in state]
        if missing:
            after = f"after subtask {i}" if i else "at the start"
            problems.append(f"{_name(i, subtask)}: L_P not met: {_facts(missing)} false {after}")
            return problems
        state = replay.apply_atoms(state, action)
    end = replay.to_facts(state)
    unmet = [f for f in goal if f not in end]
    if unmet:
        after = f"after subtask {len(plan)}" if plan else "at the start (empty plan)"
        problems.append(f"goal not reached: {_facts(unmet)} false {after}")
    return problems


_UNKNOWN = object()  # what the gripper holds, or where the arm is, when no record says


class _MotionReplay:
    """Replays the subtasks' motions in a planning world; collects problems."""

    def __init__(self, world: PlanningWorld, resolution: float) -> None:
        self.world = world
        self.resolution = resolution
        self.blocks = {b.name: b for b in world.scenario.blocks}
        self.regions = {r.name: r for r in world.scenario.regions}
        self.problems: list[str] = []

    def run(self, plan: tuple[Subtask, ...], start: PlanState) -> tuple[list[str], int]:
        missing = sorted(set(self.blocks) - set(start.poses))
        if missing:
            self.problems.append(f"the start state has no pose for {', '.join(missing)}")
        self._set_poses("the start state", start)
        q: np.ndarray | None = np.asarray(start.q, dtype=float)
        held: object = start.held.block if start.held is not None else None
        checked = 0
        for i, subtask in enumerate(plan):
            name = _name(i, subtask)
            if subtask.motion is not None:
                checked += 1
                q, held = self._motion(name, subtask, q, held, first=i == 0)
            end = subtask.end
            if end is not None:
                self._end(name, subtask, end)
                self._set_poses(f"{name}: end state", end)
                q = np.asarray(end.q, dtype=float)
                held = end.held.block if end.held is not None else None
            elif subtask.motion is None:
                q, held = None, _UNKNOWN
        return self.problems, checked

    def _set_poses(self, what: str, state: PlanState) -> None:
        self.world.set_obstacles(state.obstacles)
        for block, (position, orientation) in state.poses.items():
            if block not in self.blocks:
                self.problems.append(
                    f"{what}: unknown block {block!r} (blocks: {', '.join(self.blocks)})"
                )
                continue
            self.world.set_block_pose(block, position, orientation)

    def _motion(
        self, name: str, subtask: Subtask, q: np.ndarray | None, held: object, first: bool
    ) -> tuple[np.ndarray | None, object]:
        assert subtask.motion is not None
        contact = skill_of(subtask).may_touch(subtask, self.blocks)
        for j, seg in enumerate(subtask.motion.segments, start=1):
            where = f"{name}: segment {j} ({seg.kind})"
            path = np.asarray(seg.path, dtype=float)
            if path.ndim != 2 or path.shape[1] != 7 or len(path) < 2:
                self.problems.append(
                    f"{where}: path of shape {path.shape}, expected (K, 7), K >= 2"
                )
                return None, _UNKNOWN
            if q is not None:
                jump = float(np.max(np.abs(path[0] - q)))
                if jump > CONTINUITY:
                    before = "the start state" if first and j == 1 else "the motion before"
                    self.problems.append(
                        f"{where}: starts {jump:.3g} rad away from where {before} ends "
                        f"(continuity tolerance {CONTINUITY:g} rad)"
                    )
            outside = [k for k, waypoint in enumerate(path, start=1) if not within_limits(waypoint)]
            if outside:
                self.problems.append(f"{where}: waypoint {outside[0]} is outside the joint limits")
            carried = seg.held.block if seg.held is not None else None
            if held is not _UNKNOWN and carried != held:
                self.problems.append(
                    f"{where}: carries {carried or 'nothing'} but the gripper holds "
                    f"{held or 'nothing'} there"
                )
            allowed = contact if seg.kind in _CONTACT_KINDS else frozenset()
            collision = self._collision(path, seg, allowed)
            if collision:
                self.problems.append(f"{where}: {collision}")
            q, held = path[-1], carried
            if seg.gripper is GripperCommand.CLOSE:
                held = subtask.args[0]
            elif seg.gripper is GripperCommand.OPEN:
                released, held = carried, None
                end = subtask.end
                if released is not None and end is not None and released in end.poses:
                    self.world.set_block_pose(released, *end.poses[released])
        return q, held

    def _collision(self, path: np.ndarray, seg: Segment, allowed: Collection[str]) -> str:
        """Where the path first collides, described; "" when it is collision-free."""
        world, res = self.world, self.resolution
        for k in range(len(path) - 1):
            a, b = path[k], path[k + 1]
            if world.check_motion(a, b, seg.held, allowed, res):
                continue
            n = max(1, math.ceil(float(np.max(np.abs(b - a))) / res))
            for step in range(n + 1):
                q_bad = a + (b - a) * (step / n)
                found = world.collisions(q_bad, seg.held, allowed)
                if found:
                    c = found[0]
                    hit = f"robot link {c.link_b}" if c.b == "robot" else c.b
                    who = f"robot link {c.link_a}" if c.a == "robot" else f"held {c.a}"
                    return (
                        f"collides between waypoints {k + 1} and {k + 2} ({step / n:.0%} of the "
                        f"way): {who} hits {hit}, {-c.distance * 1000:.1f} mm deep"
                    )
        return ""

    def _end(self, name: str, subtask: Subtask, end: PlanState) -> None:
        block = subtask.args[0] if subtask.args else None
        holding = end.held.block if end.held is not None else None
        skill = skill_of(subtask)
        if skill.holds_after:
            if holding != block:
                self.problems.append(
                    f"{name}: end state holds {holding or 'nothing'}, expected {block}"
                )
        elif holding is not None:
            self.problems.append(f"{name}: end state holds {holding}, expected nothing")
        if subtask.motion is not None:
            jump = float(np.max(np.abs(np.asarray(end.q, dtype=float) - subtask.motion.end)))
            if jump > CONTINUITY:
                self.problems.append(
                    f"{name}: end state's q is {jump:.3g} rad from the motion's end"
                )
        if skill.releases and len(subtask.args) == 2:
            reason = self._rest_problem(subtask.args[0], subtask.args[1], end)
            if reason:
                self.problems.append(f"{name}: end state {reason}")

    def _rest_problem(self, block: str, surface: str, end: PlanState) -> str:
        """Why ``block`` does not rest on ``surface`` in ``end``; "" when it does."""
        if block not in self.blocks:
            return f"names unknown block {block!r} (blocks: {', '.join(self.blocks)})"
        if block not in end.poses:
            return f"has no pose for {block}"
        (x, y, z), _ = end.poses[block]
        if surface in self.blocks:
            if surface not in end.poses:
                return f"has no pose for {surface}"
            (sx, sy, sz), _ = end.poses[surface]
            half = self.blocks[surface].size / 2
            top, over = sz + half, math.hypot(x - sx, y - sy) <= half
        elif surface in self.regions:
            top, over = 0.0, self.regions[surface].contains(x, y)
        elif surface == "table":
            top, over = 0.0, self.world.scenario.table.contains(x, y)
        else:
            return f"names unknown surface {surface!r}"
        if not over:
            return f"has {block} at ({x:.3f}, {y:.3f}) m, not over {surface}"
        dz = z - (top + self.blocks[block].size / 2)
        if abs(dz) > REST_TOLERANCE:
            return (
                f"has {block} {dz * 1000:+.1f} mm from resting on {surface} "
                f"(tolerance {REST_TOLERANCE * 1000:g} mm)"
            )
        return ""
