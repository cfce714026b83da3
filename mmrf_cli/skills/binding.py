"""Binding a subtask chain to geometry: params, targets, motions and end states, in order.

Shared by the TAMP Solver (binding a fresh skeleton) and the Subtask Planner (Algorithm 2:
re-verifying the actual plan every cycle). Each subtask starts where the one before ends. Params
come from the subtask's prior version first (kept while they work) and from the samplers after;
a holding episode (move_free b, pick b, move_hold b s, place b s) shares one grasp, and a
move_hold b s right before place b s shares its placement, so a resampled param restarts the
chain at its first user. Blocks found in the way are reported only once no sample avoids them;
when one of them was put down earlier in the chain, it is put elsewhere first.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from mmrf_cli.core.geometry import gripper_yaw
from mmrf_cli.core.subtask import Grasp, PlanState, Subtask, SubtaskParams
from mmrf_cli.errors import MmrfError
from mmrf_cli.skills.param_groups import ParamKey, param_groups
from mmrf_cli.skills.registry import skill_of
from mmrf_cli.skills.samplers import grasps, placements
from mmrf_cli.skills.skill_result import SkillStatus, Target
from mmrf_cli.skills.skill_set import Skills
from mmrf_cli.skills.verdict_reuse import moved_start, pose_tolerance, standing
from mmrf_cli.skills.work import Work

if TYPE_CHECKING:
    from mmrf_cli.scenario import Scenario

#: Subtask plannings of one chain at most before it is given up, beyond one per subtask (a
#: chain of 64 subtasks gets 124).
MAX_BINDINGS = 60
#: A block reaches this far over another's edge at least to stand on it [m].
STANDS_OVER = 0.002

#: Called with (index, subtask with its params, start state, target) once a target is known.
TargetHook = Callable[[int, Subtask, PlanState, Target], None]


@dataclass(frozen=True, eq=False)
class Binding:
    """A chain bound to geometry.

    Attributes:
        plan: the subtasks with params, end states and (when motions were planned) motions.
        targets: each subtask's target, as f_target gave it.
        reused_params: params kept from the priors.
        reused_motions: motions kept from the priors.
        kept: for each subtask, whether its prior's verdict was kept whole (same params,
            start within tolerance: no geometry computed; its target is then None).
        progress: the planning world's total work (its meter's) when each subtask was bound.
    """

    plan: tuple[Subtask, ...]
    targets: tuple[Target | None, ...]
    reused_params: int = 0
    reused_motions: int = 0
    kept: tuple[bool, ...] = ()
    progress: tuple[Work, ...] = ()


@dataclass(frozen=True, eq=False)
class BindFailure:
    """Why a chain could not be bound.

    Attributes:
        index: the first subtask that failed (0-based).
        reason: what went wrong there.
        obstructing: blocks found in the way of every sample tried.
        surface: what they are in the way of (a block, region or ``table``).
        status: the failing subtask's last skill status.
        prefix: the subtasks before it, bound (params, motions when planned, end states).
    """

    index: int
    reason: str
    obstructing: tuple[str, ...] = ()
    surface: str = ""
    status: SkillStatus = SkillStatus.NO_TARGET
    prefix: tuple[Subtask, ...] = ()


class Binder:
    """Binds chains of subtasks in one planning world.

    Args:
        scenario: the scene's geometry.
        skills: f_target and pi_n in the planning world.
        rng: draws the samples.
    """

    def __init__(self, scenario: Scenario, skills: Skills, rng: np.random.Generator) -> None:
        self.scenario = scenario
        self.skills = skills
        self.rng = rng
        self.same_pose = pose_tolerance(scenario)

    def bind(
        self,
        chain: Sequence[Subtask],
        start: PlanState,
        priors: Sequence[Subtask | None],
        deadline: float,
        *,
        motions: bool = True,
        on_target: TargetHook | None = None,
    ) -> Binding | BindFailure:
        """Binds ``chain`` from ``start``.

        Args:
            chain: the subtasks, in order.
            start: chi_start of the first.
            priors: for each subtask, its previous version (params and motion to keep), or None.
            deadline: ``time.perf_counter()`` value to give up at.
            motions: plan the motions too; False gives targets and end states only (the
                motions may then be planned apart, e.g. in parallel).
            on_target: with ``motions=False``, called as ``on_target(i, subtask, start,
                target)`` the moment subtask i's target is known (params bound), so that its
                motion can be started at once; i comes again if a resampled param restarts
                the chain before it.

        Returns:
            The binding, or the first subtask that could not be bound and why.
        """
        if len(priors) != len(chain):
            raise MmrfError(f"{len(priors)} priors for {len(chain)} subtasks")
        out: list[Subtask] = []
        bound = self._bind(chain, start, priors, deadline, motions, out, on_target)
        if isinstance(bound, BindFailure):
            return replace(bound, prefix=tuple(out[: bound.index]))
        return bound

    def _bind(
        self,
        chain: Sequence[Subtask],
        start: PlanState,
        priors: Sequence[Subtask | None],
        deadline: float,
        motions: bool,
        out: list[Subtask],
        on_target: TargetHook | None,
    ) -> Binding | BindFailure:
        groups = param_groups(chain)
        values: dict[ParamKey, object] = {}
        samplers: dict[ParamKey, Iterator[object]] = {}
        in_way: dict[ParamKey, set[str]] = {}
        reused_params = 0
        states = [start]
        targets: list[Target | None] = []
        reused: list[bool] = []
        kept: list[bool] = []
        progress: list[Work] = []
        i, bindings = 0, 0
        while i < len(chain):
            if time.perf_counter() > deadline:
                return BindFailure(i, "out of time while binding")
            bindings += 1
            if bindings > MAX_BINDINGS + len(chain):
                return BindFailure(i, "no params found that make it feasible")
            st, state, prior = chain[i], states[i], priors[i]
            gkey, pkey = groups[i]
            for key, kind in ((gkey, "grasp"), (pkey, "placement")):
                if key is None or key in values:
                    continue
                prior_value = getattr(prior.params, kind) if prior is not None else None
                grasp = values.get(gkey) if gkey is not None else None
                samplers[key] = self._sampler(kind, st, state, prior_value, grasp)
                values[key] = next(samplers[key], None)
                if prior_value is not None and values[key] is prior_value:
                    reused_params += 1
                if values[key] is None:
                    return BindFailure(i, f"no {kind} for {st}", *self._in_way(st, state, kind))
            params = SubtaskParams(
                grasp=values[gkey] if gkey else None,  # type: ignore[arg-type]
                placement=values[pkey] if pkey else None,  # type: ignore[arg-type]
            )
            st = replace(st, params=params)
            deciding = time.perf_counter()
            moved = standing(self.scenario, self.same_pose, prior, params, state)
            if moved is not None:
                assert prior is not None and prior.end is not None
                motion, end = moved_start(prior, state)
                # Deciding that the verdict stands is the work a kept verdict costs.
                self.skills.meter.add("kept", time.perf_counter() - deciding)
                if moved:  # the subtask leaves them where they are now
                    end = replace(end, poses={**end.poses, **{n: state.poses[n] for n in moved}})
                out[i:] = [replace(st, motion=motion, end=end, start=prior.start)]
                targets[i:] = [None]
                reused[i:] = [prior.motion is not None]
                kept[i:] = [True]
                progress[i:] = [self.skills.meter.total]
                states[i + 1 :] = [end]
                i += 1
                continue
            target = self.skills.target(st, state)
            if not isinstance(target, Target):
                result = target
            elif motions:
                result = self.skills.motion(st, state, target, prior.motion if prior else None)
            else:
                result = None
                if on_target is not None:
                    on_target(i, st, state, target)
            if result is None or result:
                assert isinstance(target, Target)
                motion = result.motion if result is not None else None
                out[i:] = [replace(st, motion=motion, end=target.end, start=state)]
                targets[i:] = [target]
                reused[i:] = [bool(result is not None and result.reused)]
                kept[i:] = [False]
                progress[i:] = [self.skills.meter.total]
                states[i + 1 :] = [target.end]
                i += 1
                continue
            key = pkey if pkey is not None else gkey
            if result.status is SkillStatus.OBSTRUCTED and key is not None:
                in_way.setdefault(key, set()).update(result.obstructing)
                covered = self._covered(st, state, result.obstructing)
                if covered:
                    # Every grasp is top-down and a block surface one block wide: no other
                    # sample gets past a block standing on top.
                    top, below = covered
                    reason = f"{st}: {top} stands on {below}, in the way of every sample"
                    return BindFailure(i, reason, (top,), below, result.status)
            if key is not None:
                values[key] = next(samplers[key], None)
            if key is None or values[key] is None:
                surface = st.args[-1] if skill_of(st).holding else st.args[0]
                found = in_way.get(key, set()) if key is not None else set()
                moved = _placed_before(chain, groups, i, found, values, samplers)
                if moved is not None and key is not None:
                    # A block this chain put down is in the way of every sample: put it
                    # elsewhere, and sample this subtask afresh after it.
                    del values[key]
                    i = min(j for j, g in enumerate(groups) if moved in g)
                    continue
                blocks = tuple(sorted(found - {surface, st.args[0]}))
                reason = result.reason
                if blocks:  # what stood in the way says more than the last sample's failure
                    reason = f"{st}: {', '.join(blocks)} in the way of every sample tried"
                return BindFailure(i, reason, blocks, surface if blocks else "", result.status)
            i = min(j for j, g in enumerate(groups) if key in g)
        return Binding(
            tuple(out),
            tuple(targets),
            reused_params,
            sum(reused[: len(out)]),
            tuple(kept),
            tuple(progress),
        )

    def _sampler(
        self, kind: str, st: Subtask, state: PlanState, prior: object, grasp: object = None
    ) -> Iterator[object]:
        """The sampler of a grasp or a placement of ``st``; a placement's knows the grasp that
        carries the block there (``grasp``, else the one holding it now), for the hand."""
        block = st.args[0]
        if kind == "grasp":
            if state.held is not None and state.held.block == block:
                fresh: Iterator[object] = iter([state.held])
            else:
                q = np.asarray(state.q, dtype=float)
                yaw = gripper_yaw(self.skills.world.kinematics.fk(q)[1])
                fresh = grasps(block, state.poses[block], yaw, self.rng)
        else:
            if grasp is None and state.held is not None and state.held.block == block:
                grasp = state.held
            fresh = placements(
                self.scenario,
                block,
                st.args[1],
                state.poses,
                self.rng,
                obstacles=state.obstacles,
                grasp=grasp if isinstance(grasp, Grasp) else None,
            )
        if prior is None:
            return fresh
        return _chain_first(prior, fresh)

    def _covered(
        self, st: Subtask, state: PlanState, obstructing: tuple[str, ...]
    ) -> tuple[str, str] | None:
        """(top, below) when something is in the way and a block stands on the block ``st``
        grasps (a pick) or on the block it places on (a place), else None; ``top`` is the
        lowest such block."""
        skill = skill_of(st)
        if skill.grasps:
            below = st.args[0]
        elif skill.releases and st.args[-1] in state.poses:
            below = st.args[-1]
        else:
            return None
        under = state.poses[below][0]
        above = [
            top
            for top in (state.poses if obstructing else ())
            if top not in st.args
            and _stands_on(self.scenario, state.poses[top][0], under, top, below)
        ]
        # The lowest is the one standing on it; those above it go with it or after it.
        return (min(above, key=lambda b: state.poses[b][0][2]), below) if above else None

    def _in_way(self, st: Subtask, state: PlanState, kind: str) -> tuple[tuple[str, ...], str]:
        """Blocks standing on a placement's surface when no placement fits there."""
        if kind != "placement":
            return (), ""
        surface = st.args[1]
        if surface in state.poses:
            below = state.poses[surface][0]
            on_it = tuple(
                n
                for n, (p, _) in state.poses.items()
                if n not in (surface, st.args[0])
                and _stands_on(self.scenario, p, below, n, surface)
            )
            return on_it, surface
        try:
            region = self.scenario.region(surface)
        except MmrfError:
            return (), surface
        inside = tuple(
            n
            for n, (p, _) in state.poses.items()
            if n != st.args[0] and region.contains(p[0], p[1])
        )
        return inside, surface


