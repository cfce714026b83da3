"""Worker processes that live no longer than the process that started them, and leave Ctrl-C to it.

A worker started by ``spawn`` is a program of its own: nothing ends it when its parent dies, and
it keeps the parent's standard output and standard error open, so that ``mmrf compare | cat``
never ends. :func:`bind_to_parent`, called first in a worker, ties the worker's life to its
parent's: on Linux the kernel kills the worker when the parent dies (``PR_SET_PDEATHSIG``);
elsewhere a thread of the worker looks every :data:`WATCH_PERIOD` seconds whether the parent is
still there.

Ctrl-C reaches every process of the terminal's foreground group, the workers included; the
parent alone decides what stops, so workers ignore SIGINT. A worker takes a second or so to
import what it runs; a SIGINT in that time would print a KeyboardInterrupt traceback from the
worker, so workers are started with SIGINT blocked (:func:`starting_workers`), and
:func:`bind_to_parent` ignores it before unblocking it. SIGTERM keeps its default in a worker: a
parent stops its workers with it.
"""

from __future__ import annotations

import contextlib
import ctypes
import os
import signal
import sys
import threading
import time
from collections.abc import Iterator
from multiprocessing import resource_tracker
from typing import Any

#: How often a worker without ``PR_SET_PDEATHSIG`` looks whether its parent is alive [s].
WATCH_PERIOD = 0.5
#: ``PR_SET_PDEATHSIG`` of <linux/prctl.h>.
_PR_SET_PDEATHSIG = 1
#: Exit status of a worker that finds its parent gone.
_ORPHANED = 1


@contextlib.contextmanager
def starting_workers() -> Iterator[None]:
    """The block in which worker processes are started: SIGINT and SIGTERM wait for its end.

    A worker reads what it runs from a pipe its parent writes right after starting it; a stop
    raised in between (after ``fork``, before the write) leaves it to fail with a traceback of
    its own. So here the two signals are only noted, and raised again when the block ends.
    SIGINT is also blocked: a started process inherits the signal mask of the thread that
    starts it, so a Ctrl-C during its start-up stays pending in it until :func:`bind_to_parent`
    ignores it. (SIGKILL cannot wait: a parent killed in that instant leaves the worker to
    report an EOFError, before any code of ours runs in it.)
    """
    noted: list[int] = []
    held: dict[int, Any] = {}
    if threading.current_thread() is threading.main_thread():  # where handlers can be set
        for signum in (signal.SIGINT, signal.SIGTERM):
            if signal.getsignal(signum) not in (signal.SIG_IGN, None):
                held[signum] = signal.signal(signum, lambda n, _frame: noted.append(n))
    masked = hasattr(signal, "pthread_sigmask")  # not on Windows, which has no masks
    if masked:
        # The first worker started also starts multiprocessing's resource tracker, which
        # unblocks SIGINT on its way out: started first, it leaves the mask below alone.
        resource_tracker.ensure_running()
        old = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        if masked:
            signal.pthread_sigmask(signal.SIG_SETMASK, old)
        for signum, handler in held.items():
            signal.signal(signum, handler)
        for signum in dict.fromkeys(noted):
            signal.raise_signal(signum)  # now, as if it came now


def bind_to_parent(parent: int) -> None:
    """Makes this worker process die with its parent, and ignore Ctrl-C.

    Call it first thing in the worker's main thread. On Linux the kernel sends the worker
    SIGKILL when the parent's thread that started it ends: start workers from a thread that
    outlives them (the main thread).

    Args:
        parent: the pid of the process that started this one, passed by it (``os.getppid()``
            here could already be the pid of whatever adopted an orphan).
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if hasattr(signal, "pthread_sigmask"):
        # A SIGINT that came while this worker started is discarded, being ignored now.
        signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT})
    if not _die_with_parent():
        threading.Thread(target=_watch, args=(parent,), name="parent-watch", daemon=True).start()
    # The parent may have died before the line above: then nothing would ever signal us.
    if os.getppid() != parent:
        os._exit(_ORPHANED)


def _die_with_parent() -> bool:
    """Asks the kernel to SIGKILL this process when its parent dies; whether it could."""
    if not sys.platform.startswith("linux"):
        return False
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        return libc.prctl(_PR_SET_PDEATHSIG, signal.SIGKILL, 0, 0, 0) == 0
    except (OSError, AttributeError):  # no prctl in this C library
        return False


def _watch(parent: int) -> None:
    """Ends this process once its parent is gone (an orphan gets another parent)."""
    while os.getppid() == parent:
        time.sleep(WATCH_PERIOD)
    os._exit(_ORPHANED)
