"""The logic vocabulary: predicates the State Evaluator has rules for, and the solver's own.

Kept free of numpy and pybullet so that loading and validating files stays fast.
"""

from __future__ import annotations

from dataclasses import dataclass

#: Predicates the State Evaluator has a rule for, with their argument types
#: (``surface`` is a block, a region or the ``table``).
PREDICATE_SIGNATURES: dict[str, tuple[str, ...]] = {
    "holding": ("block",),
    "hand-empty": (),
    "gripper-on": ("surface",),
    "on": ("block", "block"),
    "in": ("block", "region"),
    "on-table": ("block",),
}

#: Predicates the TAMP Solver states itself (no sensor gives them): they never enter a subtask's
#: L_P or L_E, so the logic level of a subtask leaves out "nothing stands on the target".
SOLVER_PREDICATES: frozenset[str] = frozenset({"clear", "obstructs"})


def normalize_predicate(name: str) -> str:
    """Canonical spelling of a predicate name: ``HandEmpty``, ``hand_empty`` -> ``hand-empty``.

    Returns the key of :data:`PREDICATE_SIGNATURES` when the name matches one up to case,
    hyphens and underscores, else ``name`` lower-cased.
    """
    squashed = name.lower().replace("-", "").replace("_", "")
    for key in PREDICATE_SIGNATURES:
        if key.replace("-", "") == squashed:
            return key
    return name.lower()


@dataclass(frozen=True)
class Fact:
    """A ground logic fact, e.g. ``on green red`` is ``Fact("on", ("green", "red"))``."""

    predicate: str
    args: tuple[str, ...] = ()

    def __str__(self) -> str:
        return " ".join((self.predicate, *self.args))
