"""The sphere model's batched check against pybullet's, and compiled against plain numpy.

Run: python benchmarks/bench_sphere_check.py [--scene FILE] [--batch N] [--repeats R]
[--seed K] [--json FILE]

A MotionBenchMaker scene (default ``tests/data/mbm/box_panda/scene0001.yaml``: a box with a
tilted lid and a can, 7 obstacles), N random configurations within the joint limits (seed K).
Prints the median time per configuration over R batches for the compiled kernels
(``SphereScene.free``, one call per batch), the same check in vectorised numpy
(:mod:`mmrf_cli.motion.sphere_reference`: no coarse pass, no early exit) and pybullet's exact
check (``PrimitiveWorld.check``, one call per configuration), the ratios, and how many
configurations each calls free (the model, conservative, never more than pybullet).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np
from bench_json import add_json_option, write_json

from mmrf_cli.core.panda import Q_LOWER, Q_UPPER
from mmrf_cli.motion.sphere_filter import sphere_scene
from mmrf_cli.motion.sphere_reference import reference_free
from mmrf_cli.scenario.motionbench import read_scene
from mmrf_cli.sim.primitive_world import PrimitiveWorld

ROOT = Path(__file__).resolve().parent.parent
SCENE = ROOT / "tests" / "data" / "mbm" / "box_panda" / "scene0001.yaml"


def per_config(fn, qs: np.ndarray, repeats: int) -> float:
    """Median time per configuration [us] of ``fn(qs)`` over ``repeats`` calls."""
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn(qs)
        times.append((time.perf_counter() - t0) / len(qs))
    return statistics.median(times) * 1e6


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", type=Path, default=SCENE, help="a MoveIt scene file")
    ap.add_argument("--batch", type=int, default=1000, help="configurations per batch")
    ap.add_argument("--repeats", type=int, default=20, help="batches timed")
    ap.add_argument("--seed", type=int, default=0, help="seed of the configurations")
    add_json_option(ap)
    args = ap.parse_args()
    started = time.perf_counter()
    obstacles = read_scene(args.scene)
    qs = np.random.default_rng(args.seed).uniform(Q_LOWER, Q_UPPER, (args.batch, 7))
    with PrimitiveWorld(obstacles) as world:
        scene = sphere_scene(world.collision_scene())
        scene.free(qs[:2])  # compiled (or loaded from the cache) before timing
        compiled = per_config(scene.free, qs, args.repeats)
        vectorised = per_config(lambda q: reference_free(scene, q), qs, max(1, args.repeats // 4))
        exact = per_config(lambda q: [world.check(c) for c in q], qs, 1)
        free_model = int(scene.free(qs).sum())
        free_exact = sum(world.check(c) for c in qs)
    print(f"{args.scene.name}: {len(obstacles)} obstacles, {scene.model.count} spheres, "
          f"{args.batch} random configurations (seed {args.seed})")
    print(f"  compiled (numba), one call per batch: {compiled:.2f} us per configuration")
    print(f"  numpy, vectorised:                    {vectorised:.2f} us "
          f"({vectorised / compiled:.1f}x the compiled)")
    print(f"  pybullet, one call per configuration: {exact:.2f} us "
          f"({exact / compiled:.1f}x the compiled)")
    print(f"  free: {free_model} in the model, {free_exact} in pybullet")
    write_json(args.json, {
        "scene": args.scene.name, "batch": args.batch, "seed": args.seed,
        "compiled_us": round(compiled, 3), "numpy_us": round(vectorised, 3),
        "pybullet_us": round(exact, 3), "free_model": free_model, "free_exact": free_exact,
    }, started)
    return 0


if __name__ == "__main__":
    sys.exit(main())
