"""Things that hold a resource until closed (a pybullet client, worker processes): ``close()``,
and a ``with`` block that closes them when it ends."""

from __future__ import annotations

from types import TracebackType
from typing import TypeVar

_Self = TypeVar("_Self", bound="Closing")


class Closing:
    """A resource holder: subclasses implement :meth:`close` (safe to call twice)."""

    def close(self) -> None:
        """Frees the resource; the object cannot be used afterwards."""
        raise NotImplementedError

    def __enter__(self: _Self) -> _Self:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()
