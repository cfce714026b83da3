"""The sensing cameras' frames of a run, rendered again after it from copied world states,
with the markers the sensor's own detector finds in them: what a recording shows of a camera
run (:mod:`mmrf_cli.experiments.replay`).

A world of the same scenario and seed takes each state (:meth:`~mmrf_cli.sim.world.World.
restore`); each camera renders it through its own pinhole and detects its markers
(:meth:`~mmrf_cli.sim.camera_sensor.CameraSensor.frame` and ``markers``): the images the State
Evaluator's cameras saw at those moments, without the depth noise (the colour image has none).
The run's own world is never touched, so rendering costs the run nothing.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from mmrf_cli.errors import MmrfError
from mmrf_cli.scenario.sensing import SensingMode

if TYPE_CHECKING:
    from mmrf_cli.core.snapshot import WorldSnapshot
    from mmrf_cli.scenario import Scenario


class SensorFrame(NamedTuple):
    """One camera's frame.

    Attributes:
        t: simulated time of the state rendered [s] (since execution started).
        camera: the camera's index in ``sensing.cameras``.
        rgb: (h, w, 3) uint8 image.
        markers: (block, (4, 2) corner pixels) of each marker found.
    """

    t: float
    camera: int
    rgb: np.ndarray
    markers: tuple[tuple[str, np.ndarray], ...]


def sensor_frames(
    scenario: Scenario, seed: int, states: Sequence[tuple[float, WorldSnapshot]]
) -> Iterator[SensorFrame]:
    """Every camera's frame of each ``(t, state)``, in order.

    Raises:
        MmrfError: the scenario has no camera (``sensing.mode`` is not camera).
    """
    from mmrf_cli.sim.world import World

    if scenario.sensing.mode is not SensingMode.CAMERA:
        raise MmrfError(f"{scenario.name}: sensing.mode is {scenario.sensing.mode.value}, "
                        "not camera: there are no camera frames")  # fmt: skip
    with World(scenario, seed=seed) as world:
        assert world.camera is not None
        for t, state in states:
            world.restore(state)
            for k, sensor in enumerate(world.camera.sensors):
                rgb, _ = sensor.frame()
                yield SensorFrame(t, k, rgb, tuple(sensor.markers(rgb)))
