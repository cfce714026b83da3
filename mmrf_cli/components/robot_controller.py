"""Robot Controller (paper, Section III-D): executes the first subtask of the actual plan.

u_a = pi_a(chi_curr, u_n): the subtask's skill (:mod:`mmrf_cli.skills`) runs its body on an
:class:`~mmrf_cli.skills.execution.Executor`: the planned motion u_n is time-parameterized
(rest-to-rest quintics, :func:`mmrf_cli.motion.trajectory.time_parameterize`) from the arm's
measured configuration and tracked (:mod:`mmrf_cli.motion.tracker`) by a law of
:mod:`mmrf_cli.motion.control_laws` (joint impedance by computed torque, or position control).
Pick and place follow the objects' live poses: a descent is re-aimed at the grasp of the block
where it is measured now (or at the placement on the surface where it is now), then the
gripper closes (and holds 0.5 s before lifting) or opens (until it is open).

Execution failures (paper, Fig. 5) end the subtask with status FAILED and a reason naming it:
the gripper closed on nothing or on something else, the block did not rise with the gripper, a
carried block slipped out, the block did not come to rest where it was placed, the arm was
blocked, the block moved more than :data:`~mmrf_cli.skills.execution.RETARGET_LIMIT` since
planning, an obstacle came into the way (the guard, :mod:`mmrf_cli.skills.guard`, looks at the
coming stretch of every path 20 times a second and stops the arm on its path short of it). The
robot is then left safe: for pick and place, gripper open (a place still holding keeps it) and
back at the subtask's start above the block; elsewhere, held still where it is. A failure is not
a plan failure: the loop runs the subtask again when its preconditions hold.

Stepping contract (the loop owns the clock and the world)::

    controller.start(subtask)
    while controller.step() is ControllerStatus.RUNNING:   # reads the state, sets commands
        world.step()                                        # the loop advances physics

``step()`` sets the motor commands for exactly one physics step; the loop then calls
``world.step()`` once (and may apply interference between the two). A subtask is never
switched in the middle: while :attr:`RobotController.busy`, ``start`` raises MmrfError. When
``step()`` returns DONE or FAILED the arm is handed back to the world's position motors,
holding its last configuration, so the world can be stepped with no controller in the loop
(the robot holds still while a framework plans).

While busy, call ``step()`` before every ``world.step()``: an applied torque lasts one physics
step only, so physics stepped without it (e.g. :meth:`mmrf_cli.sim.world.World.apply` with its
default ``settle``; pass ``settle=0`` while busy and let the loop settle) lets the arm sag in
impedance mode. The controller's clock counts its ``step()`` calls, so it resumes the
reference where it left it. :meth:`mmrf_cli.sim.world.World.restore` re-sends the world's
tracked position targets (in impedance mode, the hold from before the subtask): restore before
``step()``, never between it and ``world.step()``, and the next command switches them off
again. The controller's progress is not in a snapshot: :meth:`RobotController.abort` before
restoring one taken at another moment.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Sequence

import numpy as np

from mmrf_cli.components.execution_result import ControllerStatus, ExecutionResult
from mmrf_cli.core.closing import Closing
from mmrf_cli.core.geometry import Pose
from mmrf_cli.core.obstacle_track import ObstacleTrack
from mmrf_cli.core.subtask import Grasp, Subtask
from mmrf_cli.errors import MmrfError
from mmrf_cli.motion.control_laws import NATURAL_FREQUENCY
from mmrf_cli.motion.control_modes import DEFAULT_CONTROL_MODE, make_law
from mmrf_cli.motion.tracker import Halt, Tracker
from mmrf_cli.motion.trajectory import for_motion
from mmrf_cli.sim.client import ClientOwner
from mmrf_cli.sim.kinematics import Kinematics
from mmrf_cli.sim.scene import add_robot
from mmrf_cli.sim.world import World
from mmrf_cli.skills.detour import Detour, Rerouter
from mmrf_cli.skills.evasion import EVADE_SPEED, Evasion, Retreat
from mmrf_cli.skills.execution import OPEN_TIME, ExecutionFailure, Executor, is_open
from mmrf_cli.skills.guard import ObstacleGuard, would_stop
from mmrf_cli.skills.registry import skill_of


class _KinematicsModel(ClientOwner):
    """A Panda alone in a private client, for the controller's IK of re-aimed descents."""

    def __init__(self, world: World) -> None:
        super().__init__()
        robot = add_robot(self.client, world.scenario.robot, self_collision=False)
        self.kinematics = Kinematics(self.client, robot, seed=world.seed)


