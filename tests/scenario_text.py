"""Scenario texts for the scenario tests: a base scenario, and one-edit checks of its findings."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from mmrf_cli.errors import Finding, ScenarioError
from mmrf_cli.scenario import Scenario
from mmrf_cli.scenario.loader import parse_scenario

PATH = Path("scenarios/x.yaml")

BASE = """\
name: base
blocks:
  red:    {size: 0.05, color: red,    position: [0.50, -0.20]}
  green:  {size: 0.05, color: green,  position: [0.40,  0.15]}
  blue:   {size: 0.05, color: blue,   position: [0.60,  0.15]}
  yellow: {size: 0.05, color: yellow, position: [0.35, -0.35]}
regions:
  left:  {center: [0.45,  0.40], size: [0.20, 0.20]}
  right: {center: [0.45, -0.60], size: [0.20, 0.20]}
goal:
  - on green red
  - on blue green
interference:
  - when: {before: pick blue}
    do: {displace: blue, by: [0.04, 0.03]}
"""


def line_of(text: str, fragment: str) -> int:
    """1-based line of the only line of ``text`` containing ``fragment``."""
    hits = [i + 1 for i, line in enumerate(text.splitlines()) if fragment in line]
    assert len(hits) == 1, f"{fragment!r} is on lines {hits}"
    return hits[0]


def findings_of(text: str, path: Path | None = PATH) -> tuple[Finding, ...]:
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, path)
    return info.value.findings


def check(
    old: str, new: str, key: str, *says: str, line: int | None = None, base: str = BASE
) -> Finding:
    """Replaces ``old`` by ``new`` in ``base`` and expects exactly one finding.

    The finding must be at ``key``, on ``line`` (default: the first line of ``new`` that is not a
    line of ``old``), and its message must contain every one of ``says``.
    """
    assert base.count(old) == 1, old
    text = base.replace(old, new)
    findings = findings_of(text)
    assert len(findings) == 1, "\n".join(map(str, findings))
    found = findings[0]
    assert found.key == key, found
    if line is None:
        changed = next(x for x in new.splitlines() if x not in old.splitlines())
        line = line_of(text, changed)
    assert found.line == line, found
    assert found.path == PATH
    for part in says:
        assert part in found.message, found
    return found


def without_lines(s: Scenario) -> Scenario:
    """The scenario with the file lines of its events zeroed (they depend on the layout)."""
    return replace(s, interference=tuple(replace(e, line=0) for e in s.interference))


#: BASE with obstacles: a wall beyond the blocks, a post on the left, a person's arm floating
#: at the far edge.
WITH_OBSTACLES = BASE.replace(
    "goal:",
    """\
obstacles:
  wall: {shape: box, size: [0.04, 0.50, 0.30], position: [0.80, 0.0], color: gray}
  post: {shape: cylinder, radius: 0.03, height: 0.40, position: [0.20, 0.40]}
  arm:  {size: [0.50, 0.08, 0.08], position: [0.45, 0.75, 0.20], color: pink}
goal:""",
)
