"""The seeded moving-stress scenes (benchmarks/moving_scenes.py): the files kept in
``scenarios/moving_stress/`` are the generator's, and each loads as a valid scenario whose
person sets off as the first block is carried."""

from __future__ import annotations

import sys

from conftest import REPO_ROOT

from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.validation.validator import Validator

sys.path.insert(0, str(REPO_ROOT / "benchmarks"))
import moving_scenes


def test_the_kept_scenes_are_the_generators_and_valid():
    made = moving_scenes.scenes(4)
    kept = sorted(p.stem for p in moving_scenes.OUT.glob("*.yaml"))
    assert kept == sorted(made)
    for name, text in made.items():
        path = moving_scenes.OUT / f"{name}.yaml"
        assert path.read_text() == text, f"{name}: run benchmarks/moving_scenes.py --write"
        assert Validator().validate([path]).valid, name
        scenario = load_scenario(path)
        assert len(scenario.obstacles) == 1 and len(scenario.interference) == 1
        assert str(scenario.interference[0].when).startswith("before move_hold b1 b0")
