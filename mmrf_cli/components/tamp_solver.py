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
3. The plan is checked independently (:mod:`mmrf_cli.skills.plan_check`) before it is returned.

Given the previous plan, the solver first reuses its skeleton when it still reaches the goal
from the current logic state (no search at all), and its params and still-valid motions
(Garrett et al. 2020), so replanning after a slight displacement is much cheaper than cold.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from mmrf_cli.components.later_obstruction import built_in_the_way
from mmrf_cli.components.tamp_result import SolveStats, TampResult, TampStatus
from mmrf_cli.core.geometry import cube_upright
from mmrf_cli.core.panda import GRASPABLE_SIZE, Q_LOWER, Q_UPPER
from mmrf_cli.core.predicates import Fact
from mmrf_cli.core.subtask import Grasp, PlanState, Subtask, SubtaskType
from mmrf_cli.errors import MmrfError, PddlError
from mmrf_cli.logic import symbolic, transfers
from mmrf_cli.logic.problem import make_problem
from mmrf_cli.logic.subtask_logic import SymbolicReplay, regress_preconditions, subtasks_of
from mmrf_cli.motion.motion_planner import MotionPlanner
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.skills.binding import Binder, BindFailure, Binding
from mmrf_cli.skills.plan_check import check_plan
from mmrf_cli.skills.skill_set import Skills
from mmrf_cli.validation.reach import infeasibility

if TYPE_CHECKING:
    from mmrf_cli.core.state import NumericState
    from mmrf_cli.pddl.model import Domain
    from mmrf_cli.scenario import Scenario

#: Searches of one solve at most (each adds what the geometry found in the way).
MAX_SEARCHES = 8


