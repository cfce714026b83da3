"""A scenario: the scene, the goal, the interference timeline (its events'
records are in :mod:`mmrf_cli.scenario.events`) and the limits of a run.

These are plain frozen records; :mod:`mmrf_cli.scenario.loader` reads them from YAML (the format
is documented in ``docs/scenario-format.md``) and checks them before anything runs.
Lengths are metres, angles radians, times simulated seconds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum
from pathlib import Path

from mmrf_cli.core.predicates import Fact
from mmrf_cli.core.primitives import quat_rows, rpy_quat
from mmrf_cli.scenario.events import Interference
from mmrf_cli.scenario.sensing import Sensing

#: Named colours a block or region may use, as RGBA in [0, 1].
COLORS: dict[str, tuple[float, float, float, float]] = {
    "red": (0.85, 0.15, 0.15, 1.0),
    "green": (0.15, 0.7, 0.2, 1.0),
    "blue": (0.15, 0.3, 0.85, 1.0),
    "yellow": (0.95, 0.85, 0.1, 1.0),
    "orange": (1.0, 0.55, 0.0, 1.0),
    "purple": (0.55, 0.2, 0.75, 1.0),
    "cyan": (0.1, 0.8, 0.85, 1.0),
    "magenta": (0.9, 0.2, 0.7, 1.0),
    "white": (0.95, 0.95, 0.95, 1.0),
    "black": (0.1, 0.1, 0.1, 1.0),
    "gray": (0.5, 0.5, 0.5, 1.0),
    "brown": (0.55, 0.35, 0.15, 1.0),
    "pink": (1.0, 0.6, 0.7, 1.0),
}

ROBOT_MODELS: tuple[str, ...] = ("panda",)


class Clock(str, Enum):
    """How thinking is charged on the simulated clock."""

    MEASURED = "measured"
    MODEL = "model"


@dataclass(frozen=True)
class Robot:
    """The arm.

    Attributes:
        model: robot model name, one of :data:`ROBOT_MODELS`.
        base: (x, y) of the robot base on the table [m].
        speed: fraction in (0, 1] of the joint velocity and acceleration limits.
    """

    model: str = "panda"
    base: tuple[float, float] = (0.0, 0.0)
    speed: float = 0.3


@dataclass(frozen=True)
class Table:
    """The table; its top is the plane z = 0.

    Attributes:
        size: (x, y) extent [m].
        center: (x, y) of the table centre [m].
    """

    size: tuple[float, float] = (1.2, 1.6)
    center: tuple[float, float] = (0.4, 0.0)

    def contains(self, x: float, y: float, margin: float = 0.0) -> bool:
        """Whether (x, y) lies on the table top, at least ``margin`` [m] inside its edge."""
        hx, hy = self.size[0] / 2 - margin, self.size[1] / 2 - margin
        return abs(x - self.center[0]) <= hx and abs(y - self.center[1]) <= hy


@dataclass(frozen=True)
class Block:
    """A cube, resting on the table at ``position`` or on the block ``on``.

    Attributes:
        name: unique name, used in goals and triggers.
        size: edge length [m].
        color: RGBA in [0, 1].
        position: (x, y) of its centre on the table [m], or None when it starts on a block.
        yaw: rotation about z [rad].
        on: name of the block it starts on, or None.
        mass: [kg].
        friction: lateral friction coefficient.
    """

    name: str
    size: float = 0.05
    color: tuple[float, float, float, float] = COLORS["gray"]
    position: tuple[float, float] | None = None
    yaw: float = 0.0
    on: str | None = None
    mass: float = 0.1
    friction: float = 0.8


@dataclass(frozen=True)
class Region:
    """A flat marked rectangle on the table.

    Attributes:
        name: unique name.
        center: (x, y) [m].
        size: (x, y) extent [m].
        color: RGBA in [0, 1] of its marker.
    """

    name: str
    center: tuple[float, float]
    size: tuple[float, float]
    color: tuple[float, float, float, float] = (0.6, 0.6, 0.9, 0.5)

    def contains(self, x: float, y: float, margin: float = 0.0) -> bool:
        """Whether (x, y) lies inside the region, at least ``margin`` [m] inside its edge."""
        hx, hy = self.size[0] / 2 - margin, self.size[1] / 2 - margin
        return abs(x - self.center[0]) <= hx and abs(y - self.center[1]) <= hy


class Shape(str, Enum):
    """The shape of an obstacle."""

    BOX = "box"
    CYLINDER = "cylinder"  # its axis along its own z: upright unless turned
    SPHERE = "sphere"


@dataclass(frozen=True)
class Obstacle:
    """A body the robot must never touch: a wall, a shelf, a post, a person's arm.

    Obstacles are not objects of the task (no PDDL names them): they are in every collision
    check, and the ``move`` and ``reach`` actions of the timeline move them.

    Attributes:
        name: unique name (no block or region has it).
        shape: box, cylinder (its axis along its own z) or sphere.
        size: (x, y, z) extent [m] in its own frame; a cylinder's x and y are its diameter,
            a sphere's three its diameter.
        position: (x, y, z) centre at the start [m].
        yaw: rotation about z [rad] (an upright obstacle).
        color: RGBA in [0, 1].
        orientation: its full orientation, a unit quaternion (x, y, z, w), when it is not
            upright (then ``yaw`` is 0 and unused); None for an upright one.
    """

    name: str
    shape: Shape
    size: tuple[float, float, float]
    position: tuple[float, float, float]
    yaw: float = 0.0
    color: tuple[float, float, float, float] = (0.55, 0.55, 0.6, 1.0)
    orientation: tuple[float, float, float, float] | None = None

    @property
    def quaternion(self) -> tuple[float, float, float, float]:
        """Its orientation (x, y, z, w) at the start: the full one, else its yaw's."""
        if self.orientation is not None:
            return self.orientation
        return rpy_quat(0.0, 0.0, self.yaw)

    @property
    def extents(self) -> tuple[float, float, float]:
        """Half sizes [m] of its axis-aligned bounding box in the world, as it is oriented."""
        if self.shape is Shape.SPHERE:
            return (self.radius,) * 3
        rot = quat_rows(self.quaternion)
        hx, hy, hz = self.half_extents
        if self.shape is Shape.CYLINDER:
            return tuple(  # type: ignore[return-value]
                abs(r[2]) * hz + hx * math.sqrt(max(0.0, 1 - r[2] * r[2])) for r in rot
            )
        return tuple(abs(r[0]) * hx + abs(r[1]) * hy + abs(r[2]) * hz for r in rot)  # type: ignore[return-value]

    @property
    def half_extents(self) -> tuple[float, float, float]:
        """(x, y, z) half sizes [m]."""
        return (self.size[0] / 2, self.size[1] / 2, self.size[2] / 2)

    @property
    def radius(self) -> float:
        """A cylinder's or sphere's radius [m] (for a box: half its x extent)."""
        return self.size[0] / 2


