"""Windows of a camera image: where the camera looks for each block in a frame.

A block moves little between two frames at 5 Hz, so its markers are looked for in a window
around where it was last seen, not in the whole image. A window is rendered on its own with an
off-axis projection, a part of the camera's frustum: its pixels are those of the whole image
at the same place (tested), at a fraction of the cost (TinyRenderer's cost grows with the
pixels drawn: a 960x720 frame takes about 115 ms here, a 200x200 window 7 ms).
"""

from __future__ import annotations

from typing import NamedTuple


class Window(NamedTuple):
    """A rectangle of the image, in pixels: columns ``left`` to ``right`` and rows ``top`` to
    ``bottom``, the ends excluded."""

    left: int
    top: int
    right: int
    bottom: int

    @property
    def width(self) -> int:
        """Columns [px]."""
        return self.right - self.left

    @property
    def height(self) -> int:
        """Rows [px]."""
        return self.bottom - self.top

    @property
    def pixels(self) -> int:
        """Its area [px]."""
        return self.width * self.height

    def overlaps(self, other: Window) -> bool:
        """Whether the two share a pixel."""
        return (
            self.left < other.right
            and other.left < self.right
            and self.top < other.bottom
            and other.top < self.bottom
        )

    def union(self, other: Window) -> Window:
        """The smallest window holding both."""
        return Window(
            min(self.left, other.left),
            min(self.top, other.top),
            max(self.right, other.right),
            max(self.bottom, other.bottom),
        )


def square(u: float, v: float, radius: float, width: int, height: int) -> Window | None:
    """The square of half side ``radius`` [px] around pixel (``u``, ``v``), cut to a
    ``width`` x ``height`` image; None if nothing of it is in the image."""
    box = Window(
        max(0, int(u - radius)),
        max(0, int(v - radius)),
        min(width, int(u + radius) + 1),
        min(height, int(v + radius) + 1),
    )
    return box if box.width > 0 and box.height > 0 else None


def merged(windows: list[Window]) -> list[Window]:
    """The windows with every overlapping pair replaced by their union, until none overlap (a
    marker across two windows would be cut in both)."""
    out = list(windows)
    joined = True
    while joined:
        joined = False
        for i in range(len(out)):
            for j in range(i + 1, len(out)):
                if out[i].overlaps(out[j]):
                    out[i] = out[i].union(out.pop(j))
                    joined = True
                    break
            if joined:
                break
    return out
