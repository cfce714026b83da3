"""Writing a Scenario back as YAML in the documented format (``docs/scenario-format.md``).

The text loads back to an equal Scenario: ``parse_scenario(dump_scenario(s), s.source) == s`` up
to the ``line`` of each interference event (the line it has in the new text). A domain other
than the project's default is written relative to the folder the text will be saved in.
"""

from __future__ import annotations

import math
import os
from dataclasses import fields
from pathlib import Path

import yaml

from mmrf_cli.scenario import (
    COLORS,
    Action,
    ActionKind,
    Block,
    Obstacle,
    Region,
    Scenario,
    Shape,
    Trigger,
    TriggerKind,
)
from mmrf_cli.scenario.yaml_schema import Dumper

_COLOR_NAMES = {rgba: name for name, rgba in COLORS.items()}


def _flow(value: object) -> str:
    """``value`` as one line of flow-style YAML."""
    text = yaml.dump(
        _plain(value),
        Dumper=Dumper,
        default_flow_style=True,
        sort_keys=False,
        width=math.inf,
        allow_unicode=True,
    )
    return text.removesuffix("\n...\n").removesuffix("\n")


def _block_style(key: str, text: str) -> str:
    """``key: text`` as block-style YAML (a long or multi-line text may span lines)."""
    # PyYAML writes these line breaks raw in single quotes, where reading folds them to spaces.
    style = '"' if any(c in text for c in "\x85\u2028\u2029") else None
    pair = {key: text}
    dumped = yaml.dump(pair, Dumper=Dumper, allow_unicode=True, width=math.inf, default_style=style)
    return dumped.rstrip("\n")


def _plain(value: object) -> object:
    if isinstance(value, tuple):
        return [_plain(v) for v in value]
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    return value


def _color(rgba: tuple[float, ...]) -> object:
    if rgba in _COLOR_NAMES:
        return _COLOR_NAMES[rgba]
    return list(rgba[:3]) if rgba[3] == 1.0 else list(rgba)


def _block(b: Block) -> dict[str, object]:
    spec: dict[str, object] = {"size": b.size, "color": _color(b.color)}
    spec.update({"position": b.position} if b.on is None else {"on": b.on})
    defaults = Block(b.name)
    for field in ("yaw", "mass", "friction"):
        if getattr(b, field) != getattr(defaults, field):
            spec[field] = getattr(b, field)
    return spec


def _region(r: Region) -> dict[str, object]:
    spec: dict[str, object] = {"center": r.center, "size": r.size}
    if r.color != Region.color:
        spec["color"] = _color(r.color)
    return spec


def _obstacle(o: Obstacle) -> dict[str, object]:
    spec: dict[str, object] = {"shape": o.shape.value}
    if o.shape is Shape.SPHERE:
        spec["radius"] = o.radius
    elif o.shape is Shape.CYLINDER:
        spec.update(radius=o.radius, height=o.size[2])
    else:
        spec["size"] = o.size
    spec["position"] = o.position
    if o.orientation is not None:
        spec["orientation"] = o.orientation
    elif o.yaw:
        spec["yaw"] = o.yaw
    if o.color != Obstacle.color:
        spec["color"] = _color(o.color)
    return spec


def _trigger(t: Trigger) -> object:
    if t.kind is TriggerKind.START:
        return "start"
    if t.kind is TriggerKind.AT:
        return {"at": t.time}
    return {t.kind.value: str(t.subtask)}


def _action(a: Action) -> dict[str, object]:
    spec: dict[str, object] = {a.kind.value: a.target}
    if a.kind is ActionKind.DISPLACE:
        assert a.offset is not None
        spec["by"] = a.offset if a.offset[2] else a.offset[:2]
    elif a.kind is ActionKind.BLOCK:
        spec["for"] = a.duration
    elif a.kind is ActionKind.PUT:
        spec.update({"on": a.on} if a.on else {"in": a.region} if a.region else {"at": a.at})
    elif a.kind in (ActionKind.MOVE, ActionKind.REACH):
        assert a.path is not None
        spec.update({"to": a.path[0]} if len(a.path) == 1 else {"through": a.path})
        spec["speed"] = a.speed
        if a.kind is ActionKind.REACH:
            spec["hold"] = a.duration
    return spec


def _domain_text(domain: Path, base: Path | None) -> str:
    if base is not None and domain.is_absolute():
        try:
            return Path(os.path.relpath(domain, base.resolve())).as_posix()
        except ValueError:  # another drive
            pass
    return domain.as_posix()


def dump_scenario(scenario: Scenario, *, base: Path | None = None) -> str:
    """Writes ``scenario`` as YAML text in the documented format.

    Args:
        scenario: the scenario.
        base: the folder the text will be saved in, for writing ``domain`` relative to it;
            default: the folder of ``scenario.source``, and without a source the domain is
            written as it is (absolute when loaded). The default domain is left out.

    Returns:
        The YAML text; ``source`` is not part of it (it is where a text was read from).
    """
    from mmrf_cli.scenario.records import DEFAULT_DOMAIN

    s = scenario
    if base is None and s.source is not None:
        base = s.source.parent
    lines = [_block_style("name", s.name)]
    if s.description:
        lines.append(_block_style("description", s.description))
    if s.domain != DEFAULT_DOMAIN:
        lines.append(f"domain: {_flow(_domain_text(s.domain, base))}")
    lines.append(f"seed: {s.seed}")
    robot = {"model": s.robot.model, "base": s.robot.base, "speed": s.robot.speed}
    lines.append(f"robot: {_flow(robot)}")
    lines.append(f"table: {_flow({'size': s.table.size, 'center': s.table.center})}")
    lines.append("blocks:")
    lines.extend(f"  {_flow(b.name)}: {_flow(_block(b))}" for b in s.blocks)
    if s.regions:
        lines.append("regions:")
        lines.extend(f"  {_flow(r.name)}: {_flow(_region(r))}" for r in s.regions)
    if s.obstacles:
        lines.append("obstacles:")
        lines.extend(f"  {_flow(o.name)}: {_flow(_obstacle(o))}" for o in s.obstacles)
    lines.append("goal:")
    lines.extend(f"  - {_flow(str(f))}" for f in s.goal)
    if s.interference:
        lines.append("interference:")
        for event in s.interference:
            lines.append(f"  - when: {_flow(_trigger(event.when))}")
            lines.append(f"    do: {_flow(_action(event.do))}")
    lines.append(f"layout_jitter: {_flow(s.layout_jitter)}")
    limits = {f.name: getattr(s.limits, f.name) for f in fields(s.limits)}
    lines.append(f"limits: {_flow(limits)}")
    sensing: dict[str, object] = {"position_noise": s.sensing.position_noise}
    if s.sensing.mode.value != "truth":
        sensing["mode"] = s.sensing.mode.value
    cams = [
        {"eye": list(cam.eye), "target": list(cam.target), "resolution": list(cam.resolution),
         "fov": cam.fov, "rate": cam.rate, "depth_noise": cam.depth_noise}
        for cam in s.sensing.cameras
    ]  # fmt: skip
    if len(cams) == 1:
        sensing["camera"] = cams[0]
    else:
        sensing["cameras"] = cams
    lines.append(f"sensing: {_flow(sensing)}")
    lines.append(f"clock: {s.clock.value}")
    lines.append(f"compute_scale: {_flow(s.compute_scale)}")
    return "\n".join(lines) + "\n"
