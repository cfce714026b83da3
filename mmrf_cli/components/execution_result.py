"""How the execution of one subtask stands and went: the Robot Controller's status and result
(:class:`~mmrf_cli.components.robot_controller.RobotController`)."""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum


class ControllerStatus(str, Enum):
    """Where the execution of a subtask stands."""

    RUNNING = "running"
    DONE = "done"
    FAILED = "failed"


@dataclass(frozen=True)
class ExecutionResult:
    """How the execution of one subtask went.

    Attributes:
        subtask: its written form, ``pick blue``.
        status: DONE or FAILED.
        reason: why it failed, naming the subtask ("" when done).
        duration: simulated time from start to end [s].
        max_error: largest joint tracking error, max over joints and steps [rad].
        mean_error: mean over steps of the largest joint error [rad].
        path_length: joint-space length of the executed arm trajectory [rad].
        stopped_for: the obstacle the arm stopped short of ("" when none did).
        doubt: the block whose estimate the failure put in doubt ("" when none).
    """

    subtask: str
    status: ControllerStatus
    reason: str
    duration: float
    max_error: float
    mean_error: float
    path_length: float
    stopped_for: str = ""
    doubt: str = ""

    def __bool__(self) -> bool:
        """Whether the subtask was done."""
        return self.status is ControllerStatus.DONE
