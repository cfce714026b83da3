"""How an obstacle is turned: ``yaw`` (upright), ``rpy`` or ``orientation`` (at will)."""

from __future__ import annotations

import math
from collections.abc import Mapping

from mmrf_cli.core.primitives import rpy_quat
from mmrf_cli.scenario.ranges import ANGLE
from mmrf_cli.scenario.yaml_lines import Fields

TURNS = ("yaw", "rpy", "orientation")


def read_turn(
    f: Fields, spec: Mapping[str, object], key: str
) -> tuple[float | None, tuple[float, float, float, float] | None]:
    """(yaw, full orientation or None) of an obstacle's ``spec`` at ``key``, from ``yaw``,
    ``rpy`` (fixed-axis roll, pitch, yaw, as URDF) or ``orientation`` (a quaternion), at most
    one of them; yaw None after a problem (reported to ``f``)."""
    given = [k for k in TURNS if k in spec]
    if len(given) > 1:
        f.error(
            f"{key}.{given[1]}",
            f"give one of 'yaw', 'rpy' and 'orientation', not {' and '.join(given)}",
            "conflict",
        )
        return None, None
    if not given:
        return 0.0, None
    if given[0] == "yaw":
        yaw = f.number(spec["yaw"], f"{key}.yaw", **ANGLE)
        return yaw, None
    if given[0] == "rpy":
        rpy = f.vector(spec["rpy"], f"{key}.rpy", "[roll, pitch, yaw] in rad", (3,),
                            **ANGLE)
        return (None, None) if rpy is None else (0.0, rpy_quat(*rpy))
    q = f.vector(spec["orientation"], f"{key}.orientation",
                      "a quaternion [x, y, z, w]", (4,), ge=-1.0, le=1.0)
    if q is None:
        return None, None
    n = math.sqrt(sum(v * v for v in q))
    if n < 1e-6:
        f.error(f"{key}.orientation", "a quaternion of length 0 is no orientation; "
                     "[0, 0, 0, 1] is upright", "range")
        return None, None
    if abs(n - 1.0) < 1e-12:  # already unit: kept exactly, so a dumped file reads back
        return 0.0, q  # type: ignore[return-value]
    return 0.0, tuple(v / n for v in q)  # type: ignore[return-value]
