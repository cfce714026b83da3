"""Plan files and their replay: the first failing step and literal, unmet goals, costs; plans
found by the real Fast Downward replay as valid."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
from conftest import DATA

from mmrf_cli.pddl.parser import parse
from mmrf_cli.pddl.plan import ReplayStatus, read_plan, replay, replay_findings

DOMAIN = parse((DATA / "pddl" / "mmrf_blocks.pddl").read_text()).domain
PROBLEM = parse((DATA / "pddl" / "mmrf_blocks_stack.pddl").read_text()).problem
GOOD = "(move_free green)\n(pick green)\n(move_hold green red)\n(place green red)\n"


def _replay(plan: str, domain=DOMAIN, problem=PROBLEM):
    return replay(domain, problem, read_plan(textwrap.dedent(plan)).steps)


def test_plan_lines_comments_step_numbers_durations_and_cost():
    plan = read_plan(
        "; found by X\n0: (PICK a)\n\n1.5: (place a b) [2.0]\n(noop) ; why\n"
        "; cost = 3 (unit cost)\n"
    )
    assert [(str(s), s.line) for s in plan.steps] == [
        ("(pick a)", 2),
        ("(place a b)", 4),
        ("(noop)", 5),
    ]
    assert plan.stated_cost == 3 and plan.findings == ()


def test_a_line_that_is_not_a_step_is_reported_with_its_line():
    plan = read_plan("(pick a)\n  pick b\n(place a b\n")
    assert [(f.line, f.column) for f in plan.findings] == [(2, 3), (3, 1)]


def test_a_good_plan_reaches_the_goal():
    result = _replay(GOOD)
    assert result.status is ReplayStatus.VALID
    assert (result.applied, result.cost) == (4, 4)


def test_the_first_failing_step_names_its_false_precondition_literal():
    result = _replay("(move_free green)\n(pick green)\n(pick red)\n(place green red)\n")
    assert result.status is ReplayStatus.PRECONDITION_FAILED
    assert (result.applied, result.step.line) == (2, 3)
    assert result.reason == "precondition (hand-empty) is false"
    (finding,) = replay_findings(result, read_plan(GOOD), Path("p.plan"))
    assert finding.line == 3 and finding.message.startswith("step 3 (pick red): precondition")


def test_a_negative_precondition_that_fails_names_the_true_atom():
    result = _replay("(move_free green)\n(move_free green)\n")
    assert result.step.line == 2
    assert (
        result.reason
        == "precondition (not (gripper-on green)) is false: (gripper-on green) is true"
    )


def test_a_negated_existential_precondition_names_its_witness():
    result = _replay(GOOD + "(pick red)\n")
    assert result.step.line == 5
    assert result.reason.endswith("is false: ?other = green satisfies it")


def test_an_existential_precondition_that_fails_is_named():
    either = "(or (forall (?m - node) (not (lit ?m)))\n                      (exists"
    assert either in ADL
    domain = parse(ADL.replace(either, "(and (exists")).domain
    result = _replay("(light n1)\n", domain, parse(ADL_PROBLEM).problem)
    assert result.step.line == 1
    assert "no ?m satisfies the (exists ...) at line 8" in result.reason


def test_unmet_goal_facts_are_listed():
    result = _replay("(move_free green)\n(pick green)\n")
    assert result.status is ReplayStatus.GOAL_NOT_REACHED
    assert result.unmet == ("(on green red) is false", "(hand-empty) is false")
    (finding,) = replay_findings(result, read_plan("(move_free green)\n(pick green)\n"), None)
    assert finding.line == 2 and "(on green red) is false; (hand-empty) is false" in finding.message


@pytest.mark.parametrize(
    ("plan", "reason"),
    [
        ("(move_free green)\n(pik green)\n", "unknown action 'pik'; did you mean 'pick'?"),
        ("(move_free green)\n(pick green red)\n", "action 'pick' takes 1 arguments (?b), got 2"),
        ("(move_free green)\n(pick purple)\n", "unknown object 'purple' for ?b"),
        ("(move_free left)\n", "object 'left' is of type region but ?to expects block"),
    ],
)
def test_bad_steps_are_named_with_their_line(plan, reason):
    result = _replay(plan)
    assert result.status is ReplayStatus.BAD_STEP
    assert result.step.line == plan.count("\n")
    assert result.reason.startswith(reason)


def test_conditional_and_universal_effects_apply():
    problem = parse(
        (DATA / "pddl" / "mmrf_blocks_stack.pddl")
        .read_text()
        .replace(
            "(:goal (and (on green red) (hand-empty)))",
            "(:goal (and (in green left) (on-table green) (not (on green left))))",
        )
    ).problem
    plan = "(move_free green)\n(pick green)\n(move_hold green left)\n(place green left)\n"
    assert _replay(plan, problem=problem).status is ReplayStatus.VALID
    # pick's universal effect deletes (on green red) again
    stacked_then_lifted = GOOD + "(move_free green)\n(pick green)\n"
    wanted = parse(
        (DATA / "pddl" / "mmrf_blocks_stack.pddl")
        .read_text()
        .replace("(:goal (and (on green red) (hand-empty)))", "(:goal (not (on green red)))")
    ).problem
    assert _replay(stacked_then_lifted, problem=wanted).status is ReplayStatus.VALID


ADL = """\
(define (domain adl) (:requirements :adl :derived-predicates :action-costs)
  (:types node)
  (:predicates (edge ?a ?b - node) (lit ?n - node) (reach ?a ?b - node))
  (:functions (total-cost) (len ?a ?b - node))
  (:derived (reach ?a ?b - node)
    (or (edge ?a ?b) (exists (?c - node) (and (edge ?a ?c) (reach ?c ?b)))))
  (:action light :parameters (?n - node)
    :precondition (or (forall (?m - node) (not (lit ?m)))
                      (exists (?m - node) (and (lit ?m) (edge ?m ?n))))
    :effect (and (lit ?n) (increase (total-cost) 2)))
  (:action link :parameters (?a ?b - node)
    :precondition (and (not (= ?a ?b)) (imply (lit ?a) (lit ?b)))
    :effect (and (edge ?a ?b) (increase (total-cost) (len ?a ?b)))))
