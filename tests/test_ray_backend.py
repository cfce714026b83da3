"""``mmrf compare --backend ray`` (mmrf_cli.experiments.ray_backend) on a real local Ray head at
127.0.0.1 with 2 CPUs and token authentication, started as the README says in a Ray home of its
own: the same records as the local back-end, a killed worker's episode run again and kept once,
Ctrl-C and resume; a driver with the wrong token or none is told what to do."""

from __future__ import annotations

import collections
import contextlib
import json
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from importlib.metadata import version
from pathlib import Path

import pytest
from conftest import REPO_ROOT, SCENARIOS

pytest.importorskip("ray", reason="the ray extra is not installed (pip install -e '.[ray]')")

RAY = Path(sys.executable).with_name("ray")
RAY_VERSION = tuple(int(part) for part in version("ray").split(".")[:2])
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


def _ray_processes(home: Path) -> list[int]:
    """The processes of the cluster whose files live under ``home``: its daemons name the folder
    on their command line, and its workers hold their log files open there."""
    pids = []
    for proc in Path("/proc").iterdir():
        if not proc.name.isdigit() or int(proc.name) == os.getpid():
            continue
        try:
            if str(home) in (proc / "cmdline").read_bytes().decode(errors="replace"):
                pids.append(int(proc.name))
                continue
            for fd in (proc / "fd").iterdir():
                if os.readlink(fd).startswith(str(home)):
                    pids.append(int(proc.name))
                    break
        except OSError:  # gone meanwhile, or not ours to read
            continue
    return pids


def _stop(home: Path, grace: float = 10.0) -> list[int]:
    """Stops the cluster under ``home`` alone (``ray stop`` would stop every Ray on the machine);
    the pids still alive after SIGTERM, the grace period and SIGKILL."""
    for sig in (signal.SIGTERM, signal.SIGKILL):
        for pid in _ray_processes(home):
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, sig)
        t0 = time.monotonic()
        while _ray_processes(home) and time.monotonic() - t0 < grace:
            time.sleep(0.2)
    return _ray_processes(home)


@pytest.fixture(scope="module")
def ray_home():
    """A home of its own for Ray, as a new user's machine has: no token until the README's
    recipe makes one. Short, since Ray's socket paths under it must fit in 107 bytes."""
    home = Path(tempfile.mkdtemp(prefix="mmrf-ray-"))
    yield home
    shutil.rmtree(home, ignore_errors=True)


@pytest.fixture(scope="module")
def head(ray_home):
    """A Ray head on 127.0.0.1 with 2 CPUs and token authentication, started as the README's
    recipe says, for this module: its address and the environment its driver runs in. Stopped
    afterwards, with nothing of it left running or on disk."""
    env = {**os.environ, "HOME": str(ray_home), "RAY_AUTH_MODE": "token"}
    env.pop("RAY_AUTH_TOKEN", None)
    env.pop("RAY_AUTH_TOKEN_PATH", None)
    made = subprocess.run([str(RAY), "get-auth-token", "--generate"], env=env,
                          capture_output=True, text=True, timeout=120)  # fmt: skip
    assert made.returncode == 0, made.stderr
    token = ray_home / ".ray" / "auth_token"
    assert token.read_text() == made.stdout and len(made.stdout) == 64
    port = _free_port()
    start = [str(RAY), "start", "--head", f"--port={port}", "--node-ip-address=127.0.0.1"]
    start += ["--num-cpus=2", "--include-dashboard=false", "--disable-usage-stats"]
    start += [f"--temp-dir={ray_home / 't'}"]
    started = subprocess.run(start, env=env, capture_output=True, text=True, timeout=120)
    assert started.returncode == 0, started.stdout + started.stderr
    yield f"127.0.0.1:{port}", env
    left = _stop(ray_home)
    assert not left, f"Ray processes left running: {left}"


def _mmrf(
    *args: str, out: Path, env: dict[str, str] | None = None, timeout: float = 600
) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "mmrf_cli.cli", *args, "--out", str(out)],
        capture_output=True,
        text=True,
        cwd=REPO_ROOT,
        env=env,
        timeout=timeout,
    )


def _start(*args: str, out: Path, env: dict[str, str]) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "mmrf_cli.cli", *args, "--out", str(out)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        cwd=REPO_ROOT,
        env=env,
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
    address, env = head
    on_ray = _mmrf(*CAMPAIGN, "--trials", "2", "--backend", "ray", "--address", address,
                   out=tmp_path / "ray", env=env)  # fmt: skip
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
    address, env = head
    out = tmp_path / "kill"
    proc = _start(*CAMPAIGN, "--trials", "3", "--backend", "ray", "--address", address, out=out,
                  env=env)  # fmt: skip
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
    address, env = head
    out = tmp_path / "stop"
    args = (*CAMPAIGN, "--trials", "3", "--backend", "ray", "--address", address)
    proc = _start(*args, out=out, env=env)
    _wait_for_records(out, 2, proc)
    proc.send_signal(signal.SIGINT)
    _, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 130, stderr
    assert "run the same command again to resume" in stderr
    kept = _records(out)
    assert 2 <= len(kept) < 12 and set(_keys(kept).values()) == {1}
    resumed = _mmrf(*args, out=out, env=env)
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


def _driver_env(head_env: dict[str, str], home: Path, token: str | None) -> dict[str, str]:
    """A driver on another machine: its own home, holding ``token`` (None: no token at all)."""
    home.mkdir(parents=True)
    if token is not None:
        (home / ".ray").mkdir()
        (home / ".ray" / "auth_token").write_text(token)
    return {**head_env, "HOME": str(home)}


def test_a_driver_whose_token_the_cluster_refuses_is_told_what_to_do(head, tmp_path) -> None:
    address, env = head
    wrong = _driver_env(env, tmp_path / "home", "0" * 64)
    run = _mmrf(*CAMPAIGN, "--trials", "1", "--backend", "ray", "--address", address,
                out=tmp_path / "wrong", env=wrong, timeout=180)  # fmt: skip
    assert run.returncode == 2, run.stdout + run.stderr
    assert "Traceback" not in run.stderr
    if RAY_VERSION >= (2, 61):  # before, Ray reports a refused token as a failed connection
        assert f"the Ray cluster at {address} refused this driver's token" in run.stderr
    assert str(tmp_path / "home" / ".ray" / "auth_token") in run.stderr
    assert "run `ray get-auth-token` on the head node" in run.stderr
    episodes = tmp_path / "wrong" / "episodes.jsonl"
    assert not episodes.exists() or not episodes.read_text().strip()  # no episode ran


def test_a_driver_without_a_token_is_told_where_it_looked(head, tmp_path) -> None:
    address, env = head
    bare = _driver_env(env, tmp_path / "home", None)
    run = _mmrf(*CAMPAIGN, "--trials", "1", "--backend", "ray", "--address", address,
                out=tmp_path / "none", env=bare, timeout=180)  # fmt: skip
    assert run.returncode == 2, run.stdout + run.stderr
    assert "Traceback" not in run.stderr
    assert "this machine has no token" in run.stderr
    assert str(tmp_path / "home" / ".ray" / "auth_token") in run.stderr
    assert not (tmp_path / "home" / ".ray").exists()  # the driver made no token of its own
