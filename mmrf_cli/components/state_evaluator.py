"""State Evaluator (paper, Section III-E): numeric state chi -> logic state L_curr.

Each predicate is a set of inequalities over the numeric state. The paper traverses every object
combination of every predicate one by one, whose cost grows exponentially with the number of
objects and predicates; here each predicate is evaluated over all its argument combinations at
once with numpy, so the cost grows with the number of block pairs (``on``) at most.

Rules (all lengths in [m]; ``top(s)`` is the z of a surface's top, 0 for a region):

- ``holding b``: |w_gripper - size_b| < width and ||p_gripper - p_b|| < grasp_distance.
- ``hand-empty``: no ``holding b`` holds.
- ``gripper-on s``: the gripper is above s, ready to descend: horizontal distance to a block's
  centre < above_xy (for a region: inside it; for the ``table``: over the table, outside every
  region and farther than one block size from every block not held, and, once the plan has
  named its table spots, within above_xy of one of them), and
  approach_min <= z_gripper - top(s) <= approach_max.

The table spots (:meth:`StateEvaluator.put_down_at`) are where the nominal plan puts blocks
down on the table. Without them, the gripper is "on the table" anywhere over it: right after
a pick from the table it is, above the spot just emptied, and Algorithm 1 would take the
chain's ``place b table`` for ready, skip the ``move_hold b table`` before it, and set b down
where it was lifted from (often where the plan moved it away from, to clear another block).
- ``on a b``: a is not held, |xy_a - xy_b| < stack_xy and
  |z_a - z_b - (size_a + size_b)/2| < rest_z.
- ``on-table b``: b is not held and |z_b - size_b/2| < rest_z.
- ``in b r``: ``on-table b`` and b's centre lies inside region r, at least region_margin inside.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from mmrf_cli.core.predicates import PREDICATE_SIGNATURES, Fact, normalize_predicate
from mmrf_cli.core.state import NumericState
from mmrf_cli.core.subtask import PlanState
from mmrf_cli.errors import MmrfError, UnknownNameError

if TYPE_CHECKING:
    from mmrf_cli.scenario import Table

LogicState = frozenset[Fact]
#: A block this far below the table top has gone through it or off it [m].
LOST_DEPTH = 0.05


@dataclass(frozen=True)
class Tolerances:
    """The epsilons of the predicate inequalities [m].

    Attributes:
        width: |gripper width - block size| bound of ``holding`` (the paper's epsilon_1).
        grasp_distance: |p_gripper - p_block| bound of ``holding`` (the paper's epsilon_2).
        above_xy: horizontal distance bound of ``gripper-on`` a block.
        approach_min: lowest height of the gripper above a surface's top for ``gripper-on``.
        approach_max: highest height of the gripper above a surface's top for ``gripper-on``.
        stack_xy: horizontal offset bound of ``on``.
        rest_z: vertical bound of ``on`` and ``on-table`` around the resting height.
        region_margin: how far inside a region's edge a block's centre must be for ``in``.
    """

    width: float = 0.006
    grasp_distance: float = 0.03
    above_xy: float = 0.02
    approach_min: float = 0.03
    approach_max: float = 0.30
    stack_xy: float = 0.02
    rest_z: float = 0.008
    region_margin: float = 0.0

    def __post_init__(self) -> None:
        for name, value in self.__dict__.items():
            if name != "region_margin" and not value > 0:
                raise MmrfError(f"tolerance {name} must be > 0 [m], got {value!r}")
        if self.region_margin < 0:
            raise MmrfError(f"tolerance region_margin must be >= 0 [m], got {self.region_margin!r}")
        if self.approach_min >= self.approach_max:
            raise MmrfError(
                f"tolerance approach_min ({self.approach_min}) must be below "
                f"approach_max ({self.approach_max})"
            )


class StateEvaluator:
    """Turns a numeric state into the set of facts that hold in it.

    Args:
        tolerances: the epsilons of the rules.
    """

    def __init__(self, tolerances: Tolerances | None = None) -> None:
        self.tolerances = tolerances or Tolerances()
        self._spots: np.ndarray | None = None  # (S, 2) table spots [m]; None: anywhere
        self._rules: dict[str, Callable[[NumericState, _Masks], Iterable[Fact]]] = {
            "holding": self._holding,
            "hand-empty": self._hand_empty,
            "gripper-on": self._gripper_on,
            "on": self._on,
            "in": self._in,
            "on-table": self._on_table,
        }

    def evaluate(self, state: NumericState, predicates: Iterable[str] | None = None) -> LogicState:
        """Logic state of ``state``: every fact whose inequalities hold.

        Args:
            state: the measured numeric state.
            predicates: evaluate only these predicates (default: all of PREDICATE_SIGNATURES).

        Returns:
            The facts that hold, as a frozenset.
        """
        names = (
            list(PREDICATE_SIGNATURES)
            if predicates is None
            else [self._check_predicate(p) for p in predicates]
        )
        masks = self._masks(state)
        facts: set[Fact] = set()
        for name in names:
            facts.update(self._rules[name](state, masks))
        return frozenset(facts)

    def put_down_at(self, spots: Iterable[Sequence[float]] | None) -> None:
        """Where the plan puts blocks down on the table: (x, y) [m] of each placement's
        centre; ``gripper-on table`` then holds only above one of them (an empty list: above
        none). None: anywhere over the table, as before any plan."""
        if spots is None:
            self._spots = None
            return
        rows = [tuple(map(float, spot)) for spot in spots]
        if any(len(r) != 2 for r in rows):
            raise MmrfError(f"a table spot is (x, y) [m], got {rows}")
        xy = np.array(rows, dtype=float).reshape(-1, 2)
        if not np.all(np.isfinite(xy)):
            raise MmrfError(f"table spots must be finite (x, y) [m], got {xy.tolist()}")
        self._spots = xy

    def holds(self, state: NumericState, fact: Fact) -> bool:
        """Whether ``fact`` holds in ``state``; its predicate and arguments are checked first."""
        name = self._check_predicate(fact.predicate)
        expected = PREDICATE_SIGNATURES[name]
        if len(fact.args) != len(expected):
            kinds = ", ".join(expected) or "none"
            raise MmrfError(
                f"{fact}: {name} takes {len(expected)} argument(s) ({kinds}), got {len(fact.args)}"
            )
        for arg, kind in zip(fact.args, expected, strict=True):
            known = {
                "block": state.blocks,
                "region": state.regions,
                "surface": (*state.blocks, *state.regions, "table"),
            }[kind]
            if arg not in known:
                raise UnknownNameError(kind, arg, known)
        canonical = Fact(name, fact.args)
        return canonical in self.evaluate(state, [name])

    @staticmethod
    def _check_predicate(name: str) -> str:
        key = normalize_predicate(name)
        if key not in PREDICATE_SIGNATURES:
            raise UnknownNameError("predicate", name, PREDICATE_SIGNATURES)
        return key

    # -- rules ------------------------------------------------------------------------------

    def _masks(self, state: NumericState) -> _Masks:
        """Per-block quantities several rules share, computed once per evaluation."""
        tol = self.tolerances
        pos = np.asarray(state.positions, dtype=float).reshape(-1, 3)
        sizes = np.asarray(state.sizes, dtype=float).reshape(-1)
        grip = np.asarray(state.gripper_position, dtype=float)
        width_ok = np.abs(state.gripper_width - sizes) < tol.width
        near = np.linalg.norm(pos - grip, axis=1) < tol.grasp_distance
        held = width_ok & near
        resting_on_table = (np.abs(pos[:, 2] - sizes / 2) < tol.rest_z) & ~held
        return _Masks(pos, sizes, grip, held, resting_on_table)

    def _holding(self, state: NumericState, m: _Masks) -> Iterable[Fact]:
        return (Fact("holding", (state.blocks[i],)) for i in np.flatnonzero(m.held))

    def _hand_empty(self, state: NumericState, m: _Masks) -> Iterable[Fact]:
        return () if m.held.any() else (Fact("hand-empty"),)

    def _gripper_on(self, state: NumericState, m: _Masks) -> Iterable[Fact]:
        tol = self.tolerances
        grip = m.grip
        # A held block travels with the gripper: it is never a surface under it.
        block_xy = np.linalg.norm(m.pos[:, :2] - grip[:2], axis=1) < tol.above_xy
        height = grip[2] - (m.pos[:, 2] + m.sizes / 2)
        block_ok = block_xy & (height >= tol.approach_min) & (height <= tol.approach_max) & ~m.held
        facts = [Fact("gripper-on", (state.blocks[i],)) for i in np.flatnonzero(block_ok)]
        if not tol.approach_min <= grip[2] <= tol.approach_max:
            return facts
        centers = np.asarray(state.region_centers, dtype=float).reshape(-1, 2)
        half = np.asarray(state.region_sizes, dtype=float).reshape(-1, 2) / 2
        inside = np.all(np.abs(grip[:2] - centers) <= half, axis=1)
        facts += [Fact("gripper-on", (state.regions[j],)) for j in np.flatnonzero(inside)]
        # The table counts where nothing else is under the gripper: no region, and no block
        # (held ones excepted) within one block size of the gripper's vertical.
        over_table = np.all(np.abs(grip[:2] - state.table_center) <= state.table_size / 2)
        over_block = (np.linalg.norm(m.pos[:, :2] - grip[:2], axis=1) < m.sizes) & ~m.held
        at_spot = self._spots is None or bool(
            np.any(np.linalg.norm(self._spots - grip[:2], axis=1) < tol.above_xy))
        if over_table and not inside.any() and not over_block.any() and at_spot:
            facts.append(Fact("gripper-on", ("table",)))
        return facts

    def _on(self, state: NumericState, m: _Masks) -> Iterable[Fact]:
        tol = self.tolerances
        # (N, N) pair tables: row a (the upper block), column b (the lower one).
        dxy = np.linalg.norm(m.pos[:, None, :2] - m.pos[None, :, :2], axis=2)
        gap = m.pos[:, None, 2] - m.pos[None, :, 2] - (m.sizes[:, None] + m.sizes[None, :]) / 2
        ok = (dxy < tol.stack_xy) & (np.abs(gap) < tol.rest_z) & ~m.held[:, None]
        np.fill_diagonal(ok, False)
        return (Fact("on", (state.blocks[a], state.blocks[b])) for a, b in np.argwhere(ok))

    def _on_table(self, state: NumericState, m: _Masks) -> Iterable[Fact]:
        return (Fact("on-table", (state.blocks[i],)) for i in np.flatnonzero(m.resting_on_table))

    def _in(self, state: NumericState, m: _Masks) -> Iterable[Fact]:
        if not state.regions:
            return ()
        centers = np.asarray(state.region_centers, dtype=float).reshape(-1, 2)
        half = (
            np.asarray(state.region_sizes, dtype=float).reshape(-1, 2) / 2
            - self.tolerances.region_margin
        )
        # (N, R): block i inside region j.
        inside = np.all(
            np.abs(m.pos[:, None, :2] - centers[None, :, :]) <= half[None, :, :], axis=2
        )
        ok = inside & m.resting_on_table[:, None]
        return (Fact("in", (state.blocks[i], state.regions[j])) for i, j in np.argwhere(ok))


@dataclass(frozen=True)
class _Masks:
    pos: np.ndarray  # (N, 3) block centres [m]
    sizes: np.ndarray  # (N,) block edges [m]
    grip: np.ndarray  # (3,) grasp-target point [m]
    held: np.ndarray  # (N,) bool: holding b
    resting_on_table: np.ndarray  # (N,) bool: on-table b


def goal_reached(goal: Iterable[Fact], logic: LogicState) -> bool:
    """Whether every goal fact is in ``logic`` (predicate names compared canonically)."""
    return all(Fact(normalize_predicate(f.predicate), f.args) in logic for f in goal)


def lost_block(table: Table, state: PlanState) -> str:
    """Why no plan can reach some block any more, or "": it is not in the gripper and off the
    table top (outside its footprint, or fallen below it)."""
    held = state.held.block if state.held is not None else None
    for name, ((x, y, z), _) in state.poses.items():
        if name != held and (not table.contains(x, y) or z < -LOST_DEPTH):
            return f"{name} left the table, to ({x:.2f}, {y:.2f}, {z:.2f}) m: no plan can reach it"
    return ""
