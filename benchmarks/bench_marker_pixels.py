"""The detection curve of the camera State Evaluator: how large a block's marker must look for
OpenCV's detector to find it.

Run: python benchmarks/bench_marker_pixels.py [--views N] [--seed S] [--json FILE]

One of the paper's stack blocks is put at a random pose on the table (the others far out of
sight, so that none hides it), and each of N random cameras (seeded: 0.4-3.5 m from the
workspace's centre, log-uniform, 20-85 deg above the table, from across it or its sides,
320x240 to 960x720, fov 40-70 deg) takes a whole frame. When the block is in the image its
marker's apparent side is computed from the pinhole model, as ``mmrf validate`` does
(:func:`mmrf_cli.validation.camera_view.marker_views`), and its marker looked for in the
frame. Printed: the detection rate per 2-pixel bin, and the smallest bin from which on every
bin's rate is at least the threshold's rate (``MIN_DETECTION``): the validator's threshold
``MIN_MARKER_PX`` should be that bin's lower edge.
"""

from __future__ import annotations

import argparse
import math
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
from bench_json import add_json_option, write_json

from mmrf_cli.core.camera_model import Pinhole, marker_view
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.scenario.sensing import CameraSpec, Sensing, SensingMode
from mmrf_cli.sim.camera_sensor import CameraSensor
from mmrf_cli.sim.client import bullet
from mmrf_cli.sim.world import World
from mmrf_cli.validation.camera_view import MIN_DETECTION, MIN_MARKER_PX

ROOT = Path(__file__).resolve().parent.parent
RESOLUTIONS = ((320, 240), (640, 480), (960, 720))
CENTRE = np.array([0.45, 0.0, 0.0])
BIN = 2.0  # [px]
TOP = 40.0  # [px]: bins up to here; larger markers in the last bin


def random_camera(rng: np.random.Generator) -> CameraSpec:
    """A camera looking at the workspace from a seeded random pose."""
    d = math.exp(rng.uniform(math.log(0.4), math.log(3.5)))
    up, around = math.radians(rng.uniform(20, 85)), math.radians(rng.uniform(-70, 70))
    eye = CENTRE + d * np.array([math.cos(up) * math.cos(around),
                                 math.cos(up) * math.sin(around), math.sin(up)])  # fmt: skip
    target = CENTRE + np.array([rng.uniform(-0.1, 0.1), rng.uniform(-0.15, 0.15), 0.0])
    width, height = RESOLUTIONS[int(rng.integers(len(RESOLUTIONS)))]
    return CameraSpec(tuple(map(float, eye)), tuple(map(float, target)), (width, height),
                      float(rng.uniform(40, 70)))  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--views", type=int, default=200)
    parser.add_argument("--seed", type=int, default=0)
    add_json_option(parser)
    args = parser.parse_args()
    started = time.perf_counter()
    base = load_scenario(ROOT / "scenarios" / "stack_none.yaml")
    scenario = replace(base, sensing=Sensing(mode=SensingMode.CAMERA))
    rng = np.random.default_rng(args.seed)
    p = bullet()
    samples: list[tuple[float, bool]] = []
    shown, *away = scenario.blocks
    with World(scenario, seed=args.seed) as world:
        for i, b in enumerate(away):
            world.set_block_pose(b.name, (0.4 + 0.1 * i, 5.0, b.size / 2), (0, 0, 0, 1))
        for _ in range(args.views):
            x, y, yaw = rng.uniform(0.3, 0.62), rng.uniform(-0.3, 0.3), rng.uniform(-3, 3)
            centre = (x, y, shown.size / 2)
            world.set_block_pose(shown.name, centre, p.getQuaternionFromEuler([0, 0, yaw]))
            spec = random_camera(rng)
            sensor = CameraSensor(world.client, scenario, spec, rng)
            camera = Pinhole.looking(spec.eye, spec.target, spec.fov, spec.resolution)
            view = marker_view(camera, centre, yaw, shown.size)
            if not view.inside:
                continue
            rgb, _ = sensor.frame()
            found = {name for name, _ in sensor.markers(rgb)}
            samples.append((view.pixels, shown.name in found))
    edges = np.arange(0.0, TOP + BIN, BIN)
    bins = []
    for lo in edges:
        inside = [seen for px, seen in samples
                  if px >= lo and (px < lo + BIN or lo == edges[-1])]  # fmt: skip
        if inside:
            bins.append({"from_px": float(lo), "to_px": float(lo + BIN) if lo < edges[-1] else None,
                         "markers": len(inside), "rate": sum(inside) / len(inside)})  # fmt: skip
    threshold = None
    for i, b in enumerate(bins):
        if all(later["rate"] >= MIN_DETECTION for later in bins[i:]):
            threshold = b["from_px"]
            break
    for b in bins:
        top = f"{b['to_px']:.0f}" if b["to_px"] is not None else "..."
        print(f"{b['from_px']:4.0f}-{top:>3} px: {b['rate'] * 100:5.1f} % of {b['markers']}")
    print(f"{len(samples)} markers seen whole in {args.views} views (seed {args.seed}); "
          f"detected in at least {MIN_DETECTION * 100:.0f} % of the frames from {threshold} px "
          f"on (mmrf validate warns below {MIN_MARKER_PX:g} px)")
    write_json(args.json, {"seed": args.seed, "views": args.views, "bin_px": BIN,
                           "min_detection": MIN_DETECTION, "bins": bins,
                           "threshold_px": threshold, "validator_px": MIN_MARKER_PX},
               started)  # fmt: skip


if __name__ == "__main__":
    main()
