"""TAMP Solver (paper, Section III-A): (state, goal, previous plan) -> nominal plan P_n.

A stream-based solver in the spirit of PDDLStream, on Fast Downward and OMPL:

1. Symbolic search (Fast Downward) from the current logic state plus the solver's own facts
   (``clear``, ``obstructs``) gives a skeleton of ground actions, turned into subtasks with
   their L_P and L_E.
2. Binding samples each subtask's object-centric params (grasps, relative placements) and
   plans its target, motion and end state in order, each start the end of the one before
   (the same f_target and pi_n the Subtask Planner uses). A failed sample is resampled; a
   subtask whose geometry finds another block in the way feeds back into the search: the fact
   ``obstructs x s`` is added and the next search plans to move x first.
3. The plan is checked independently (:mod:`mmrf_cli.plan_check`) before it is returned.

Given the previous plan, the solver first reuses its skeleton when it still reaches the goal
from the current logic state (no search at all), and its params and still-valid motions
(Garrett et al. 2020), so replanning after a slight displacement is much cheaper than cold.
"""

from __future__ import annotations

import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, replace
from enum import Enum
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from mmrf_cli import symbolic
from mmrf_cli.errors import MmrfError, PddlError
from mmrf_cli.kinematics import gripper_yaw
from mmrf_cli.motion import MotionPlanner
from mmrf_cli.plan_check import PlanCheck, check_plan
from mmrf_cli.planning_world import Grasp, PlanningWorld
from mmrf_cli.problem import make_problem
from mmrf_cli.samplers import grasps, placements
from mmrf_cli.scenario import Fact
from mmrf_cli.skills import Skills, SkillStatus
from mmrf_cli.subtask import PlanState, Subtask, SubtaskParams, SubtaskType
from mmrf_cli.subtask_logic import apply_symbolic, subtasks_of

if TYPE_CHECKING:
    from mmrf_cli.pddl.model import Domain
    from mmrf_cli.scenario import Scenario
    from mmrf_cli.state import NumericState

#: Searches of one solve at most (each adds what the geometry found in the way).
MAX_SEARCHES = 8
#: Bindings of one skeleton at most before it is given up.
MAX_BINDINGS = 60


class TampStatus(str, Enum):
    """Outcome of a TAMP solve."""

    SOLVED = "solved"
    UNREACHABLE = "unreachable"  # no symbolic plan reaches the goal
    INFEASIBLE = "infeasible"  # plans exist symbolically but none could be bound geometrically
    TIMEOUT = "timeout"
    ERROR = "error"  # the symbolic planner failed (Fast Downward's reason in ``reason``)


@dataclass(frozen=True, eq=False)
class TampResult:
    """What a TAMP solve returned.

    Attributes:
        status: the outcome.
        plan: the nominal plan P_n, every subtask with params, motion and end state (SOLVED).
        reason: for a failure, why, naming the subtask and the level.
        time: wall time of the solve [s].
        search_time: of it, time in symbolic search [s].
        searches: symbolic searches run (0 when the previous skeleton was reused).
        solver_facts: the facts the geometry added (``obstructs x s``).
        reused_params: subtasks whose params came from the previous plan.
        reused_motions: subtasks whose motion came from the previous plan.
        check: the independent check of the returned plan.
    """

    status: TampStatus
    plan: tuple[Subtask, ...] = ()
    reason: str = ""
    time: float = 0.0
    search_time: float = 0.0
    searches: int = 0
    solver_facts: frozenset[Fact] = frozenset()
    reused_params: int = 0
    reused_motions: int = 0
    check: PlanCheck | None = None

    @property
    def solved(self) -> bool:
        """Whether a plan was found."""
        return self.status is TampStatus.SOLVED


@dataclass(frozen=True, eq=False)
class _Failure:
    index: int
    reason: str
    obstructing: tuple[str, ...] = ()
    surface: str = ""


