"""Whether the scenario's camera can read every block's marker, judged before a run.

Each block is put where it starts (stacks resolved, without the layout's jitter) and its
markers projected through the camera's pinhole model (:mod:`mmrf_cli.core.camera_model`): a
block whose best marker is smaller than :data:`MIN_MARKER_PX`, or falls outside the image, is
one the camera State Evaluator will not find. The threshold is read off the measured detection
curve (``benchmarks/bench_marker_pixels.py``, stored as ``docs/data/marker-pixels.json``, shown
in ``docs/results.md``): the smallest marker from which on the detector found it in at least
:data:`MIN_DETECTION` of the frames tried.

What the arm hides at the start, and what a block hides behind it, are not judged here.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING

from mmrf_cli.core.camera_model import MarkerView, Pinhole, marker_view
from mmrf_cli.errors import Finding

if TYPE_CHECKING:
    from mmrf_cli.scenario import Scenario

#: Apparent marker side from which on OpenCV's detector reads it [px] (the measured curve).
MIN_MARKER_PX = 12.0
#: Detection rate the threshold stands for, from the stored curve.
MIN_DETECTION = 0.9


def marker_views(scenario: Scenario) -> dict[str, MarkerView]:
    """Block name -> its best marker at its start pose, from whichever of the scenario's
    cameras sees it best (within the image first, then largest)."""
    cameras = [Pinhole.looking(c.eye, c.target, c.fov, c.resolution)
               for c in scenario.sensing.cameras]  # fmt: skip
    centres = scenario.start_positions()
    covered = {b.on for b in scenario.blocks if b.on is not None}
    return {
        b.name: max(
            (marker_view(c, centres[b.name], b.yaw, b.size, top=b.name not in covered)
             for c in cameras),
            key=lambda v: (v.inside, v.pixels),
        )
        for b in scenario.blocks
    }


def unreadable(views: Mapping[str, MarkerView]) -> tuple[list[str], list[str]]:
    """(blocks outside the image or facing it with no face, blocks too small) of ``views``."""
    outside = [n for n, v in views.items() if not v.inside]
    small = [n for n, v in views.items() if v.inside and v.pixels < MIN_MARKER_PX]
    return outside, small


def camera_findings(path: Path, scenario: Scenario, lines: Mapping[str, int]) -> list[Finding]:
    """Warnings at the line of ``sensing.camera`` for the blocks a camera-sensed scenario's
    camera cannot read at the start: outside its image, or too small to be read."""
    from mmrf_cli.scenario.sensing import SensingMode

    if scenario.sensing.mode is not SensingMode.CAMERA:
        return []
    key = next((k for k in ("sensing.camera", "sensing.cameras") if k in lines), "sensing")
    line = lines.get(key, 0)
    views = marker_views(scenario)
    outside, small = unreadable(views)
    out = []
    if outside:
        out.append(Finding(
            path, line, key,
            f"the camera does not see {', '.join(outside)} at the start (outside its image): "
            "aim sensing.camera at them or widen its fov", "warning", 0, "camera-view"))
    if small:
        sizes = ", ".join(f"{n} {views[n].pixels:.0f} px" for n in small)
        out.append(Finding(
            path, line, key,
            f"the markers of {', '.join(small)} look too small to be read ({sizes}; the "
            f"detector needs {MIN_MARKER_PX:.0f} px): move sensing.camera nearer or raise its "
            "resolution", "warning", 0, "camera-resolution"))
    return out
