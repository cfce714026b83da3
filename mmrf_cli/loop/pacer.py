"""Pacing a run for a person watching it in a window: simulated time kept at a chosen factor of
wall time, and the current subtask and last event written into the scene.

The run's physics stays in its headless client, so a watched run is the run ``mmrf run`` makes;
the window shows a world of its own (the same scenario and seed, the robot with its visual
meshes) into which the run's state is copied :data:`MIRROR_RATE` times per simulated second.
Stepping physics in a window's client is slow (pybullet draws while it steps: about 400 steps
per second against 240 needed, with software OpenGL on a virtual display); copying a state is
about 0.1 ms.
"""

from __future__ import annotations

import time
from typing import TYPE_CHECKING

from mmrf_cli.errors import MmrfError
from mmrf_cli.sim.client import bullet

if TYPE_CHECKING:
    from mmrf_cli.loop.episode_record import View
    from mmrf_cli.sim.world import World

#: How often the caption in the window is rewritten [simulated s].
CAPTION_PERIOD = 0.1
#: States copied into the window per simulated second.
MIRROR_RATE = 30.0


class RealTimePacer:
    """A :class:`~mmrf_cli.loop.pacing.StepWatcher` that sleeps so that the run goes at
    ``factor`` times real time (it never speeds a run up; thinking that takes longer than its
    simulated cost shows as a stall).

    Args:
        window: the world shown in the window (``World(scenario, seed, gui=True)``).
        factor: simulated seconds per wall second (1: real time, 2: twice as fast).
        framework: shown in the caption.
    """

    def __init__(self, window: World, factor: float = 1.0, framework: str = "") -> None:
        if not factor > 0:
            raise MmrfError(f"pace {factor:g}: it must be > 0 (1 is real time)")
        self.window, self.factor, self.framework = window, factor, framework
        self._next_mirror = 0.0
        self._origin: tuple[float, float] | None = None  # (wall, simulated) when it began
        self._caption = -1
        self._next_caption = 0.0

    def __call__(self, world: World, view: View, t: float) -> None:
        now = time.perf_counter()
        if self._origin is None:
            self._origin = (now, t)
        wall0, t0 = self._origin
        ahead = (t - t0) / self.factor - (now - wall0)
        if ahead > 0:
            time.sleep(ahead)
        if t >= self._next_mirror:
            self._next_mirror = t + 1.0 / MIRROR_RATE
            self.window.restore(world.snapshot(exact=False))
        if t >= self._next_caption:
            self._next_caption = t + CAPTION_PERIOD
            self._write_caption(view, t)

    def _write_caption(self, view: View, t: float) -> None:
        current = next(
            (str(st) for i, st in enumerate(view.nominal) if view.status.get(i) == "current"),
            "-",
        )
        last = view.events[-1].detail if view.events else ""
        text = f"t = {t:.1f} s  {self.framework}  {current}" + (f"  |  {last}" if last else "")
        p = bullet()
        kwargs = {"replaceItemUniqueId": self._caption} if self._caption >= 0 else {}
        self._caption = p.addUserDebugText(
            text[:120],
            (0.0, 0.0, 0.9),
            textColorRGB=(0.1, 0.1, 0.1),
            textSize=1.2,
            physicsClientId=self.window.client,
            **kwargs,
        )