@dataclass(frozen=True)
class Limits:
    """Limits of a run [s of simulated time], and of one TAMP solve [s of wall time].

    Attributes:
        time: the run fails when the goal is not reached this long after execution began.
        scheduler_patience, planner_patience: no actual plan, or no motion, this long: TAMP
            replanning.
        planning: wall-clock budget of one TAMP solve (``mmrf plan --budget``, ``mmrf run
            --budget``). 30 s: the stress suite's hardest plans take 1-10 s on a 2-core
            machine, twice that under load, and a solve that finds nothing stops there.
    """

    time: float = 300.0
    scheduler_patience: float = 20.0
    planner_patience: float = 10.0
    planning: float = 30.0


@dataclass(frozen=True)
class Scenario:
    """A whole scenario. Build it with :func:`mmrf_cli.scenario.loader.load_scenario`.

    Attributes:
        name: scenario name (default: the file's stem).
        description: free text.
        domain: path of the PDDL domain.
        seed: base seed; trials use seed, seed + 1, ...
        robot, table: the arm and the table.
        blocks: the blocks, in the order given (a block standing on another comes after it).
        regions: the regions.
        obstacles: the obstacles, in the order given.
        goal: facts that must hold at the end.
        interference: the timeline, in file order.
        layout_jitter: std of a random (x, y) offset added to each table-standing block per
            trial [m].
        limits, sensing: see their classes.
        clock: how thinking is charged.
        compute_scale: planning costs this many times its measured time.
        source: the file it was read from, if any.
    """

    name: str
    domain: Path
    description: str = ""
    seed: int = 0
    robot: Robot = field(default_factory=Robot)
    table: Table = field(default_factory=Table)
    blocks: tuple[Block, ...] = ()
    regions: tuple[Region, ...] = ()
    obstacles: tuple[Obstacle, ...] = ()
    goal: tuple[Fact, ...] = ()
    interference: tuple[Interference, ...] = ()
    layout_jitter: float = 0.0
    limits: Limits = field(default_factory=Limits)
    sensing: Sensing = field(default_factory=Sensing)
    clock: Clock = Clock.MEASURED
    compute_scale: float = 1.0
    source: Path | None = None

    def block(self, name: str) -> Block:
        """Returns the block called ``name``; raises UnknownNameError otherwise."""
        for b in self.blocks:
            if b.name == name:
                return b
        from mmrf_cli.errors import UnknownNameError

        raise UnknownNameError("block", name, [b.name for b in self.blocks])

    def region(self, name: str) -> Region:
        """Returns the region called ``name``; raises UnknownNameError otherwise."""
        for r in self.regions:
            if r.name == name:
                return r
        from mmrf_cli.errors import UnknownNameError

        raise UnknownNameError("region", name, [r.name for r in self.regions])

    def obstacle(self, name: str) -> Obstacle:
        """Returns the obstacle called ``name``; raises UnknownNameError otherwise."""
        for o in self.obstacles:
            if o.name == name:
                return o
        from mmrf_cli.errors import UnknownNameError

        raise UnknownNameError("obstacle", name, [o.name for o in self.obstacles])

    def object_types(self) -> dict[str, tuple[str, ...]]:
        """Every block and region name -> its PDDL type, as the problems declare them."""
        out: dict[str, tuple[str, ...]] = {b.name: ("block",) for b in self.blocks}
        out.update((r.name, ("region",)) for r in self.regions)
        return out

    def start_positions(self) -> dict[str, tuple[float, float, float]]:
        """Centre (x, y, z) [m] of every block at the start, stacks resolved, without jitter."""
        out: dict[str, tuple[float, float, float]] = {}
        for b in self.blocks:
            if b.on is None:
                assert b.position is not None
                out[b.name] = (b.position[0], b.position[1], b.size / 2)
            else:
                below = self.block(b.on)
                x, y, z = out[below.name]
                out[b.name] = (x, y, z + below.size / 2 + b.size / 2)
        return out


#: The project's blocks domain (the file is written with the PDDL domains; it may not exist yet).
DEFAULT_DOMAIN: Path = Path(__file__).resolve().parents[2] / "pddl" / "blocks.pddl"
