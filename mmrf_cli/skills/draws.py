"""The params drawn while one chain is bound, and the earlier choices a failure goes back to.

When a subtask's own samples are used up, binding goes back over the choices that constrain
it, in this order:

1. conflict-directed: a block put down earlier in the chain that was found in the way of every
   sample is put elsewhere (:func:`placed_before`);
2. the region packed: when the failing subtask sets its block into a region, every placement
   into that region, from the first, is drawn again from the region's packed cells
   (:mod:`~mmrf_cli.skills.packing`), once per region and chain;
3. another grasp of the block (a different quarter turn changes what the wrist meets);
4. the placement of the block put into the same surface most recently before it, moved on to
   its next sample (chronological: the failing check did not say what was hit).

Going back to a choice forgets the params first drawn after it, so that they are drawn afresh
from the state the new choice leaves. Each step back counts against the binder's limit.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field

from mmrf_cli.core.subtask import Subtask
from mmrf_cli.skills.param_groups import ParamKey
from mmrf_cli.skills.registry import skill_of

Groups = list[tuple[ParamKey | None, ParamKey | None]]


@dataclass(eq=False)
class Draws:
    """The params drawn so far while one chain is bound.

    Attributes:
        values: each shared param's sample in use (a key of :func:`param_groups`).
        samplers: where each param's next sample comes from.
        in_way: the blocks found in the way of each param's samples so far.
        in_way_of: for each param, the blocks in the way of each of its obstructed samples.
        reused: samples drawn that were their prior's value.
        packed: regions whose placements are drawn from their packed cells.
        backtracks: steps back to an earlier choice so far (kinds 2 to 4 of the module
            docstring).
        bindings: subtask bindings tried so far.
    """

    values: dict[ParamKey, object] = field(default_factory=dict)
    samplers: dict[ParamKey, Iterator[object]] = field(default_factory=dict)
    in_way: dict[ParamKey, set[str]] = field(default_factory=dict)
    in_way_of: dict[ParamKey, list[frozenset[str]]] = field(default_factory=dict)
    reused: int = 0
    packed: set[str] = field(default_factory=set)
    backtracks: int = 0
    bindings: int = 0

    def forget_after(self, groups: Groups, j: int) -> None:
        """Forgets every param first used after subtask ``j`` (drawn afresh when reached)."""
        for key in [k for k in self.values if first_user(groups, k) > j]:
            del self.values[key]
            self.samplers.pop(key, None)
            self.in_way.pop(key, None)
            self.in_way_of.pop(key, None)


def growth_before_pick(chain: Sequence[Subtask], i: int, block: str) -> dict[str, int]:
    """The blocks that subtasks after ``i`` set a block on before ``block`` is picked again,
    each with how many blocks it gets on top, itself or what stands on it (how tall a stack
    grows beside the block while it waits where subtask ``i`` puts it); none when the block
    is not picked again."""
    places = []
    for st in chain[i + 1 :]:
        if st.args[0] == block and skill_of(st).grasps:
            break
        if st.action == "place":
            places.append((st.args[0], st.args[1]))
    else:
        return {}  # never picked again: no room to keep for the hand
    below_of = dict(places)
    grows: dict[str, int] = {}
    for _, below in places:
        b: str | None = below
        seen: set[str] = set()
        while b is not None and b not in seen:  # down the stack: each support grows
            grows[b] = grows.get(b, 0) + 1
            seen.add(b)
            b = below_of.get(b)
    return grows


def first_user(groups: Groups, key: ParamKey) -> int:
    """The first subtask that uses the param ``key``, where binding restarts once it is
    resampled."""
    return min(j for j, g in enumerate(groups) if key in g)


def placed_before(
    chain: Sequence[Subtask],
    groups: Groups,
    i: int,
    in_way: set[str],
    draws: Draws,
    open_surfaces: frozenset[str],
) -> ParamKey | None:
    """The placement key of a subtask before ``i`` that put one of the blocks ``in_way`` down
    on one of ``open_surfaces`` (the table, a region), moved on to its next sample; None when
    there is none or its samples are used up. A block put onto a block is centred on it:
    another sample does not move it aside."""
    for j in range(i - 1, -1, -1):
        st, pkey = chain[j], groups[j][1]
        if pkey is None or st.args[0] not in in_way or not skill_of(st).releases:
            continue
        if st.args[-1] not in open_surfaces or any(
            later.args[0] == st.args[0] and skill_of(later).grasps for later in chain[j + 1 : i]
        ):
            continue  # onto a block (centred on it), or no longer there when i needs the room
        sampler = draws.samplers.get(pkey)
        nxt = next(sampler, None) if sampler is not None else None
        if nxt is not None:
            draws.values[pkey] = nxt
            return pkey
    return None


def fewest_in_way(
    samples: Sequence[frozenset[str]], exclude: set[str], chain: Sequence[Subtask]
) -> tuple[str, ...]:
    """The blocks to move so that one of the obstructed samples is free: those of the sample
    with the fewest blocks in the way that the chain does not move anyway, then the fewest in
    all (a grasp is blocked on one side or the other, and clearing one side is enough; moving
    everything found would ask the search for more than is needed, or for what cannot be
    done: a tower's base in the way of a block that stands in the way of the base)."""
    moved = {st.args[0] for st in chain}
    sets = [sorted(s - exclude) for s in samples if s - exclude]
    if not sets:
        return ()
    best = min(sets, key=lambda s: (sum(b not in moved for b in s), len(s), s))
    return tuple(best)


def put_down_here(chain: Sequence[Subtask], i: int, blocks: Sequence[str]) -> bool:
    """Whether every one of ``blocks`` (none at all included) was put down by a subtask
    before ``i`` and not picked again since: what only the chain's own earlier choices put in
    the way is for them to change, not for the search (which would carry those blocks off
    their goals)."""
    for block in blocks:
        last = max((j for j in range(i) if chain[j].args[0] == block
                    and (skill_of(chain[j]).releases or skill_of(chain[j]).grasps)), default=None)
        if last is None or not skill_of(chain[last]).releases:
            return False
    return True


def revisit(
    chain: Sequence[Subtask], groups: Groups, i: int, regions: frozenset[str], draws: Draws
) -> int | None:
    """Where binding restarts after subtask ``i`` used up its samples, one of the earlier
    choices that constrain it changed (kinds 2 to 4 of the module docstring); None when
    none is left."""
    st = chain[i]
    gkey, pkey = groups[i]
    surface = st.args[-1] if skill_of(st).holding else None
    if pkey is not None and surface in regions and surface not in draws.packed:
        draws.packed.add(surface)
        users = [
            first_user(groups, k)
            for j, (_, k) in enumerate(groups[: i + 1])
            if k is not None and chain[j].args[-1] == surface and skill_of(chain[j]).holding
        ]
        return _restart(groups, min(users), draws, None)
    if pkey is not None and gkey is not None and gkey in draws.samplers:
        nxt = next(draws.samplers[gkey], None)
        if nxt is not None:
            draws.values[gkey] = nxt
            return _restart(groups, first_user(groups, gkey), draws, gkey)
    if surface is None:
        return None
    for j in range(i - 1, -1, -1):
        key = groups[j][1]
        if key is None or key == pkey or not skill_of(chain[j]).releases:
            continue
        if chain[j].args[-1] != surface or key not in draws.samplers:
            continue
        nxt = next(draws.samplers[key], None)
        if nxt is not None:
            draws.values[key] = nxt
            return _restart(groups, first_user(groups, key), draws, key)
    return None


def _restart(groups: Groups, j: int, draws: Draws, kept: ParamKey | None) -> int:
    """Subtask ``j``, where binding restarts, the params first used from it on forgotten
    (``kept``, just drawn, stays); one more step back counted."""
    draws.backtracks += 1
    value = draws.values.get(kept) if kept is not None else None
    sampler = draws.samplers.get(kept) if kept is not None else None
    draws.forget_after(groups, j - 1)
    if kept is not None:
        draws.values[kept], draws.samplers[kept] = value, sampler  # type: ignore[assignment]
    return j


def chain_first(first: object, rest: Iterator[object]) -> Iterator[object]:
    """``first``, then what ``rest`` yields."""
    yield first
    yield from rest
