"""The pybullet client: the one quiet import of pybullet, headless (DIRECT) clients, and
their owner, which closes its client when done."""

from __future__ import annotations

import functools
import os
import sys
import weakref
from types import ModuleType

from mmrf_cli.core.closing import Closing
from mmrf_cli.errors import MmrfError

#: The window's size: smaller than pybullet's default 1024x768, which software OpenGL draws
#: slowly.
GUI_OPTIONS = "--width=800 --height=600"
#: Contact breaking threshold of a collision check [m]. Bullet keeps a contact point from one
#: collision pass to the next while it lies within this distance, and refreshes its depth
#: along the old normal: at pybullet's 2 cm a point kept from the previous configuration
#: reported a 0.05 mm penetration where the fresh distance is +0.05 mm (a path checked in one
#: order passed, in another failed). At 0.1 mm no point survives a move, and every
#: penetration is still reported (0 would drop them).
CHECK_BREAKING_THRESHOLD = 1e-4
#: Bullet's own breaking threshold [m], which simulation needs. The threshold is one value
#: for the whole process (``gContactBreakingThreshold``), not per client: a check sets its
#: own and puts this one back, or every simulated world in the process would step with it.
SIM_BREAKING_THRESHOLD = 0.02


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


def connect(*, gui: bool = False) -> int:
    """Opens a new pybullet client that finds pybullet_data's models: headless (DIRECT), or
    a window (GUI; one per process, and it needs a display).

    Returns:
        The client id; pass it as ``physicsClientId`` to every call.

    Raises:
        MmrfError: the window could not be opened (no display).
    """
    p = bullet()
    import pybullet_data

    if gui:
        if sys.platform.startswith("linux") and not os.environ.get("DISPLAY"):
            # pybullet's window needs an X server; without one it ends the whole process.
            raise MmrfError(
                "no display for the pybullet window (DISPLAY is not set): run on a desktop, "
                "or under a virtual one (xvfb-run -a mmrf view ...), or use mmrf run --record"
            )
        # With software OpenGL (Mesa's llvmpipe: a virtual display, no GPU) the window's
        # drawing thread takes every core and the run falls to 0.4x real time; on one core
        # it keeps to real time. A GPU's driver ignores the variable.
        os.environ.setdefault("LP_NUM_THREADS", "1")
        cid = p.connect(p.GUI, options=GUI_OPTIONS)
        if cid < 0:
            raise MmrfError(
                f"the pybullet window could not be opened on display {os.environ.get('DISPLAY')!r}"
            )
        p.configureDebugVisualizer(p.COV_ENABLE_GUI, 0, physicsClientId=cid)
    else:
        cid = p.connect(p.DIRECT)
    p.setAdditionalSearchPath(pybullet_data.getDataPath(), physicsClientId=cid)
    return cid


def detect_collisions(cid: int) -> None:
    """Runs client ``cid``'s collision detection independently of the configurations checked
    before (:data:`CHECK_BREAKING_THRESHOLD`), leaving the process's threshold as Bullet
    has it for simulation."""
    p = bullet()
    p.setPhysicsEngineParameter(contactBreakingThreshold=CHECK_BREAKING_THRESHOLD,
                                physicsClientId=cid)
    try:
        p.performCollisionDetection(physicsClientId=cid)
    finally:
        p.setPhysicsEngineParameter(contactBreakingThreshold=SIM_BREAKING_THRESHOLD,
                                    physicsClientId=cid)


class ClientOwner(Closing):
    """Owns one pybullet client: opened when it is built, closed by :meth:`close`, by leaving
    a ``with`` block, or when the owner is garbage-collected.

    Args:
        gui: a window (see :func:`connect`) rather than a headless client.

    Attributes:
        client: the client id.
    """

    def __init__(self, *, gui: bool = False) -> None:
        p = bullet()
        self.client = connect(gui=gui)
        self._closed = False
        self._finalizer = weakref.finalize(self, p.disconnect, self.client)

    def close(self) -> None:
        """Disconnects the client; the owner cannot be used afterwards."""
        if not self._closed:
            self._closed = True
            self._finalizer()
