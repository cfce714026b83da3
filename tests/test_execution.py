"""Tests of mmrf_cli.skills.execution: a descent re-aimed at a live pose stays a descent."""

from __future__ import annotations

import numpy as np
import pytest

from mmrf_cli.core.panda import Q_UPPER
from mmrf_cli.skills.execution import AIM_TOLERANCE, ExecutionFailure, Executor
from mmrf_cli.skills.primitives import DESCENT_LIMIT

#: A placement a tower's binding chose with joints 1 and 7 at their upper limits (pillar_0).
AT_LIMITS = np.array([Q_UPPER[0], -0.20719, -2.62764, -2.43193, -0.19897, 2.60431, Q_UPPER[6]])


def test_a_target_shifted_past_a_joint_limit_is_reached_on_the_same_branch(kin):
    # 0.3 mm off, the exact pose lies beyond the limits on this branch; IK's restarts find it
    # on the other one, joint 1 turned by 3 rad, and the unchecked joint-space line to there
    # swept the arm through the tower it was placing on.
    pos, orn = kin.fk(AT_LIMITS)
    shifted = pos + np.array([0.0001, 0.00026, 0.0])
    q = Executor._ik(kin, shifted, orn, AT_LIMITS, "the placement on b1")
    assert np.max(np.abs(q - AT_LIMITS)) <= DESCENT_LIMIT
    assert np.linalg.norm(kin.fk(q)[0] - shifted) <= AIM_TOLERANCE


def test_a_target_reachable_only_on_another_branch_fails_the_subtask(kin):
    pos, orn = kin.fk(AT_LIMITS)
    with pytest.raises(ExecutionFailure, match="only on another branch of the arm"):
        Executor._ik(kin, pos + np.array([-0.05, 0.05, 0.0]), orn, AT_LIMITS, "the placement")
