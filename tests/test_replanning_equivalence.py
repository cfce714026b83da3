"""Replanning after interference succeeds wherever planning from the layout it left succeeds.

Each case is a seeded random scene of three blocks, a random tower goal and one random act of
interference right after the initial plan (a block put on another, or pushed and turned). The
loop replans from the state it measures. The same measured layout, written as the start of a
new scenario (blocks on the table at their measured place and yaw, stacks as ``on:``), is
planned from scratch: whenever that plan exists, the loop must reach the goal too.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from conftest import SCENARIOS

from mmrf_cli.components.scenario_plan import plan_scenario
from mmrf_cli.components.state_evaluator import StateEvaluator
from mmrf_cli.core.geometry import cube_upright, quaternion_yaw
from mmrf_cli.errors import MmrfError
from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.episode import Episode
from mmrf_cli.scenario import Clock
from mmrf_cli.scenario.loader import parse_scenario
from mmrf_cli.sim.start import settled_start
from mmrf_cli.sim.world import World

CASES = 16
NAMES = ("a", "b", "c")


def random_case(seed: int) -> str:
    """A scenario text: three blocks apart on the table, a tower goal, one start interference."""
    rng = np.random.default_rng(seed)
    spots: list[tuple[float, float]] = []
    while len(spots) < 3:
        x, y = float(rng.uniform(0.35, 0.6)), float(rng.uniform(-0.3, 0.3))
        if all(math.hypot(x - u, y - v) > 0.09 for u, v in spots):
            spots.append((round(x, 3), round(y, 3)))
    order = [str(n) for n in rng.permutation(NAMES)]
    goal = [f"on {order[0]} {order[1]}"]
    if rng.random() < 0.5:
        goal.append(f"on {order[1]} {order[2]}")
    x, y = (str(n) for n in rng.choice(NAMES, 2, replace=False))
    if rng.random() < 0.5:
        act = f"{{put: {x}, on: {y}}}"
    else:
        dx, dy = (round(float(v), 3) for v in rng.uniform(-0.08, 0.08, 2))
        act = f"{{displace: {x}, by: [{dx}, {dy}, {round(float(rng.uniform(-1, 1)), 2)}]}}"
    blocks = ", ".join(
        f"{n}: {{position: [{px}, {py}]}}" for n, (px, py) in zip(NAMES, spots, strict=True)
    )
    return (
        f"name: case{seed}\nseed: {seed}\nblocks: {{{blocks}}}\ngoal: [{', '.join(goal)}]\n"
        f"interference: [{{when: start, do: {act}}}]\nlimits: {{time: 150}}\n"
    )


def measured_layout(text: str, seed: int) -> str | None:
    """The layout the interference leaves, as a start layout; None when the format cannot say
    it (a block held, or leaning on another)."""
    scenario = parse_scenario(text, SCENARIOS / f"case{seed}.yaml")
    with World(scenario, seed=seed) as world:
        settled_start(world, start_events=True, noise=False)
        world.run(1.0)
        numeric = world.numeric_state(noise=False)
    logic = StateEvaluator().evaluate(numeric)
    under = {f.args[0]: f.args[1] for f in logic if f.predicate == "on"}
    lines = []
    for i, name in enumerate(numeric.blocks):
        if name in under:
            lines.append(f"  {name}: {{on: {under[name]}}}")
        elif any(f.predicate == "on-table" and f.args == (name,) for f in logic):
            x, y, _ = numeric.positions[i]
            yaw = quaternion_yaw(tuple(cube_upright(numeric.orientations[i])))
            lines.append(f"  {name}: {{position: [{x:.4f}, {y:.4f}], yaw: {yaw:.4f}}}")
        else:
            return None
    head, _, rest = text.partition("blocks:")
    goal = rest[rest.index("goal:") : rest.index("interference:")]
    return f"{head}blocks:\n" + "\n".join(lines) + f"\n{goal}"


@pytest.mark.slow
def test_replanning_from_a_measured_state_succeeds_where_planning_from_it_does():
    compared, outcomes = 0, []
    for seed in range(CASES):
        text = random_case(seed)
        layout = measured_layout(text, seed)
        if layout is None:
            outcomes.append((seed, "not a start layout"))
            continue
        try:
            start = parse_scenario(layout, SCENARIOS / f"layout{seed}.yaml")
        except MmrfError as e:  # e.g. blocks pushed a hair into each other
            outcomes.append((seed, f"layout refused: {e}"))
            continue
        if not plan_scenario(start, seed=seed).result:
            outcomes.append((seed, "no plan from the layout either"))
            continue
        compared += 1
        scenario = parse_scenario(text, SCENARIOS / f"case{seed}.yaml")
        result = Episode(scenario, seed=seed, clock=ThinkingClock(Clock.MODEL)).run()
        assert result.success, f"seed {seed}:\n{text}\nfails: {result.failure_reason}"
    assert compared >= CASES * 3 // 4, outcomes