def _placed_before(
    chain: Sequence[Subtask],
    groups: list[tuple[ParamKey | None, ParamKey | None]],
    i: int,
    in_way: set[str],
    values: dict[ParamKey, object],
    samplers: dict[ParamKey, Iterator[object]],
) -> ParamKey | None:
    """The placement key of a subtask before ``i`` that put down one of the blocks ``in_way``,
    moved on to its next sample; None when there is none or its samples are used up."""
    for j in range(i - 1, -1, -1):
        st, pkey = chain[j], groups[j][1]
        if pkey is None or st.args[0] not in in_way or not skill_of(st).releases:
            continue
        sampler = samplers.get(pkey)
        nxt = next(sampler, None) if sampler is not None else None
        if nxt is not None:
            values[pkey] = nxt
            return pkey
    return None


def _chain_first(first: object, rest: Iterator[object]) -> Iterator[object]:
    yield first
    yield from rest


def _stands_on(
    scenario: Scenario, p: tuple[float, ...], q: tuple[float, ...], top: str, bottom: str
) -> bool:
    reach = (scenario.block(top).size + scenario.block(bottom).size) / 2
    # Over it by more than a touch, and above by more than half a block: a block touching it
    # from the side, or standing on its neighbour, is not on it.
    over = reach - STANDS_OVER
    return abs(p[0] - q[0]) < over and abs(p[1] - q[1]) < over and p[2] - q[2] > reach / 2
