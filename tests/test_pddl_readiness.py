"""MMRF readiness: actions -> subtask types, predicates -> State Evaluator rules."""

from __future__ import annotations

import pytest
from conftest import DATA, PDDL_DIR

from mmrf_cli.pddl.parser import parse
from mmrf_cli.pddl.readiness import check_readiness, subtask_type_of


def test_the_mmrf_blocks_domain_is_ready():
    readiness = check_readiness(parse((DATA / "pddl" / "mmrf_blocks.pddl").read_text()).domain)
    assert readiness.ready and readiness.findings == ()
    assert readiness.actions == {
        "move_free": "move_free",
        "pick": "pick",
        "move_hold": "move_hold",
        "place": "place",
    }
    assert set(readiness.predicates.values()) == {
        "holding",
        "hand-empty",
        "gripper-on",
        "on",
        "in",
        "on-table",
    }
    assert readiness.summary()[-1] == "MMRF-ready"


@pytest.mark.parametrize(
    ("name", "expected"),
    [
        ("Move-Free", "move_free"),
        ("PICK", "pick"),
        ("move_hold", "move_hold"),
        ("place_on_table", "place"),
        ("pick-up", "pick"),
        ("unstack", None),
        ("picks", None),
    ],
)
def test_action_names_match_a_type_or_a_form_of_it(name, expected):
    assert subtask_type_of(name) == expected


def test_the_project_blocks_domain_is_ready():
    readiness = check_readiness(parse((PDDL_DIR / "blocks.pddl").read_text()).domain, strict=True)
    assert readiness.ready, readiness.findings
    assert readiness.actions["place_in"] == "place"
    assert readiness.predicates["clear"] == "solver"


def test_an_ipc_domain_lists_what_mmrf_cannot_handle(ipc_corpus):
    path = ipc_corpus / "ipc-2000" / "logistics-strips-typed" / "domain.pddl"
    text = path.read_text()
    readiness = check_readiness(parse(text, path).domain)
    assert not readiness.ready
    found = {f.key: f for f in readiness.findings}
    actions = [
        "load-truck",
        "load-airplane",
        "unload-truck",
        "unload-airplane",
        "drive-truck",
        "fly-airplane",
    ]
    assert set(found) == {f"action {a}" for a in actions} | {
        "predicate in-city",
        "predicate at",
    }
    assert all(f.severity == "note" for f in found.values())
    lines = text.splitlines()
    assert found["action drive-truck"].line == 1 + next(
        i for i, ln in enumerate(lines) if "(:action DRIVE-TRUCK" in ln
    )
    # in takes (block, region) in the State Evaluator: logistics' (in ?obj ?vehicle) matches
    assert readiness.predicates["in"] == "in"
    summary = readiness.summary()
    assert summary[0] == f"actions mapped to subtask types: 0/6 (none for: {', '.join(actions)})"
    assert summary[1] == "predicates with a State Evaluator rule: 1/3 (none for: in-city, at)"
    assert summary[2] == "subtask types without an action: move_free, move_hold, pick, place, push"


def test_strict_readiness_makes_the_findings_errors_and_checks_arity():
    text = """(define (domain d) (:predicates (Hand_Empty) (on ?x) (glued ?x))
      (:action PICK :parameters (?x) :effect (glued ?x)))"""
    readiness = check_readiness(parse(text).domain, strict=True)
    assert readiness.actions == {"pick": "pick"}
    assert readiness.predicates == {"hand_empty": "hand-empty", "on": None, "glued": None}
    by_key = {f.key: f for f in readiness.findings}
    assert all(f.severity == "error" for f in by_key.values())
    assert (
        "has 1 parameters but the State Evaluator rule 'on' takes 2"
        in by_key["predicate on"].message
    )
    assert "has no State Evaluator rule" in by_key["predicate glued"].message


def test_the_projects_domain_is_valid_and_ready_under_strict_readiness():
    """`mmrf validate --mmrf pddl/blocks.pddl` passes: every action a subtask type, every
    predicate a State Evaluator rule or the TAMP Solver's own."""
    import subprocess
    import sys

    domain = PDDL_DIR / "blocks.pddl"
    readiness = check_readiness(parse(domain.read_text()).domain)
    assert readiness.ready
    assert {readiness.actions[a] for a in ("place", "place_in", "place_on_table")} == {"place"}
    run = subprocess.run(
        [sys.executable, "-m", "mmrf_cli.cli", "validate", "--mmrf", str(domain)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert run.returncode == 0, run.stdout + run.stderr
    assert "MMRF-ready" in run.stdout and "valid" in run.stdout
