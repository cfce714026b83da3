"""What a skill's controller body is made of (paper, Section III-D): the :class:`Executor`'s
steps on the physics world, and the execution failures a body raises (paper, Fig. 5).

A step tracks a path with the controller's law (rest-to-rest quintics from the measured
configuration), works the gripper, or re-aims a descent at the live pose of its block or
surface (the same, optionally noisy, measurement the State Evaluator reads; a shift beyond
:data:`SHIFT_ABOVE` is made at the approach height first, then the arm goes straight down, as
planned; re-aimed descents are not collision-checked). The Robot Controller
(:class:`mmrf_cli.components.robot_controller.RobotController`) runs a skill's body one physics
step per ``yield``; an :class:`ExecutionFailure` tells it how to leave the robot safe.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING

import numpy as np

from mmrf_cli.core.geometry import (
    Pose,
    compose_pose,
    cube_upright,
    gripper_yaw,
    quat_angle,
    quat_conjugate,
    quat_multiply,
    quat_rotate,
    wrap_angle,
    yaw_quaternion,
)
from mmrf_cli.core.panda import FINGER_OPEN
from mmrf_cli.core.state import NumericState
from mmrf_cli.core.subtask import Grasp, Subtask
from mmrf_cli.motion.tracker import Halt, Reroute, Tracker
from mmrf_cli.motion.trajectory import GRIPPER_TIME
from mmrf_cli.sim.kinematics import Kinematics
from mmrf_cli.sim.world import World
from mmrf_cli.skills.primitives import DESCENT_LIMIT
from mmrf_cli.skills.surfaces import placement_pose

if TYPE_CHECKING:
    from mmrf_cli.skills.detour import Rerouter
    from mmrf_cli.skills.guard import ObstacleGuard

#: A block (or surface) farther than this from where it was planned is not chased [m].
RETARGET_LIMIT = 0.06
#: Re-aimed by more than this, the arm shifts at the approach height, then descends [m].
SHIFT_ABOVE = 0.005
#: A re-aimed descent ends this close to the live target at least [m]: placing and grasping
#: tolerate millimetres, and the planned end was farther off by the shift it corrects.
AIM_TOLERANCE = 0.002
#: Closer than this (and turned less than SAME_TURN) to the planned target: follow the plan [m].
SAME_TARGET = 1e-4
SAME_TURN = 1e-3  # [rad]
#: The arm may start this far from the planned start of a subtask; farther fails it [rad].
START_LIMIT = 0.1
#: A tracking error above this means the arm is blocked [rad].
STALL_ERROR = 0.05
#: The gripper tip within this of the target after a descent, or something is in the way [m].
REACH_TOLERANCE = 0.01
#: The gripper counts as open within this of its full width [m].
OPEN_TOLERANCE = 0.002
#: Detours at most in one motion; then the arm stops as without re-routing.
MOST_DETOURS = 3
#: Longest wait for the gripper to open [s].
OPEN_TIME = 1.0
#: Longest wait for the camera's next frame before a descent, in frame periods.
LOOK_FRAMES = 1.5
#: Gripper width within this of the block's size when it holds the block [m].
GRIP_TOLERANCE = 0.01
#: The held block's centre within this of the grasp point [m].
GRASP_DISTANCE = 0.03


class ExecutionFailure(Exception):
    """Ends a subtask early: why, and how to leave the robot safe.

    Args:
        reason: what went wrong, in words (the subtask's name is added by the controller).
        safe_q: (7,) configuration to go back to [rad], or None to hold still where it is.
        open_gripper: open the gripper first.
        obstacle: the obstacle the arm stopped short of, if that is what happened.
        doubt: the block whose estimate the failure puts in doubt (a grasp that closed on
            nothing, a block that is not where it was put), if any.
    """

    def __init__(
        self,
        reason: str,
        safe_q: np.ndarray | None,
        open_gripper: bool,
        obstacle: str = "",
        doubt: str = "",
    ) -> None:
        super().__init__(reason)
        self.reason = reason
        self.safe_q = safe_q
        self.open_gripper = open_gripper
        self.obstacle = obstacle
        self.doubt = doubt


class Executor:
    """The steps a skill's body composes on the physics world: tracking paths, the gripper,
    re-aiming a descent at live poses, and the checks between.

    Args:
        world: the physics world.
        tracker: follows joint paths with the controller's tracking law.
        kinematics: gives the IK for re-aimed descents (built on first use).
        guard: checks the coming stretch of every path against the measured obstacles, or
            None (a scene without obstacles).
        rerouter: plans a detour when the guard sees an obstacle ahead of a transit, or None
            (the arm stops).
    """

    def __init__(
        self,
        world: World,
        tracker: Tracker,
        kinematics: Callable[[], Kinematics],
        guard: ObstacleGuard | None = None,
        rerouter: Rerouter | None = None,
    ) -> None:
        self.world = world
        self.tracker = tracker
        self._kinematics = kinematics
        self.guard = guard
        self.rerouter = rerouter
        #: What the arm is doing: idle, transit, look, approach, close, open, retreat, recover.
        self.phase = "idle"
        self._aimed = np.zeros(3)  # where the last descent aims the gripper [m]
        self._above: np.ndarray | None = None  # where a shifted descent left its line

    def begin(self) -> None:
        """Forgets the last subtask's aim: a new subtask starts."""
        self._above = None

    def sense(self) -> NumericState:
        """The measured numeric state now (the State Evaluator's, noise included)."""
        return self.world.numeric_state()

    def follow(
        self,
        path: np.ndarray,
        phase: str,
        where: str,
        *,
        back: np.ndarray | None = None,
        open_gripper: bool = False,
        held: Grasp | None = None,
    ) -> Iterator[None]:
        """Tracks the (K, 7) ``path`` [rad] as ``phase`` (carrying ``held``); a blocked arm
        fails the subtask ("the arm is blocked ``where``"), leaving it ``back`` at a
        configuration (the gripper opened first if ``open_gripper``) or, with no ``back``,
        where it is. An obstacle the guard sees ahead stops the arm on its path and fails
        the subtask naming it, the arm held where it stopped; on a transit, the
        :attr:`rerouter` (if any) is asked for a detour first."""
        self.phase = phase
        watch = self.guard.watch(held) if self.guard is not None else None
        reroute = self._reroute(held) if phase == "transit" else None
        error = yield from self.tracker.follow(
            path, stall=STALL_ERROR, watch=watch, reroute=reroute
        )
        if isinstance(error, Halt):
            where_to = f"{error.ahead:.2f} s ahead" if error.ahead > 0 else "where the arm is"
            miss = f"; {self.rerouter.miss}" if reroute and self.rerouter.miss else ""
            raise ExecutionFailure(
                f"stopped short of the obstacle {error.obstacle} {where}: the path "
                f"{where_to} comes within {max(error.distance, 0.0) * 100:.1f} cm of it{miss}",
                None,
                False,
                obstacle=error.obstacle,
            )
        if error is not None:
            raise ExecutionFailure(
                f"the arm is blocked {where} (tracking error {error:.3f} rad): "
                "something is in the way",
                back,
                open_gripper,
            )

    def _reroute(self, held: Grasp | None) -> Reroute | None:
        """The detours of one motion (:class:`_Detours`), or None without a rerouter."""
        return None if self.rerouter is None else _Detours(self.rerouter, held)

    def look(self) -> Iterator[None]:
        """Holds the arm still for the camera's next frame (``sensing.mode: camera``; at once
        with the ground truth): a descent aims at a frame taken with the arm above its target,
        not at one from before the arm got there or before a person moved the block."""
        camera = self.world.camera
        if camera is None:
            return
        self.phase = "look"
        frames = camera.frames
        wait = round(LOOK_FRAMES / (camera.sensor.spec.rate * self.world.time_step))
        yield from self.tracker.hold(wait, until=lambda _: camera.frames > frames)

    def close_gripper(self) -> Iterator[None]:
        """Closes the gripper and holds while the grasp forms (:data:`GRIPPER_TIME`)."""
        self.phase = "close"
        self.world.close_gripper()
        yield from self.tracker.hold(round(GRIPPER_TIME / self.world.time_step))

    def open_gripper(self) -> Iterator[None]:
        """Opens the gripper until it is open; fails the subtask after :data:`OPEN_TIME`."""
        self.phase = "open"
        self.world.open_gripper()
        if not (
            yield from self.tracker.hold(round(OPEN_TIME / self.world.time_step), until=is_open)
        ):
            width = self.world.gripper_width * 1e3
            raise ExecutionFailure(f"the gripper did not open (width {width:.1f} mm)", None, False)

    def check_start(self, q_start: np.ndarray) -> None:
        """Fails the subtask when the arm is more than :data:`START_LIMIT` from ``q_start``."""
        offset = float(np.max(np.abs(q_start - self.world.q)))
        if offset > START_LIMIT:
            raise ExecutionFailure(
                f"the arm is {offset:.2f} rad from the start of the planned motion "
                f"(more than {START_LIMIT} rad): plan it from where the arm is",
                None,
                False,
            )

    def aim(
        self,
        path: np.ndarray,
        held: tuple[np.ndarray, np.ndarray],
        target: Pose,
        what: str,
    ) -> np.ndarray:
        """The descent ``path`` re-aimed so that a block held as ``held`` ((3,) position and
        (4,) orientation in the grasp-target frame) ends at ``target``, the live pose of
        ``what``. A shift beyond :data:`SHIFT_ABOVE` is made at the approach height first
        (:meth:`retreat` comes back the same way); beyond :data:`RETARGET_LIMIT` the subtask
        fails. Re-aimed descents are not collision-checked."""
        held_pos, held_orn = held
        inv_orn = quat_conjugate(np.asarray(held_orn, dtype=float))
        inv_pos = -quat_rotate(inv_orn, np.asarray(held_pos, dtype=float))
        pos, orn = compose_pose(np.asarray(target[0]), np.asarray(target[1]), inv_pos, inv_orn)
        kin = self._kinematics()
        plan_pos, plan_orn = kin.fk(path[-1])
        pos, orn = _nearest_quarter_turn(pos, orn, np.asarray(target[0]), plan_orn)
        self._aimed = pos
        offset = float(np.linalg.norm(pos - plan_pos))
        if offset < SAME_TARGET and quat_angle(orn, plan_orn) < SAME_TURN:
            return path
        if offset > RETARGET_LIMIT:
            raise ExecutionFailure(
                f"{what} is {offset * 100:.1f} cm from where it was planned "
                f"(more than {RETARGET_LIMIT * 100:.0f} cm): plan the subtask again",
                None,
                False,
            )
        q_at = self._ik(kin, pos, orn, path[-1], what)
        if offset <= SHIFT_ABOVE:
            return np.vstack([path[:-1], q_at])
        rise = float(kin.fk(path[0])[0][2] - plan_pos[2])
        self._above = self._ik(kin, pos + np.array([0.0, 0.0, rise]), orn, path[0], what)
        return np.array([path[0], self._above, q_at])

    @staticmethod
    def _ik(
        kin: Kinematics, pos: np.ndarray, orn: np.ndarray, seed: np.ndarray, what: str
    ) -> np.ndarray:
        """The configuration at ``pos``, ``orn`` on the branch of ``seed``: the re-aimed
        descent is the straight joint-space line to it, unchecked, so one on another branch
        (IK's restarts find those near the joint limits) would swing the arm through the
        scene instead of going down. The branch's own answer is taken to within
        :data:`AIM_TOLERANCE` (a planned target at a joint limit may have no exact one)."""
        result = kin.ik(pos, orn, seed)
        if not (result and _same_branch(result.q, seed)):
            near = kin.ik(pos, orn, seed, tolerance=AIM_TOLERANCE, rounds=1)
            result = near if near else result
        if not result:
            raise ExecutionFailure(
                f"{what} is out of reach where it is now (IK error {result.error * 1e3:.1f} mm)",
                None,
                False,
            )
        q = np.asarray(result.q, dtype=float)
        if not _same_branch(q, seed):
            turn = float(np.max(np.abs(q - seed)))
            raise ExecutionFailure(
                f"{what} is within reach where it is now only on another branch of the arm "
                f"(a joint would turn {turn:.2f} rad, more than {DESCENT_LIMIT}): "
                "plan the subtask again",
                None,
                False,
            )
        return q

    def retreat(self, path: np.ndarray) -> np.ndarray:
        """The ascent ``path``, back through the approach-height point of a shifted descent."""
        if self._above is None:
            return path
        return np.vstack([path[:1], self._above, path[1:]])

    def check_reach(self, back: np.ndarray | None, open_gripper: bool) -> None:
        """Fails the subtask when the gripper stopped more than :data:`REACH_TOLERANCE` short of
        where :meth:`aim` aimed it (going ``back``, opening the gripper if asked)."""
        gap = float(np.linalg.norm(self.world.grasp_pose()[0] - self._aimed))
        if gap > REACH_TOLERANCE:
            raise ExecutionFailure(
                f"the gripper stopped {gap * 100:.1f} cm short of its target: "
                "something is in the way",
                back,
                open_gripper,
            )


def _same_branch(q: np.ndarray, seed: np.ndarray) -> bool:
    """Whether ``q`` is within a descent's joint turn of ``seed`` (both (7,) [rad])."""
    return float(np.max(np.abs(np.asarray(q, dtype=float) - seed))) <= DESCENT_LIMIT


class _Detours:
    """The detours of one motion, carrying ``held``: at most MOST_DETOURS (a quicker way
    taken while one runs counts too), then the arm stops."""

    def __init__(self, rerouter: Rerouter, held: Grasp | None) -> None:
        self.rerouter, self.held, self.taken = rerouter, held, 0

    def __call__(
        self, start: np.ndarray, lead: float, goal: np.ndarray, halt: Halt
    ) -> tuple[tuple[np.ndarray, float], ...] | None:
        if self.taken >= MOST_DETOURS:
            self.rerouter.miss = f"no detour ({MOST_DETOURS} taken in this motion already)"
            return None
        legs = self.rerouter.plan(start, lead, goal, halt.obstacle, self.held)
        self.taken += legs is not None
        return legs

    def shorter(
        self, start: np.ndarray, lead: float, goal: np.ndarray, remaining: float
    ) -> tuple[tuple[np.ndarray, float], ...] | None:
        if self.taken >= MOST_DETOURS:
            return None
        legs = self.rerouter.shorter(start, lead, goal, remaining, self.held)
        self.taken += legs is not None
        return legs


def off_placement(ctl: Executor, st: Subtask) -> np.ndarray:
    """(3,) where ``st``'s block is measured now, less the pose its placement gives in the
    measured scene [m]: how far a place or a push left it from where it was to go."""
    block, placement = st.args[0], st.params.placement
    assert placement is not None
    state = ctl.sense()
    target, _ = placement_pose(ctl.world.scenario, placement, measured_poses(state))
    return state.position(block) - np.asarray(target, dtype=float)


def measured_poses(state: NumericState) -> dict[str, Pose]:
    """Block name -> measured pose, upright as planning sees a cube (:func:`cube_upright`)."""
    out: dict[str, Pose] = {}
    for i, name in enumerate(state.blocks):
        (x, y, z), (qx, qy, qz, qw) = state.positions[i], cube_upright(state.orientations[i])
        out[name] = ((float(x), float(y), float(z)), (float(qx), float(qy), float(qz), float(qw)))
    return out


def check_held(ctl: Executor, st: Subtask, what: str, *, open_gripper: bool) -> None:
    """Fails ``st`` (``what`` happened to its block) unless the gripper holds its block."""
    block = st.args[0]
    state = ctl.sense()
    size = ctl.world.scenario.block(block).size
    gap = float(np.linalg.norm(state.position(block) - state.gripper_position))
    if gap > GRASP_DISTANCE or abs(state.gripper_width - size) > GRIP_TOLERANCE:
        raise ExecutionFailure(
            f"{block} {what} (width {state.gripper_width * 1e3:.1f} mm, "
            f"{gap * 100:.1f} cm from the gripper)",
            None,
            open_gripper,
        )


def is_open(positions: np.ndarray) -> bool:
    """Whether the gripper is open, from the (9,) movable joints' positions."""
    return float(positions[7:].sum()) >= 2 * FINGER_OPEN - OPEN_TOLERANCE


def _nearest_quarter_turn(
    pos: np.ndarray, orn: np.ndarray, centre: np.ndarray, ref_orn: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The gripper pose turned about the cube's vertical axis by the quarter turns that bring
    its yaw nearest ``ref_orn``'s: a cube held so is held the same, with the least wrist turn."""
    turns = round(wrap_angle(gripper_yaw(ref_orn) - gripper_yaw(orn)) / (math.pi / 2))
    if turns == 0:
        return pos, orn
    rot = np.array(yaw_quaternion(turns * math.pi / 2))
    return centre + quat_rotate(rot, pos - centre), quat_multiply(rot, orn)
