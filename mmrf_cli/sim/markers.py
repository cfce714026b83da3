"""ArUco markers on the blocks: one id per block (its place in the scenario), drawn on every
face of a UV-mapped cube (pybullet_data's ``cube.obj``; a ``GEOM_BOX`` visual maps a texture
unreadably).

The texture is the marker (OpenCV's 4x4 dictionary of 50) inside a white border of
:data:`~mmrf_cli.core.camera_model.MARKER_BORDER` of the face on each side, so the black square
is :data:`~mmrf_cli.core.camera_model.MARKER_FRACTION` of the block's edge and stays clear of
the edges the neighbouring faces share.
"""

from __future__ import annotations

import functools
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING

from mmrf_cli.core.camera_model import MARKER_FRACTION
from mmrf_cli.errors import MmrfError

if TYPE_CHECKING:
    from mmrf_cli.scenario import Scenario

#: OpenCV's predefined dictionary the markers come from.
DICTIONARY = "DICT_4X4_50"
#: Markers in it.
MARKERS = 50
#: Texture size [px].
TEXTURE_PX = 256


def marker_ids(scenario: Scenario) -> dict[str, int]:
    """Block name -> its marker id, in scenario order.

    Raises:
        MmrfError: more blocks than the dictionary has markers.
    """
    names = [b.name for b in scenario.blocks]
    if len(names) > MARKERS:
        raise MmrfError(
            f"camera sensing marks each block with its own ArUco marker, and {DICTIONARY} has "
            f"{MARKERS}; this scenario has {len(names)} blocks"
        )
    return {name: i for i, name in enumerate(names)}


def opencv():
    """The ``cv2`` module, with its ``aruco`` part.

    Raises:
        MmrfError: OpenCV is not installed (the message says how to install it).
    """
    try:
        import cv2

        cv2.aruco  # noqa: B018  (the contrib part, not in every OpenCV wheel)
    except (ImportError, AttributeError):
        raise MmrfError(
            "sensing.mode camera needs OpenCV with its aruco module, which is not installed; "
            "install it with: pip install -e '.[camera]'"
        ) from None
    return cv2


def dictionary():
    """OpenCV's marker dictionary (cv2.aruco)."""
    cv2 = opencv()
    return cv2.aruco.getPredefinedDictionary(getattr(cv2.aruco, DICTIONARY))


@functools.cache
def texture_file(marker: int) -> Path:
    """A PNG of marker ``marker`` with its white border, made once per process."""
    import numpy as np

    cv2 = opencv()

    inner = round(TEXTURE_PX * MARKER_FRACTION)
    image = np.full((TEXTURE_PX, TEXTURE_PX, 3), 255, np.uint8)
    offset = (TEXTURE_PX - inner) // 2
    square = cv2.aruco.generateImageMarker(dictionary(), marker, inner)
    image[offset : offset + inner, offset : offset + inner] = square[:, :, None]
    folder = Path(tempfile.mkdtemp(prefix="mmrf-markers-"))
    path = folder / f"{DICTIONARY.lower()}_{marker}.png"
    cv2.imwrite(str(path), image)
    return path
