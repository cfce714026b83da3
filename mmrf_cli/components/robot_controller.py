"""Robot Controller (paper, Section III-D): executes the first subtask of the actual plan.

u_a = pi_a(chi_curr, u_n): the subtask's planned motion u_n is time-parameterized (rest-to-rest
quintics, :func:`mmrf_cli.motion.trajectory.time_parameterize`) from the arm's measured
configuration
and tracked by a law of :mod:`mmrf_cli.motion.control_laws` (joint impedance by computed torque, or
position control). Pick and place follow the objects' live poses: a descent is re-aimed at
the grasp of the block where it is measured now (or at the placement on the surface where it
is now), then the gripper closes (and holds 0.5 s before lifting) or opens (until it is open).

Execution failures (paper, Fig. 5) end the subtask with status FAILED and a reason naming it:
the gripper closed on nothing or on something else, the block did not rise with the gripper,
a carried block slipped out, the block did not come to rest where it was placed, the arm was
blocked, the block moved more than :data:`RETARGET_LIMIT` since planning. The robot is then
left safe: for pick and place, gripper open (a place still holding keeps it) and back at the
subtask's start above the block; elsewhere, held still where it is. A failure is not a plan
failure: the executive runs the subtask again when its preconditions hold.

Stepping contract (the executive owns the clock and the world)::

    controller.start(subtask)
    while controller.step() is ControllerStatus.RUNNING:   # reads the state, sets commands
        world.step()                                        # the executive advances physics

``step()`` sets the motor commands for exactly one physics step; the executive then calls
``world.step()`` once (and may apply interference between the two). A subtask is never
switched in the middle: while :attr:`RobotController.busy`, ``start`` raises MmrfError. When
``step()`` returns DONE or FAILED the arm is handed back to the world's position motors,
holding its last configuration, so the world can be stepped with no controller in the loop
(the robot holds still while a framework plans).

While busy, call ``step()`` before every ``world.step()``: an applied torque lasts one physics
step only, so physics stepped without it (e.g. :meth:`mmrf_cli.sim.world.World.apply` with its
default ``settle``; pass ``settle=0`` while busy and let the loop settle) lets the arm sag in
impedance mode. The controller's clock counts its ``step()`` calls, so it resumes the
reference where it left it. :meth:`mmrf_cli.sim.world.World.restore` re-sends the world's tracked
position targets (in impedance mode, the hold from before the subtask): restore before
``step()``, never between it and ``world.step()``, and the next command switches them off
again. The controller's progress is not in a snapshot: :meth:`RobotController.abort` before
restoring one taken at another moment.

Live poses come from :meth:`mmrf_cli.sim.world.World.numeric_state`, the same (optionally noisy)
measurement the State Evaluator reads. Re-aimed descents are not collision-checked: a shift
beyond :data:`SHIFT_ABOVE` is made at the approach height first, then the arm goes straight
down, as planned.
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from dataclasses import dataclass
from enum import Enum

import numpy as np

from mmrf_cli.core.geometry import (
    Pose,
    compose_pose,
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
from mmrf_cli.core.subtask import Subtask
from mmrf_cli.errors import MmrfError
from mmrf_cli.motion.control_laws import NATURAL_FREQUENCY, Tracker
from mmrf_cli.motion.control_modes import make_law
from mmrf_cli.motion.trajectory import GRIPPER_TIME, for_motion
from mmrf_cli.sim.client import ClientOwner
from mmrf_cli.sim.kinematics import Kinematics
from mmrf_cli.sim.scene import add_robot
from mmrf_cli.sim.world import World
from mmrf_cli.skills.execution import ExecutionFailure
from mmrf_cli.skills.registry import skill_of

#: A block (or surface) farther than this from where it was planned is not chased [m].
RETARGET_LIMIT = 0.06
#: Re-aimed by more than this, the arm shifts at the approach height, then descends [m].
SHIFT_ABOVE = 0.005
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
#: Longest wait for the gripper to open [s].
OPEN_TIME = 1.0


class ControllerStatus(str, Enum):
    """Where the execution of a subtask stands."""

    RUNNING = "running"
    DONE = "done"
    FAILED = "failed"


@dataclass(frozen=True)
class ExecutionResult:
    """How the execution of one subtask went.

    Attributes:
        subtask: its written form, ``pick blue``.
        status: DONE or FAILED.
        reason: why it failed, naming the subtask ("" when done).
        duration: simulated time from start to end [s].
        max_error: largest joint tracking error, max over joints and steps [rad].
        mean_error: mean over steps of the largest joint error [rad].
        path_length: joint-space length of the executed arm trajectory [rad].
    """

    subtask: str
    status: ControllerStatus
    reason: str
    duration: float
    max_error: float
    mean_error: float
    path_length: float

    @property
    def ok(self) -> bool:
        """Whether the subtask was done."""
        return self.status is ControllerStatus.DONE


class _KinematicsModel(ClientOwner):
    """A Panda alone in a private client, for the controller's IK of re-aimed descents."""

    def __init__(self, world: World) -> None:
        cid = self._open_client()
        robot = add_robot(cid, world.scenario.robot, self_collision=False)
        self.kinematics = Kinematics(cid, robot, seed=world.seed)


