"""The interference timeline's records: when an event fires (:class:`Trigger`), what the
person does (:class:`Action`), and the event (:class:`Interference`).

Plain frozen records, like the rest of :mod:`mmrf_cli.scenario.records`;
:mod:`mmrf_cli.scenario.timeline_reader` reads them from a scenario file. Lengths are
metres, angles radians, times simulated seconds.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

from mmrf_cli.core.subtask import SubtaskRef


class TriggerKind(str, Enum):
    """When an interference event fires."""

    START = "start"  # right after the initial plan is made, before execution
    AT = "at"  # a simulated time after execution started
    BEFORE = "before"  # the moment a subtask starts
    AFTER = "after"  # the moment a subtask ends


@dataclass(frozen=True)
class Trigger:
    """The trigger of an interference event.

    Attributes:
        kind: which kind of trigger.
        time: for ``at``: simulated seconds after execution started.
        subtask: for ``before`` and ``after``: the subtask.
    """

    kind: TriggerKind
    time: float | None = None
    subtask: SubtaskRef | None = None

    def __str__(self) -> str:
        if self.kind is TriggerKind.START:
            return "start"
        if self.kind is TriggerKind.AT:
            return f"at {self.time:g} s"
        return f"{self.kind.value} {self.subtask}"


class ActionKind(str, Enum):
    """What a person does to the scene."""

    DISPLACE = "displace"  # push a block by an offset (slight)
    RESTORE = "restore"  # put a block back where it started (middle)
    PUT = "put"  # put a block onto another, into a region or at a point (heavy)
    BLOCK = "block"  # hold a hand over a block for a while: grasps fail
    MOVE = "move"  # move an obstacle along waypoints at a speed; it stays at the last one
    REACH = "reach"  # move an obstacle along waypoints, hold, and bring it back the same way


@dataclass(frozen=True)
class Action:
    """The action of an interference event.

    Attributes:
        kind: which kind of action.
        target: the block acted on.
        offset: for ``displace``: (dx, dy, dyaw) [m, m, rad].
        on: for ``put``: the block it is put onto.
        region: for ``put``: the region it is put into.
        at: for ``put``: the (x, y) table point it is put at [m].
        duration: for ``block``: how long the hand stays [s]; for ``reach``: how long the
            obstacle stays at the last waypoint before it comes back [s].
        path: for ``move`` and ``reach``: the waypoints its centre goes through, in order,
            from where it is when the event fires: (x, y, z) [m].
        speed: for ``move`` and ``reach``: how fast its centre moves along them [m/s].
    """

    kind: ActionKind
    target: str
    offset: tuple[float, float, float] | None = None
    on: str | None = None
    region: str | None = None
    at: tuple[float, float] | None = None
    duration: float | None = None
    path: tuple[tuple[float, float, float], ...] | None = None
    speed: float | None = None

    def __str__(self) -> str:
        if self.kind is ActionKind.DISPLACE:
            assert self.offset is not None
            dx, dy, dyaw = self.offset
            text = f"displace {self.target} by ({dx:+.3f}, {dy:+.3f}) m"
            return text + (f", yaw {dyaw:+.2f} rad" if dyaw else "")
        if self.kind is ActionKind.RESTORE:
            return f"restore {self.target}"
        if self.kind is ActionKind.BLOCK:
            return f"block {self.target} for {self.duration:g} s"
        if self.kind in (ActionKind.MOVE, ActionKind.REACH):
            assert self.path is not None
            x, y, z = self.path[-1]
            text = f"{self.kind.value} {self.target} to ({x:.2f}, {y:.2f}, {z:.2f}) m"
            if len(self.path) > 1:
                text += f" through {len(self.path) - 1} waypoint{'s' * (len(self.path) > 2)}"
            text += f" at {self.speed:g} m/s"
            if self.kind is ActionKind.REACH:
                text += f", {self.duration:g} s there, and back"
            return text
        if self.on is not None:
            return f"put {self.target} on {self.on}"
        if self.region is not None:
            return f"put {self.target} in {self.region}"
        assert self.at is not None
        return f"put {self.target} at ({self.at[0]:.3f}, {self.at[1]:.3f})"


@dataclass(frozen=True)
class Interference:
    """One event of the interference timeline: it fires once, when its trigger comes.

    Attributes:
        when: the trigger.
        do: the action.
        line: line of the event in its scenario file (0 when not read from a file).
    """

    when: Trigger
    do: Action
    line: int = field(default=0, compare=False)  # where it was written, not what it is