class RobotController(Closing):
    """Executes one subtask at a time on the physics world (see the module docstring).

    Args:
        world: the physics world.
        mode: tracking law, a key of :data:`mmrf_cli.motion.control_modes.CONTROL_MODES`.
        speed: fraction of the Panda's velocity and acceleration limits, in (0, 1]; default
            the scenario's ``robot.speed``.
        kinematics: IK for re-aimed descents, on a Panda of the same base in another client
            (e.g. a planning world's); default a private one, built on the first pick or place.
        natural_frequency: wn of the impedance law [rad/s].
        reroute: a transit the guard would stop takes a detour around the obstacle's
            predicted volume instead, when one is found in time (:mod:`mmrf_cli.skills.
            detour`); False: it stops.
    """

    def __init__(
        self,
        world: World,
        *,
        mode: str = DEFAULT_CONTROL_MODE,
        speed: float | None = None,
        kinematics: Kinematics | None = None,
        natural_frequency: float = NATURAL_FREQUENCY,
        reroute: bool = False,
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
        self._guard = ObstacleGuard(world) if world.scenario.obstacles else None
        self._evasion = Evasion(world, self._guard.checker) if self._guard is not None else None
        guard = self._guard
        self._rerouter = (
            Rerouter(
                world, guard.checker, guard.track, lambda: guard.orientations,
                speed=self.speed, seed=world.seed,
            )
            if guard is not None and reroute
            else None
        )
        self._executor = Executor(world, self._tracker, self._kin, guard, self._rerouter)
        self._kinematics = kinematics
        self._model: _KinematicsModel | None = None
        self._program: Iterator[None] | None = None
        self._subtask: Subtask | None = None
        self._still = ""  # what the still arm's motion is ("retreat", "look again")
        self._result: ExecutionResult | None = None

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
        """What the controller is doing: idle, transit, look, approach, close, open, retreat,
        recover, evade."""
        return self._executor.phase

    @property
    def detours(self) -> Sequence[Detour]:
        """Every detour the arm took around a moving obstacle, in order (not copied: the
        loop looks at it every physics step)."""
        return () if self._rerouter is None else self._rerouter.detours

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
        self._begin(subtask, self._run(subtask))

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
            self._program, self._executor.phase = None, "idle"
            self._tracker.stop()
            self._tracker.release()
            raise
        return ControllerStatus.RUNNING

    def look_out(self, held: Callable[[], Grasp | None]) -> tuple[str, Retreat | None] | None:
        """While the arm holds still: (the obstacle, the retreat out of its way, or None when
        there is none) when a moving obstacle comes at it, else None. ``held`` says what the
        gripper holds; it is asked only then."""
        ev = self._evasion
        if ev is None or self.busy or not ev.moving():
            return None
        grasp = held()
        name = ev.threat(self.world.q, grasp)
        if name is None:
            return None
        return name, ev.way_out(self.world.q, grasp, name)

    def would_stop(self, subtask: Subtask) -> Halt | None:
        """While the arm holds still: the stop the guard would make if ``subtask`` (its motion
        planned) started now, on the moving obstacles' velocities as the look-out last
        measured them (:func:`~mmrf_cli.skills.guard.would_stop`), or None. Nothing is
        measured here: a look-out older than the track's baseline says nothing of now."""
        track = self._recent_track()
        if track is None or subtask.motion is None:
            return None
        assert self._guard is not None
        return would_stop(
            self._guard.checker(), track, self._guard.orientations, subtask.motion,
            self.speed, self.world.time_step, since=self.world.time - track.time,
        )

    def obstacles_ahead(self, dt: float) -> dict[str, Pose]:
        """While the arm holds still: where each obstacle the look-out last measured moving
        will be ``dt`` [s] from now, its velocity kept (name -> pose); none when the
        look-out's last measurement is older than the track's baseline."""
        track = self._recent_track()
        if track is None:
            return {}
        assert self._guard is not None
        ahead = track.ahead(self.world.time - track.time + dt)
        return {
            name: (tuple(map(float, ahead[i])), tuple(map(float, self._guard.orientations[i])))
            for i, name in enumerate(track.names)
            if track.moving[i]
        }

    def _recent_track(self) -> ObstacleTrack | None:
        """The look-out's obstacle track while the arm holds still, if it measured within
        the track's baseline; else None."""
        ev = self._evasion
        if ev is None or self._guard is None or self.busy:
            return None
        track = ev.track
        if track.time is None or self.world.time - track.time > track.baseline:
            return None
        return track

    def start_retreat(self, retreat: Retreat) -> None:
        """Begins moving the still arm along ``retreat.path``, outside any subtask (the
        gripper stays as it is); then :meth:`step` as for a subtask.

        Raises:
            MmrfError: a subtask is running.
        """
        self._start_still("retreat", self._retreat(np.asarray(retreat.path, dtype=float)))

    def start_look(self, path: np.ndarray) -> None:
        """Begins moving the still arm along ``path`` ((n, 7) [rad]) to where it hides nothing
        the camera must see, then holding it there for the camera's next frame, outside any
        subtask; then :meth:`step` as for a subtask.

        Raises:
            MmrfError: a subtask is running.
        """
        self._start_still("look again", self._look(np.asarray(path, dtype=float)))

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
        """Frees the private kinematics client and the guard's planning world (the evasion's
        too), if built."""
        if self._guard is not None:
            self._guard.close()
        if self._model is not None:
            self._model.close()
            self._model = None
            self._kinematics = None

    def _start_still(self, what: str, program: Iterator[None]) -> None:
        if self._program is not None:
            raise MmrfError(
                f"cannot {what}: the controller is executing {self._subtask}; that is for the "
                "still arm"
            )
        self._begin(None, program)
        self._still = what

    def _begin(self, subtask: Subtask | None, program: Iterator[None]) -> None:
        """Starts ``program`` (a subtask's, or a retreat's when ``subtask`` is None) afresh."""
        self._subtask = subtask
        self._result = None
        self._reason = ""
        self._stopped_for = ""
        self._doubt = ""
        self._start_time = self.world.time
        self._executor.begin()
        self._tracker.reset()
        self._program = program

    def _finish(self) -> ControllerStatus:
        tracker = self._tracker
        tracker.release()
        status = ControllerStatus.FAILED if self._reason else ControllerStatus.DONE
        self._result = ExecutionResult(
            str(self._subtask) if self._subtask is not None else self._still,
            status,
            self._reason,
            self.world.time - self._start_time,
            tracker.max_error,
            tracker.mean_error,
            tracker.path_length,
            self._stopped_for,
            self._doubt,
        )
        self._program = None
        self._executor.phase = "idle"
        return status

    # ----- the program of a subtask: one yield per physics step ----------------------------
    def _run(self, st: Subtask) -> Iterator[None]:
        try:
            yield from skill_of(st).execute(self._executor, st)
        except ExecutionFailure as failure:
            self._reason = f"{st}: {failure.reason}"
            self._stopped_for = failure.obstacle
            self._doubt = failure.doubt
            self._tracker.stop()
            yield from self._recover(failure)

    def _look(self, path: np.ndarray) -> Iterator[None]:
        self._executor.phase = "look"
        yield from self._tracker.follow(path)
        yield from self._executor.look()

    def _retreat(self, path: np.ndarray) -> Iterator[None]:
        self._executor.phase = "evade"
        yield from self._tracker.follow(path, speed=max(self.speed, EVADE_SPEED))

    def _recover(self, abort: ExecutionFailure) -> Iterator[None]:
        self._executor.phase = "recover"
        if abort.open_gripper:
            self.world.open_gripper()
            yield from self._tracker.hold(self._open_steps, until=is_open)
        if abort.safe_q is not None:
            yield from self._tracker.follow(np.array([self.world.q, abort.safe_q]))

    def _kin(self) -> Kinematics:
        if self._kinematics is None:
            self._model = _KinematicsModel(self.world)
            self._kinematics = self._model.kinematics
        return self._kinematics

    @property
    def _open_steps(self) -> int:
        return round(OPEN_TIME / self.world.time_step)


def _check_subtask(st: Subtask, world: World) -> None:
    if st.motion is None or not st.motion.segments:
        raise MmrfError(f"{st}: no motion to execute; plan it first (Subtask Planner)")
    world.block_id(st.args[0])  # raises UnknownNameError with the choices
    problem = skill_of(st).check_executable(st)
    if problem:
        raise MmrfError(problem)
