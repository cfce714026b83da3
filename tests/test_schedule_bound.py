"""Tests of the optimal scheduler's lower bound (mmrf_cli.logic.schedule_bound).

Facts are bits; a group is (L_P bits, L_E bits, member bits). Its admissibility over real
tasks is checked against brute force in test_schedule_search.py.
"""

from __future__ import annotations

import math

from mmrf_cli.logic.schedule_bound import RelaxedBound

A, B, C, D, G1, G2 = (1 << i for i in range(6))


def test_independent_chains_count_every_landmark_where_h_max_sees_only_the_depth() -> None:
    # Two goals, each needing its own two-step chain: h_max says 2, every plan takes 4.
    groups = [(0, A, 1), (A, G1, 2), (0, B, 4), (B, G2, 8)]
    bound = RelaxedBound(groups, G1 | G2, sound=True)
    assert bound(0, 0) == 4
    assert bound(A, 1) == 3  # the first step taken
    assert bound(A | G1 | B, 1 | 2 | 4) == 1


def test_a_fact_two_groups_add_is_no_landmark() -> None:
    # A comes from either of two groups: only the goal's own achiever is certain.
    groups = [(0, A, 1), (0, A, 2), (A, G1, 4)]
    assert RelaxedBound(groups, G1, sound=True)(0, 0) == 2  # h_max: two layers
    # With one of them used, the other is the only way left.
    groups = [(0, A, 1), (0, A, 2), (A, C, 4), (C, G1, 8)]
    assert RelaxedBound(groups, G1, sound=True)(0, 1) == 3


def test_used_groups_and_unreachable_goals() -> None:
    groups = [(0, A, 1), (A | D, G1, 2)]  # D is added by nothing
    assert RelaxedBound(groups, G1, sound=True)(0, 0) == math.inf
    assert RelaxedBound([(0, G1, 1)], G1, sound=True)(0, 1) == math.inf  # its only group used
    assert RelaxedBound([(0, G1, 1)], G1, sound=True)(G1, 1) == 0


def test_an_unsound_relaxation_bounds_by_one_step() -> None:
    groups = [(0, A, 1), (A, G1, 2)]
    bound = RelaxedBound(groups, G1, sound=False)
    assert bound(0, 0) == 1 and bound(G1, 0) == 0