class TampSolver:
    """Plans nominal subtask plans for one scenario.

    Args:
        scenario: the scene and its domain.
        world: the planning world to check geometry in.
        search: Fast Downward configuration (a key of :data:`mmrf_cli.symbolic.SEARCHES`).
        planner: OMPL planner for the motions.
        seed: seed of every sampler.
        motion_budget: time budget of one motion [s].
    """

    def __init__(
        self,
        scenario: Scenario,
        world: PlanningWorld,
        *,
        search: str = "optimal",
        planner: str = "rrtconnect",
        seed: int = 0,
        motion_budget: float = 1.0,
    ) -> None:
        if search not in symbolic.SEARCHES:
            from mmrf_cli.errors import UnknownNameError

            raise UnknownNameError("search configuration", search, symbolic.SEARCHES)
        self.scenario = scenario
        self.world = world
        self.search = search
        self.seed = seed
        self.domain_text, self.domain = _read_domain(scenario.domain)
        self.motion = MotionPlanner(world, seed=seed)
        self.skills = Skills(scenario, world, self.motion, planner=planner, budget=motion_budget)
        self._rng = np.random.default_rng(seed)

    def solve(
        self,
        start: PlanState,
        logic: frozenset[Fact],
        goal: Sequence[Fact] | None = None,
        previous: Sequence[Subtask] = (),
        *,
        budget: float = 20.0,
    ) -> TampResult:
        """Plans from ``start`` to ``goal``.

        Args:
            start: the numeric state chi_curr as planning sees it.
            logic: the logic state L_curr (State Evaluator facts).
            goal: the goal facts (default: the scenario's).
            previous: the previous plan's remaining subtasks, to reuse.
            budget: wall-clock limit [s].

        Returns:
            The result; failures are statuses with a reason, not exceptions.
        """
        if not budget > 0:
            raise MmrfError(f"budget must be > 0 s, got {budget!r}")
        missing = set(self.scenario.start_positions()) - set(start.poses)
        if missing:
            raise MmrfError(f"start state lacks the pose of {', '.join(sorted(missing))}")
        return self._solve(start, logic, tuple(goal or self.scenario.goal), tuple(previous), budget)

    # -- the loop --------------------------------------------------------------------------

    def _solve(
        self,
        start: PlanState,
        logic: frozenset[Fact],
        goal: tuple[Fact, ...],
        previous: tuple[Subtask, ...],
        budget: float,
    ) -> TampResult:
        t0 = time.perf_counter()
        solver_facts: set[Fact] = set()
        search_time, searches = 0.0, 0
        skeleton = self._reusable_skeleton(logic, goal, previous)
        last = "no plan"
        while True:
            left = budget - (time.perf_counter() - t0)
            if left <= 0:
                return TampResult(
                    TampStatus.TIMEOUT,
                    reason=f"no plan within {budget:g} s: {last}",
                    time=time.perf_counter() - t0,
                    search_time=search_time,
                    searches=searches,
                    solver_facts=frozenset(solver_facts),
                )
            if skeleton is None:
                if searches >= MAX_SEARCHES:
                    return self._fail(
                        TampStatus.INFEASIBLE, last, t0, search_time, searches, solver_facts
                    )
                problem = make_problem(
                    self.domain,
                    [b.name for b in self.scenario.blocks],
                    [r.name for r in self.scenario.regions],
                    logic,
                    goal,
                    frozenset(solver_facts),
                )
                found = symbolic.solve(
                    self.domain_text, problem.to_pddl(), search=self.search, timeout=max(left, 0.5)
                )
                search_time += found.time
                searches += 1
                if not found.solved:
                    status = {
                        symbolic.SearchStatus.UNSOLVABLE: TampStatus.UNREACHABLE,
                        symbolic.SearchStatus.TIMEOUT: TampStatus.TIMEOUT,
                    }.get(found.status, TampStatus.ERROR)
                    why = found.reason
                    if solver_facts:
                        why += " (given " + ", ".join(sorted(map(str, solver_facts))) + ")"
                    return self._fail(
                        status, f"symbolic level: {why}", t0, search_time, searches, solver_facts
                    )
                skeleton = subtasks_of(self.domain, found.plan)
            bound = self._bind(skeleton, start, previous, t0 + budget)
            if isinstance(bound, _Failure):
                st = skeleton[bound.index] if bound.index < len(skeleton) else None
                last = (
                    f"subtask {bound.index + 1} ({st}) infeasible at motion level: {bound.reason}"
                )
                new = {Fact("obstructs", (x, bound.surface)) for x in bound.obstructing}
                if not new or new <= solver_facts:
                    return self._fail(
                        TampStatus.INFEASIBLE, last, t0, search_time, searches, solver_facts
                    )
                solver_facts |= new
                skeleton = None
                continue
            plan, reused_params, reused_motions = bound
            check = check_plan(self.domain, plan, logic, goal, world=self.world, start=start)
            if not check.ok:
                return self._fail(
                    TampStatus.ERROR,
                    "the plan failed its independent check: " + "; ".join(check.problems),
                    t0,
                    search_time,
                    searches,
                    solver_facts,
                )
            return TampResult(
                TampStatus.SOLVED,
                plan,
                "",
                time.perf_counter() - t0,
                search_time,
                searches,
                frozenset(solver_facts),
                reused_params,
                reused_motions,
                check,
            )

    def _fail(
        self,
        status: TampStatus,
        reason: str,
        t0: float,
        search_time: float,
        searches: int,
        solver_facts: set[Fact],
    ) -> TampResult:
        return TampResult(
            status,
            (),
            reason,
            time.perf_counter() - t0,
            search_time,
            searches,
            frozenset(solver_facts),
        )

    def _reusable_skeleton(
        self, logic: frozenset[Fact], goal: tuple[Fact, ...], previous: tuple[Subtask, ...]
    ) -> tuple[Subtask, ...] | None:
        """The previous subtasks when they still reach the goal from ``logic``, else None."""
        if not previous:
            return None
        facts = _with_solver_facts(logic, self.scenario)
        for st in previous:
            if not st.pre <= facts:
                return None
            facts = apply_symbolic(self.domain, facts, _ground(st))
        if all(g in facts for g in goal):
            return tuple(replace(st, motion=None, end=None) for st in previous)
        return None

    # -- binding ---------------------------------------------------------------------------

    def _bind(
        self,
        skeleton: tuple[Subtask, ...],
        start: PlanState,
        previous: tuple[Subtask, ...],
        deadline: float,
    ) -> tuple[tuple[Subtask, ...], int, int] | _Failure:
        groups = _param_groups(skeleton)
        old = {(st.type, st.args): st for st in previous}
        values: dict[tuple[str, int], object] = {}
        samplers: dict[tuple[str, int], Iterator[object]] = {}
        reused_params = 0
        states = [start]
        out: list[Subtask] = []
        reused: list[bool] = []
        in_way: dict[tuple[str, int], set[str]] = {}
        i, bindings = 0, 0
        while i < len(skeleton):
            if time.perf_counter() > deadline:
                return _Failure(i, "out of time while binding")
            bindings += 1
            if bindings > MAX_BINDINGS:
                return _Failure(i, "no params found that make it feasible")
            st, state = skeleton[i], states[i]
            gkey, pkey = groups[i]
            for key, kind in ((gkey, "grasp"), (pkey, "placement")):
                if key is None or key in values:
                    continue
                prior = old.get((st.type, st.args))
                prior_value = getattr(prior.params, kind) if prior else None
                samplers[key] = self._sampler(kind, st, state, prior_value)
                values[key] = next(samplers[key], None)
                if prior_value is not None and values[key] is prior_value:
                    reused_params += 1
                if values[key] is None:
                    return _Failure(i, f"no {kind} for {st}", *self._in_way(st, state, kind))
            params = SubtaskParams(
                grasp=values[gkey] if gkey else None,  # type: ignore[arg-type]
                placement=values[pkey] if pkey else None,  # type: ignore[arg-type]
            )
            st = replace(st, params=params)
            prior = old.get((st.type, st.args))
            result = self.skills.plan(st, state, prior.motion if prior else None)
            if result.ok:
                out[i:] = [replace(st, motion=result.motion, end=result.end)]
                reused[i:] = [result.reused]
                states[i + 1 :] = [result.end]  # type: ignore[list-item]
                i += 1
                continue
            # Resample the param this subtask depends on most, and replan from its first user;
            # blocks found in the way are told to the search only once no sample avoids them.
            key = pkey if pkey is not None else gkey
            if result.status is SkillStatus.OBSTRUCTED and key is not None:
                in_way.setdefault(key, set()).update(result.obstructing)
            if key is not None:
                values[key] = next(samplers[key], None)
            if key is None or values[key] is None:
                blocks = tuple(sorted(in_way.get(key, ()))) if key is not None else ()
                if not blocks:
                    return _Failure(i, result.reason)
                surface = (
                    st.args[-1]
                    if st.type in (SubtaskType.MOVE_HOLD, SubtaskType.PLACE)
                    else st.args[0]
                )
                return _Failure(i, result.reason, blocks, surface)
            i = min(j for j, g in enumerate(groups) if key in g)
        return tuple(out), reused_params, sum(reused[: len(out)])

    def _sampler(self, kind: str, st: Subtask, state: PlanState, prior: object) -> Iterator[object]:
        block = st.args[0]
        if kind == "grasp":
            if state.held is not None and state.held.block == block:
                fresh: Iterator[object] = iter([state.held])
            else:
                q = np.asarray(state.q, dtype=float)
                yaw = gripper_yaw(self.world.kinematics.fk(q)[1])
                fresh = grasps(block, state.poses[block], yaw, self._rng)
        else:
            fresh = placements(self.scenario, block, st.args[1], state.poses, self._rng)
        if prior is None:
            return fresh
        return _chain_first(prior, fresh)

    def _in_way(self, st: Subtask, state: PlanState, kind: str) -> tuple[tuple[str, ...], str]:
        """Blocks standing on a placement's surface when no placement fits there."""
        if kind != "placement":
            return (), ""
        surface = st.args[1]
        if surface in state.poses:
            return tuple(
                n
                for n, (p, _) in state.poses.items()
                if n not in (surface, st.args[0])
                and _stands_on(self.scenario, p, state.poses[surface][0], n, surface)
            ), surface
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


