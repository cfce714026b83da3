"""``mmrf compare --backend ray`` (mmrf_cli.experiments.ray_backend) on a real local Ray head at
127.0.0.1 with 2 CPUs: the same records as the local back-end, a killed worker's episode run
again and kept once, Ctrl-C and resume."""

from __future__ import annotations

import collections
import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest
from conftest import REPO_ROOT, SCENARIOS

pytest.importorskip("ray", reason="the ray extra is not installed (pip install -e '.[ray]')")

RAY = Path(sys.executable).with_name("ray")
CAMPAIGN = [
    "compare", "mmrf", "rlds",
    "--scenarios", str(SCENARIOS / "stack_none.yaml"),
    "--scenarios", str(SCENARIOS / "stack_heavy.yaml"),
    "--clock", "model",
]  # fmt: skip


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def head():
    """A Ray head on 127.0.0.1 with 2 CPUs, for this module; its address."""
    port = _free_port()
    start = [str(RAY), "start", "--head", f"--port={port}", "--node-ip-address=127.0.0.1"]
    start += ["--num-cpus=2", "--include-dashboard=false", "--disable-usage-stats"]
    subprocess.run(start, check=True, capture_output=True, timeout=120)
    yield f"127.0.0.1:{port}"
    subprocess.run([str(RAY), "stop", "--force"], capture_output=True, timeout=120)


def _mmrf(*args: str, out: Path, timeout: float = 600) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "mmrf_cli.cli", *args, "--out", str(out)],
        capture_output=True,
        text=True,
        cwd=REPO_ROOT,
        timeout=timeout,
    )


def _start(*args: str, out: Path) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "mmrf_cli.cli", *args, "--out", str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=REPO_ROOT,
    )


def _records(out: Path) -> list[dict]:
    return [json.loads(line) for line in (out / "episodes.jsonl").read_text().splitlines()]


def _keys(records: list[dict]) -> collections.Counter:
    return collections.Counter((r["scenario"], r["framework"], r["seed"]) for r in records)


def _wait_for_records(out: Path, n: int, proc: subprocess.Popen, limit: float = 120) -> None:
    t0 = time.monotonic()
    while time.monotonic() - t0 < limit and proc.poll() is None:
        path = out / "episodes.jsonl"
        if path.exists() and len(path.read_text().splitlines()) >= n:
            return
        time.sleep(0.1)
    raise AssertionError(f"fewer than {n} records after {limit} s")


def test_a_ray_campaign_writes_the_records_a_local_one_writes(head, tmp_path) -> None:
    on_ray = _mmrf(*CAMPAIGN, "--trials", "2", "--backend", "ray", "--address", head,
                   out=tmp_path / "ray")  # fmt: skip
    assert on_ray.returncode == 0, on_ray.stderr
    local = _mmrf(*CAMPAIGN, "--trials", "2", "--jobs", "2", out=tmp_path / "local")
    assert local.returncode == 0, local.stderr

    def comparable(r: dict) -> tuple:
        events = [e["detail"] for e in r["events"]]
        return (r["scenario"], r["framework"], r["seed"], r["success"], r["completion_time"],
                r["scenario_path"], r["scenario_digest"], events)  # fmt: skip

    a, b = _records(tmp_path / "ray"), _records(tmp_path / "local")
    assert sorted(map(comparable, a)) == sorted(map(comparable, b))
    assert len(a) == 8 and max(_keys(a).values()) == 1
    assert set(a[0]) == set(b[0])  # the same fields: the format does not depend on the back-end
    # Resuming finds them all, whichever back-end wrote them.
    again = _mmrf(*CAMPAIGN, "--trials", "2", out=tmp_path / "ray")
    assert again.returncode == 0 and "(0 run now, 8 resumed)" in again.stdout


def test_a_killed_worker_takes_no_record_with_it_and_leaves_no_duplicate(head, tmp_path) -> None:
    out = tmp_path / "kill"
    proc = _start(*CAMPAIGN, "--trials", "3", "--backend", "ray", "--address", head, out=out)
    _wait_for_records(out, 1, proc)
    found = subprocess.run(["pgrep", "-f", "ray::run_portable"], capture_output=True, text=True)
    pids = [int(p) for p in found.stdout.split()]
    assert pids, "no Ray worker was running an episode"
    os.kill(pids[0], signal.SIGKILL)
    _, stderr = proc.communicate(timeout=600)
    assert proc.returncode == 0, stderr
    records = _records(out)
    assert len(records) == 12 and set(_keys(records).values()) == {1}
    assert all(not r.get("crashed") for r in records)


def test_ctrl_c_stops_the_driver_and_the_next_run_resumes(head, tmp_path) -> None:
    out = tmp_path / "stop"
    args = (*CAMPAIGN, "--trials", "3", "--backend", "ray", "--address", head)
    proc = _start(*args, out=out)
    _wait_for_records(out, 2, proc)
    proc.send_signal(signal.SIGINT)
    _, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130, stderr
    assert "run the same command again to resume" in stderr
    kept = _records(out)
    assert 2 <= len(kept) < 12 and set(_keys(kept).values()) == {1}
    resumed = _mmrf(*args, out=out)
    assert resumed.returncode == 0, resumed.stderr
    assert f"({12 - len(kept)} run now, {len(kept)} resumed)" in resumed.stdout
    records = _records(out)
    assert len(records) == 12 and set(_keys(records).values()) == {1}


def test_an_unreachable_cluster_is_bad_input(tmp_path) -> None:
    port = _free_port()  # nothing listens there
    run = _mmrf(*CAMPAIGN, "--trials", "1", "--backend", "ray", "--address",
                f"127.0.0.1:{port}", out=tmp_path / "none", timeout=180)  # fmt: skip
    assert run.returncode == 2, run.stdout + run.stderr
    assert "Traceback" not in run.stderr
    assert f"cannot start or reach the Ray cluster at 127.0.0.1:{port}" in run.stderr
