"""What an episode runs on, built before its loop starts: the physics world, the planning world,
the five MMRF components and the clock, in one value (paper, Fig. 2).

Nothing of it is made once the loop runs: the loop is handed a :class:`Rig` and only uses it.
:func:`build_rig` builds one in the order the components need (the worlds first, the blocks
left to settle and measured, then the components over them) and closes it in the reverse order.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import ExitStack, contextmanager
from dataclasses import dataclass

from mmrf_cli.components.robot_controller import RobotController
from mmrf_cli.components.state_evaluator import StateEvaluator
from mmrf_cli.components.subtask_planner import SubtaskPlanner
from mmrf_cli.components.subtask_scheduler import SubtaskScheduler
from mmrf_cli.components.tamp_solver import TampSolver, start_state
from mmrf_cli.core.predicates import Fact
from mmrf_cli.core.state import NumericState
from mmrf_cli.core.subtask import PlanState
from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.planner_activity import PlannerActivity
from mmrf_cli.loop.sensing_audit import SensingAudit
from mmrf_cli.scenario import Scenario
from mmrf_cli.sim.planning_world import PlanningWorld
from mmrf_cli.sim.start import settled_start
from mmrf_cli.sim.world import World

#: The Subtask Scheduler of the loop: Algorithm 1, repaired where deletes break its plan.
SCHEDULER = "paper-repaired"


@dataclass(frozen=True)
class RigOptions:
    """How a rig is built, beside its scenario.

    Attributes:
        seed: of the world (layout jitter, sensor noise) and of every sampler.
        clock: how thinking is charged.
        workers: Subtask Planner worker processes.
        control: the Robot Controller's tracking law.
        optimize: the Subtask Planner takes the anytime step over verified plans.
        raw_paths: searched transit paths are executed as found, not shortened.
        recheck: how often the Subtask Planner verifies an infeasible plan again [s].
        reroute: the Robot Controller takes detours around moving obstacles.
    """

    seed: int
    clock: ThinkingClock
    workers: int
    control: str
    optimize: bool
    raw_paths: bool
    recheck: float
    reroute: bool = False


@dataclass(frozen=True)
class Rig:
    """The worlds and the components of one episode.

    Attributes:
        scenario: what runs.
        clock: prices thinking.
        world: the physics world (the robot, the blocks, the person's interference).
        planning_world: the planning world the components plan in.
        evaluator: the State Evaluator.
        audit: the camera's decisions checked against the ground truth (camera mode), else None.
        solver: the TAMP Solver.
        scheduler: the Subtask Scheduler.
        planner: the Subtask Planner.
        activity: the Subtask Planner on its own timeline.
        controller: the Robot Controller.
        start: the world as measured once its blocks settled.
        t0: the world's time when execution starts [s].
    """

    scenario: Scenario
    clock: ThinkingClock
    world: World
    planning_world: PlanningWorld
    evaluator: StateEvaluator
    audit: SensingAudit | None
    solver: TampSolver
    scheduler: SubtaskScheduler
    planner: SubtaskPlanner
    activity: PlannerActivity
    controller: RobotController
    start: NumericState
    t0: float

    @property
    def t(self) -> float:
        """Simulated seconds since execution started."""
        return self.world.time - self.t0

    def measure(self, numeric: NumericState | None = None) -> tuple[PlanState, frozenset[Fact]]:
        """chi_curr and L_curr: of ``numeric``, or of the world measured now."""
        if numeric is None:
            numeric = self.world.numeric_state()
        logic = self.evaluator.evaluate(numeric)
        return start_state(numeric, logic), logic


@contextmanager
def build_rig(
    scenario: Scenario, options: RigOptions, evaluator: StateEvaluator | None = None
) -> Iterator[Rig]:
    """Builds the rig of one episode and closes it afterwards.

    Args:
        scenario: the scenario.
        options: how the components are set up.
        evaluator: the State Evaluator (default: a new one).
    """
    evaluator = evaluator if evaluator is not None else StateEvaluator()
    seed = options.seed
    with ExitStack() as stack:
        world = stack.enter_context(World(scenario, seed=seed))
        pw = stack.enter_context(PlanningWorld(scenario, seed=seed))
        audit = SensingAudit(world, evaluator) if world.camera is not None else None
        start = settled_start(world)
        t0 = world.time
        solver = TampSolver(scenario, pw, seed=seed)
        scheduler = SubtaskScheduler(SCHEDULER, domain=solver.domain)
        planner = stack.enter_context(
            SubtaskPlanner(
                scenario, pw, seed=seed, workers=options.workers, raw_paths=options.raw_paths
            )
        )
        activity = PlannerActivity(
            planner, options.clock, optimize=options.optimize, recheck=options.recheck
        )
        controller = stack.enter_context(
            RobotController(
                world, mode=options.control, kinematics=pw.kinematics, reroute=options.reroute
            )
        )
        yield Rig(
            scenario, options.clock, world, pw, evaluator, audit, solver, scheduler, planner,
            activity, controller, start.numeric, t0,
        )  # fmt: skip
