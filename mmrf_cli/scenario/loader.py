"""Reading and checking scenario files; the format is documented in ``docs/scenario-format.md``.

Everything is checked before anything runs, and every problem is reported at once, each as
``file:line: key.path: what is wrong and what would be valid``. Loading never imports pybullet.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Literal, overload

from mmrf_cli.errors import Finding, ScenarioError
from mmrf_cli.scenario import (
    ROBOT_MODELS,
    Clock,
    Limits,
    Robot,
    Scenario,
    Table,
)
from mmrf_cli.scenario.dump import dump_scenario
from mmrf_cli.scenario.geometry import off_table
from mmrf_cli.scenario.goal import GoalReader
from mmrf_cli.scenario.input_limits import not_utf8
from mmrf_cli.scenario.layout import LayoutReader
from mmrf_cli.scenario.names import Names
from mmrf_cli.scenario.obstacles import ObstacleReader
from mmrf_cli.scenario.ranges import (
    COMPUTE_SCALE,
    COORDINATE,
    DEVIATION,
    DURATION,
    EXTENT,
    SEED,
    SPEED,
)
from mmrf_cli.scenario.records import DEFAULT_DOMAIN
from mmrf_cli.scenario.sensing import read_sensing
from mmrf_cli.scenario.timeline_reader import TimelineReader
from mmrf_cli.scenario.yaml_lines import Fields, YamlDocument, read_yaml

__all__ = ["DEFAULT_DOMAIN", "dump_scenario", "load_scenario", "parse_scenario"]


TOP_KEYS = (
    "name",
    "description",
    "domain",
    "seed",
    "robot",
    "table",
    "blocks",
    "regions",
    "obstacles",
    "goal",
    "interference",
    "layout_jitter",
    "limits",
    "sensing",
    "clock",
    "compute_scale",
)
ROBOT_KEYS = ("model", "base", "speed")
#: The range of ``compute_scale`` (``mmrf compare --compute-scale`` takes the same).
MIN_COMPUTE, MAX_COMPUTE = COMPUTE_SCALE["ge"], COMPUTE_SCALE["le"]
TABLE_KEYS = ("size", "center")
LIMIT_KEYS = ("time", "scheduler_patience", "planner_patience", "planning")
CLOCKS = tuple(c.value for c in Clock)


@overload
def load_scenario(path: str | Path, *, with_lines: Literal[False] = False) -> Scenario: ...
@overload
def load_scenario(
    path: str | Path, *, with_lines: Literal[True]
) -> tuple[Scenario, dict[str, int]]: ...
def load_scenario(
    path: str | Path, *, with_lines: bool = False
) -> Scenario | tuple[Scenario, dict[str, int]]:
    """Reads and checks a scenario file.

    Args:
        path: the YAML file.
        with_lines: also return key path -> 1-based line for every key and list item.

    Returns:
        The scenario, or (scenario, lines) when ``with_lines``.

    Raises:
        ScenarioError: carrying every problem found, sorted by line (also when the file cannot
            be read: code "unreadable", line 0; or is not UTF-8: code "encoding", at the byte).
    """
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        reason = exc.strerror or str(exc)
        message = f"cannot read the scenario file ({reason}); give the path of a UTF-8 YAML file"
        raise ScenarioError([Finding(path, 0, "", message, code="unreadable")]) from None
    try:
        # bytes decoded as they are: YAML reads CR, LF and CRLF as line breaks all the same
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ScenarioError([not_utf8(data, exc, path)]) from None
    return parse_scenario(text, path, with_lines=with_lines)


@overload
def parse_scenario(
    text: str, path: str | Path | None = None, *, with_lines: Literal[False] = False
) -> Scenario: ...
@overload
def parse_scenario(
    text: str, path: str | Path | None = None, *, with_lines: Literal[True]
) -> tuple[Scenario, dict[str, int]]: ...
def parse_scenario(
    text: str, path: str | Path | None = None, *, with_lines: bool = False
) -> Scenario | tuple[Scenario, dict[str, int]]:
    """Reads and checks a scenario from YAML text.

    Args:
        text: the YAML text.
        path: the file it came from: names the findings, gives the default ``name`` (its stem,
            else "scenario") and the folder a relative ``domain`` is resolved in (else the
            current folder). It becomes ``Scenario.source``.
        with_lines: also return key path -> 1-based line for every key and list item.

    Raises:
        ScenarioError: carrying every problem found, sorted by line.
    """
    path = Path(path) if path is not None else None
    doc = read_yaml(text, path)
    if not doc.syntax_ok:
        raise ScenarioError(doc.findings)
    reader = _ScenarioReader(doc, path)
    scenario = reader.scenario(doc.data)
    if reader.findings or scenario is None:
        raise ScenarioError(sorted(reader.findings, key=lambda f: (f.line, f.column)))
    return (scenario, dict(doc.lines)) if with_lines else scenario


class _ScenarioReader(Fields):
    """Reads each section; records findings and carries on, so that all problems are found."""

    def __init__(self, doc: YamlDocument, path: Path | None) -> None:
        super().__init__(doc, path)
        names = Names(self)
        self.layout = LayoutReader(self, names)
        self.obstacles = ObstacleReader(self, names, self.layout)
        self.goal = GoalReader(self, names)
        self.timeline = TimelineReader(self, names)

    def scenario(self, data: object) -> Scenario | None:
        if data is None:
            self.error(
                "", "the file is empty; a scenario needs at least 'blocks' and 'goal'", "empty"
            )
            return None
        top = self.mapping(data, "", TOP_KEYS, ("blocks", "goal"), "a mapping of scenario keys")
        if top is None:
            return None
        default_name = self.path.stem if self.path is not None else "scenario"
        name = self._text(top, "name", default_name, nonempty=True)
        description = self._text(top, "description", "")
        domain = self._domain(top.get("domain"))
        seed = self.integer(top["seed"], "seed", ge=SEED[0], le=SEED[1]) if "seed" in top else 0
        before = len(self.findings)
        table = self._table(top.get("table"))
        on = table if len(self.findings) == before else None  # checks against a table read well
        before = len(self.findings)
        robot = self._robot(top.get("robot"), on)
        # obstacles keep clear of a robot base read well
        bad_base = any(
            f.key == "robot" or f.key.startswith("robot.base") for f in self.findings[before:]
        )
        base = None if bad_base else robot.base
        blocks = self.layout.blocks(top["blocks"], on) if "blocks" in top else ()
        regions = self.layout.regions(top.get("regions"), on)
        obstacles = self.obstacles.read(top.get("obstacles"), on, self.layout.placed, base)
        goal = self.goal.read(top["goal"]) if "goal" in top else ()
        before = len(self.findings)
        limits = self._section(top, "limits", LIMIT_KEYS, Limits, **DURATION)
        # timed events are checked against the time limit only when it was read well
        bad_limit = any(f.key in ("limits", "limits.time") for f in self.findings[before:])
        interference = self.timeline.read(
            top.get("interference"),
            on,
            {b.name: b for b in blocks},
            None if bad_limit else limits.time,
            obstacles=self.obstacles.checked,
            base=base,
        )
        jitter = self._number(top, "layout_jitter", 0.0, **DEVIATION)
        sensing = read_sensing(self, top.get("sensing"))
        clock = (
            self.choice(top["clock"], "clock", CLOCKS, "clock") if "clock" in top else "measured"
        )
        compute_scale = self._number(top, "compute_scale", 1.0, **COMPUTE_SCALE)
        if self.findings:
            return None
        return Scenario(
            name=name,
            domain=domain,
            description=description,
            seed=seed,
            robot=robot,
            table=table,
            blocks=blocks,
            regions=regions,
            obstacles=obstacles,
            goal=goal,
            interference=interference,
            layout_jitter=jitter,
            limits=limits,
            sensing=sensing,
            clock=Clock(clock),
            compute_scale=compute_scale,
            source=self.path,
        )

    # -- small sections -------------------------------------------------------------------------

    def _text(self, top: dict, key: str, default: str, nonempty: bool = False) -> str:
        if key not in top:
            return default
        value = self.string(top[key], key, "a non-empty text" if nonempty else "a text")
        if value is not None and nonempty and not value.strip():
            self.error(key, "expected a non-empty text, got an empty one", "range")
        return value if value is not None else default

    def _number(self, top: dict, key: str, default: float, **bounds: float) -> float:
        value = self.number(top[key], key, **bounds) if key in top else default
        return default if value is None else value

    def _domain(self, value: object) -> Path:
        if value is None:
            return DEFAULT_DOMAIN
        text = self.string(value, "domain", "the path of a PDDL domain file")
        if text is not None and not text.strip():
            self.error(
                "domain",
                "expected the path of a PDDL domain file, got an empty text; "
                "leave 'domain' out for the project's blocks domain",
                "range",
            )
        if not text or not text.strip():
            return DEFAULT_DOMAIN
        folder = self.path.parent if self.path is not None else Path.cwd()
        domain = (folder / Path(text).expanduser()).resolve()
        if not domain.is_file():
            where = "the scenario's folder" if self.path is not None else "the current folder"
            self.error(
                "domain",
                f"domain file not found: {domain} ({text!r}, relative to {where}); "
                "give the path of a PDDL domain file, or leave 'domain' out for the project's "
                "blocks domain",
                "not-found",
            )
        return domain

    def _section(self, top: dict, key: str, keys: Sequence[str], cls: type, **bounds: float):
        """A mapping of numbers, every key optional (default: the dataclass's)."""
        if top.get(key) is None:
            return cls()
        spec = self.mapping(top[key], key, keys)
        if spec is None:
            return cls()
        values = {k: self.number(v, f"{key}.{k}", **bounds) for k, v in spec.items()}
        return cls(**{k: v for k, v in values.items() if v is not None})

    def _table(self, value: object) -> Table:
        if value is None:
            return Table()
        spec = self.mapping(value, "table", TABLE_KEYS) or {}
        size = self.vector(spec["size"], "table.size", **EXTENT) if "size" in spec else None
        center = (
            self.vector(spec["center"], "table.center", **COORDINATE) if "center" in spec else None
        )
        return Table(size=size or Table.size, center=center or Table.center)  # type: ignore[arg-type]

    def _robot(self, value: object, table: Table | None) -> Robot:
        spec = (self.mapping(value, "robot", ROBOT_KEYS) or {}) if value is not None else {}
        model = (
            self.choice(spec["model"], "robot.model", ROBOT_MODELS, "robot model")
            if "model" in spec
            else None
        )
        base = self.vector(spec["base"], "robot.base", **COORDINATE) if "base" in spec else None
        speed = self.number(spec["speed"], "robot.speed", **SPEED) if "speed" in spec else None
        robot = Robot(
            model=model or Robot.model, base=base or Robot.base, speed=speed or Robot.speed
        )  # type: ignore[arg-type]
        # the default base too: a table moved away from (0, 0) leaves the robot beside it
        written = base is not None
        if table is not None and written == ("base" in spec) and not table.contains(*robot.base):
            self.error(
                "robot.base" if written else "table",
                f"the robot base {_xy(robot.base)}{'' if written else ' (the default)'} is not on "
                f"the table; valid: {off_table(table, 0.0)}"
                + ("" if written else "; give robot.base there or move the table"),
                "off-table",
            )
        return robot


def _xy(point: Sequence[float]) -> str:
    return f"({point[0]:g}, {point[1]:g})"