"""
ADL_PROBLEM = """\
(define (problem p) (:domain adl) (:objects n1 n2 n3 - node)
  (:init (= (total-cost) 0) (= (len n1 n2) 5) (= (len n2 n3) 7) (edge n2 n3))
  (:goal (and (reach n1 n3) (lit n3))) (:metric minimize (total-cost)))
"""


def test_disjunction_quantifiers_equality_derived_predicates_and_costs():
    domain, problem = parse(ADL).domain, parse(ADL_PROBLEM).problem
    result = _replay("(link n1 n2)\n(light n2)\n(light n3)\n", domain, problem)
    assert result.status is ReplayStatus.VALID, result
    assert result.cost == 5 + 2 + 2
    # n1 lights n2 only if lit n1 or nothing lit: the second light fails its disjunction
    failed = _replay("(light n1)\n(light n3)\n", domain, problem)
    assert failed.step.line == 2 and "no alternative of the (or ...)" in failed.reason
    same = _replay("(link n1 n1)\n", domain, problem)
    assert same.reason == "precondition (not (= n1 n1)) is false: (= n1 n1) is true"
    # without the link, (reach n1 n3) is not derived
    assert _replay("(light n3)\n", domain, problem).unmet == ("(reach n1 n3) is false",)


def test_a_stated_cost_that_differs_is_a_warning():
    plan = read_plan(GOOD + "; cost = 7 (unit cost)\n")
    findings = replay_findings(replay(DOMAIN, PROBLEM, plan.steps), plan, None)
    assert [f.severity for f in findings] == ["note", "warning"]


def _fast_downward() -> Path:
    spec = importlib.util.find_spec("up_fast_downward")
    assert spec is not None and spec.submodule_search_locations, "up_fast_downward not installed"
    return Path(next(iter(spec.submodule_search_locations))) / "downward" / "fast-downward.py"


@pytest.mark.parametrize(
    "folder",
    [
        "ipc-2000/blocks-strips-typed",
        "ipc-2000/elevator-adl-full-typed",  # conditional effects, quantifiers
        "ipc-2000/schedule-adl-typed",  # conditional effects, forall, negation
        "ipc-1998/assembly-round-1-adl",  # forall/exists/or preconditions
        "ipc-2004/psr-middle-derived-predicates-adl",  # derived predicates
        "ipc-2008/transport-sequential-satisficing-strips",  # fluent action costs
        "ipc-2008/openstacks-sequential-satisficing-adl",  # action costs, ADL
    ],
)
def test_fast_downward_plans_replay_as_valid(ipc_corpus, tmp_path, folder):
    domain_file, problem_file = (
        ipc_corpus / folder / "domain.pddl",
        ipc_corpus / folder / "instance-1.pddl",
    )
    subprocess.run(
        [
            sys.executable,
            str(_fast_downward()),
            "--alias",
            "lama-first",
            str(domain_file),
            str(problem_file),
        ],
        cwd=tmp_path,
        capture_output=True,
        check=True,
        timeout=300,
    )
    plan = read_plan((tmp_path / "sas_plan").read_text())
    domain, problem = parse(domain_file.read_text()).domain, parse(problem_file.read_text()).problem
    result = replay(domain, problem, plan.steps)
    assert result.status is ReplayStatus.VALID, result
    assert result.cost == plan.stated_cost
    # the plan's last step is needed: without it the goal is not reached
    assert replay(domain, problem, plan.steps[:-1]).status is not ReplayStatus.VALID


def _fd_plan(folder: Path, workdir: Path) -> Path | None:
    """Fast Downward's lama-first plan for a corpus folder's first instance, or None if it finds
    none within a short search limit."""
    workdir.mkdir()
    command = [
        sys.executable,
        str(_fast_downward()),
        "--alias",
        "lama-first",
        "--search-time-limit",
        "2",
        str(folder / "domain.pddl"),
        str(folder / "instance-1.pddl"),
    ]
    try:
        subprocess.run(command, cwd=workdir, capture_output=True, timeout=120)
    except subprocess.TimeoutExpired:
        return None
    plan = workdir / "sas_plan"
    return plan if plan.exists() else None


@pytest.mark.slow
def test_fast_downward_plans_of_the_whole_corpus_replay_as_valid(ipc_corpus, tmp_path):
    """Every plan FD finds quickly for an FD-accepted corpus domain replays as valid with FD's
    cost, and without its last step it does not reach the goal."""
    from concurrent.futures import ThreadPoolExecutor

    from fd_agreement import load_verdicts

    accepted = sorted(k for k, v in load_verdicts().items() if v["accepted"])
    with ThreadPoolExecutor(max_workers=2) as pool:
        plans = list(
            pool.map(lambda k: _fd_plan(ipc_corpus / k, tmp_path / k.replace("/", "_")), accepted)
        )
    solved = [(k, p) for k, p in zip(accepted, plans, strict=True) if p is not None]
    assert len(solved) >= 100, f"FD solved only {len(solved)} of {len(accepted)} quickly"
    wrong = []
    for key, plan_file in solved:
        folder = ipc_corpus / key
        domain = parse((folder / "domain.pddl").read_text(encoding="latin-1")).domain
        problem = parse((folder / "instance-1.pddl").read_text(encoding="latin-1")).problem
        plan = read_plan(plan_file.read_text())
        result = replay(domain, problem, plan.steps)
        if result.status is not ReplayStatus.VALID or result.cost != plan.stated_cost:
            wrong.append(
                f"{key}: {result.status.value} cost {result.cost} "
                f"(FD {plan.stated_cost}) {result.reason} {result.unmet[:2]}"
            )
        elif replay(domain, problem, plan.steps[:-1]).status is ReplayStatus.VALID:
            wrong.append(f"{key}: still valid without its last step")
    assert not wrong, "\n".join(wrong)