def start_state(numeric: NumericState, logic: frozenset[Fact]) -> PlanState:
    """chi_curr for planning: measured poses and joints, the held block's grasp as measured."""
    poses = {
        name: (tuple(map(float, numeric.positions[i])), tuple(map(float, numeric.orientations[i])))
        for i, name in enumerate(numeric.blocks)
    }
    held = next((f.args[0] for f in logic if f.predicate == "holding"), None)
    grasp = Grasp.from_state(numeric, held) if held is not None else None
    return PlanState(poses, tuple(map(float, numeric.q)), grasp)  # type: ignore[arg-type]


def _read_domain(path: Path) -> tuple[str, Domain]:
    from mmrf_cli.pddl.parser import parse

    try:
        text = Path(path).read_text()
    except OSError as exc:
        raise MmrfError(f"cannot read domain {path}: {exc.strerror}") from None
    parsed = parse(text, Path(path))
    errors = [f for f in parsed.findings if f.severity == "error"]
    if parsed.domain is None or errors:
        raise PddlError(errors or [])
    return text, parsed.domain


def _ground(st: Subtask) -> symbolic.GroundAction:
    return symbolic.GroundAction(st.action, st.args)


def _with_solver_facts(logic: frozenset[Fact], scenario: Scenario) -> frozenset[Fact]:
    """``logic`` plus the ``clear`` facts the problem generator would state."""
    covered = {f.args[1] for f in logic if f.predicate == "on"}
    held = {f.args[0] for f in logic if f.predicate == "holding"}
    clear = {Fact("clear", (b.name,)) for b in scenario.blocks if b.name not in covered | held}
    clear |= {Fact("clear", (r.name,)) for r in scenario.regions}
    return frozenset(logic | clear)


