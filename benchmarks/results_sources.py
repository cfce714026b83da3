"""The measurements ``docs/results.md`` is generated from: each a command, and where its result
is stored (``docs/data/<name>.json``).

A ``compare`` source is an ``mmrf compare`` campaign: its episodes are run into a fresh folder
and stored without their traces and event logs (the tables need neither). A ``bench`` source
is a benchmark script run with ``--json``. An ``output`` source is a command whose printed
output the README shows (at 120 columns, as a terminal would print it). A ``static`` source was
measured once with software that is not on the package registry; its file is kept as it is and
never rerun. A ``quiet``
source times the machine itself (the measured clock, or a benchmark of wall time): run it
with nothing else running.
"""

from __future__ import annotations

import datetime
import json
import os
import shlex
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
DATA = ROOT / "docs" / "data"
#: Where compare campaigns run (their full records and figures stay there).
RUNS = ROOT / "results" / "doc"
#: The fields of an episode record the stored campaigns keep.
KEPT_FIELDS = (
    "scenario",
    "framework",
    "seed",
    "trial",
    "clock",
    "compute_scale",
    "success",
    "completion_time",
    "failure_reason",
    "subtasks_executed",
    "tamp_replans",
    "planning_pause",
    "scheduler_time",
    "path_length",
    "ee_path_length",
    "obstacle_contacts",
    "guard_stops",
    "retreats",
    "detours",
    "detour_decisions",
    "wall_time",
    "initial_planning_time",
    "planner_cycles",
    "planner_busy",
    "planner_work",
    "sensing",
    "crashed",
)
@dataclass(frozen=True)
class Source:
    """One stored measurement.

    Attributes:
        name: its key, and the stem of its file in ``docs/data``.
        kind: compare, bench, output or static.
        argv: the command, run from the repository's root (``mmrf compare ...`` or a script's
            arguments after ``python``); empty for a static source.
        quiet: it measures wall time, so nothing else may run beside it.
        figures: (file in the campaign's folder, path under ``docs/``) to copy after a run.
    """

    name: str
    kind: str
    argv: tuple[str, ...] = ()
    quiet: bool = False
    figures: tuple[tuple[str, str], ...] = ()

    @property
    def path(self) -> Path:
        """Its stored file."""
        return DATA / f"{self.name}.json"

    @property
    def command(self) -> str:
        """The command as a reader types it."""
        return shlex.join(self.argv)


def _compare(name: str, *args: str, quiet: bool = False, figures=()) -> Source:
    return Source(name, "compare", ("mmrf", "compare", *args), quiet, tuple(figures))


def _bench(name: str, script: str, *args: str, quiet: bool = True) -> Source:
    return Source(name, "bench", ("python", f"benchmarks/{script}.py", *args), quiet)


