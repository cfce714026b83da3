"""The camera State Evaluator: pose error at the default camera, and what a frame costs.

Run: python benchmarks/bench_camera.py [--poses N] [--frames N] [--seed S] [--json FILE]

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
from bench_json import add_json_option, write_json

from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.scenario.sensing import Sensing, SensingMode
from mmrf_cli.sim.client import bullet
from mmrf_cli.sim.world import World

ROOT = Path(__file__).resolve().parent.parent
POSITION_MM, YAW_DEG = 5.0, 3.0  # targets: median pose error


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--poses", type=int, default=50)
    parser.add_argument("--frames", type=int, default=20)
    parser.add_argument("--seed", type=int, default=0)
    add_json_option(parser)
    args = parser.parse_args()
    started = time.perf_counter()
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
    error_mm, p90_mm = float(np.median(errors)) * 1e3, float(np.percentile(errors, 90)) * 1e3
    yaw_deg = float(np.median(turns))
    print(
        f"pose error over {args.poses} layouts ({seen} of {shown} blocks seen): median "
        f"{error_mm:.2f} mm (p90 {p90_mm:.2f} mm), "
        f"yaw {yaw_deg:.2f} deg (targets: {POSITION_MM:g} mm, {YAW_DEG:g} deg)"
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
    whole_ms, windows_ms = float(np.median(whole)) * 1e3, float(np.median(windowed)) * 1e3
    pixel_share = float(np.median(pixels))
    print(
        f"frame: whole image {whole_ms:.1f} ms, windows "
        f"{windows_ms:.1f} ms ({pixel_share * 100:.0f} % of the pixels), "
        f"medians of {args.frames}"
    )
    rate = spec.rate
    cost = rate * windows_ms / 1e3
    print(
        f"at {rate:g} Hz: {cost:.3f} s of wall time per simulated second for the camera, "
        f"{physics:.3f} s for the physics alone (one second, no camera)"
    )
    results = {
        "seed": args.seed,
        "poses": args.poses,
        "frames": args.frames,
        "camera": {
            "eye": list(spec.eye),
            "target": list(spec.target),
            "resolution": list(spec.resolution),
            "fov_deg": spec.fov,
            "rate_hz": rate,
        },
        "blocks_shown": shown,
        "blocks_seen": seen,
        "position_error_median_mm": error_mm,
        "position_error_p90_mm": p90_mm,
        "yaw_error_median_deg": yaw_deg,
        "position_target_mm": POSITION_MM,
        "yaw_target_deg": YAW_DEG,
        "position_met": error_mm <= POSITION_MM,
        "yaw_met": yaw_deg <= YAW_DEG,
        "frame_whole_median_ms": whole_ms,
        "frame_windows_median_ms": windows_ms,
        "frame_windows_pixel_share": pixel_share,
        "camera_wall_s_per_sim_s": cost,
        "physics_wall_s_per_sim_s": physics,
    }
    write_json(args.json, results, started)


if __name__ == "__main__":
    main()
