"""When a subtask's last verdict still stands (the Subtask Planner's incremental
verification): the tolerances within which a start state counts as the same, and the test that
lets a verdict stand when blocks or obstacles moved clear of everything its motion sweeps.

Obstacles move (a person's hand); a verdict that fell whenever one moved anywhere would keep
the robot waiting for a fresh one as long as the hand moves. A moved obstacle leaves a verdict
standing when its box, grown by the planning world's clearance, lies clear of every box the
motion sweeps; whether it comes into the way while the arm moves is the guard's to see.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from mmrf_cli.core.geometry import Pose
from mmrf_cli.core.subtask import Motion, PlanState, Segment, Subtask, SubtaskParams, poses_near
from mmrf_cli.sim.planning_world import OBSTACLE_CLEARANCE

if TYPE_CHECKING:
    from mmrf_cli.scenario import Scenario

#: A block within this of where a verdict saw it leaves the verdict standing, without noise
#: [m]: a pick or place is aimed at its block's live pose when it runs, and a placed block
#: settles a millimetre or two away from where the plan put it.
SAME_POSE = 0.003
#: With sensor noise of std s, the same for 4.5 * sqrt(2) * s: two measurements of a block
#: that did not move differ by more than that once in 4000 times.
NOISE_MARGIN = 4.5 * 2**0.5
#: The arm within this of a verdict's start leaves it standing [rad]: the Robot Controller
#: ends a subtask this close to its target (REACH_TOLERANCE) and starts the next from there.
SAME_Q = 0.01
#: A block turned by less than this leaves a verdict standing [rad]: a 5 cm cube's corners then
#: move by 2 mm at most, within SAME_POSE (a held block turns that much in the gripper).
SAME_TURN = 0.05


#: Clearance kept between a moved block and what a kept motion sweeps [m].
CLEARANCE = 0.005
#: Half the diagonal of a cube per unit of its side: the half-size of its box at any turn.
_HALF_DIAGONAL = 3**0.5 / 2


def pose_tolerance(scenario: Scenario) -> float:
    """How far [m] a block may be from where a verdict saw it for the verdict to stand."""
    return max(SAME_POSE, NOISE_MARGIN * scenario.sensing.position_noise)


def standing(
    scenario: Scenario,
    same_pose: float,
    prior: Subtask | None,
    params: SubtaskParams,
    state: PlanState,
) -> frozenset[str] | None:
    """The blocks that moved if ``prior``'s verdict stands from ``state``, else None.

    It stands when it was verified with these params from a start that ``state`` differs
    from only within the tolerances, but for blocks that are neither the subtask's own nor
    its surface and that now lie clear of everything its motion sweeps.
    """
    if (
        prior is None
        or prior.start is None
        or prior.motion is None
        or prior.end is None
        or prior.params != params
    ):
        return None
    start = prior.start
    if start.same_as(state, same_pose, SAME_Q, SAME_TURN):
        return frozenset()
    moved = _moved(start, state, same_pose)
    gone = moved_obstacles(start, state, same_pose)
    if not (moved or gone) or moved & set(prior.args):
        return None
    shifted = replace(
        start.moved_many(state, moved),
        obstacles={**start.obstacles, **{n: state.obstacles[n] for n in gone}},
    )
    if not shifted.same_as(state, same_pose, SAME_Q, SAME_TURN):
        return None  # something else changed too: the arm, the grasp
    segments = prior.motion.segments
    if any(seg.sweep is None for seg in segments):
        return None
    for n in moved:
        half = scenario.block(n).size * _HALF_DIAGONAL + CLEARANCE
        if _meets(segments, np.asarray(state.poses[n][0], dtype=float), half):
            return None
    if not obstacles_clear(scenario, (prior.motion,), {n: state.obstacles[n] for n in gone}):
        return None
    return moved


def moved_obstacles(start: PlanState, state: PlanState, same_pose: float) -> frozenset[str]:
    """The obstacles ``state`` has beyond the tolerances of where ``start`` has them."""
    return frozenset(
        n
        for n, pose in state.obstacles.items()
        if n in start.obstacles and not poses_near(pose, start.obstacles[n], same_pose, SAME_TURN)
    )


def obstacles_clear(
    scenario: Scenario, motions: Iterable[Motion | None], obstacles: Mapping[str, Pose]
) -> bool:
    """Whether each of ``obstacles`` (name -> pose), its box grown by the planning world's
    clearance, lies clear of every box the ``motions`` sweep (False when one has no boxes)."""
    if not obstacles:
        return True
    segments = [seg for m in motions if m is not None for seg in m.segments]
    if any(seg.sweep is None for seg in segments):
        return False
    for n, (pos, _) in obstacles.items():
        half = np.asarray(scenario.obstacle(n).extents, dtype=float) + OBSTACLE_CLEARANCE
        if _meets(segments, np.asarray(pos, dtype=float), half):
            return False
    return True


def _meets(segments: Iterable[Segment], centre: np.ndarray, half: float | np.ndarray) -> bool:
    """Whether the box ``centre`` +- ``half`` [m] overlaps a box the segments sweep."""
    lo, hi = centre - half, centre + half
    for seg in segments:
        boxes = seg.sweep
        assert boxes is not None
        if np.any(np.all((boxes[:, 0] <= hi) & (boxes[:, 1] >= lo), axis=1)):
            return True
    return False


def moved_start(prior: Subtask, state: PlanState) -> tuple[Motion | None, PlanState]:
    """A kept verdict's motion and end state from ``state``, whose arm is within SAME_Q of
    where it was verified from: its motion starts (and, returning along its descent, ends)
    exactly at ``state.q``, so the chain stays continuous."""
    assert prior.start is not None and prior.end is not None
    q0 = np.asarray(prior.start.q, dtype=float)
    q = np.asarray(state.q, dtype=float)
    returns = np.allclose(prior.end.q, q0, atol=1e-9)
    end = replace(prior.end, q=state.q) if returns else prior.end
    if prior.motion is None:
        return None, end
    if np.array_equal(q, q0):
        return prior.motion, end
    # A moved end invalidates the boxes of what the segment sweeps; they are made again.
    segments = list(prior.motion.segments)
    first = np.array(segments[0].path, dtype=float)
    first[0] = q
    segments[0] = replace(segments[0], path=first, sweep=None)
    if returns:
        last = np.array(segments[-1].path, dtype=float)
        last[-1] = q
        segments[-1] = replace(segments[-1], path=last, sweep=None)
    return Motion(tuple(segments), prior.motion.planning_time), end


def _moved(start: PlanState, state: PlanState, same_pose: float) -> frozenset[str]:
    """The blocks ``state`` has beyond the tolerances of where ``start`` has them."""
    return frozenset(n for n, pose in state.poses.items()
                     if n in start.poses and not poses_near(pose, start.poses[n], same_pose,
                                                            SAME_TURN))
