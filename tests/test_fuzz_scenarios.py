"""Random valid scenarios with random interference, run end to end with the model clock.

Each run must end cleanly (no exception), reach the goal or fail with a reason that names a
subtask or a block, never try the same subtask (or the same short cycle of subtasks, such as
``move_hold`` then ``place``) more than ``GIVE_UP_AFTER`` times in a row, counting executions
and motion-level verdicts of infeasibility (no livelock), and leave a final logic state the
physics agrees with: every fact the State Evaluator measures at the end is borne out by the
bodies' contacts, and a reached goal holds in the true (noise-free) final state, is the logic
state the loop last measured, and still holds a second later.

The run's final world is read just before the episode closes it (``World.close``), and the
loop's last logic state from its State Evaluator; the episode keeps neither after ``run()``.
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from unittest import mock

import pytest
from fuzz_strategies import FuzzScenario, fuzz_scenarios
from hypothesis import HealthCheck, Phase, given, note, settings
from hypothesis import event as hypothesis_event

from mmrf_cli.components.state_evaluator import LogicState, StateEvaluator, Tolerances
from mmrf_cli.core.panda import FINGER_JOINTS
from mmrf_cli.core.predicates import Fact, normalize_predicate
from mmrf_cli.core.state import NumericState
from mmrf_cli.loop import rig as rig_module
from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.episode import Episode, EpisodeResult
from mmrf_cli.loop.failure_streak import GIVE_UP_AFTER
from mmrf_cli.scenario import Clock, Scenario
from mmrf_cli.scenario.loader import load_scenario
from mmrf_cli.sim.client import bullet
from mmrf_cli.sim.world import World

#: Random scenarios per run of the suite: a run takes 0.5-3 s of CPU (one that ends at its
#: time limit about 10 s), so the suite takes about two minutes.
MAX_EXAMPLES = 75
#: Physics time the final scene is left alone to show that a reached goal lasts [s].
AFTERMATH = 1.0
#: Gap up to which a block counts as resting on what is under it: the State Evaluator's
#: vertical bound of ``on`` and ``on-table`` [m].
REST = Tolerances().rest_z
#: Gap up to which a finger counts as touching a block [m].
TOUCH = 2e-3
#: Penetration deeper than this is a broken scene [m].
PENETRATION = 5e-3


@dataclass
class FinalScene:
    """What the physics says at the end of a run.

    Attributes:
        truth: the noise-free numeric state when the run ended.
        later: the same, :data:`AFTERMATH` seconds later, nothing acting.
        contradictions: facts measured at the end that the bodies' contacts deny.
    """

    truth: NumericState
    later: NumericState
    contradictions: list[str] = field(default_factory=list)


class _RecordingEvaluator(StateEvaluator):
    """The loop's State Evaluator, remembering the last full logic state it measured."""

    last: LogicState | None = None

    def evaluate(self, state: NumericState, predicates: Iterable[str] | None = None) -> LogicState:
        """As :meth:`StateEvaluator.evaluate`; a full evaluation is remembered."""
        logic = super().evaluate(state, predicates)
        if predicates is None:
            self.last = logic
        return logic


def _final_world(scenes: list[FinalScene]) -> type[World]:
    """A :class:`World` that appends its final scene to ``scenes`` when it is closed."""

    class FinalWorld(World):
        def close(self) -> None:
            if not self._closed:
                truth = self.numeric_state(noise=False)
                denied = contradictions(self, StateEvaluator().evaluate(truth))
                self.run(AFTERMATH)
                scenes.append(FinalScene(truth, self.numeric_state(noise=False), denied))
            super().close()

    return FinalWorld


