"""Tests of mmrf_cli.scenario.goal: the goal's facts, their arguments and contradictions."""

from __future__ import annotations

import pytest
from scenario_text import BASE, check, findings_of

# -- errors: goal ---------------------------------------------------------------------------------


def test_goal_names_an_unknown_block() -> None:
    f = check(
        "- on blue green",
        "- on bleu green",
        "goal[1]",
        "unknown block 'bleu'",
        "did you mean 'blue'?",
    )
    assert f.code == "unknown-name"


def test_goal_argument_of_the_wrong_kind() -> None:
    check(
        "- on blue green",
        "- in blue green",
        "goal[1]",
        "'green' is a block",
        "needs a region",
        "left, right",
    )
    check("- on blue green", "- on blue left", "goal[1]", "'left' is a region", "needs a block")


def test_goal_arity_and_unknown_predicate() -> None:
    check("- on blue green", "- on blue", "goal[1]", "on takes 2 arguments", "'on <block> <block>'")
    check("- on blue green", "- hand-empty blue", "goal[1]", "takes 0 arguments")
    check("- on blue green", "- onn blue green", "goal[1]", "did you mean 'on'?", "on-table")
    check("- on blue green", "- 3", "goal[1]", "expected a predicate", "'in <block> <region>'")


@pytest.mark.parametrize(
    ("new", "says"),
    [
        ("- on green blue", "green can stand on one thing only"),
        ("- on-table green", "green can stand on one thing only"),
        ("- on yellow red", "only one block fits on red"),
        ("- on green red", "already goal[0]"),
        ("- on red blue", "the 'on' goals form a circle (red on blue on green on red)"),
        ("- holding blue", "blue is held"),
    ],
)
def test_contradictory_goals(new: str, says: str) -> None:
    text = BASE.replace("  - on blue green\n", f"  - on blue green\n  {new}\n")
    (f,) = findings_of(text)
    assert f.code in ("contradiction", "duplicate-goal") and says in f.message, f
    assert (f.key, f.line) == ("goal[2]", 13), f  # the later of the goals that clash
    check("- on blue green", "- on blue blue", "goal[1]", "cannot be on itself")


def test_regions_in_goals() -> None:
    text = BASE.replace("  - on blue green\n", "  - in blue left\n  - in blue right\n")
    (f,) = findings_of(text)
    assert (f.key, f.line) == ("goal[2]", 13) and "one region only" in f.message
