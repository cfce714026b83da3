"""How a command stops when asked to: Ctrl-C (SIGINT) and SIGTERM.

Ctrl-C raises KeyboardInterrupt wherever the command is; library code lets it through, or ends
what it started (a campaign's workers, the Subtask Planner's) and says so in what it returns.
The group's error boundary (:class:`mmrf_cli.cli.options.MmrfGroup`) turns it into one line on
standard error and exit status 130, never click's "Aborted!" nor a traceback.

Run as a program (:func:`install`, from the console script or ``python -m mmrf_cli.cli``), the
process also turns SIGTERM into :class:`Terminated`, a KeyboardInterrupt, so that the same
clean-up runs (workers terminated, finished episodes kept), and exits 143. A second signal while
stopping, or any signal while the interpreter exits, ends the process at once, quietly; workers
die with it (:mod:`mmrf_cli.components.worker_lifetime`). Before :func:`install` runs, in the
interpreter's start-up and the command line's imports (about 0.15 s), Python's own defaults
apply.
"""

from __future__ import annotations

import _thread
import contextlib
import os
import signal
import sys
import threading
from types import FrameType

import click

#: Exit status of a command stopped by a signal: 128 plus its number, as a shell reports it.
SIGNAL_STATUS_BASE = 128
#: Where a KeyboardInterrupt must not be raised: in the import system's own bookkeeping, which
#: it leaves inconsistent (a later import then fails with a KeyError, or hangs).
_NOT_HERE = "<frozen importlib._bootstrap"
#: How soon a stop that came in such code is tried again [s].
_RETRY = 0.005


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised where Ctrl-C would be: library code that stops cleanly on Ctrl-C then
    stops as cleanly."""


class _State:
    """What the handlers know: the first stop signal, whether it was told, whether exiting."""

    first: int | None = None
    told = False
    exiting = False


def install() -> None:
    """Makes this process stop on SIGINT and SIGTERM as the module says.

    Call it in the main thread of ``mmrf`` run as a program, never in a process that goes on
    afterwards (a test's). A signal the process was started ignoring (a background job's
    SIGINT) stays ignored.
    """
    if threading.current_thread() is not threading.main_thread():
        return
    _State.first, _State.told, _State.exiting = None, False, False
    if signal.getsignal(signal.SIGINT) is signal.default_int_handler:
        signal.signal(signal.SIGINT, _on_signal)
    if signal.getsignal(signal.SIGTERM) == signal.SIG_DFL:
        signal.signal(signal.SIGTERM, _on_signal)


def exiting() -> None:
    """From now on a stop signal ends the process at once: the command is over."""
    _State.exiting = True
    # A KeyboardInterrupt that went through code exec'd from a string (a dataclass being made
    # while Ctrl-C came) leaves CPython set to kill this process with SIGINT once it has exited
    # (``python -m``), in place of the status chosen; a string exec'd without one clears that.
    exec("")


def stopped_by() -> signal.Signals:
    """The signal that stopped the command: SIGINT unless SIGTERM came first."""
    return signal.SIGTERM if _State.first == signal.SIGTERM else signal.SIGINT


def word() -> str:
    """What the stop is called on standard error: ``interrupted`` or ``terminated``."""
    return "terminated" if stopped_by() == signal.SIGTERM else "interrupted"


def status() -> int:
    """The exit status of the stopped command: 130 for SIGINT, 143 for SIGTERM."""
    return SIGNAL_STATUS_BASE + stopped_by()


def tell(line: str) -> int:
    """Writes the one line that says why and how the command stopped; its exit status.

    Args:
        line: what to write on standard error.
    """
    click.echo(line, err=True)
    _State.told = True
    return status()


def _on_signal(signum: int, frame: FrameType | None) -> None:
    if _State.first is not None or _State.exiting:
        _exit_now(signum)
    if frame is not None and frame.f_code.co_filename.startswith(_NOT_HERE):
        threading.Timer(_RETRY, _thread.interrupt_main, (signum,)).start()
        return
    _State.first = signum
    raise Terminated() if signum == signal.SIGTERM else KeyboardInterrupt()


def _exit_now(signum: int) -> None:
    """Ends the process with the signal's status, the stop told once, nothing else run."""
    with contextlib.suppress(Exception):  # a stream cut mid-write may refuse to flush
        sys.stdout.flush()
        sys.stderr.flush()
    if _State.first is not None and not _State.told:  # stopped again before it was told
        with contextlib.suppress(OSError):
            os.write(2, f"{word()}\n".encode())
    os._exit(SIGNAL_STATUS_BASE + (_State.first or signum))
