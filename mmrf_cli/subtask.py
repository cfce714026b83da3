"""The subtask (paper, Section III-A): its four types and how a subtask is named.

A subtask is written as its type and arguments, ``pick blue`` or ``place green red``, in
scenario triggers, tables and logs alike.
"""

from __future__ import annotations

from enum import Enum
from typing import NamedTuple


class SubtaskType(str, Enum):
    """The four subtask types shared by the stack and rearrange domains."""

    MOVE_FREE = "move_free"
    PICK = "pick"
    MOVE_HOLD = "move_hold"
    PLACE = "place"

    @property
    def arity(self) -> int:
        """Number of object arguments in the written form (``place green red``: 2)."""
        return _ARITY[self]


_ARITY = {
    SubtaskType.MOVE_FREE: 1,
    SubtaskType.PICK: 1,
    SubtaskType.MOVE_HOLD: 2,
    SubtaskType.PLACE: 2,
}

SUBTASK_TYPES: tuple[str, ...] = tuple(t.value for t in SubtaskType)


class SubtaskRef(NamedTuple):
    """A subtask named by type and object arguments, e.g. ``place green red``."""

    type: SubtaskType
    args: tuple[str, ...]

    def __str__(self) -> str:
        return " ".join((self.type.value, *self.args))
