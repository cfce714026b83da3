"""The start of every run: the blocks settled on the table, the ``start`` interference applied
if asked, and the numeric state measured: what the TAMP Solver plans from and the loop starts
with."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from mmrf_cli.core.state import NumericState
from mmrf_cli.scenario import TriggerKind
from mmrf_cli.sim.world import World

#: Physics time the blocks get to settle on the table before anything is measured [s].
SETTLE_TIME = 0.25


@dataclass(frozen=True, eq=False)
class SettledStart:
    """The measured start of a run.

    Attributes:
        numeric: the numeric state chi, measured after settling (and the start interference).
        events: descriptions of the interference applied before measuring.
    """

    numeric: NumericState
    events: tuple[str, ...] = ()


def settled_start(
    world: World,
    *,
    start_events: bool = False,
    act: Callable[[World], object] | None = None,
    noise: bool = True,
) -> SettledStart:
    """Lets a new world's blocks settle, then measures it.

    Args:
        world: the physics world, as built.
        start_events: apply the scenario's ``when: start`` interference first (so that a plan
            made from the measurement sees it, e.g. stack_heavy's yellow block on red).
        act: anything else to do to the world before measuring (a benchmark's or a test's
            own displacement).
        noise: measure with the scenario's sensor noise.

    Returns:
        The measured state and the interference applied.
    """
    world.run(SETTLE_TIME)
    events = []
    if start_events:
        for event in world.scenario.interference:
            if event.when.kind is TriggerKind.START:
                events.append(world.apply(event.do))
    if act is not None:
        act(world)
    return SettledStart(world.numeric_state(noise=noise), tuple(events))