def _param_groups(skeleton: Sequence[Subtask]) -> list[tuple[tuple[str, int] | None, ...]]:
    """For each subtask, the keys of the grasp and placement it shares with its neighbours.

    A holding episode (move_free b, pick b, move_hold b s..., place b s) shares one grasp; a
    move_hold b s right before place b s shares its placement.
    """
    out: list[tuple[tuple[str, int] | None, ...]] = []
    last_pick: dict[str, int] = {}
    for i, st in enumerate(skeleton):
        b = st.args[0]
        gkey: tuple[str, int] | None
        pkey: tuple[str, int] | None = None
        if st.type is SubtaskType.MOVE_FREE:
            nxt = next(
                (
                    j
                    for j in range(i + 1, len(skeleton))
                    if skeleton[j].type in (SubtaskType.MOVE_FREE, SubtaskType.PICK)
                ),
                None,
            )
            same = (
                nxt is not None
                and skeleton[nxt].type is SubtaskType.PICK
                and skeleton[nxt].args[0] == b
            )
            gkey = ("grasp", nxt if same else i)  # type: ignore[assignment]
        elif st.type is SubtaskType.PICK:
            gkey = ("grasp", i)
            last_pick[b] = i
        else:
            gkey = ("grasp", last_pick.get(b, -1))
            if st.type is SubtaskType.MOVE_HOLD:
                nxt_st = skeleton[i + 1] if i + 1 < len(skeleton) else None
                same = (
                    nxt_st is not None
                    and nxt_st.type is SubtaskType.PLACE
                    and nxt_st.args == st.args
                )
                pkey = ("placement", i + 1 if same else i)
            else:
                pkey = ("placement", i)
        out.append((gkey, pkey))
    return out


