"""The subtask (paper, Section III-A): its types, its written form and its records.

A subtask tau = (type, params, L_P, L_E, f_target, pi_n, u_n, chi_end). Here it is plain data:
``Subtask`` holds type, objects, object-centric ``params``, ``pre`` (L_P), ``eff`` (L_E), the
motion ``u_n`` and the end state ``chi_end`` (a ``PlanState``); f_target and pi_n are the
type's skill (:mod:`mmrf_cli.skills`). A subtask is written as its type and arguments,
``pick blue`` or ``place green red``, in scenario triggers, tables and logs alike.

This module imports neither numpy nor pybullet at run time, so loading scenarios stays light.
"""

from __future__ import annotations

import math
from collections.abc import Collection, Mapping
from dataclasses import dataclass, field, replace
from enum import Enum
from typing import TYPE_CHECKING, NamedTuple

if TYPE_CHECKING:
    import numpy as np

    from mmrf_cli.core.geometry import Pose
    from mmrf_cli.core.predicates import Fact
    from mmrf_cli.core.state import NumericState


class SubtaskType(str, Enum):
    """The subtask types: the vocabulary of plans, triggers and logs.

    What a type does (its f_target, pi_n, controller body and checks) is its skill, in
    :mod:`mmrf_cli.skills` (one module per type, registered in
    :data:`mmrf_cli.skills.registry.SKILLS`); here it is only a name and the kinds of its
    arguments, so that reading scenarios and PDDL needs no physics.
    """

    MOVE_FREE = "move_free"
    PICK = "pick"
    MOVE_HOLD = "move_hold"
    PLACE = "place"
    PUSH = "push"

    @property
    def signature(self) -> tuple[str, ...]:
        """Argument kinds of the written form: ``place <block> <surface>`` is (block, surface)."""
        return _SIGNATURES[self]

    @property
    def arity(self) -> int:
        """Number of object arguments in the written form (``place green red``: 2)."""
        return len(self.signature)


_SIGNATURES = {
    SubtaskType.MOVE_FREE: ("block",),
    SubtaskType.PICK: ("block",),
    SubtaskType.MOVE_HOLD: ("block", "surface"),
    SubtaskType.PLACE: ("block", "surface"),
    SubtaskType.PUSH: ("block", "region"),
}

SUBTASK_TYPES: tuple[str, ...] = tuple(t.value for t in SubtaskType)


class SubtaskRef(NamedTuple):
    """A subtask named by type and object arguments, e.g. ``place green red``."""

    type: SubtaskType
    args: tuple[str, ...]

    def __str__(self) -> str:
        return " ".join((self.type.value, *self.args))


class Placement(NamedTuple):
    """Where a block goes, relative to the surface it goes onto (^S T_B, object-centric).

    The frame of a block surface is the block's own pose; that of a region its centre on the
    table top, axes as the world's; that of the table its centre, likewise.

    Attributes:
        surface: a block, a region or ``table``.
        position: (3,) block centre in the surface frame [m].
        orientation: (4,) block orientation in the surface frame, quaternion (x, y, z, w).
    """

    surface: str
    position: tuple[float, float, float]
    orientation: tuple[float, float, float, float]


@dataclass(frozen=True)
class SubtaskParams:
    """The object-centric numbers of a subtask: they stay right when objects move.

    Attributes:
        grasp: how the block sits in the gripper (pick, move_hold, place; and move_free, whose
            approach pose is the grasp's, raised).
        placement: where the block goes on its surface (move_hold, place; push, into its
            region).
    """

    grasp: Grasp | None = None
    placement: Placement | None = None


@dataclass(frozen=True, eq=False)
class PlanState:
    """The numeric state chi as planning sees it: a start or end state of a subtask.

    Attributes:
        poses: block name -> pose, every block of the scene.
        q: (7,) arm joint angles [rad].
        held: the block in the gripper and how it sits there, or None.
        obstacles: obstacle name -> pose, as measured when the chain of states began (no
            subtask moves an obstacle).
    """

    poses: Mapping[str, Pose]
    q: tuple[float, ...]
    held: Grasp | None = None
    obstacles: Mapping[str, Pose] = field(default_factory=dict)

    def moved(self, block: str, pose: Pose) -> PlanState:
        """A copy with ``block`` at ``pose``."""
        return replace(self, poses={**self.poses, block: pose})

    def moved_many(self, other: PlanState, blocks: Collection[str]) -> PlanState:
        """A copy with ``blocks`` where ``other`` has them."""
        return replace(self, poses={**self.poses, **{n: other.poses[n] for n in blocks}})

    def same_as(self, other: PlanState, pose: float, q: float, turn: float) -> bool:
        """Whether ``other`` is this state up to small differences: the same held block and
        grasp, the arm within ``q`` [rad] in every joint, every block and obstacle within
        ``pose`` [m] and turned by less than ``turn`` [rad]."""
        a, b = self.held, other.held
        if (a is None) != (b is None) or self.poses.keys() != other.poses.keys():
            return False
        if self.obstacles.keys() != other.obstacles.keys():
            return False
        if max(abs(x - y) for x, y in zip(self.q, other.q, strict=True)) > q:
            return False
        if (
            a is not None
            and b is not None
            and (
                a.block != b.block
                or not poses_near((a.position, a.orientation), (b.position, b.orientation),
                                  pose, turn)
            )
        ):
            return False
        return all(
            poses_near(self.poses[n], other.poses[n], pose, turn) for n in self.poses
        ) and all(
            poses_near(self.obstacles[n], other.obstacles[n], pose, turn) for n in self.obstacles
        )


