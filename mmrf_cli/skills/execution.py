"""What a skill's controller body may do: the Robot Controller's steps, as a protocol, and the
execution failures a body raises (paper, Fig. 5).

The Robot Controller (:class:`mmrf_cli.components.robot_controller.RobotController`) implements
:class:`Executor`; a skill's ``execute`` drives it one physics step per ``yield`` and raises
:class:`ExecutionFailure` when the world does not do what the subtask needs. The controller
then leaves the robot safe as the failure says.
"""

from __future__ import annotations

from collections.abc import Generator
from typing import Protocol

import numpy as np

from mmrf_cli.core.geometry import Pose
from mmrf_cli.core.state import NumericState
from mmrf_cli.core.subtask import Subtask
from mmrf_cli.sim.world import World

#: Gripper width within this of the block's size when it holds the block [m].
GRIP_TOLERANCE = 0.01
#: The held block's centre within this of the grasp point [m].
GRASP_DISTANCE = 0.03


class ExecutionFailure(Exception):
    """Ends a subtask early: why, and how to leave the robot safe.

    Args:
        reason: what went wrong, in words (the subtask's name is added by the controller).
        safe_q: (7,) configuration to go back to [rad], or None to hold still where it is.
        open_gripper: open the gripper first.
    """

    def __init__(self, reason: str, safe_q: np.ndarray | None, open_gripper: bool) -> None:
        super().__init__(reason)
        self.reason = reason
        self.safe_q = safe_q
        self.open_gripper = open_gripper


class Executor(Protocol):
    """The Robot Controller's steps that a skill's body composes."""

    world: World

    def sense(self) -> NumericState:
        """The measured numeric state now (the State Evaluator's, noise included)."""
        ...

    def check_start(self, q_start: np.ndarray) -> None:
        """Fails the subtask when the arm is too far from the planned start ``q_start``."""
        ...

    def follow(
        self,
        path: np.ndarray,
        phase: str,
        where: str,
        *,
        back: np.ndarray | None = None,
        open_gripper: bool = False,
    ) -> Generator[None, None, None]:
        """Tracks the (K, 7) ``path`` [rad] as ``phase``; a blocked arm fails the subtask
        "on ``where``", going ``back`` to a configuration (and opening the gripper) if given."""
        ...

    def aim(
        self,
        path: np.ndarray,
        held: tuple[np.ndarray, np.ndarray],
        target: Pose,
        what: str,
    ) -> np.ndarray:
        """A descent re-aimed so that the block held as ``held`` (its pose in the gripper
        frame) ends at ``target``, the live pose of ``what``; remembers where it aims."""
        ...

    def check_reach(self, back: np.ndarray | None, open_gripper: bool) -> None:
        """Fails the subtask when the gripper stopped short of where the descent aimed."""
        ...

    def retreat(self, path: np.ndarray) -> np.ndarray:
        """The ascent ``path`` back along a re-aimed descent."""
        ...

    def close_gripper(self) -> Generator[None, None, None]:
        """Closes the gripper and holds while the grasp forms."""
        ...

    def open_gripper(self) -> Generator[None, None, None]:
        """Opens the gripper until it is open; fails the subtask when it does not open."""
        ...


def measured_poses(state: NumericState) -> dict[str, Pose]:
    """Block name -> measured pose."""
    out: dict[str, Pose] = {}
    for i, name in enumerate(state.blocks):
        (x, y, z), (qx, qy, qz, qw) = state.positions[i], state.orientations[i]
        out[name] = ((float(x), float(y), float(z)), (float(qx), float(qy), float(qz), float(qw)))
    return out


def check_held(ctl: Executor, st: Subtask, what: str, *, open_gripper: bool) -> None:
    """Fails ``st`` (``what`` happened to its block) unless the gripper holds its block."""
    block = st.args[0]
    state = ctl.sense()
    size = ctl.world.scenario.block(block).size
    gap = float(np.linalg.norm(state.position(block) - state.gripper_position))
    if gap > GRASP_DISTANCE or abs(state.gripper_width - size) > GRIP_TOLERANCE:
        raise ExecutionFailure(
            f"{block} {what} (width {state.gripper_width * 1e3:.1f} mm, "
            f"{gap * 100:.1f} cm from the gripper)",
            None,
            open_gripper,
        )