def contradictions(world: World, logic: LogicState) -> list[str]:
    """Facts of ``logic`` the bodies' contacts deny, and bodies sunk into each other.

    ``on a b``: a touches b and is higher; ``on-table b``: b touches the table; ``holding b``:
    both fingers touch b; ``hand-empty``: no block touches both fingers.
    """
    p, cid, bodies = bullet(), world.client, world.bodies

    def near(a: int, b: int, within: float, link: int = -2) -> bool:
        extra = {} if link == -2 else {"linkIndexB": link}
        return bool(p.getClosestPoints(a, b, within, physicsClientId=cid, **extra))

    def gripped(block: int) -> bool:
        return all(near(block, bodies.robot, TOUCH, finger) for finger in FINGER_JOINTS)

    out: list[str] = []
    for fact in sorted(logic, key=str):
        ids = [bodies.blocks[a] for a in fact.args if a in bodies.blocks]
        if fact.predicate == "on":
            upper, lower = (world.block_pose(a)[0][2] for a in fact.args)
            if not near(ids[0], ids[1], REST) or upper <= lower:
                out.append(f"{fact}: the first block does not rest on the second")
        elif fact.predicate == "on-table" and not near(ids[0], bodies.table, REST):
            out.append(f"{fact}: the block does not touch the table")
        elif fact.predicate == "holding" and not gripped(ids[0]):
            out.append(f"{fact}: the block is not between both fingers")
        elif fact.predicate == "hand-empty":
            out += [
                f"{fact}: {n} is between both fingers"
                for n, b in bodies.blocks.items()
                if gripped(b)
            ]
    solids = [*bodies.blocks.items(), ("table", bodies.table)]
    for (na, a), (nb, b) in itertools.combinations(solids, 2):
        depth = max((-c[8] for c in p.getContactPoints(a, b, physicsClientId=cid)), default=0.0)
        if depth > PENETRATION:
            out.append(f"{na} and {nb} sink {depth * 1e3:.1f} mm into each other")
    return out


@dataclass
class Outcome:
    """A run of a scenario and what it left behind."""

    result: EpisodeResult
    believed: LogicState | None
    scene: FinalScene | None


def run_scenario(scenario: Scenario, seed: int) -> Outcome:
    """Runs MMRF on ``scenario`` with the model clock, reading the final scene."""
    scenes: list[FinalScene] = []
    episode = Episode(scenario, seed=seed, clock=ThinkingClock(Clock.MODEL, 1.0))
    evaluator = _RecordingEvaluator()
    episode.evaluator = evaluator
    with mock.patch.object(rig_module, "World", _final_world(scenes)):
        result = episode.run()
    return Outcome(result, evaluator.last, scenes[0] if scenes else None)


#: A subtask as the event log writes it at the start of a detail: its type and arguments.
SUBTASK = re.compile(r"^(?:(?:move_free|pick) \S+|(?:move_hold|place) \S+ \S+)(?= )")
#: Event levels whose details start with the subtask they are about: an attempt to execute
#: it, or a finding that its motion is infeasible.
ATTEMPT_LEVELS = ("execution", "motion")
#: Longest cycle of subtasks looked for when telling a livelock (move_hold, place, ...).
MAX_PERIOD = 4


def attempts(result: EpisodeResult) -> list[str]:
    """The subtasks the loop tried, in order: each execution and each motion-level verdict of
    infeasibility (the loop then waits or replans, and tries again)."""
    out = []
    for e in result.events:
        m = SUBTASK.match(e.detail) if e.level in ATTEMPT_LEVELS else None
        if m is not None:
            out.append(m.group(0))
    return out


def longest_repeat(tried: list[str]) -> tuple[tuple[str, ...], int]:
    """The cycle of at most :data:`MAX_PERIOD` subtasks repeated most often in a row in
    ``tried``, and how often (one subtask again and again is a cycle of one)."""
    best: tuple[tuple[str, ...], int] = ((), 0)
    for period in range(1, MAX_PERIOD + 1):
        for start in range(len(tried) - period + 1):
            cycle = tuple(tried[start : start + period])
            n = 1
            while tuple(tried[start + n * period : start + (n + 1) * period]) == cycle:
                n += 1
            if n > best[1] or (n == best[1] and period < len(best[0])):
                best = (cycle, n)
    return best


def _goal(scenario: Scenario) -> list[Fact]:
    return [Fact(normalize_predicate(f.predicate), f.args) for f in scenario.goal]


def violations(scenario: Scenario, outcome: Outcome) -> list[str]:
    """Every property the run breaks, in words (empty: it behaved)."""
    result, scene = outcome.result, outcome.scene
    found: list[str] = []
    names = [b.name for b in scenario.blocks]
    if not result.success:
        reason = result.failure_reason or ""
        if not reason.strip():
            found.append("the run failed without a reason")
        elif reason.startswith("internal error"):
            found.append(f"the run raised: {reason}")
        elif not any(re.search(rf"\b{re.escape(n)}\b", reason) for n in names):
            found.append(f"the failure names no subtask or block: {reason!r}")
    for what, tried in (("ran", result.executed), ("was tried", attempts(result))):
        cycle, times = longest_repeat(tried)
        if times > GIVE_UP_AFTER:
            found.append(f"livelock: {' -> '.join(cycle)} {what} {times} times in a row")
            break
    if scene is None:
        found.append("the run left no final scene")
        return found
    found += [f"the physics disagrees: {c}" for c in scene.contradictions]
    evaluator = StateEvaluator()
    truth, later = evaluator.evaluate(scene.truth), evaluator.evaluate(scene.later)
    if result.success:
        goal = _goal(scenario)
        missing = [str(f) for f in goal if f not in truth]
        if missing:
            found.append(f"goal reached, but in the true final state {missing} do not hold")
        gone = [str(f) for f in goal if f in truth and f not in later]
        if gone:
            found.append(f"goal reached, but {gone} no longer hold {AFTERMATH:g} s later")
        if outcome.believed != truth:
            found.append(
                "goal reached, but the loop's last logic state is not the true final one: "
                f"{sorted(map(str, (outcome.believed or frozenset()) ^ truth))} differ"
            )
    return found