def _chain_first(first: object, rest: Iterator[object]) -> Iterator[object]:
    yield first
    yield from rest


def _stands_on(
    scenario: Scenario, p: tuple[float, ...], q: tuple[float, ...], top: str, bottom: str
) -> bool:
    size_t, size_b = scenario.block(top).size, scenario.block(bottom).size
    return (
        abs(p[0] - q[0]) < (size_t + size_b) / 2
        and abs(p[1] - q[1]) < (size_t + size_b) / 2
        and p[2] > q[2]
    )


@dataclass(frozen=True, eq=False)
class ScenarioPlan:
    """A nominal plan made for a scenario from its measured start.

    Attributes:
        result: the solver's result.
        logic: the logic state it planned from.
        events: descriptions of the interference applied before planning.
        seed: the seed of the world (layout jitter, noise) and of the samplers.
    """

    result: TampResult
    logic: frozenset[Fact]
    events: tuple[str, ...]
    seed: int


def plan_scenario(
    scenario: Scenario,
    *,
    seed: int | None = None,
    search: str = "optimal",
    planner: str = "rrtconnect",
    start_events: bool = False,
    budget: float = 20.0,
) -> ScenarioPlan:
    """Builds the scenario's world, measures its start state and plans from it.

    Args:
        scenario: the scenario.
        seed: world and sampler seed (default: the scenario's).
        search: Fast Downward configuration.
        planner: OMPL planner.
        start_events: apply the ``when: start`` interference before planning (so the plan
            sees, e.g., stack_heavy's yellow block on red).
        budget: the solve's wall-clock limit [s].
    """
    from mmrf_cli.scenario import TriggerKind
    from mmrf_cli.state_evaluator import StateEvaluator
    from mmrf_cli.world import World

    seed = scenario.seed if seed is None else seed
    events: list[str] = []
    with World(scenario, seed=seed) as world:
        world.run(0.25)  # let the blocks settle on the table
        if start_events:
            for event in scenario.interference:
                if event.when.kind is TriggerKind.START:
                    events.append(world.apply(event.do))
        numeric = world.numeric_state()
    logic = StateEvaluator().evaluate(numeric)
    with PlanningWorld(scenario, seed=seed) as pw:
        pw.set_state(numeric)
        solver = TampSolver(scenario, pw, search=search, planner=planner, seed=seed)
        result = solver.solve(start_state(numeric, logic), logic, budget=budget)
    return ScenarioPlan(result, logic, tuple(events), seed)