class TampSolver:
    """Plans nominal subtask plans for one scenario.

    Args:
        scenario: the scene and its domain.
        world: the planning world to check geometry in.
        search: Fast Downward configuration (a key of :data:`mmrf_cli.logic.symbolic.SEARCHES`).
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
        self.domain_text, self.domain = read_domain(scenario.domain)
        self.motion = MotionPlanner(world, seed=seed)
        self.skills = Skills(scenario, world, self.motion, planner=planner, budget=motion_budget)
        self.binder = Binder(scenario, self.skills, np.random.default_rng(seed))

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
        stats = SolveStats(time.perf_counter())
        proof = infeasibility(
            self.scenario, goal, {n: p[0] for n, p in start.poses.items() if n != _held(start)}
        )
        if proof is not None:
            return stats.result(TampStatus.INFEASIBLE, f"proved: {proof}")
        skeleton = self._reusable_skeleton(logic, goal, previous)
        problem_init = _with_solver_facts(logic, self.scenario)
        last = "no plan"
        while True:
            left = budget - (time.perf_counter() - stats.t0)
            if left <= 0:
                return stats.result(
                    TampStatus.TIMEOUT, f"no plan within {budget:g} s: {last} ({stats.tried()})"
                )
            if skeleton is None:
                if stats.searches >= MAX_SEARCHES:
                    return stats.result(TampStatus.NO_PLAN, stats.gave_up())
                found = self._search(logic, goal, left, stats)
                if isinstance(found, TampResult):
                    return found
                skeleton, problem_init = found
            priors = _priors(skeleton, previous)
            bound = self.binder.bind(skeleton, start, priors, stats.t0 + budget)
            if isinstance(bound, BindFailure):
                last = stats.failed(skeleton, bound)
                hover = _hover_in_the_way(logic, skeleton, bound.index)
                if hover:  # the arm hovers there by chance: the next search may move it first
                    logic -= hover
                    stats.left_hover |= hover
                    skeleton = None
                    continue
                later = built_in_the_way(skeleton, bound.index, bound.obstructing)
                if later is not None:  # a stack the chain builds is in the way: move it first
                    new = {later}
                    stats.later += later not in stats.solver_facts
                else:
                    new = {Fact("obstructs", (x, bound.surface)) for x in bound.obstructing}
                # one in the way of the other and the other in the way of the one: no order
                # frees either, and another grasp may well free one
                new = {f for f in new if Fact("obstructs", f.args[::-1]) not in stats.solver_facts}
                if not new or new <= stats.solver_facts:
                    if stats.searches == 0:  # the previous skeleton, reused: search afresh
                        skeleton = None
                        continue
                    return stats.result(TampStatus.NO_PLAN, stats.gave_up())
                stats.solver_facts |= new
                skeleton = None
                continue
            return self._checked(bound, start, logic, goal, problem_init, stats)

    def _search(
        self, logic: frozenset[Fact], goal: tuple[Fact, ...], left: float, stats: SolveStats
    ) -> tuple[tuple[Subtask, ...], frozenset[Fact]] | TampResult:
        """A skeleton from a symbolic search with the facts the geometry added so far, and
        the problem's initial state; the failed result when the search finds none.

        Args:
            logic: the logic state L_curr.
            goal: the goal facts.
            left: what is left of the budget [s].
            stats: the solve's, which count the search.
        """
        problem = make_problem(
            self.domain,
            [b.name for b in self.scenario.blocks],
            [r.name for r in self.scenario.regions],
            logic,
            goal,
            frozenset(stats.solver_facts),
            graspable=[b.name for b in self.scenario.blocks if b.size <= GRASPABLE_SIZE],
        )
        found = transfers.search(
            self.domain, self.domain_text, problem, search=self.search, timeout=max(left, 0.5)
        )
        stats.search_time += found.time
        stats.searches += 1
        if not found:
            status = {
                symbolic.SearchStatus.UNSOLVABLE: TampStatus.UNREACHABLE,
                symbolic.SearchStatus.TIMEOUT: TampStatus.TIMEOUT,
            }.get(found.status, TampStatus.ERROR)
            why = found.reason
            if stats.solver_facts:
                given = ", ".join(sorted(map(str, stats.solver_facts)))
                if status is TampStatus.UNREACHABLE:
                    # proved only given what the samplers found in the way: not a proof
                    return stats.result(
                        TampStatus.NO_PLAN,
                        f"{stats.gave_up()}; then no symbolic plan given {given}",
                    )
                why += f" (given {given})"
            return stats.result(status, f"symbolic level: {why}")
        return subtasks_of(self.domain, found.plan), problem.init

    def _checked(
        self,
        bound: Binding,
        start: PlanState,
        logic: frozenset[Fact],
        goal: tuple[Fact, ...],
        problem_init: frozenset[Fact],
        stats: SolveStats,
    ) -> TampResult:
        """The bound skeleton as the nominal plan, its preconditions regressed from the goal
        over ``problem_init``, once it passes its independent check."""
        plan = regress_preconditions(self.domain, bound.plan, goal, problem_init)
        check = check_plan(self.domain, plan, logic, goal, world=self.world, start=start)
        if not check:
            reason = "the plan failed its independent check: " + "; ".join(check.problems)
            return stats.result(TampStatus.ERROR, reason)
        return stats.result(
            TampStatus.SOLVED,
            plan=plan,
            reused_params=bound.reused_params,
            reused_motions=bound.reused_motions,
            check=check,
        )

    def _reusable_skeleton(
        self, logic: frozenset[Fact], goal: tuple[Fact, ...], previous: tuple[Subtask, ...]
    ) -> tuple[Subtask, ...] | None:
        """The previous subtasks when they still reach the goal from ``logic``, else None."""
        if not previous:
            return None
        replay = SymbolicReplay(self.domain, self.scenario.object_types())
        facts = _with_solver_facts(logic, self.scenario)
        for st in previous:
            # The whole precondition, not L_P: only ``clear`` says nothing stands on a block.
            if not (st.pre <= facts and replay.allows(facts, _ground(st))):
                return None
            facts = replay.apply(facts, _ground(st))
        if all(g in facts for g in goal):
            return tuple(replace(st, motion=None, end=None) for st in previous)
        return None


def start_state(numeric: NumericState, logic: frozenset[Fact]) -> PlanState:
    """chi_curr for planning: measured poses and joints, the held block's grasp as measured.

    A block measured below the table top (sensor noise) is lifted onto it: no block can be
    inside the table, and planning from such a pose would reject every grasp of it; a joint
    measured past its limit is taken at the limit. A block tipped onto a side is planned as the
    cube it is, upright (:func:`cube_upright`), so it is grasped and built on from above like
    any other.
    """
    held = next((f.args[0] for f in logic if f.predicate == "holding"), None)
    upright = np.array([cube_upright(o) for o in numeric.orientations]).reshape(-1, 4)
    numeric = replace(numeric, orientations=upright)
    poses = {}
    for i, name in enumerate(numeric.blocks):
        x, y, z = map(float, numeric.positions[i])
        if name != held:
            z = max(z, float(numeric.sizes[i]) / 2)
        poses[name] = ((x, y, z), tuple(map(float, upright[i])))
    grasp = Grasp.from_state(numeric, held) if held is not None else None
    # pybullet lets a joint pushed by a collision overshoot its limit by a hair; planning from
    # there would refuse the start.
    q = np.clip(numeric.q, Q_LOWER, Q_UPPER)
    obstacles = numeric.obstacle_poses()
    return PlanState(poses, tuple(map(float, q)), grasp, obstacles)  # type: ignore[arg-type]


def read_domain(path: Path) -> tuple[str, Domain]:
    """The text and the parsed model of a PDDL domain; PddlError with the findings if invalid."""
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


def _held(start: PlanState) -> str | None:
    return start.held.block if start.held is not None else None


def _hover_in_the_way(
    logic: frozenset[Fact], skeleton: Sequence[Subtask], index: int
) -> frozenset[Fact]:
    """The ``gripper-on`` facts of ``logic`` when subtask ``index`` of ``skeleton`` failed from
    where the gripper hovers now (nothing before it moves the arm, and it descends: a pick or
    a place); empty otherwise.

    A search that finds the gripper above a block picks it from there, with the grasp the
    hover happens to give; when that grasp's descent is blocked, a fresh approach (a
    move_free first) lets the binder choose among all of the block's grasps.
    """
    moves = (SubtaskType.MOVE_FREE, SubtaskType.MOVE_HOLD)
    if index >= len(skeleton) or skeleton[index].type in moves:
        return frozenset()
    if any(st.type in moves for st in skeleton[:index]):
        return frozenset()
    return frozenset(f for f in logic if f.predicate == "gripper-on")


def _priors(
    skeleton: Sequence[Subtask], previous: Sequence[Subtask]
) -> list[Subtask | None]:
    """Each subtask's prior version in ``previous``: the k-th ``pick b3`` of the skeleton gets
    the k-th of the previous plan (a block put aside and later taken to its goal is planned
    twice, for two scenes), or None."""
    left: dict[tuple[SubtaskType, tuple[str, ...]], list[Subtask]] = {}
    for st in previous:
        left.setdefault((st.type, st.args), []).append(st)
    return [
        (left[key].pop(0) if left.get(key) else None)
        for key in ((st.type, st.args) for st in skeleton)
    ]


def _ground(st: Subtask) -> symbolic.GroundAction:
    return symbolic.GroundAction(st.action, st.args)


def _with_solver_facts(logic: frozenset[Fact], scenario: Scenario) -> frozenset[Fact]:
    """``logic`` plus the ``clear`` facts the problem generator would state."""
    covered = {f.args[1] for f in logic if f.predicate == "on"}
    held = {f.args[0] for f in logic if f.predicate == "holding"}
    clear = {Fact("clear", (b.name,)) for b in scenario.blocks if b.name not in covered | held}
    clear |= {Fact("clear", (r.name,)) for r in scenario.regions}
    return frozenset(logic | clear)
