"""Scenarios: the records (re-exported here), and their YAML loader and dumper.

``from mmrf_cli.scenario import Scenario, Block, Fact`` for the records;
``from mmrf_cli.scenario.loader import load_scenario`` to read a file.
"""

from mmrf_cli.core.predicates import Fact
from mmrf_cli.scenario.events import Action, ActionKind, Interference, Trigger, TriggerKind
from mmrf_cli.scenario.records import (
    COLORS,
    ROBOT_MODELS,
    Block,
    Clock,
    Limits,
    Obstacle,
    Region,
    Robot,
    Scenario,
    Sensing,
    Shape,
    Table,
)

__all__ = [
    "COLORS",
    "ROBOT_MODELS",
    "Action",
    "ActionKind",
    "Block",
    "Clock",
    "Fact",
    "Interference",
    "Limits",
    "Obstacle",
    "Region",
    "Robot",
    "Scenario",
    "Sensing",
    "Shape",
    "Table",
    "Trigger",
    "TriggerKind",
]