PAPER_SIX = ()  # the default suite of mmrf compare: the paper's six conditions
ABLATIONS = ("rlds", "rlds-keep", "rlds-eager", "rlds-shorten", "rlds-raw")
ABLATIONS += ("mmrf", "mmrf-noopt", "mmrf-nolookahead", "mmrf-eager", "mmrf-prefix")
SOURCES: dict[str, Source] = {
    s.name: s
    for s in (
        _compare(
            "paper-measured", "rc", "rlds", "mmrf", "--trials", "5", "--clock", "measured",
            "--jobs", "2", quiet=True,
            figures=[("completion_times.png", "img/completion_times.png")],
        ),
        _compare("paper-model", "rc", "rlds", "rlds-keep", "mmrf", "--trials", "5",
                 "--clock", "model"),
        _compare("none", "rlds", "mmrf", "--scenarios", "scenarios/stack_none.yaml",
                 "--scenarios", "scenarios/rearrange_none.yaml", "--trials", "3",
                 "--clock", "model"),
        _compare(
            "fig7", "rlds", "mmrf", "--scenarios", "scenarios/stack_heavy.yaml",
            "--scenarios", "scenarios/stack_wall_heavy.yaml", "--trials", "1", "--clock", "model",
            figures=[
                ("figure_stack_heavy.png", "media/figure_stack_heavy.png"),
                ("figure_stack_wall_heavy.png", "media/figure_stack_wall_heavy.png"),
            ],
        ),
        _compare(
            "detour", "rlds", "mmrf", "--scenarios", "scenarios/moving/sweep.yaml",
            "--scenarios", "scenarios/moving/hand_tower.yaml", "--trials", "1", "--clock",
            "model",
            figures=[
                ("figure_sweep.png", "media/figure_sweep.png"),
                ("figure_hand_tower.png", "media/figure_hand_tower.png"),
            ],
        ),
        _compare("ablations", *ABLATIONS, "--trials", "3", "--clock", "model"),
        _compare("ablations-30", *ABLATIONS, "--trials", "3", "--clock", "model",
                 "--compute-scale", "30"),
        _compare("scale-2", "rc", "rlds", "mmrf", "--trials", "5", "--clock", "measured",
                 "--compute-scale", "2", "--jobs", "2", quiet=True),
        _bench("paper-planner", "bench_paper_planner"),
        _bench("beside", "bench_beside"),
        _bench("noise", "bench_noise", quiet=False),
        _bench("clock", "bench_clock", "--trials", "2"),
        _bench("workers", "bench_subtask_planner", "--cycles", "30"),
        _compare("obstacles", "rlds", "mmrf", "rlds-raw", "--suite", "obstacles", "--trials",
                 "5", "--clock", "measured", "--jobs", "2", quiet=True),
        _bench("paper-rtf", "bench_episode", "--seeds", "3", "--fresh"),
        _bench("obstacles-rtf", "bench_episode", "--suite", "obstacles", "--seeds", "3",
               "--fresh"),
        _bench("wall-motion", "bench_wall_motion", "--seeds", "30", "--star-seeds", "3",
               "--star-budget", "10"),
        _bench("scale-plans", "bench_scale", "--seeds", "5"),
        _bench("stress-plans", "bench_stress", "--seeds", "3"),
        _compare("stress", "rlds", "mmrf", "--suite", "stress", "--trials", "2", "--clock",
                 "model"),
        _compare("moving", "rc", "rlds", "mmrf-timer", "mmrf-stop", "mmrf", "--suite", "moving",
                 "--trials", "5", "--clock", "measured", "--jobs", "2", quiet=True),
        _compare("moving-stress", "rlds", "mmrf-stop", "mmrf", "--suite", "moving-stress",
                 "--trials", "1", "--clock", "model", quiet=True),
        _bench("mbm", "bench_mbm", "tests/data/mbm-dev", "--repeats", "3"),
        _bench("mbm-exact", "bench_mbm", "tests/data/mbm-dev", "--no-spheres"),
        _bench("mbm-step-1", "bench_mbm", "tests/data/mbm-dev", "--step", "1.0", "--repeats",
               "3"),
        _bench("mbm-omplrrtconnect", "bench_mbm", "tests/data/mbm-dev", "--planner",
               "omplrrtconnect"),
        _bench("mbm-bkpiece", "bench_mbm", "tests/data/mbm-dev", "--planner", "bkpiece"),
        _bench("mbm-prm", "bench_mbm", "tests/data/mbm-dev", "--planner", "prm"),
        _bench("sphere-check", "bench_sphere_check"),
        _bench("path-check", "bench_path_check"),
        _compare("scale-runs", "mmrf", "--suite", "scale", "--trials", "5", "--clock",
                 "measured", "--jobs", "2", quiet=True),
        _bench("scale-rtf", "bench_episode", "--suite", "scale", "--seeds", "3", "--fresh",
               "--target", "5"),
        _bench("scale-loop", "bench_scale_loop", "scenarios/scale/rearrange_16.yaml",
               "--seeds", "2"),
        _bench("state-evaluator", "bench_state_evaluator"),
        _bench("scheduler", "bench_scheduler"),
        Source("pddlstream", "static"),
        _compare("push", "rc", "rlds", "mmrf", "--suite", "push", "--trials", "5", "--clock",
                 "model"),
        _compare("push-measured", "rlds", "mmrf", "--suite", "push", "--trials", "5",
                 "--clock", "measured", "--jobs", "2", quiet=True),
        _bench("backends", "bench_backends"),
        _bench("camera-pose", "bench_camera"),
        _bench("marker-pixels", "bench_marker_pixels", "--views", "1000", quiet=False),
        _bench("look-again", "bench_look_again", "--seeds", "5", quiet=False),
        _bench("moving-resume", "bench_resume", "--seeds", "3", quiet=False),
        _bench("moving-bound", "bench_moving_bound", "--seeds", "3", quiet=False),
        _bench("replay", "bench_replay", "--runs", "5"),
        _bench("camera-rtf", "bench_episode", "--suite", "camera", "--seeds", "3", "--fresh",
               "--target", "2"),
        _compare("camera", "rlds", "mmrf", "rlds-eager", "mmrf-eager", "--suite", "camera",
                 "--trials", "5", "--clock", "model"),
        _compare("camera-measured", "rlds", "mmrf", "--suite", "camera", "--trials", "5",
                 "--clock", "measured", "--jobs", "2", quiet=True),
        Source("readme-plan", "output",
               ("mmrf", "plan", "scenarios/stack_heavy.yaml", "--start-events"), quiet=True),
        Source("readme-run", "output",
               ("mmrf", "run", "scenarios/stack_middle.yaml", "--clock", "model")),
    )
}  # fmt: skip


