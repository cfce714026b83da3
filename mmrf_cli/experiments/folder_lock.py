"""One driver per results folder: a second campaign pointed at a folder another one is writing
is refused rather than interleaved with it."""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator
from pathlib import Path

from mmrf_cli.errors import MmrfError

#: The lock file in the results folder.
LOCK_FILE = "episodes.jsonl.lock"


@contextlib.contextmanager
def folder_lock(out: Path) -> Iterator[None]:
    """Holds ``out``'s lock for the block: an exclusive ``flock`` on :data:`LOCK_FILE`, which
    the system releases when the process ends, however it ends.

    Raises:
        MmrfError: another process holds it (its pid is named).
    """
    try:
        import fcntl
    except ImportError:  # not on POSIX: no lock
        yield
        return
    path = out / LOCK_FILE
    with open(path, "a+", encoding="utf-8") as f:
        try:
            fcntl.flock(f, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            f.seek(0)
            holder = f.read().strip() or "another process"
            raise MmrfError(
                f"{out} is in use: a campaign (pid {holder}) is writing its episodes.jsonl; "
                "wait for it to end, or give another --out"
            ) from None
        f.seek(0)
        f.truncate()
        f.write(str(os.getpid()))
        f.flush()
        try:
            yield
        finally:
            fcntl.flock(f, fcntl.LOCK_UN)
