"""What a run's figures need, kept in its record: a timeline of activities and the grasp point's
path, with the scene they happened in.

The timeline has one lane per kind of activity (:data:`LANES`): each subtask executed, the
robot holding still for thinking (``planning``) or for a TAMP replan (``replan``), holding
still for anything else (``hold``: waiting out the patience, a guard stop), moving out of an
obstacle's way (``retreat``), looking again at a block after a miss (``look``), and the
moments of detours around one (``detour``), of interference and of execution failures.
The path is the measured grasp point, sampled every :data:`PATH_PERIOD` of simulated time
while the arm executes; each obstacle's path (its true centre, for figures) is sampled at the
same period whenever it has moved :data:`OBSTACLE_STEP` since its last sample, so a still
obstacle adds one sample.

Size budget: a span is about 40 bytes of JSON and a path sample about 35, so a paper scenario
(40-80 s, 30-60 spans) adds 10-20 kB to its record and a 16-block run (140 s) about 30 kB.
"""

from __future__ import annotations

from typing import Any, NamedTuple

#: The timeline's lanes, top to bottom in a figure.
LANES = (
    "subtask", "planning", "replan", "hold", "retreat", "look", "detour", "interference",
    "failure",
)
#: Lanes whose entries are moments, not spans.
MOMENTS = ("detour", "interference", "failure")
#: Simulated seconds between two path samples [s].
PATH_PERIOD = 0.2
#: An obstacle's path gets a sample when it has moved this far since its last one [m].
OBSTACLE_STEP = 0.002
#: Gaps shorter than this join two spans of one lane [s] (holds come in 0.25 s pieces).
_JOIN = 1e-6


class Span(NamedTuple):
    """One entry of the timeline.

    Attributes:
        lane: one of :data:`LANES`.
        start, end: simulated seconds since execution started (equal for a moment) [s].
        label: what it was: the subtask, the interference, the failure's reason.
    """

    lane: str
    start: float
    end: float
    label: str = ""


class SceneBox(NamedTuple):
    """A rectangle of the scene seen from above, with its height.

    Attributes:
        name: the block, region or obstacle.
        kind: block, region or obstacle.
        center: (x, y, z) [m]; a region's z is the table top.
        size: (x, y, z) extent [m] (before ``yaw``).
        yaw: rotation about z [rad].
        color: RGBA in [0, 1].
        end: a block's (x, y, z) at the end of the run [m], else None.
    """

    name: str
    kind: str
    center: tuple[float, float, float]
    size: tuple[float, float, float]
    yaw: float
    color: tuple[float, float, float, float]
    end: tuple[float, float, float] | None = None


class Trace:
    """The timeline and path of one run, as it is recorded.

    Args:
        path_period: simulated seconds between two path samples [s].
    """

    def __init__(self, path_period: float = PATH_PERIOD) -> None:
        self.spans: list[Span] = []
        self.path: list[tuple[float, float, float, float]] = []  # (t [s], x, y, z [m])
        self.scene: list[SceneBox] = []
        #: Obstacle name -> its centre's path, (t [s], x, y, z [m]) samples.
        self.obstacles: dict[str, list[tuple[float, float, float, float]]] = {}
        self._period = path_period
        self._last_sample = -float("inf")
        self._last_obstacles = -float("inf")

    def span(self, lane: str, start: float, end: float, label: str = "") -> None:
        """Adds an activity from ``start`` to ``end`` [s]; one that continues the last span of
        its lane with the same label extends it."""
        if lane not in LANES:
            raise ValueError(f"unknown lane {lane!r}; lanes: {', '.join(LANES)}")
        for i in range(len(self.spans) - 1, -1, -1):
            last = self.spans[i]
            if last.lane == lane:
                if last.label == label and start - last.end <= _JOIN:
                    self.spans[i] = last._replace(end=max(end, last.end))
                    return
                break
        self.spans.append(Span(lane, start, end, label))

    def moment(self, lane: str, t: float, label: str) -> None:
        """Adds a moment: an interference or an execution failure at ``t`` [s]."""
        self.spans.append(Span(lane, t, t, label))

    def sample(self, t: float, x: tuple[float, float, float]) -> None:
        """Adds the grasp point ``x`` [m] at ``t`` [s] when a period has passed since the
        last sample."""
        if t - self._last_sample >= self._period - 1e-9:
            self._last_sample = t
            self.path.append((t, float(x[0]), float(x[1]), float(x[2])))

    def obstacles_due(self, t: float) -> bool:
        """Whether a period has passed since the obstacles were last sampled, at ``t`` [s]."""
        return t - self._last_obstacles >= self._period - 1e-9

    def sample_obstacles(self, t: float, centres: dict[str, tuple[float, float, float]]) -> None:
        """Adds each obstacle's centre [m] at ``t`` [s] to its path where it has moved
        OBSTACLE_STEP since its last sample (and the first time)."""
        self._last_obstacles = t
        for name, (x, y, z) in centres.items():
            path = self.obstacles.setdefault(name, [])
            if path:
                _, px, py, pz = path[-1]
                if (x - px) ** 2 + (y - py) ** 2 + (z - pz) ** 2 < OBSTACLE_STEP**2:
                    continue
            path.append((t, float(x), float(y), float(z)))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready, rounded to the millimetre and the millisecond."""
        out: dict[str, Any] = {
            "spans": [[s.lane, round(s.start, 3), round(s.end, 3), s.label] for s in self.spans],
            "path": [[round(v, 3) for v in p] for p in self.path],
            "scene": [_box_dict(b) for b in self.scene],
        }
        if self.obstacles:
            out["obstacles"] = {
                name: [[round(v, 3) for v in p] for p in path]
                for name, path in self.obstacles.items()
            }
        return out

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Trace:
        """The inverse of :meth:`to_dict`; an empty trace for an empty dict (an older record)."""
        trace = cls()
        trace.spans = [
            Span(str(a), float(b), float(c), str(d)) for a, b, c, d in data.get("spans", ())
        ]
        trace.path = [
            (float(t), float(x), float(y), float(z)) for t, x, y, z in data.get("path", ())
        ]
        trace.scene = [_box_of(b) for b in data.get("scene", ())]
        trace.obstacles = {
            str(name): [(float(t), float(x), float(y), float(z)) for t, x, y, z in path]
            for name, path in data.get("obstacles", {}).items()
        }
        return trace


def _box_dict(b: SceneBox) -> dict[str, Any]:
    out: dict[str, Any] = {
        "name": b.name,
        "kind": b.kind,
        "center": [round(v, 4) for v in b.center],
        "size": [round(v, 4) for v in b.size],
        "yaw": round(b.yaw, 4),
        "color": [round(v, 3) for v in b.color],
    }
    if b.end is not None:
        out["end"] = [round(v, 4) for v in b.end]
    return out


def _box_of(d: dict[str, Any]) -> SceneBox:
    end = d.get("end")
    return SceneBox(
        d["name"],
        d["kind"],
        tuple(d["center"]),  # type: ignore[arg-type]
        tuple(d["size"]),  # type: ignore[arg-type]
        float(d.get("yaw", 0.0)),
        tuple(d["color"]),  # type: ignore[arg-type]
        None if end is None else tuple(end),  # type: ignore[arg-type]
    )
