"""The camera State Evaluator: pose error at the default camera, and what a frame costs.

Run: python benchmarks/bench_camera.py [--poses N] [--frames N]

Pose error: the paper's stack blocks put at N random poses on the table (seeded), each frame
searched whole; the median distance and yaw error of the blocks seen (targets: 5 mm, 3 deg).
Frame cost: wall time of a whole-image frame and of a frame looking in the windows around the
blocks (the camera's usual frame), medians over N frames of each, and what 5 frames a
simulated second cost at the usual frame.
"""

from __future__ import annotations

import argparse
import math
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.scenario.sensing import Sensing, SensingMode
from mmrf_cli.sim.client import bullet
from mmrf_cli.sim.world import World

ROOT = Path(__file__).resolve().parent.parent


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--poses", type=int, default=50)
    parser.add_argument("--frames", type=int, default=20)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    base = load_scenario(ROOT / "scenarios" / "stack_none.yaml")
    scenario = replace(base, sensing=Sensing(mode=SensingMode.CAMERA))
    spec = scenario.sensing.camera
    rng = np.random.default_rng(args.seed)
    p = bullet()
    errors, turns, shown, seen = [], [], 0, 0
    with World(scenario, seed=args.seed) as world:
        sensor = world.camera.sensor
        for k in range(args.poses):
            truth = {}
            for b in scenario.blocks:
                x, y, yaw = rng.uniform(0.35, 0.6), rng.uniform(-0.3, 0.25), rng.uniform(-3, 3)
                world.set_block_pose(
                    b.name, (x, y, b.size / 2), p.getQuaternionFromEuler([0, 0, yaw])
                )
                truth[b.name] = ((x, y, b.size / 2), yaw)
            found = sensor.observe(k * 0.2, whole=True)
            shown, seen = shown + len(truth), seen + len(found)
            for name in found:
                estimate = sensor.estimates[name]
                errors.append(math.dist(estimate.position, truth[name][0]))
                yaw = 2 * math.atan2(estimate.orientation[2], estimate.orientation[3])
                d = (yaw - truth[name][1] + math.pi / 4) % (math.pi / 2) - math.pi / 4
                turns.append(abs(math.degrees(d)))
    print(
        f"camera at {list(spec.eye)} looking at {list(spec.target)}, "
        f"{spec.resolution[0]}x{spec.resolution[1]}, fov {spec.fov:g} deg, seed {args.seed}"
    )
    print(
        f"pose error over {args.poses} layouts ({seen} of {shown} blocks seen): median "
        f"{np.median(errors) * 1e3:.2f} mm (p90 {np.percentile(errors, 90) * 1e3:.2f} mm), "
        f"yaw {np.median(turns):.2f} deg (targets: 5 mm, 3 deg)"
    )
    with World(base, seed=args.seed) as truth_world, World(scenario, seed=args.seed) as world:
        world.numeric_state()  # the first frame: every block seen
        sensor = world.camera.sensor
        whole, windowed, pixels = [], [], []
        for k in range(args.frames):
            t0 = time.perf_counter()
            sensor.observe(1.0 + k, whole=True)
            whole.append(time.perf_counter() - t0)
            before = sensor.pixels
            t0 = time.perf_counter()
            sensor.observe(1.5 + k)
            windowed.append(time.perf_counter() - t0)
            pixels.append((sensor.pixels - before) / (spec.resolution[0] * spec.resolution[1]))
        t0 = time.perf_counter()
        truth_world.run(1.0)
        physics = time.perf_counter() - t0
    print(
        f"frame: whole image {np.median(whole) * 1e3:.1f} ms, windows "
        f"{np.median(windowed) * 1e3:.1f} ms ({np.median(pixels) * 100:.0f} % of the pixels), "
        f"medians of {args.frames}"
    )
    rate = spec.rate
    cost = rate * np.median(windowed)
    print(
        f"at {rate:g} Hz: {cost:.3f} s of wall time per simulated second for the camera, "
        f"{physics:.3f} s for the physics alone (one second, no camera)"
    )


if __name__ == "__main__":
    main()
