"""Recordings of a run to scrub through: a Rerun recording (``.rrd``) and an MCAP log
(``.mcap``), written from the episode's record and what :class:`~mmrf_cli.loop.
replay_capture.ReplayCapture` sampled while it ran, once the run has ended. The run is only
observed meanwhile, so a recorded run equals an unrecorded one (model clock: the same events
at the same times).

Both need the ``[replay]`` extra (``pip install -e '.[replay]'``): rerun-sdk and mcap,
imported only when a recording is written. :func:`check_recording` says what is wrong before
a run starts: a file name without the format's suffix, or the extra missing.
"""

from __future__ import annotations

import importlib.util
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple

from mmrf_cli.errors import MmrfError
from mmrf_cli.experiments.replay_scene import ReplayScene
from mmrf_cli.loop.replay_capture import FRAME_RATE, ReplayCapture, ReplayLog
from mmrf_cli.scenario.sensing import SensingMode

if TYPE_CHECKING:
    from mmrf_cli.scenario import Scenario

#: The install command a missing extra's message names.
INSTALL = "pip install -e '.[replay]'"


class Format(NamedTuple):
    """A recording format.

    Attributes:
        option: the command-line option that asks for it.
        suffix: its file suffix.
        module: the package it needs.
        write: writes a run's scene to a path (and a recording id).
    """

    option: str
    suffix: str
    module: str
    write: Callable[[Path, ReplayScene, str], Path]


def _rerun(path: Path, scene: ReplayScene, rid: str) -> Path:
    from mmrf_cli.experiments.replay_rerun import write_rerun

    return write_rerun(path, scene, rid)


def _mcap(path: Path, scene: ReplayScene, rid: str) -> Path:
    from mmrf_cli.experiments.replay_mcap import write_mcap

    return write_mcap(path, scene)


#: Recording formats by name.
FORMATS: dict[str, Format] = {
    "rerun": Format("--rerun", ".rrd", "rerun", _rerun),
    "mcap": Format("--mcap", ".mcap", "mcap", _mcap),
}


def check_recording(kind: str, path: Path, *, directory: bool = False) -> None:
    """Checks a recording can be written to ``path`` (a file, or a directory of them).

    Raises:
        MmrfError: an unknown format, a file without its suffix, or the extra missing.
    """
    if kind not in FORMATS:
        raise MmrfError(f"unknown recording format {kind!r}; choose one of {', '.join(FORMATS)}")
    fmt = FORMATS[kind]
    if not directory and path.suffix != fmt.suffix:
        raise MmrfError(f"{fmt.option} {path}: the file must end in {fmt.suffix}")
    if importlib.util.find_spec(fmt.module) is None:
        raise MmrfError(
            f"{fmt.option} needs the {fmt.module} package, which is not installed; install "
            f"it with: {INSTALL}"
        )


def episode_name(record: dict[str, Any]) -> str:
    """``<scenario>_<framework>_seed<seed>``: a recording's name in a directory of them."""
    return f"{record['scenario']}_{record['framework']}_seed{record['seed']}"


def capture_for(scenario: Scenario) -> ReplayCapture:
    """The capture a recording of a run of ``scenario`` needs: world states for the cameras'
    frames too in camera mode."""
    camera = scenario.sensing.mode is SensingMode.CAMERA
    return ReplayCapture(frame_rate=FRAME_RATE if camera else 0.0)


def write_recording(
    kind: str, path: Path, record: dict[str, Any], log: ReplayLog, scenario: Scenario
) -> Path:
    """Writes one run's recording.

    Args:
        kind: a key of :data:`FORMATS`.
        path: the file (its parent is made).
        record: the episode's JSON record.
        log: what was captured while it ran (:func:`capture_for`).
        scenario: the scenario it ran.

    Returns:
        The file written.
    """
    check_recording(kind, path)
    path.parent.mkdir(parents=True, exist_ok=True)
    scene = ReplayScene(record, log, scenario)
    return FORMATS[kind].write(path, scene, episode_name(record))
