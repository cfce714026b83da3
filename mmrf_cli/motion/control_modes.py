"""The Robot Controller's tracking modes by name: the registry ``--control`` chooses from.

A mode names its law in :mod:`mmrf_cli.motion.control_laws`, which is imported only when a law
is made, so that reading the names (``mmrf --help``) imports no numpy.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple

from mmrf_cli.errors import UnknownNameError

if TYPE_CHECKING:
    from mmrf_cli.motion.control_laws import TrackingLaw
    from mmrf_cli.sim.world import World


class ControlMode(NamedTuple):
    """A tracking mode: a line for help texts and its law's class in ``control_laws``."""

    summary: str
    law: str


#: Mode name -> tracking law.
CONTROL_MODES: dict[str, ControlMode] = {
    "impedance": ControlMode("joint impedance by computed torque (the paper's)", "ImpedanceLaw"),
    "position": ControlMode("pybullet's position motors along the reference", "PositionLaw"),
}
DEFAULT_CONTROL_MODE = "impedance"


def make_law(mode: str, world: World, *, natural_frequency: float | None = None) -> TrackingLaw:
    """The tracking law named ``mode`` (a key of :data:`CONTROL_MODES`) on ``world``.

    Args:
        mode: "impedance" or "position".
        world: the physics world.
        natural_frequency: wn of the impedance law [rad/s] (ignored by the position law);
            default :data:`mmrf_cli.motion.control_laws.NATURAL_FREQUENCY`.

    Raises:
        UnknownNameError: ``mode`` is not a registered mode.
    """
    if mode not in CONTROL_MODES:
        raise UnknownNameError("control mode", mode, CONTROL_MODES)
    from mmrf_cli.motion import control_laws

    law = getattr(control_laws, CONTROL_MODES[mode].law)
    if natural_frequency is None:
        return law(world)
    return law(world, natural_frequency)