def load(name: str) -> dict[str, Any]:
    """A stored measurement.

    Raises:
        FileNotFoundError: it was never run (``python benchmarks/results.py --run NAME``).
    """
    return json.loads(SOURCES[name].path.read_text())


def run(source: Source) -> Path:
    """Runs ``source`` and stores its result; the stored file.

    Raises:
        subprocess.CalledProcessError: the command failed.
        ValueError: a static source (it cannot be run again).
    """
    if source.kind == "static":
        raise ValueError(f"{source.name} is stored as measured once; it cannot be run here")
    DATA.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    if source.kind == "output":
        env = {**os.environ, "COLUMNS": "120"}
        argv = [sys.executable, "-m", "mmrf_cli.cli", *source.argv[1:]]
        done = subprocess.run(argv, cwd=ROOT, env=env, capture_output=True, text=True)
        from mmrf_cli.experiments.results_folder import machine

        stored = {
            "source": source.name,
            "command": source.command,
            "date": datetime.date.today().isoformat(),
            "machine": machine(),
            "wall_time": round(time.perf_counter() - t0, 1),
            "exit_status": done.returncode,
            "output": done.stdout + done.stderr,
        }
        source.path.write_text(json.dumps(stored, indent=1) + "\n")
        return source.path
    if source.kind == "bench":
        argv = [sys.executable, *source.argv[1:], "--json", str(source.path)]
        subprocess.run(argv, cwd=ROOT, check=True)
        return source.path
    out = RUNS / source.name
    shutil.rmtree(out, ignore_errors=True)
    argv = [sys.executable, "-m", "mmrf_cli.cli", *source.argv[1:], "--out", str(out)]
    done = subprocess.run(argv, cwd=ROOT)
    if done.returncode not in (0, 1):  # 1: an episode crashed, which its record says
        raise subprocess.CalledProcessError(done.returncode, argv)
    summary = json.loads((out / "summary.json").read_text())
    records = [json.loads(line) for line in (out / "episodes.jsonl").read_text().splitlines()]
    stored = {
        "source": source.name,
        "command": source.command,
        "date": datetime.date.today().isoformat(),
        "machine": summary["machine"],
        "wall_time": round(time.perf_counter() - t0, 1),
        "episodes": [{k: r[k] for k in KEPT_FIELDS if k in r} for r in records],
    }
    source.path.write_text(json.dumps(stored, indent=None, separators=(",", ":")) + "\n")
    for name, target in source.figures:
        shutil.copyfile(out / name, ROOT / "docs" / target)
    return source.path
