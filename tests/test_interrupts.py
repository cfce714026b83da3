"""Stopping ``mmrf``: SIGKILL, SIGTERM and Ctrl-C at any moment leave no process behind and no
pipe open; Ctrl-C exits 130 and SIGTERM 143, each with one line and no traceback.

The commands run as real programs in a session of their own; every process they start stays in
that session, wherever it is reparented, so the session is what is searched for survivors.
"""

from __future__ import annotations

import multiprocessing
import os
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import pytest
from conftest import REPO_ROOT, SCENARIOS

from mmrf_cli.components.worker_lifetime import WATCH_PERIOD
from mmrf_cli.experiments.campaign import Campaign, run_campaign
from mmrf_cli.experiments.episodes_file import EPISODES_FILE, load_records
from mmrf_cli.experiments.worker_pool import WorkerDied, run_in_workers

pytestmark = pytest.mark.skipif(not Path("/proc/self/stat").is_file(), reason="reads /proc")

SLIGHT = SCENARIOS / "stack_slight.yaml"
#: How long every process of a stopped command may take to be gone [s].
GONE_WITHIN = 5.0
#: The exit status each way of stopping gives (SIGKILL: killed, nothing runs).
STATUS = {signal.SIGKILL: -signal.SIGKILL, signal.SIGTERM: 143, signal.SIGINT: 130}


def start(*args: str) -> subprocess.Popen[str]:
    """``mmrf ARGS`` in a session of its own, both outputs piped (as ``mmrf ... | cat``)."""
    return subprocess.Popen(
        [sys.executable, "-m", "mmrf_cli.cli", *args],
        cwd=REPO_ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )


def compare(out: Path, trials: int = 6) -> subprocess.Popen[str]:
    """A campaign of two workers, on the model clock (fast and the same on any machine)."""
    return start(
        *("compare", "rc", "--scenarios", str(SLIGHT), "--trials", str(trials)),
        *("--jobs", "2", "--clock", "model", "--out", str(out)),
    )


def session(sid: int) -> dict[int, str]:
    """Live processes of session ``sid`` (a zombie is dead), pid -> command line."""
    found = {}
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
            cmdline = (entry / "cmdline").read_bytes()
        except OSError:  # ended while looked at
            continue
        state, _ppid, _pgrp, sid_of, *_ = stat[stat.rindex(")") + 2 :].split()
        if int(sid_of) == sid and state not in "ZX":
            found[int(entry.name)] = cmdline.replace(b"\0", b" ").decode(errors="replace")
    return found


def workers_of(proc: subprocess.Popen[str]) -> list[int]:
    """The multiprocessing workers among ``proc``'s processes."""
    return [pid for pid, cmd in session(proc.pid).items() if "spawn_main" in cmd]


def wait_for(proc: subprocess.Popen[str], what: str, ready: Callable[[], bool]) -> None:
    """Polls ``ready`` until it holds; fails with the command's output if it ends first."""
    deadline = time.monotonic() + 120
    while not ready():
        if proc.poll() is not None or time.monotonic() > deadline:
            proc.kill()
            pytest.fail(f"no {what} (exit {proc.returncode}): {proc.communicate()}")
        time.sleep(0.02)


def command_line_up(proc: subprocess.Popen[str]) -> bool:
    """Whether the command handles SIGTERM: the command line has started, its imports done."""
    status = Path(f"/proc/{proc.pid}/status").read_text()
    caught = int(next(ln for ln in status.splitlines() if ln.startswith("SigCgt")).split()[1], 16)
    return bool(caught & (1 << (signal.SIGTERM - 1)))


def stop(proc: subprocess.Popen[str], sig: signal.Signals) -> str:
    """Sends ``sig`` as it comes (Ctrl-C: to the whole group, as a terminal does); the stderr.

    The pipes must reach their end soon: no process left holds them.
    """
    if sig == signal.SIGINT:
        os.killpg(proc.pid, sig)
    else:
        proc.send_signal(sig)
    try:
        return proc.communicate(timeout=20)[1]
    except subprocess.TimeoutExpired:
        left = session(proc.pid)
        for pid in left:
            os.kill(pid, signal.SIGKILL)
        pytest.fail(f"the pipes are still open 20 s after {sig.name}; alive: {left}")


