"""The logic vocabulary: predicates the State Evaluator has rules for, and the solver's own.

Kept free of numpy and pybullet so that loading and validating files stays fast.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

from mmrf_cli.errors import MmrfError, UnknownNameError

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
#: ``graspable b``: b fits between the open fingers (from the scenario's block sizes).
SOLVER_PREDICATES: frozenset[str] = frozenset({"clear", "obstructs", "graspable"})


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


def evaluator_facts(facts: Iterable[Fact], what: str) -> frozenset[Fact]:
    """``facts`` with canonical predicate names, each a State Evaluator predicate of its arity.

    Args:
        facts: the facts to check.
        what: where they come from, for the messages ("L_curr", "the goal").

    Raises:
        MmrfError: a fact that is not a Fact, of a solver or unknown predicate, or of the
            wrong arity; the message names it and the valid choices.
    """
    out = []
    for f in facts:
        if not isinstance(f, Fact):
            raise MmrfError(f"{what} holds {f!r}, not a Fact (e.g. Fact('on', ('green', 'red')))")
        name = f.predicate
        if name not in PREDICATE_SIGNATURES:
            name = normalize_predicate(name)
            if name in SOLVER_PREDICATES:
                raise MmrfError(
                    f"{f} in {what}: {name!r} is the solver's own predicate; give State "
                    f"Evaluator facts only (valid: {', '.join(sorted(PREDICATE_SIGNATURES))})"
                )
            if name not in PREDICATE_SIGNATURES:
                error = UnknownNameError("predicate", f.predicate, PREDICATE_SIGNATURES)
                raise MmrfError(f"{f} in {what}: {error}")
            f = Fact(name, tuple(f.args))
        params = PREDICATE_SIGNATURES[name]
        if len(f.args) != len(params):
            shape = " ".join(f"<{t}>" for t in params) or "no arguments"
            raise MmrfError(
                f"{f} in {what}: {name} takes {len(params)} argument(s) ({shape}), "
                f"got {len(f.args)}"
            )
        out.append(f)
    return frozenset(out)
