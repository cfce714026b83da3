"""Binding a subtask chain to geometry: params, targets, motions and end states, in order.

Shared by the TAMP Solver (binding a fresh skeleton) and the Subtask Planner (Algorithm 2:
re-verifying the actual plan every cycle). Each subtask starts where the one before ends. Params
come from the subtask's prior version first (kept while they work) and from the samplers after;
a holding episode (move_free b, pick b, move_hold b s, place b s) shares one grasp, and a
move_hold b s right before place b s shares its placement, so a resampled param restarts the
chain at its first user. Blocks found in the way are reported only once no sample avoids them;
when one of them was put down earlier in the chain, it is put elsewhere first. When a subtask's
samples are used up, binding goes back over the earlier choices that constrain it (a region
packed, another grasp, an earlier placement into the same surface: :mod:`.draws`), up to
``backtracks`` times per chain.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from mmrf_cli.core.geometry import gripper_yaw
from mmrf_cli.core.subtask import Grasp, PlanState, Subtask, SubtaskParams
from mmrf_cli.errors import MmrfError
from mmrf_cli.skills.bound import BindFailure, Binding, BoundStep
from mmrf_cli.skills.clearance import fingers_blocked
from mmrf_cli.skills.draws import (
    Draws,
    chain_first,
    fewest_in_way,
    first_user,
    growth_before_pick,
    placed_before,
    put_down_here,
    revisit,
)
from mmrf_cli.skills.param_groups import ParamKey, param_groups
from mmrf_cli.skills.registry import skill_of
from mmrf_cli.skills.samplers import grasps, placements
from mmrf_cli.skills.skill_result import SkillResult, SkillStatus, Target
from mmrf_cli.skills.skill_set import Skills
from mmrf_cli.skills.standing_on import on_surface, on_top
from mmrf_cli.skills.surfaces import TABLE
from mmrf_cli.skills.verdict_reuse import moved_start, pose_tolerance, standing

if TYPE_CHECKING:
    from mmrf_cli.scenario import Scenario

#: Subtask plannings of one chain at most before it is given up, beyond one per subtask (a
#: chain of 64 subtasks gets 124), and again after each step back to an earlier choice.
MAX_BINDINGS = 60
#: Steps back to an earlier choice of one chain at most (:mod:`mmrf_cli.skills.draws`): the
#: planning budget bounds the search too.
MAX_BACKTRACKS = 24

#: Called with (index, subtask with its params, start state, target) once a target is known.
TargetHook = Callable[[int, Subtask, PlanState, Target], None]


class Binder:
    """Binds chains of subtasks in one planning world.

    Args:
        scenario: the scene's geometry.
        skills: f_target and pi_n in the planning world.
        rng: draws the samples.
        backtracks: steps back to an earlier choice per chain at most, once a subtask's own
            samples are used up (0: a chain fails at its first subtask without a sample, as
            the Subtask Planner wants it, whose failures go up to the TAMP Solver).
    """

    def __init__(
        self,
        scenario: Scenario,
        skills: Skills,
        rng: np.random.Generator,
        backtracks: int = MAX_BACKTRACKS,
    ) -> None:
        if backtracks < 0:
            raise MmrfError(f"backtracks must be >= 0, got {backtracks!r}")
        self.scenario = scenario
        self.skills = skills
        self.rng = rng
        self.backtracks = backtracks
        self.same_pose = pose_tolerance(scenario)
        self.regions = frozenset(r.name for r in scenario.regions)
        self.open_surfaces = self.regions | {TABLE}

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
        steps: list[BoundStep] = []
        draws = Draws()
        bound = self._bind(chain, start, priors, deadline, motions, steps, on_target, draws)
        if isinstance(bound, BindFailure):
            return replace(
                bound,
                prefix=tuple(s.subtask for s in steps[: bound.index]),
                bindings=draws.bindings,
                backtracks=draws.backtracks,
            )
        return bound

    def _bind(
        self,
        chain: Sequence[Subtask],
        start: PlanState,
        priors: Sequence[Subtask | None],
        deadline: float,
        motions: bool,
        steps: list[BoundStep],
        on_target: TargetHook | None,
        draws: Draws,
    ) -> Binding | BindFailure:
        """Binds ``chain`` into ``steps``, which hold the bound prefix when it fails; ``draws``
        keeps the params drawn and the counts."""
        groups = param_groups(chain)
        i = 0
        while i < len(chain):  # steps holds subtasks 0 to i - 1, bound
            if time.perf_counter() > deadline:
                return BindFailure(i, "out of time while binding")
            draws.bindings += 1
            if draws.bindings > (MAX_BINDINGS + len(chain)) * (1 + draws.backtracks):
                return BindFailure(i, "no params found that make it feasible")
            state = steps[-1].end if steps else start
            params = self._params(chain, i, state, priors[i], groups[i], draws)
            if isinstance(params, BindFailure):  # a sampler with nothing at all (a full region)
                back = None
                ours = put_down_here(chain, i, params.obstructing)
                if ours and draws.backtracks < self.backtracks:
                    back = revisit(chain, groups, i, self.regions, draws)
                if back is None:
                    return params
                i = back
                del steps[i:]
                continue
            st = replace(chain[i], params=params)
            step = self._step(i, st, state, priors[i], motions, on_target)
            if isinstance(step, BoundStep):
                steps.append(step)
                i += 1
                continue
            again = self._again(chain, groups, i, st, state, step, draws)
            if isinstance(again, BindFailure):
                return again
            i = again
            del steps[i:]
        return Binding.of(steps, draws.reused)

    def _params(
        self,
        chain: Sequence[Subtask],
        i: int,
        state: PlanState,
        prior: Subtask | None,
        keys: tuple[ParamKey | None, ParamKey | None],
        draws: Draws,
    ) -> SubtaskParams | BindFailure:
        """The params of subtask ``i`` of ``chain`` (its grasp and placement keys ``keys``):
        those drawn for its groups, a missing one drawn now (its prior's value first); the
        failure when a sampler has none."""
        st = chain[i]
        gkey, pkey = keys
        for key, kind in ((gkey, "grasp"), (pkey, "placement")):
            if key is None or key in draws.values:
                continue
            prior_value = getattr(prior.params, kind) if prior is not None else None
            grasp = draws.values.get(gkey) if gkey is not None else None
            held = state.held.block if state.held is not None else None
            grows = growth_before_pick(chain, i, st.args[0]) if kind == "placement" else {}
            stacks = [(*state.poses[s][0][:2], n) for s, n in grows.items()
                      if s in state.poses and s not in (st.args[0], held)]
            draws.samplers[key] = self._sampler(
                kind, st, state, prior_value, grasp, draws.packed, stacks
            )
            draws.values[key] = next(draws.samplers[key], None)
            if prior_value is not None and draws.values[key] is prior_value:
                draws.reused += 1
            if draws.values[key] is None:
                return BindFailure(
                    i, f"no {kind} for {st}", *on_surface(self.scenario, st, state, kind)
                )
        return SubtaskParams(
            grasp=draws.values[gkey] if gkey else None,  # type: ignore[arg-type]
            placement=draws.values[pkey] if pkey else None,  # type: ignore[arg-type]
        )

    def _step(
        self,
        i: int,
        st: Subtask,
        state: PlanState,
        prior: Subtask | None,
        motions: bool,
        on_target: TargetHook | None,
    ) -> BoundStep | SkillResult:
        """Binds ``st`` (subtask ``i``, params bound) from ``state``: its prior's verdict when
        it stands, else its target and, with ``motions``, its motion; the failed skill result
        when it does not bind."""
        deciding = time.perf_counter()
        moved = standing(self.scenario, self.same_pose, prior, st.params, state)
        if moved is not None:
            assert prior is not None and prior.end is not None
            motion, end = moved_start(prior, state)
            # Deciding that the verdict stands is the work a kept verdict costs.
            self.skills.meter.add("kept", time.perf_counter() - deciding)
            if moved:  # the subtask leaves them where they are now
                end = replace(end, poses={**end.poses, **{n: state.poses[n] for n in moved}})
            if end.obstacles is not state.obstacles:  # the rest of the chain sees them now
                end = replace(end, obstacles=state.obstacles)
            st = replace(st, motion=motion, end=end, start=prior.start)
            return BoundStep(st, None, prior.motion is not None, True, self.skills.meter.total)
        target = self.skills.target(st, state)
        if not isinstance(target, Target):
            return target
        result = None
        if motions:
            result = self.skills.motion(st, state, target, prior.motion if prior else None)
            if not result:
                return result
        elif on_target is not None:
            on_target(i, st, state, target)
        motion = result.motion if result is not None else None
        reused = bool(result is not None and result.reused)
        st = replace(st, motion=motion, end=target.end, start=state)
        return BoundStep(st, target, reused, False, self.skills.meter.total)

    def _again(
        self,
        chain: Sequence[Subtask],
        groups: list[tuple[ParamKey | None, ParamKey | None]],
        i: int,
        st: Subtask,
        state: PlanState,
        result: SkillResult,
        draws: Draws,
    ) -> int | BindFailure:
        """Where binding goes on after ``st`` (subtask ``i``) failed with ``result``: the
        first user of its param, resampled, or of the placement of a block put down earlier
        and in the way, resampled; the failure when neither has a sample left."""
        gkey, pkey = groups[i]
        key = pkey if pkey is not None else gkey
        if result.status is SkillStatus.OBSTRUCTED and key is not None:
            draws.in_way.setdefault(key, set()).update(result.obstructing)
            draws.in_way_of.setdefault(key, []).append(frozenset(result.obstructing))
            covered = on_top(self.scenario, st, state, result.obstructing)
            if covered:
                # Every grasp is top-down and a block surface one block wide: no other
                # sample gets past a block standing on top.
                top, below = covered
                reason = f"{st}: {top} stands on {below}, in the way of every sample"
                return BindFailure(i, reason, (top,), below, result.status)
        if key is not None:
            draws.values[key] = next(draws.samplers[key], None)
        if key is None or draws.values[key] is None:
            surface = st.args[-1] if skill_of(st).holding else st.args[0]
            found = draws.in_way.get(key, set()) if key is not None else set()
            moved = placed_before(chain, groups, i, found, draws, self.open_surfaces)
            if moved is None and found and not skill_of(st).holding:
                # every grasp of a block this chain put down is blocked: put it elsewhere
                moved = placed_before(chain, groups, i, {st.args[0]}, draws, self.open_surfaces)
            if moved is not None and key is not None:
                # A block this chain put down is in the way of every sample: put it
                # elsewhere, and sample this subtask afresh after it.
                del draws.values[key]
                return first_user(groups, moved)
            blocks = tuple(sorted(found - {surface, st.args[0]}))
            if put_down_here(chain, i, blocks) and draws.backtracks < self.backtracks:
                # nothing in the way but what this chain put down: its earlier choices were
                back = revisit(chain, groups, i, self.regions, draws)
                if back is not None:
                    return back
            reason = result.reason
            if blocks:  # what stood in the way says more than the last sample's failure
                reason = f"{st}: {', '.join(blocks)} in the way of every sample tried"
            clear = fewest_in_way(draws.in_way_of.get(key, []), {surface, st.args[0]}, chain)
            return BindFailure(i, reason, clear, surface if clear else "", result.status)
        return first_user(groups, key)

    def _sampler(
        self,
        kind: str,
        st: Subtask,
        state: PlanState,
        prior: object,
        grasp: object = None,
        packed: frozenset[str] | set[str] = frozenset(),
        stacks_to_come: Sequence[tuple[float, float, int]] = (),
    ) -> Iterator[object]:
        """The sampler of a grasp or a placement of ``st``; a placement's knows the grasp that
        carries the block there (``grasp``, else the one holding it now), for the hand,
        draws from the packed cells of a region in ``packed``, and keeps a block set down on
        the table away from ``stacks_to_come`` ((x, y) [m] of blocks later built on, and how
        many blocks each gets on top)."""
        block = st.args[0]
        if kind == "grasp":
            if state.held is not None and state.held.block == block:
                fresh: Iterator[object] = iter([state.held])
            else:
                q = np.asarray(state.q, dtype=float)
                yaw = gripper_yaw(self.skills.world.kinematics.fk(q)[1])
                fresh = grasps(
                    block, state.poses[block], yaw, self.rng,
                    blocked=lambda axis: fingers_blocked(
                        self.scenario, block, state.poses, state.obstacles, axis),
                )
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
                packed=st.args[1] in packed,
                avoid=stacks_to_come,
            )
        if prior is None:
            return fresh
        return chain_first(prior, fresh)
