"""What one episode leaves behind: its event log, its result record and the live view's data.

Kept apart from the episode so that readers of results (``mmrf compare``, the live view) need
neither physics nor planning.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import numpy as np

    from mmrf_cli.core.subtask import Subtask


@dataclass(frozen=True)
class Event:
    """One line of the event log.

    Attributes:
        t: simulated seconds since execution started.
        level: interference, execution, motion, logic or tamp.
        detail: what happened.
    """

    t: float
    level: str
    detail: str

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready."""
        return {"t": round(self.t, 3), "level": self.level, "detail": self.detail}


@dataclass
class EpisodeResult:
    """The record of one run (docs/scenario-format.md, "Results").

    Attributes:
        scenario: the scenario's name.
        framework: the framework's registry key.
        seed: the seed the run used.
        success: whether the goal was reached.
        completion_time: simulated seconds from the start of execution to the goal, or None.
        failure_reason: why the run failed: which subtask, which level, after how long.
        subtasks_executed: subtasks the Robot Controller ran, failed ones included.
        tamp_replans: TAMP replanning calls after the initial plan.
        planning_pause: simulated seconds the robot held still for thinking [s].
        scheduler_time: simulated seconds the Subtask Scheduler's refines were charged; the
            robot holds for them, in whole physics steps, within ``planning_pause`` [s].
        path_length: joint-space length of the arm's executed motion [rad].
        ee_path_length: length of the grasp point's executed path [m].
        obstacle_contacts: times a robot link began touching an obstacle (0 is the target).
        guard_stops: times the Robot Controller stopped short of an obstacle in its way.
        retreats: times the still arm moved out of the way of an obstacle coming at it.
        detours: times the moving arm took a detour around an obstacle coming into its way.
        detour_decisions: wall seconds each detour took to decide [s] (like ``wall_time``,
            not repeatable).
        wall_time: wall seconds of the whole run [s].
        initial_planning_time: wall seconds of the initial TAMP plan (not counted) [s].
        clock: measured or model.
        planner_cycles: Subtask Planner cycles run (verifications and anytime steps).
        planner_busy: simulated seconds the Subtask Planner worked [s].
        planner_work: the Subtask Planner's units of work by kind (:mod:`mmrf_cli.skills.work`).
        executed: the subtasks run, in order.
        events: the event log.
        trace: the timeline, the grasp point's path and the scene, for figures
            (:class:`mmrf_cli.loop.trace.Trace` as a dict).
        sensing: how the blocks were seen: ``mode`` (truth or camera), and for the camera its
            frames, the blocks missed, the estimates' error against the truth and what the
            misreads caused (:mod:`mmrf_cli.loop.sensing_audit`).
    """

    scenario: str
    framework: str
    seed: int
    success: bool = False
    completion_time: float | None = None
    failure_reason: str | None = None
    subtasks_executed: int = 0
    tamp_replans: int = 0
    planning_pause: float = 0.0
    scheduler_time: float = 0.0
    path_length: float = 0.0
    ee_path_length: float = 0.0
    obstacle_contacts: int = 0
    guard_stops: int = 0
    retreats: int = 0
    detours: int = 0
    detour_decisions: list[float] = field(default_factory=list)
    wall_time: float = 0.0
    initial_planning_time: float = 0.0
    clock: str = "measured"
    planner_cycles: int = 0
    planner_busy: float = 0.0
    planner_work: dict[str, int] = field(default_factory=dict)
    executed: list[str] = field(default_factory=list)
    events: list[Event] = field(default_factory=list)
    trace: dict[str, Any] = field(default_factory=dict)
    sensing: dict[str, Any] = field(default_factory=lambda: {"mode": "truth"})

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready, every event included."""
        return {
            "scenario": self.scenario,
            "framework": self.framework,
            "seed": self.seed,
            "success": self.success,
            "completion_time": None
            if self.completion_time is None
            else round(self.completion_time, 3),
            "failure_reason": self.failure_reason,
            "subtasks_executed": self.subtasks_executed,
            "tamp_replans": self.tamp_replans,
            "planning_pause": round(self.planning_pause, 3),
            "scheduler_time": round(self.scheduler_time, 4),
            "path_length": round(self.path_length, 4),
            "ee_path_length": round(self.ee_path_length, 4),
            "obstacle_contacts": self.obstacle_contacts,
            "guard_stops": self.guard_stops,
            "retreats": self.retreats,
            "detours": self.detours,
            "detour_decisions": [round(t, 4) for t in self.detour_decisions],
            "wall_time": round(self.wall_time, 3),
            "initial_planning_time": round(self.initial_planning_time, 3),
            "clock": self.clock,
            "planner_cycles": self.planner_cycles,
            "planner_busy": round(self.planner_busy, 3),
            "planner_work": dict(self.planner_work),
            "executed": list(self.executed),
            "events": [e.to_dict() for e in self.events],
            "trace": self.trace,
            "sensing": self.sensing,
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> EpisodeResult:
        """The inverse of :meth:`to_dict` (keys it does not know are ignored).

        Raises:
            KeyError: when ``scenario``, ``framework`` or ``seed`` is missing.
        """
        known = {f.name for f in fields(cls)} - {"events"}
        kwargs = {k: v for k, v in data.items() if k in known}
        events = [Event(e["t"], e["level"], e["detail"]) for e in data.get("events", ())]
        return cls(
            scenario=data["scenario"],
            framework=data["framework"],
            seed=data["seed"],
            **{k: v for k, v in kwargs.items() if k not in ("scenario", "framework", "seed")},
            events=events,
        )


@dataclass
class View:
    """What a live display shows, updated as the run goes.

    Attributes:
        nominal: the current nominal plan P_n.
        status: per nominal subtask: pending, current, done, dropped.
        added: written forms of subtasks that came with a TAMP replan.
        actual: the current actual plan P_a, in its order.
        motion: per row of ``nominal``: planned, verified or infeasible, with path length.
        events: the log so far.
        t: simulated time [s]; wall: wall time since execution started [s].
        running: the subtask being executed, as verified (its motion is the one the arm
            follows), or None between subtasks.
        planner_busy: simulated seconds the Subtask Planner has worked so far [s] (as a
            watcher sees it).
    """

    nominal: tuple[Subtask, ...] = ()
    status: dict[int, str] = field(default_factory=dict)
    added: set[str] = field(default_factory=set)
    actual: tuple[str, ...] = ()
    motion: dict[int, str] = field(default_factory=dict)
    events: list[Event] = field(default_factory=list)
    t: float = 0.0
    wall: float = 0.0
    running: Subtask | None = None
    planner_busy: float = 0.0

    def new_nominal(
        self, plan: tuple[Subtask, ...], previous: tuple[Subtask, ...] = (), *, replan: bool
    ) -> None:
        """Shows a new nominal plan; a replan keeps the old rows above it, each subtask done or
        dropped, and marks the subtasks it added to the ``previous`` plan."""
        history: list[tuple[Subtask, str]] = []
        if replan:
            for i, st in enumerate(self.nominal):
                history.append((st, "done" if self.status.get(i) == "done" else "dropped"))
        old = {str(st) for st in previous}
        self.nominal = tuple(st for st, _ in history) + plan
        self.status = {i: state for i, (_, state) in enumerate(history)}
        self.status.update({len(history) + j: "pending" for j in range(len(plan))})
        self.added = {str(st) for st in plan} - old if replan else set()

    def mark(self, subtask: Subtask, state: str) -> None:
        """Sets the status of ``subtask``'s row of the current plan (pending, current, done)."""
        self.running = subtask if state == "current" else None
        i = self._row(subtask)
        if i is not None:
            self.status[i] = state

    def set_motion(self, subtask: Subtask, what: str) -> None:
        """Sets what the Subtask Planner says of ``subtask``'s motion (verified, infeasible)."""
        i = self._row(subtask)
        if i is not None:
            self.motion[i] = what

    def _row(self, subtask: Subtask) -> int | None:
        for i, st in enumerate(self.nominal):
            if st.ref == subtask.ref and self.status.get(i) not in ("done", "dropped"):
                return i
        return None


class PathMeter:
    """Sums the executed path from the robot's measured state, independently of any plan.

    Attributes:
        joint: joint-space length so far [rad].
        grasp_point: Cartesian length of the grasp point's path so far [m].
    """

    def __init__(self) -> None:
        self.joint = 0.0
        self.grasp_point = 0.0
        self._q: np.ndarray | None = None
        self._x: np.ndarray | None = None

    def add(self, q: np.ndarray, x: np.ndarray) -> None:
        """Adds one sample.

        Args:
            q: (7,) measured arm joint angles [rad].
            x: (3,) measured grasp-point position [m].
        """
        import numpy as np

        if self._q is not None and self._x is not None:
            self.joint += float(np.linalg.norm(q - self._q))
            self.grasp_point += float(np.linalg.norm(x - self._x))
        self._q, self._x = q, x