def describe(outcome: Outcome) -> str:
    """One paragraph about a run, for the failure report."""
    r = outcome.result
    lines = [
        f"success={r.success} reason={r.failure_reason!r} replans={r.tamp_replans}",
        f"executed={r.executed}",
        *(f"  {e.t:7.2f} {e.level:12} {e.detail}" for e in r.events),
    ]
    return "\n".join(lines)


def outcome_kind(outcome: Outcome) -> str:
    """success or named failure (for the statistics)."""
    return "success" if outcome.result.success else "named failure"


#: Scenarios the random search found breaking a property, kept as they were found (made
#: minimal): the scenario text and the seed of the run.
FOUND: dict[str, tuple[str, int]] = {
    # Green stands on red and must stay there while red moves onto blue: the loop must take
    # green off first, not plan the same pick of red again and again.
    "restack-after-moving-the-base": (
        "blocks:\n"
        "  red:   {position: [0.45, -0.20]}\n"
        "  green: {on: red}\n"
        "  blue:  {position: [0.45, 0.20]}\n"
        "goal: [on green red, on red blue]\n"
        "limits: {time: 150}\n",
        0,
    ),
    # Putting red down on the table fails ("the gripper did not open"); the move_hold before
    # each new try succeeds, and the run must still give up or change its plan, not try the
    # same two subtasks until its time limit.
    "a-place-that-keeps-failing": (
        "blocks:\n"
        "  yellow: {size: 0.06, position: [0.25, -0.27]}\n"
        "  red:    {size: 0.04, on: yellow}\n"
        "goal: [on-table red]\n"
        "limits: {time: 150}\n",
        1,
    ),
    # A hand held over red, the bottom of a finished tower: the goal holds at the start, and
    # must still hold once the hand is there.
    "a-hand-over-a-tower": (
        "blocks:\n"
        "  red:  {size: 0.04, position: [0.45, -0.20]}\n"
        "  blue: {size: 0.05, on: red}\n"
        "goal: [on blue red]\n"
        "interference:\n"
        "  - when: start\n"
        "    do: {block: red, for: 4.4}\n",
        0,
    ),
}


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(FOUND))
def test_scenarios_the_fuzzer_found_end_in_the_goal_or_a_named_failure(
    name: str, tmp_path: Path
) -> None:
    text, seed = FOUND[name]
    path = tmp_path / f"{name}.yaml"
    path.write_text(text, encoding="utf-8")
    scenario = load_scenario(path)
    outcome = run_scenario(scenario, seed)
    problems = violations(scenario, outcome)
    assert not problems, "\n".join([*problems, describe(outcome)])


@pytest.mark.slow
@settings(
    max_examples=MAX_EXAMPLES,
    deadline=None,
    derandomize=True,  # the same scenarios on every run, for CI
    database=None,
    # A run takes seconds: shrinking a failure would take many minutes of CI. The scenario
    # text and the seed of every failing example are printed instead.
    phases=(Phase.explicit, Phase.reuse, Phase.generate),
    suppress_health_check=[HealthCheck.too_slow],
)
@given(fuzz=fuzz_scenarios())
def test_random_scenarios_end_in_the_goal_or_a_named_failure_the_physics_agrees_with(
    fuzz: FuzzScenario, tmp_path_factory: pytest.TempPathFactory
) -> None:
    text = fuzz.yaml()
    note(f"scenario (seed {fuzz.seed}):\n{text}")
    path = Path(tmp_path_factory.mktemp("fuzz")) / "fuzz.yaml"
    path.write_text(text, encoding="utf-8")
    scenario = load_scenario(path)
    outcome = run_scenario(scenario, fuzz.seed)
    note(describe(outcome))
    hypothesis_event(outcome_kind(outcome))
    problems = violations(scenario, outcome)
    assert not problems, "\n".join(problems)
