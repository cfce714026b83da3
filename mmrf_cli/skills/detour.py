"""Re-routing while the arm moves: a detour around where a moving obstacle is going.

The guard (:mod:`mmrf_cli.skills.guard`) sees the coming stretch of a transit meet an obstacle.
Without re-routing the arm stops on its path and the subtask fails; the loop plans it again
once the robot has held still. With it (MMRF, :attr:`~mmrf_cli.loop.frameworks.Framework.
reroutes`), the :class:`Rerouter` plans a detour at once, from the state the arm will be in
when it has braked onto its path (the stop the guard would make, 0.1-0.4 s of motion: the
planning cycle the decision has), to the same goal as the transit, around:

- every moving obstacle's predicted volume (:meth:`~mmrf_cli.core.obstacle_track.
  ObstacleTrack.swept`, from measured centres only) over the braking time and a horizon,
  grown by :data:`MARGIN` (:mod:`mmrf_cli.skills.predicted_world`);
- every still obstacle grown by the planning world's clearance;
- the scene as measured (the blocks, the table, the held block with the arm).

Each horizon of :data:`HORIZONS` gives a detour: a long one keeps it clear for longer, but a
fast obstacle's volume may then cover the arm or its goal, and the way around a long volume
is long; a shorter one still steers around where the obstacle is about to be. Of those that
keep clear of the obstacles where they will be as the arm passes (up to :data:`TRUSTED`
ahead, at the guard's margin: a detour the guard would stop at once is none), the quickest
is taken. When none does (an obstacle that will pass where the arm comes to rest), the hand
first moves straight out of its way, at the retreat's speed, then on behind it to the goal.

The planner is the Subtask Planner's (the straight line first, then the compiled search on
the sphere model, which is conservative, so a configuration it clears of a volume is clear
of it) with a wall-clock budget of :data:`BUDGET`: a detour not found in that time is no
detour, and the arm stops as it did before. The arm brakes to rest on its path and leaves
along the detour the moment it is there (every waypoint of a trajectory here is a rest point:
rest-to-rest quintics), never held, the subtask never failed. The guard watches the detour as
it watches every motion, and may turn it again, up to
:data:`~mmrf_cli.skills.execution.MOST_DETOURS` times in one motion.

A detour is planned on a prediction: the obstacles measured moving then are assumed to keep
their velocity. When that changes while the detour runs (the hand it went around has come to
rest short of where it was heading, or another one set off), a new decision is made once, in
the same way, from where the arm would come to rest; it replaces the detour when it reaches
the goal at least :data:`SHORTER` sooner (:meth:`Rerouter.shorter`).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from mmrf_cli.core.obstacle_track import ObstacleTrack
from mmrf_cli.core.subtask import Grasp
from mmrf_cli.motion.motion_planner import MotionPlanner, MotionStatus
from mmrf_cli.motion.retreat import jacobian, retreat
from mmrf_cli.motion.sphere_model import panda_model
from mmrf_cli.motion.sphere_search import warm_up
from mmrf_cli.motion.trajectory import time_parameterize
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.sim.world import World
from mmrf_cli.skills.evasion import EVADE_SPEED, escape_directions
from mmrf_cli.skills.guard import LOOK_PERIOD, MOVING_MARGIN
from mmrf_cli.skills.predicted_world import PredictedWorld, predicted_volumes

#: Prediction horizons tried, longest first [s], beyond the braking time. 1 s at a person's
#: hand speed (0.3-0.5 m/s) is 30-50 cm of travel, past the 0.6 s the guard looks ahead, so
#: the detour is not turned again at once; 0.5 s when the longer volume covers the arm or its
#: goal (an obstacle sweeping past it).
HORIZONS = (1.0, 0.5)
#: Distance the detour keeps from a moving obstacle's predicted volume [m].
MARGIN = 0.04
#: Wall-clock budget of one decision [s]: within the shortest braking the guard makes.
BUDGET = 0.1
#: How far beyond the braking a detour is checked against where the obstacles will be [s]:
#: a person keeps a velocity for about that long (a reach of 30-60 cm at 0.3-0.5 m/s);
#: the guard watches the rest of the detour as it comes.
TRUSTED = 1.0
#: A quicker way replaces a running detour when it saves at least this [s].
SHORTER = 0.3
#: Spacing of the predicted obstacle poses a detour is checked against [s].
SAMPLE = 0.05
#: Lengths of the straight move out of an obstacle's way tried first [m].
ESCAPES = (0.08, 0.14, 0.22, 0.3)
#: Each finger's opening for the kinematics of that move [m] (the grasp point does not
#: depend on it).
FINGER = 0.04


class Leg(NamedTuple):
    """A stretch of a detour.

    Attributes:
        path: (K, 7) waypoints [rad].
        speed: fraction of the Panda's limits it is executed at.
    """

    path: np.ndarray
    speed: float


class Detour(NamedTuple):
    """A detour the arm took.

    Attributes:
        legs: from where the arm comes to rest to the transit's goal.
        obstacle: the obstacle it goes around.
        horizon: the prediction horizon it was planned for [s] (0: out of the way first).
        decided_in: wall time of the decision [s].
        t: simulated time of the decision [s] (the world's clock).
        quicker: it replaced a running detour, the prediction having changed.
    """

    legs: tuple[Leg, ...]
    obstacle: str
    horizon: float
    decided_in: float
    t: float
    quicker: bool = False


class Rerouter:
    """Plans detours around moving obstacles for the Robot Controller (module docstring).

    Args:
        world: the physics world (the blocks are measured there).
        checker: the planning world to plan in, obstacles at their true size (the guard's).
        track: the guard's obstacle track (velocities as of its last look).
        orientations: the obstacles' orientations as of the guard's last look.
        speed: fraction of the Panda's limits the detour is executed at.
        seed: of the detour searches (the k-th search draws from (seed, k)).
    """

    def __init__(
        self,
        world: World,
        checker: Callable[[], PlanningWorld],
        track: ObstacleTrack,
        orientations: Callable[[], np.ndarray],
        speed: float,
        seed: int = 0,
    ) -> None:
        self.world = world
        self._checker = checker
        self.track = track
        self._orientations = orientations
        self.speed = float(speed)
        self.seed = int(seed)
        self._searches = 0
        self._halves = [np.asarray(o.half_extents, dtype=float) for o in world.scenario.obstacles]
        self._chain: np.ndarray | None = None
        self._measured: dict = {}  # the obstacles' poses as measured for the decision
        self._planned_on: np.ndarray | None = None  # which obstacles moved when it was taken
        #: Every detour taken, in order.
        self.detours: list[Detour] = []
        #: Why the last decision found no detour ("" when it found one).
        self.miss = ""
        warm_up()  # the first decision must not spend its budget loading machine code

    def plan(
        self,
        start: np.ndarray,
        lead: float,
        goal: np.ndarray,
        obstacle: str,
        held: Grasp | None,
    ) -> tuple[Leg, ...] | None:
        """A detour from ``start`` ((7,) [rad], where the arm comes to rest ``lead`` [s]
        from now) to ``goal`` ((7,) [rad]) around ``obstacle`` and the others, or None (then
        :attr:`miss` says why)."""
        t0 = time.perf_counter()
        found, horizon, why = self._best(start, lead, goal, held, t0, obstacle)
        if found is not None:
            return self._taken(found, obstacle, horizon, t0)
        self.miss = "no detour (" + "; ".join(why) + ")"
        return None

    def shorter(
        self, start: np.ndarray, lead: float, goal: np.ndarray, remaining: float,
        held: Grasp | None,
    ) -> tuple[Leg, ...] | None:
        """While a detour runs: a quicker way from ``start`` (where the arm comes to rest
        ``lead`` [s] from now) to ``goal``, by SHORTER at least than the detour's
        ``remaining`` [s], or None. Looked for only once the prediction the detour was
        planned on has changed (an obstacle it went around has come to rest, or another
        set off): a hand that stops short of where it was heading leaves a shorter way."""
        moving = self.track.moving
        if self._planned_on is None or np.array_equal(moving, self._planned_on):
            return None
        self._planned_on = moving.copy()  # once per change
        t0 = time.perf_counter()
        found, horizon, _ = self._best(start, lead, goal, held, t0, None)
        if found is None or lead + _duration(found) > remaining - SHORTER:
            return None
        obstacle = self.detours[-1].obstacle if self.detours else ""
        return self._taken(found, obstacle, horizon, t0, quicker=True)

    def _best(
        self,
        start: np.ndarray,
        lead: float,
        goal: np.ndarray,
        held: Grasp | None,
        t0: float,
        obstacle: str | None,
    ) -> tuple[tuple[Leg, ...] | None, float, list[str]]:
        """(the quickest detour clear in time, its horizon, why the others were not); out
        of ``obstacle``'s way first when none is (not without an ``obstacle``)."""
        deadline = t0 + BUDGET
        checker = self._checker()
        measured = self.world.numeric_state()
        checker.set_state(measured)
        self._measured = measured.obstacle_poses()
        self._searches += 1
        seed = int(np.random.SeedSequence([self.seed, self._searches]).generate_state(1)[0])
        why = []
        start, goal = np.asarray(start, dtype=float), np.asarray(goal, dtype=float)
        best: tuple[float, float, tuple[Leg, ...]] | None = None  # (duration, horizon, legs)
        for horizon in HORIZONS:
            around = self._around(checker, 0.0, lead + horizon)
            path, reason = self._leg(around, start, goal, held, seed, deadline)
            if path is not None:
                legs = (Leg(path, self.speed),)
                if self._clear_in_time(legs, lead, held):
                    duration = _duration(legs)
                    if best is None or duration < best[0]:
                        best = (duration, horizon, legs)
                    continue
                reason = "the path found meets it as the arm passes"
            why.append(f"around where it goes in {horizon:g} s: {reason}")
        if best is not None:
            return best[2], best[1], why
        if obstacle is not None and self.track.moving[self.track.names.index(obstacle)]:
            legs = self._out_of_the_way(start, lead, goal, obstacle, held, seed, deadline)
            if legs is not None:
                return legs, 0.0, why
        why.append("out of its way first: none clear in time")
        return None, 0.0, why

    # -- pieces --------------------------------------------------------------------------

    def _taken(
        self, legs: tuple[Leg, ...], obstacle: str, horizon: float, t0: float,
        quicker: bool = False,
    ) -> tuple[Leg, ...]:
        decided = time.perf_counter() - t0
        self.detours.append(
            Detour(legs, obstacle, horizon, decided, self.world.time, quicker)
        )
        self.miss = ""
        self._planned_on = self.track.moving.copy()
        return legs

    def _leg(
        self,
        around: PredictedWorld,
        a: np.ndarray,
        b: np.ndarray,
        held: Grasp | None,
        seed: int,
        deadline: float,
    ) -> tuple[np.ndarray | None, str]:
        """(a path from ``a`` to ``b`` in ``around``, or None and why not)."""
        budget = deadline - time.perf_counter()
        if budget <= 0:
            return None, "out of time"
        found = MotionPlanner(around, seed=seed).plan(  # type: ignore[arg-type]
            a, b, held=held, budget=budget
        )
        return found.path, _WHY.get(found.status, "")

    def _out_of_the_way(
        self,
        start: np.ndarray,
        lead: float,
        goal: np.ndarray,
        obstacle: str,
        held: Grasp | None,
        seed: int,
        deadline: float,
    ) -> tuple[Leg, ...] | None:
        """A detour that first moves the hand straight out of the obstacle's way
        (:func:`~mmrf_cli.skills.evasion.escape_directions`, at the retreat's speed), then
        goes on to ``goal`` behind it: for an obstacle that will pass where the arm comes to
        rest. The way on is planned around where the obstacles are when the arm is out of
        the way, else around the still ones; either must keep clear of them in time."""
        checker = self._checker()
        if self._chain is None:
            base = np.eye(4)
            base[:3, 3] = checker.collision_scene(None).base
            self._chain = panda_model().chain(base)
        k = self.track.names.index(obstacle)
        _, grasp = jacobian(start, self._chain, FINGER)
        still = self._around(checker, 0.0, 0.0, moving=False)
        reflex = max(self.speed, EVADE_SPEED)
        for direction in escape_directions(
            grasp, self._chain[0][:3, 3], self.track.positions[k], self.track.velocity[k]
        ):
            way = retreat(start, direction, self._chain, FINGER)
            for length in ESCAPES:
                i = round(length / 0.01) - 1
                if i >= len(way) or time.perf_counter() > deadline:
                    break
                out = Leg(np.array([start, way[i]]), reflex)
                if not still.check(way[i], held) or not MotionPlanner(
                    still  # type: ignore[arg-type]
                ).still_valid(out.path, held=held):
                    break  # longer ones in this direction meet the scene too
                there = lead + time_parameterize(out.path, reflex).duration
                for around in (self._around(checker, there, 0.0), still):
                    on, _ = self._leg(around, way[i], goal, held, seed, deadline)
                    if on is None:
                        continue
                    legs = (out, Leg(on, self.speed))
                    if self._clear_in_time(legs, lead, held):
                        return legs
        return None

    def _clear_in_time(self, legs: tuple[Leg, ...], lead: float, held: Grasp | None) -> bool:
        """Whether the arm along ``legs`` (from ``lead`` [s] from now) keeps the guard's margin from
        every moving obstacle where it will be as the arm passes, up to TRUSTED beyond
        ``lead``."""
        track = self.track
        moving = np.flatnonzero(track.moving)
        if not len(moving):
            return True
        checker, orientations = self._checker(), self._orientations()
        speeds = np.linalg.norm(track.velocity, axis=1)
        # The guard's margin, and half a sample's travel more: a detour it would stop at once
        # is no detour.
        margins = {
            track.names[k]: MOVING_MARGIN + float(speeds[k]) * (LOOK_PERIOD + SAMPLE / 2)
            for k in moving
        }
        begin = lead
        for leg in legs:
            traj = time_parameterize(leg.path, leg.speed)
            times = np.append(np.arange(0.0, traj.duration, SAMPLE), traj.duration)
            for t, q in zip(times, traj.sample_many(times)[0], strict=True):
                if begin + t > lead + TRUSTED:
                    break  # the guard watches what comes after
                ahead = track.ahead(begin + float(t))
                checker.set_obstacles({
                    track.names[k]: (
                        tuple(map(float, ahead[k])), tuple(map(float, orientations[k]))
                    )
                    for k in moving
                })
                if checker.nearest_obstacle(q, held, margins) is not None:
                    checker.set_obstacles(self._measured)
                    return False
            begin += traj.duration
        checker.set_obstacles(self._measured)
        return True

    def _around(
        self, checker: PlanningWorld, start: float, horizon: float, moving: bool = True
    ) -> PredictedWorld:
        """``checker`` with the obstacles' volumes over ``horizon`` [s] from ``start`` [s]
        (:func:`~mmrf_cli.skills.predicted_world.predicted_volumes`; moving ones grown by
        MARGIN)."""
        volumes = predicted_volumes(
            self.track, self._orientations(), self._halves, start, horizon, MARGIN, moving
        )
        return PredictedWorld(checker, volumes)


def _duration(legs: tuple[Leg, ...]) -> float:
    """The time the arm takes along ``legs`` [s]."""
    return sum(time_parameterize(leg.path, leg.speed).duration for leg in legs)


_WHY = {
    MotionStatus.START_INVALID: "the arm is in the way",
    MotionStatus.GOAL_INVALID: "the goal is in the way",
    MotionStatus.NO_PATH: "no path within the budget",
}