def assert_stopped(
    proc: subprocess.Popen[str], sig: signal.Signals, err: str, *, quiet: bool = True
) -> None:
    """The exit status ``sig`` gives, one line (none for SIGKILL), and no process of it left.

    Args:
        quiet: whether no traceback may come either (see the workers' start below).
    """
    assert proc.returncode == STATUS[sig], err
    if quiet:
        assert "Traceback" not in err and "Aborted!" not in err, err
    if sig != signal.SIGKILL:
        word = "terminated" if sig == signal.SIGTERM else "interrupted"
        assert len(err.splitlines()) == 1 and err.startswith(word), err
    assert_session_ends(proc.pid)


def assert_session_ends(sid: int) -> None:
    """No process of session ``sid`` is alive within :data:`GONE_WITHIN` seconds."""
    deadline = time.monotonic() + GONE_WITHIN
    while (left := session(sid)) and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not left, f"alive after {GONE_WITHIN} s: {left}"


SIGNALS = [signal.SIGKILL, signal.SIGTERM, signal.SIGINT]


@pytest.mark.parametrize("sig", SIGNALS, ids=lambda s: s.name)
def test_a_compare_stopped_very_early_exits_cleanly(tmp_path, sig):
    proc = compare(tmp_path)
    time.sleep(0.3)
    # Before the command line runs, the interpreter's defaults apply (see cli/stops.py).
    wait_for(proc, "command line", lambda: command_line_up(proc))
    err = stop(proc, sig)
    assert_stopped(proc, sig, err, quiet=sig != signal.SIGKILL)  # see the next test


@pytest.mark.parametrize("sig", SIGNALS, ids=lambda s: s.name)
def test_a_compare_stopped_while_its_workers_start_leaves_none_behind(tmp_path, sig):
    proc = compare(tmp_path)
    wait_for(proc, "worker", lambda: len(workers_of(proc)) >= 1)
    err = stop(proc, sig)
    # A driver killed between starting the second worker and writing it its start-up data
    # leaves that worker to report an EOFError: nothing of ours runs in either by then.
    assert_stopped(proc, sig, err, quiet=sig != signal.SIGKILL)


@pytest.mark.parametrize("sig", SIGNALS, ids=lambda s: s.name)
def test_a_compare_stopped_while_its_workers_run_keeps_what_finished(tmp_path, sig):
    proc = compare(tmp_path)
    wait_for(proc, "two workers", lambda: len(workers_of(proc)) >= 2)
    time.sleep(1.0)  # into their episodes: planning, Fast Downward subprocesses included
    err = stop(proc, sig)
    assert_stopped(proc, sig, err)
    kept, unreadable = load_records(tmp_path / EPISODES_FILE)
    assert unreadable == 0
    if sig != signal.SIGKILL:
        assert f"{len(kept)} of 6 episodes are in" in err


@pytest.fixture(scope="module")
def finished(tmp_path_factory) -> Path:
    """A results folder whose one episode is done: a compare over it only writes tables."""
    out = tmp_path_factory.mktemp("finished")
    done = run_campaign(Campaign(("rc",), (SLIGHT,), trials=1, clock="model"), out, jobs=1)
    assert done.ran == 1 and not done.error
    return out


def test_ctrl_c_while_the_tables_are_written_exits_130_in_one_line(finished, tmp_path):
    shutil.copytree(finished, tmp_path, dirs_exist_ok=True)
    proc = start(
        *("compare", "rc", "--scenarios", str(SLIGHT), "--trials", "1", "--clock", "model"),
        *("--out", str(tmp_path)),
    )
    assert proc.stderr is not None
    first = proc.stderr.readline()
    assert first.startswith("resuming: 1 of 1 episodes"), first
    time.sleep(0.1)  # the tables and the plot take most of a second
    err = stop(proc, signal.SIGINT)
    assert_stopped(proc, signal.SIGINT, err)
    assert load_records(tmp_path / EPISODES_FILE) == load_records(finished / EPISODES_FILE)


