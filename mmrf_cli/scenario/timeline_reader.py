"""The interference timeline of a scenario: what a person does to the scene, and when.

Each event is ``{when: <trigger>, do: <action>}`` and fires once. Triggers: ``start`` (right after
the initial plan is made), ``{at: <seconds>}``, ``{before: <subtask>}``, ``{after: <subtask>}``.
Actions: ``{displace: <block>, by: [dx, dy(, dyaw)]}``, ``{restore: <block>}``,
``{put: <block>, on: <block> | in: <region> | at: [x, y]}``, ``{block: <block>, for: <seconds>}``,
and for an obstacle ``{move: <obstacle>, to: <waypoint> | through: [<waypoint>, ...],
speed: <m/s>}`` (it stays at the last waypoint) and ``{reach: <obstacle>, to | through, speed,
hold: <seconds>}`` (it holds there, then comes back the same way), a waypoint being ``[x, y]``
(at the obstacle's start height) or ``[x, y, z]`` of its centre. Waypoints are checked by
:func:`mmrf_cli.scenario.obstacles.check_path`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace

from mmrf_cli.errors import did_you_mean
from mmrf_cli.scenario import (
    Action,
    ActionKind,
    Block,
    Interference,
    Obstacle,
    Table,
    Trigger,
    TriggerKind,
)
from mmrf_cli.scenario.geometry import off_table
from mmrf_cli.scenario.names import Names
from mmrf_cli.scenario.obstacles import check_path
from mmrf_cli.scenario.ranges import (
    ANGLE,
    COORDINATE,
    DURATION,
    HOLD,
    MAX_EVENTS,
    MAX_WAYPOINTS,
    MOMENT,
    OBSTACLE_SPEED,
    PUSH,
)
from mmrf_cli.scenario.yaml_lines import Fields, describe, is_number

#: The keys each kind of action takes (its own name first).
ACTION_KEYS: dict[str, tuple[str, ...]] = {
    "displace": ("displace", "by"),
    "restore": ("restore",),
    "put": ("put", "on", "in", "at"),
    "block": ("block", "for"),
    "move": ("move", "to", "through", "speed"),
    "reach": ("reach", "to", "through", "speed", "hold"),
}
_ACTION_REQUIRED = {"displace": ("by",), "block": ("for",), "move": ("speed",), "reach": ("speed",)}
#: The actions that move an obstacle (the others act on a block).
OBSTACLE_ACTIONS = ("move", "reach")
#: How long a ``reach`` holds at its last waypoint when ``hold`` is left out [s].
DEFAULT_HOLD = 1.0
_WAYPOINT = "[x, y] or [x, y, z]"
_TRIGGER_FORMS = "start, {at: <seconds>}, {before: <subtask>} or {after: <subtask>}"


class TimelineReader:
    """Reads the ``interference`` list, reporting to ``fields``."""

    def __init__(self, fields: Fields, names: Names) -> None:
        self.f, self.names = fields, names
        self._obstacles: Mapping[str, Obstacle] = {}
        self._base: tuple[float, float] | None = None

    def read(
        self,
        value: object,
        table: Table | None,
        blocks: Mapping[str, Block],
        time_limit: float | None = None,
        *,
        obstacles: Mapping[str, Obstacle] | None = None,
        base: tuple[float, float] | None = None,
    ) -> tuple[Interference, ...]:
        """Reads the interference timeline (file order).

        Args:
            value: the ``interference`` value.
            table: the table, None when it could not be read (nothing is checked against it).
            blocks: the blocks read, by name.
            time_limit: ``limits.time`` [s], which an ``at`` must come before; None when it
                could not be read.
            obstacles: the obstacles read and placed without a problem, by name; a ``move``
                or ``reach`` of another one gives no action (its problems are reported).
            base: the robot base, None when it could not be read (paths are not checked
                against the robot's column then).
        """
        self._obstacles, self._base = obstacles or {}, base
        if value is None:
            return ()
        if not isinstance(value, list):
            self.f.error(
                "interference",
                f"expected a list of events '- when: ...  do: ...', got {describe(value)}",
                "type",
            )
            return ()
        if len(value) > MAX_EVENTS:
            self.f.error(
                "interference",
                f"{len(value)} events; a scenario has at most {MAX_EVENTS}",
                "range",
            )
            return ()
        events = []
        for i, item in enumerate(value):
            key = f"interference[{i}]"
            spec = self.f.mapping(
                item, key, ("when", "do"), ("when", "do"), "an event {when: ..., do: ...}"
            )
            if spec is None:
                continue
            when = (
                self._trigger(spec["when"], f"{key}.when", time_limit) if "when" in spec else None
            )
            do = self._action(spec["do"], f"{key}.do", table, blocks) if "do" in spec else None
            if when is not None and do is not None:
                events.append(Interference(when, do, self.f.line(key)))
        return tuple(events)

    def _trigger(self, value: object, key: str, time_limit: float | None) -> Trigger | None:
        if value == "start":
            return Trigger(TriggerKind.START)
        if not isinstance(value, dict) or len(value) != 1:
            shown = f"{value!r}" if isinstance(value, str) else describe(value)
            self.f.error(key, f"expected {_TRIGGER_FORMS}, got {shown}", "type")
            return None
        spec = self.f.mapping(value, key, ("at", "before", "after"))
        if not spec:
            return None
        (word, arg), sub = next(iter(spec.items())), f"{key}.{next(iter(spec))}"
        if word == "at":
            time = self.f.number(arg, sub, **MOMENT)
            if time is not None and time_limit is not None and time >= time_limit:
                self._late(time, time_limit, sub)
                return None
            return Trigger(TriggerKind.AT, time=time) if time is not None else None
        subtask = self.names.subtask(arg, sub)
        return Trigger(TriggerKind(word), subtask=subtask) if subtask is not None else None

    def _action(
        self, value: object, key: str, table: Table | None, blocks: Mapping[str, Block]
    ) -> Action | None:
        if not isinstance(value, dict):
            self.f.error(
                key,
                f"expected an action such as {{displace: blue, by: [dx, dy]}}, got "
                f"{describe(value)}",
                "type",
            )
            return None
        kinds = [k for k in ACTION_KEYS if k in value]
        if len(kinds) > 1:
            self.f.error(
                key,
                f"expected exactly one action, got {', '.join(kinds)}; give each "
                "action its own event",
                "action",
            )
            return None
        if not kinds:
            unknown = [k for k in value if not any(k in keys for keys in ACTION_KEYS.values())]
            for name in unknown:
                self.f.error(
                    f"{key}.{name}",
                    f"unknown action {name!r}{did_you_mean(name, ACTION_KEYS)}",
                    "unknown-key",
                )
            if not unknown:
                self.f.error(key, f"no action given; valid: {', '.join(ACTION_KEYS)}", "action")
            return None
        kind = kinds[0]
        spec = self.f.mapping(value, key, ACTION_KEYS[kind], _ACTION_REQUIRED.get(kind, ()))
        if spec is None:
            return None
        target = spec[kind]
        takes = "obstacle" if kind in OBSTACLE_ACTIONS else "block"
        if not isinstance(target, str):
            article = "an" if takes == "obstacle" else "a"
            self.f.error(
                f"{key}.{kind}",
                f"expected the name of {article} {takes}, got {describe(target)}",
                "type",
            )
            target = None
        elif not self.names.argument(target, takes, f"{key}.{kind}", f"{kind} {target}"):
            target = None
        # The rest is read even without a target, so that its problems are found too.
        action: Action | None = None
        if kind == "displace" and "by" in spec:
            by = self._offset(spec["by"], f"{key}.by")
            if by is not None:
                action = Action(ActionKind.DISPLACE, "", offset=by)
        elif kind == "block" and "for" in spec:
            seconds = self.f.number(spec["for"], f"{key}.for", **DURATION)
            if seconds is not None:
                action = Action(ActionKind.BLOCK, "", duration=seconds)
        elif kind == "restore":
            action = Action(ActionKind.RESTORE, "")
        elif kind == "put":
            action = self._put(spec, key, target or "", table, blocks)
        elif kind in OBSTACLE_ACTIONS:
            obstacle = self._obstacles.get(target) if target is not None else None
            action = self._motion(spec, key, kind, obstacle, table)
        if action is None or target is None:
            return None
        return replace(action, target=target)

    def _late(self, time: float, limit: float, key: str) -> None:
        """Reports an ``at`` the run never reaches: it stops at ``limits.time`` (``limit``)."""
        written = "limits.time" in self.f.lines
        where = f"line {self.f.line('limits.time')}" if written else "the default"
        when = "as the run stops" if time == limit else "after the run has stopped"
        self.f.error(
            key,
            f"an event at {time:g} s can never happen: it would come {when}, at "
            f"limits.time = {limit:g} s ({where}); give a time before {limit:g} s, or raise "
            "limits.time",
            "range",
        )

    def _offset(self, value: object, key: str) -> tuple[float, float, float] | None:
        """``by``: [dx, dy] or [dx, dy, dyaw], each in its range (a push in m, a turn in rad)."""
        if not isinstance(value, list) or len(value) not in (2, 3):
            self.f.error(key, f"expected [dx, dy] or [dx, dy, dyaw], got {describe(value)}", "type")
            return None
        bounds = (PUSH, PUSH, ANGLE)
        items = [self.f.number(v, f"{key}[{i}]", **bounds[i]) for i, v in enumerate(value)]
        if any(v is None for v in items):
            return None
        dx, dy, dyaw = (*items, 0.0)[:3]
        return (dx, dy, dyaw)  # type: ignore[return-value]

    def _put(
        self, spec: dict, key: str, target: str, table: Table | None, blocks: Mapping[str, Block]
    ) -> Action | None:
        places = [k for k in ("on", "in", "at") if k in spec]
        if len(places) != 1:
            self.f.error(
                key,
                f"put takes exactly one of 'on: <block>', 'in: <region>', "
                f"'at: [x, y]', got {', '.join(places) or 'none'}",
                "action",
            )
            return None
        where, arg, sub = places[0], spec[places[0]], f"{key}.{places[0]}"
        if where == "at":
            at = self.f.vector(arg, sub, **COORDINATE)
            block = blocks.get(target)
            margin = block.size / 2 if block is not None else 0.0
            if at is not None and table is not None and not table.contains(*at, margin):
                self.f.error(
                    sub,
                    f"({at[0]:g}, {at[1]:g}) is off the table for {target or 'the block'}; valid: "
                    f"{off_table(table, margin)}",
                    "off-table",
                )
                return None
            return Action(ActionKind.PUT, target, at=at) if at is not None else None  # type: ignore[arg-type]
        kind = "block" if where == "on" else "region"
        if not isinstance(arg, str):
            self.f.error(sub, f"expected the name of a {kind}, got {describe(arg)}", "type")
            return None
        if not self.names.argument(arg, kind, sub, f"put {target or '<block>'} {where} {arg}"):
            return None
        if arg == target:
            self.f.error(sub, f"cannot put {target} on itself; name another block", "contradiction")
            return None
        if where == "on":
            return Action(ActionKind.PUT, target, on=arg)
        return Action(ActionKind.PUT, target, region=arg)

    def _motion(
        self, spec: dict, key: str, kind: str, obstacle: Obstacle | None, table: Table | None
    ) -> Action | None:
        """``move`` / ``reach``: its waypoints, speed and hold, and the path checked; the path is
        read without an ``obstacle`` too (then no action), so that its problems are found."""
        ways = [k for k in ("to", "through") if k in spec]
        points: list[tuple[float, ...] | None] | None = None
        keys: list[str] = []
        if len(ways) != 1:
            self.f.error(
                key,
                f"{kind} takes exactly one of 'to: {_WAYPOINT}' (one waypoint) or 'through: "
                f"[{_WAYPOINT}, ...]' (1 to {MAX_WAYPOINTS} waypoints), got "
                f"{', '.join(ways) or 'none'}",
                "action",
            )
        elif ways[0] == "to":
            keys = [f"{key}.to"]
            points = [self.f.vector(spec["to"], keys[0], _WAYPOINT, (2, 3), **COORDINATE)]
        else:
            points, keys = self._waypoints(spec["through"], f"{key}.through")
        speed = (
            self.f.number(spec["speed"], f"{key}.speed", **OBSTACLE_SPEED)
            if "speed" in spec
            else None
        )
        hold = (
            self.f.number(spec["hold"], f"{key}.hold", **HOLD) if "hold" in spec else DEFAULT_HOLD
        )
        if points is None or None in points or obstacle is None:
            return None
        z = obstacle.position[2]  # a waypoint [x, y] keeps the start height
        path = tuple((*p, z)[:3] for p in points if p is not None)
        if not check_path(self.f, obstacle, path, keys, table, self._base):
            return None
        if speed is None or hold is None:
            return None
        return Action(
            ActionKind(kind),
            obstacle.name,
            path=path,  # type: ignore[arg-type]
            speed=speed,
            duration=hold if kind == "reach" else None,
        )

    def _waypoints(
        self, value: object, key: str
    ) -> tuple[list[tuple[float, ...] | None] | None, list[str]]:
        """``through``: a list of 1 to MAX_WAYPOINTS waypoints; (None, []) when it is not."""
        if not isinstance(value, list) or (value and all(is_number(v) for v in value)):
            hint = "; one waypoint is 'to: [x, y]'" if isinstance(value, list) else ""
            self.f.error(
                key,
                f"expected a list of waypoints [{_WAYPOINT}, ...], got {describe(value)}{hint}",
                "type",
            )
            return None, []
        if not 1 <= len(value) <= MAX_WAYPOINTS:
            self.f.error(
                key,
                f"expected 1 to {MAX_WAYPOINTS} waypoints, got {len(value)}",
                "range",
            )
            return None, []
        keys = [f"{key}[{i}]" for i in range(len(value))]
        points = [
            self.f.vector(v, k, _WAYPOINT, (2, 3), **COORDINATE)
            for v, k in zip(value, keys, strict=True)
        ]
        return points, keys
