"""State Evaluator (paper, Section III-E): numeric state -> logic state L_curr."""

from __future__ import annotations

#: Predicates the State Evaluator has a rule for, with their argument types.
PREDICATE_SIGNATURES: dict[str, tuple[str, ...]] = {
    "holding": ("block",),
    "hand-empty": (),
    "gripper-on": ("surface",),
    "on": ("block", "block"),
    "in": ("block", "region"),
    "on-table": ("block",),
}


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