@pytest.mark.parametrize("sig", SIGNALS, ids=lambda s: s.name)
def test_a_run_stopped_while_its_planner_workers_run_leaves_none_behind(sig):
    proc = start("run", str(SLIGHT), "--workers", "2", "--clock", "model")
    wait_for(proc, "two planner workers", lambda: len(workers_of(proc)) >= 2)
    time.sleep(0.5)
    err = stop(proc, sig)
    assert_stopped(proc, sig, err)


#: A worker bound to the process that started it, which says so and then waits.
BOUND_CHILD = """
import sys, time
import mmrf_cli.components.worker_lifetime as lifetime
if sys.argv[2] == "watch":
    lifetime._die_with_parent = lambda: False  # as where PR_SET_PDEATHSIG does not exist
lifetime.bind_to_parent(int(sys.argv[1]))
print("bound", flush=True)
time.sleep(60)
"""
#: The parent of such a worker: starts it, sharing its standard output, and waits.
PARENT = """
import os, subprocess, sys, time
subprocess.Popen([sys.executable, "-c", sys.argv[1], str(os.getpid()), sys.argv[2]])
time.sleep(60)
"""


@pytest.mark.parametrize("how", ["pdeathsig", "watch"])
def test_a_bound_worker_dies_with_its_parent_and_lets_go_of_the_pipe(how):
    parent = subprocess.Popen(
        [sys.executable, "-c", PARENT, BOUND_CHILD, how],
        cwd=REPO_ROOT,
        stdout=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    assert parent.stdout is not None
    assert parent.stdout.readline() == "bound\n"
    parent.kill()
    t0 = time.monotonic()
    assert parent.stdout.read() == ""  # the end of the pipe: the worker let go of it
    assert time.monotonic() - t0 < WATCH_PERIOD + 2.0
    parent.wait()
    assert_session_ends(parent.pid)


def test_a_worker_whose_parent_died_before_it_was_bound_exits_at_once():
    code = "from mmrf_cli.components.worker_lifetime import bind_to_parent as b; b(1); print(1)"
    if os.getppid() == 1:
        pytest.skip("this process is a child of pid 1")
    done = subprocess.run(
        [sys.executable, "-c", code], cwd=REPO_ROOT, capture_output=True, text=True, timeout=30
    )
    assert done.returncode == 1 and done.stdout == "", done


def test_a_bound_worker_ignores_ctrl_c():
    code = (
        "import os, signal; from mmrf_cli.components.worker_lifetime import bind_to_parent; "
        "bind_to_parent(os.getppid()); os.kill(os.getpid(), signal.SIGINT); print('alive')"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], cwd=REPO_ROOT, capture_output=True, text=True, timeout=30
    )
    assert done.returncode == 0 and done.stdout == "alive\n", done


def test_the_pool_runs_every_job_and_ends_every_worker():
    kept: list[tuple[float, None]] = []
    run_in_workers(time.sleep, [0.01] * 5, 2, lambda job, result: kept.append((job, result)))
    assert kept == [(0.01, None)] * 5
    assert multiprocessing.active_children() == []


def test_ctrl_c_in_the_pool_terminates_its_busy_workers_at_once():
    def interrupt(job: float, result: None) -> None:
        raise KeyboardInterrupt

    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        run_in_workers(time.sleep, [0.01, 60, 60], 2, interrupt)
    assert time.monotonic() - t0 < 30
    assert multiprocessing.active_children() == []


def test_a_pool_worker_killed_from_outside_is_named():
    def kill_the_others(job: float, result: None) -> None:
        for child in multiprocessing.active_children():
            os.kill(child.pid, signal.SIGKILL)

    with pytest.raises(WorkerDied, match="killed by SIGKILL"):
        run_in_workers(time.sleep, [0.01, 60, 60], 2, kill_the_others)
    assert multiprocessing.active_children() == []
