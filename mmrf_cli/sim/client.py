"""The pybullet client: the one quiet import of pybullet, headless (DIRECT) clients, and
their owner, which closes its client when done."""

from __future__ import annotations

import functools
import os
import sys
import weakref
from types import ModuleType

from mmrf_cli.core.closing import Closing


@functools.cache
def bullet() -> ModuleType:
    """Imports pybullet once, with its build-time banner silenced.

    The banner is printed by the C extension on file descriptor 2 while it loads, so only an
    fd-level redirection hides it; this is not thread-safe, which is acceptable at import.

    Returns:
        The pybullet module.
    """
    if "pybullet" in sys.modules:
        return sys.modules["pybullet"]
    sys.stderr.flush()
    saved = os.dup(2)
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, 2)
        import pybullet
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(devnull)
    return pybullet


def connect() -> int:
    """Opens a new headless (DIRECT) pybullet client that finds pybullet_data's models.

    Returns:
        The client id; pass it as ``physicsClientId`` to every call.
    """
    p = bullet()
    import pybullet_data

    cid = p.connect(p.DIRECT)
    p.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=cid)
    return cid


class ClientOwner(Closing):
    """Owns one headless pybullet client: opened by :meth:`_open_client`, closed by :meth:`close`,
    by leaving a ``with`` block, or when the owner is garbage-collected."""

    client: int
    _closed: bool = True

    def _open_client(self) -> int:
        p = bullet()
        self.client = connect()
        self._closed = False
        self._finalizer = weakref.finalize(self, p.disconnect, self.client)
        return self.client

    def close(self) -> None:
        """Disconnects the client; the owner cannot be used afterwards."""
        if not self._closed:
            self._closed = True
            self._finalizer()
