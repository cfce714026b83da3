"""The pacer's holds: the still arm's look-out looks every look period of holding still,
however the holding is cut into holds and pauses."""

from __future__ import annotations

import itertools

import pytest

from mmrf_cli.loop.episode_log import EpisodeLog
from mmrf_cli.loop.episode_record import EpisodeResult, PathMeter, View
from mmrf_cli.loop.pacing import LOOK, Pacer
from mmrf_cli.loop.timeline import Timeline
from mmrf_cli.loop.trace import Trace
from mmrf_cli.scenario.loader import parse_scenario
from mmrf_cli.sim.world import World

TEXT = """
blocks:
  red:   {position: [0.50, -0.25]}
goal: [on-table red]
"""


@pytest.fixture
def pacer():
    with World(parse_scenario(TEXT), seed=0) as world:
        result = EpisodeResult("s", "rlds", 0)
        log = EpisodeLog(result, View(), None, lambda: world.time, 0.0)
        pacer = Pacer(world, Timeline(()), log, Trace(), PathMeter(), result, None)
        looks: list[float] = []
        pacer.still = lambda: looks.append(world.time)
        yield pacer, looks


@pytest.mark.parametrize("piece", [0.004, 0.02, 0.25, 1.0])
def test_the_look_out_looks_every_look_period_however_the_holding_is_cut(pacer, piece):
    pacer, looks = pacer
    total = 2.0
    for _ in range(round(total / piece)):
        pacer.hold(piece, lane="planning")  # e.g. planner cycles of a few milliseconds each
    # One look per LOOK of holding still, give or take the first and the last.
    assert abs(len(looks) - total / LOOK) <= 2
    gaps = [b - a for a, b in itertools.pairwise(looks)]
    assert max(gaps) <= LOOK + 1e-6