def poses_near(a: Pose, b: Pose, distance: float, turn: float) -> bool:
    """Whether two poses lie within ``distance`` [m] and turn by less than ``turn`` [rad]
    (unit quaternions: the turn's half-angle cosine is their dot product's magnitude).
    Plain floats: the loop asks this for every block of every subtask every cycle."""
    (px, py, pz), (qx, qy, qz) = a[0], b[0]
    if math.sqrt((px - qx) ** 2 + (py - qy) ** 2 + (pz - qz) ** 2) > distance:
        return False
    o, o2 = a[1], b[1]
    return abs(o[0] * o2[0] + o[1] * o2[1] + o[2] * o2[2] + o[3] * o2[3]) >= math.cos(turn / 2)


class GripperCommand(str, Enum):
    """What the gripper does at the end of a motion segment."""

    OPEN = "open"
    CLOSE = "close"


@dataclass(frozen=True, eq=False)
class Segment:
    """One joint-space path of a motion, the same block held all along.

    Attributes:
        path: (K, 7) waypoints [rad], K >= 2; straight joint-space lines join them.
        held: the block carried along it, or None.
        gripper: the gripper command at its end, or None.
        kind: what the segment is for: "transit", "approach" or "retreat".
        sweep: (L, 2, 3) boxes holding all the arm and its held block sweep along the path
            [m], once computed: a block that moved clear of them leaves the path valid.
    """

    path: np.ndarray
    held: Grasp | None = None
    gripper: GripperCommand | None = None
    kind: str = "transit"
    sweep: np.ndarray | None = None

    @property
    def length(self) -> float:
        """Joint-space length: sum of the Euclidean waypoint distances [rad]."""
        from mmrf_cli.core.path import path_length

        return path_length(self.path)


@dataclass(frozen=True, eq=False)
class Motion:
    """The nominal motion u_n of a subtask: its segments, in order.

    Attributes:
        segments: the joint paths, each with its held block and gripper command.
        planning_time: wall time spent finding it [s].
    """

    segments: tuple[Segment, ...]
    planning_time: float = 0.0

    @property
    def length(self) -> float:
        """Joint-space length of all segments [rad]."""
        return sum(s.length for s in self.segments)

    @property
    def start(self) -> np.ndarray:
        """(7,) first configuration [rad]."""
        return self.segments[0].path[0]

    @property
    def end(self) -> np.ndarray:
        """(7,) last configuration [rad]."""
        return self.segments[-1].path[-1]


@dataclass(frozen=True, eq=False)
class Subtask:
    """A subtask of a plan.

    Attributes:
        type: one of the four subtask types.
        args: its objects, e.g. ("green", "red") for ``place green red``.
        action: the PDDL action it grounds (``place_in`` is a form of ``place``).
        pre: L_P, the facts that must hold before it (State Evaluator predicates only).
        eff: L_E, the facts it makes hold.
        params: its object-centric numbers.
        motion: u_n, once planned.
        end: chi_end, the state it leaves, once planned.
        start: chi_start, the state its params, target and motion were verified from.
    """

    type: SubtaskType
    args: tuple[str, ...]
    action: str
    pre: frozenset[Fact] = frozenset()
    eff: frozenset[Fact] = frozenset()
    params: SubtaskParams = field(default_factory=SubtaskParams)
    motion: Motion | None = None
    end: PlanState | None = None
    start: PlanState | None = None

    @property
    def ref(self) -> SubtaskRef:
        """The subtask's written form, ``place green red``."""
        return SubtaskRef(self.type, self.args)

    def __str__(self) -> str:
        return str(self.ref)


class Grasp(NamedTuple):
    """How a held block sits in the gripper: its pose in the grasp-target (link 11) frame.

    Attributes:
        block: the held block.
        position: (3,) block centre in the grasp-target frame [m].
        orientation: (4,) block orientation in that frame, quaternion.
    """

    block: str
    position: tuple[float, float, float]
    orientation: tuple[float, float, float, float]

    @classmethod
    def from_state(cls, state: NumericState, block: str) -> Grasp:
        """The grasp that holds ``block`` where ``state`` measures it relative to the gripper."""
        from mmrf_cli.core.geometry import relative_pose

        i = state.index(block)
        pos, orn = relative_pose(
            state.gripper_position,
            state.gripper_orientation,
            state.positions[i],
            state.orientations[i],
        )
        return cls(block, tuple(map(float, pos)), tuple(map(float, orn)))  # type: ignore[arg-type]

    @classmethod
    def centered(cls, block: str) -> Grasp:
        """A top-down grasp at the block's centre, its faces aligned with the fingers."""
        return cls(block, (0.0, 0.0, 0.0), (1.0, 0.0, 0.0, 0.0))