class RobotController:
    """Executes one subtask at a time on the physics world (see the module docstring).

    Args:
        world: the physics world.
        mode: tracking law, a key of :data:`mmrf_cli.motion.control_modes.CONTROL_MODES`.
        speed: fraction of the Panda's velocity and acceleration limits, in (0, 1]; default
            the scenario's ``robot.speed``.
        kinematics: IK for re-aimed descents, on a Panda of the same base in another client
            (e.g. a planning world's); default a private one, built on the first pick or place.
        natural_frequency: wn of the impedance law [rad/s].
    """

    def __init__(
        self,
        world: World,
        *,
        mode: str = "impedance",
        speed: float | None = None,
        kinematics: Kinematics | None = None,
        natural_frequency: float = NATURAL_FREQUENCY,
    ) -> None:
        self.world = world
        self.speed = world.scenario.robot.speed if speed is None else float(speed)
        if not 0.0 < self.speed <= 1.0:
            raise MmrfError(
                f"speed must be in (0, 1] (a fraction of the joint limits), got {speed}"
            )
        self.mode = mode
        law = make_law(mode, world, natural_frequency=natural_frequency)
        self._tracker = Tracker(world, law, self.speed)
        self._kinematics = kinematics
        self._model: _KinematicsModel | None = None
        self._program: Iterator[None] | None = None
        self._subtask: Subtask | None = None
        self._result: ExecutionResult | None = None
        self._phase = "idle"

    # ----- state ----------------------------------------------------------------------------
    @property
    def busy(self) -> bool:
        """Whether a subtask is being executed (``start`` refuses another until it ends)."""
        return self._program is not None

    @property
    def subtask(self) -> Subtask | None:
        """The subtask being executed, or None."""
        return self._subtask if self.busy else None

    @property
    def phase(self) -> str:
        """What the controller is doing: idle, transit, approach, close, open, retreat, recover."""
        return self._phase

    @property
    def result(self) -> ExecutionResult | None:
        """The result of the last subtask that ended, or None."""
        return self._result

    # ----- running --------------------------------------------------------------------------
    def start(self, subtask: Subtask) -> None:
        """Begins executing ``subtask``; then call :meth:`step` once per physics step.

        Raises:
            MmrfError: a subtask is still running, or ``subtask`` has no motion or lacks the
                grasp or placement its type needs.
        """
        if self._program is not None:
            raise MmrfError(
                f"cannot start {subtask}: the controller is executing {self._subtask} and never "
                "switches subtasks in the middle of one; wait until step() returns done or failed"
            )
        _check_subtask(subtask, self.world)
        self._subtask = subtask
        self._result = None
        self._reason = ""
        self._start_time = self.world.time
        self._above: np.ndarray | None = None  # where a shifted descent left its straight line
        self._tracker.reset()
        self._program = self._run(subtask)

    def step(self) -> ControllerStatus:
        """Reads the robot's state and sets its commands for the next physics step.

        Returns:
            RUNNING, or DONE / FAILED when the subtask ended (then :attr:`result` says how,
            and the world's position motors hold the arm).
        """
        if self._program is None:
            raise MmrfError("step() without a subtask: call start(subtask) first")
        try:
            next(self._program)
        except StopIteration:
            return self._finish()
        except BaseException:
            # A broken program (e.g. bad geometry) must not leave the controller busy forever.
            self._program, self._phase = None, "idle"
            self._tracker.stop()
            self._tracker.release()
            raise
        return ControllerStatus.RUNNING

    def execute(self, subtask: Subtask, max_time: float | None = None) -> ExecutionResult:
        """Runs ``subtask`` to its end, stepping the world: start, then step and world.step.

        Args:
            subtask: the subtask, its motion planned.
            max_time: simulated time allowed [s]; past it the subtask is aborted (FAILED).
                Default twice its nominal execution time plus 5 s.

        Returns:
            The execution result.
        """
        if max_time is not None and not max_time > 0:
            raise MmrfError(f"max_time must be > 0 s, got {max_time}")
        self.start(subtask)
        if max_time is None:
            assert subtask.motion is not None
            max_time = 2.0 * for_motion(subtask.motion, self.speed) + 5.0
        limit = self.world.steps + math.ceil(max_time / self.world.time_step)
        while self.step() is ControllerStatus.RUNNING:
            if self.world.steps >= limit:
                return self.abort(f"did not finish within {max_time:.1f} s")
            self.world.step()
        assert self._result is not None
        return self._result

    def abort(self, reason: str) -> ExecutionResult:
        """Stops the running subtask where the arm is (FAILED with ``reason``); the gripper
        stays as it is. For the end of an episode or before restoring a snapshot.
        """
        if self._program is None:
            raise MmrfError("abort(): no subtask is running")
        self._program.close()
        self._reason = f"{self._subtask}: {reason}"
        self._tracker.stop()
        self._finish()
        assert self._result is not None
        return self._result

    def close(self) -> None:
        """Frees the private kinematics client, if one was built."""
        if self._model is not None:
            self._model.close()
            self._model = None
            self._kinematics = None

    def __enter__(self) -> RobotController:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _finish(self) -> ControllerStatus:
        tracker = self._tracker
        tracker.release()
        status = ControllerStatus.FAILED if self._reason else ControllerStatus.DONE
        self._result = ExecutionResult(
            str(self._subtask),
            status,
            self._reason,
            self.world.time - self._start_time,
            tracker.max_error,
            tracker.mean_error,
            tracker.path_length,
        )
        self._program = None
        self._phase = "idle"
        return status

    # ----- the program of a subtask: one yield per physics step ----------------------------
    def _run(self, st: Subtask) -> Iterator[None]:
        try:
            yield from skill_of(st).execute(self, st)
        except ExecutionFailure as failure:
            self._reason = f"{st}: {failure.reason}"
            self._tracker.stop()
            yield from self._recover(failure)

    def _recover(self, abort: ExecutionFailure) -> Iterator[None]:
        self._phase = "recover"
        if abort.open_gripper:
            self.world.open_gripper()
            yield from self._tracker.hold(self._open_steps, until=_is_open)
        if abort.safe_q is not None:
            yield from self._tracker.follow(np.array([self.world.q, abort.safe_q]))

    @property
    def _open_steps(self) -> int:
        return round(OPEN_TIME / self.world.time_step)

    # ----- the steps a skill's body composes (mmrf_cli.skills.execution.Executor) -----------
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
    ) -> Iterator[None]:
        """Tracks the (K, 7) ``path`` [rad] as ``phase``; a blocked arm fails the subtask
        ("the arm is blocked ``where``"), leaving it ``back`` at a configuration (the gripper
        opened first if ``open_gripper``) or, with no ``back``, where it is."""
        self._phase = phase
        error = yield from self._tracker.follow(path, stall=STALL_ERROR)
        if error is not None:
            raise ExecutionFailure(
                f"the arm is blocked {where} (tracking error {error:.3f} rad): "
                "something is in the way",
                back,
                open_gripper,
            )

    def close_gripper(self) -> Iterator[None]:
        """Closes the gripper and holds while the grasp forms (:data:`GRIPPER_TIME`)."""
        self._phase = "close"
        self.world.close_gripper()
        yield from self._tracker.hold(round(GRIPPER_TIME / self.world.time_step))

    def open_gripper(self) -> Iterator[None]:
        """Opens the gripper until it is open; fails the subtask after :data:`OPEN_TIME`."""
        self._phase = "open"
        self.world.open_gripper()
        if not (yield from self._tracker.hold(self._open_steps, until=_is_open)):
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

    # ----- live targets ---------------------------------------------------------------------
    def _kin(self) -> Kinematics:
        if self._kinematics is None:
            self._model = _KinematicsModel(self.world)
            self._kinematics = self._model.kinematics
        return self._kinematics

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
        kin = self._kin()
        plan_pos, plan_orn = kin.fk(path[-1])
        pos, orn = _nearest_quarter_turn(pos, orn, np.asarray(target[0]), plan_orn)
        self._target = pos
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
        result = kin.ik(pos, orn, seed)
        if not result.ok:
            raise ExecutionFailure(
                f"{what} is out of reach where it is now (IK error {result.error * 1e3:.1f} mm)",
                None,
                False,
            )
        return np.asarray(result.q, dtype=float)

    def retreat(self, path: np.ndarray) -> np.ndarray:
        """The ascent ``path``, back through the approach-height point of a shifted descent."""
        if self._above is None:
            return path
        return np.vstack([path[:1], self._above, path[1:]])

    def check_reach(self, back: np.ndarray | None, open_gripper: bool) -> None:
        """Fails the subtask when the gripper stopped more than :data:`REACH_TOLERANCE` short of
        where :meth:`aim` aimed it (going ``back``, opening the gripper if asked)."""
        gap = float(np.linalg.norm(self.world.grasp_pose()[0] - self._target))
        if gap > REACH_TOLERANCE:
            raise ExecutionFailure(
                f"the gripper stopped {gap * 100:.1f} cm short of its target: "
                "something is in the way",
                back,
                open_gripper,
            )


def _is_open(positions: np.ndarray) -> bool:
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


def _check_subtask(st: Subtask, world: World) -> None:
    if st.motion is None or not st.motion.segments:
        raise MmrfError(f"{st}: no motion to execute; plan it first (Subtask Planner)")
    world.block_id(st.args[0])  # raises UnknownNameError with the choices
    problem = skill_of(st).check_executable(st)
    if problem:
        raise MmrfError(problem)
