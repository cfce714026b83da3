"""Semantic checks: undefined names, arity, types, requirements; problems against domains."""

from __future__ import annotations

import textwrap

import pytest
from conftest import DATA

from mmrf_cli.pddl.checker import check_domain, check_problem
from mmrf_cli.pddl.parser import parse

DOMAIN = """\
(define (domain world)
  (:requirements :strips :typing :negative-preconditions)
  (:types block - object)
  (:constants table - object)
  (:predicates (on ?x - block ?y - object) (clear ?x - object) (holding ?x - block))
  (:action stack
    :parameters (?x - block ?y - block)
    :precondition (and (holding ?x) (clear ?y))
    :effect (and (on ?x ?y) (not (holding ?x)) (not (clear ?y)))))
"""


def _domain_findings(text: str):
    parsed = parse(textwrap.dedent(text))
    assert parsed.domain is not None, parsed.findings
    return [*parsed.findings, *check_domain(parsed.domain)]


def _problem_findings(problem: str, domain: str = DOMAIN):
    d = parse(textwrap.dedent(domain)).domain
    parsed = parse(textwrap.dedent(problem))
    assert parsed.problem is not None, parsed.findings
    return [*parsed.findings, *check_problem(parsed.problem, d)]


def _at(text: str, line: int, needle: str, occurrence: int = 0) -> tuple[int, int]:
    """(line, column) of the ``occurrence``-th ``needle`` on a line of ``text``."""
    row = textwrap.dedent(text).splitlines()[line - 1]
    column = -1
    for _ in range(occurrence + 1):
        column = row.index(needle, column + 1)
    return line, column + 1


def _one(findings, code, severity="error"):
    hits = [f for f in findings if f.code == code and f.severity == severity]
    assert len(hits) == 1, [(f.line, f.column, f.code, f.message) for f in findings]
    return hits[0]


def test_a_correct_domain_and_problem_have_no_findings():
    assert _domain_findings(DOMAIN) == []
    problem = """\
    (define (problem p) (:domain world)
      (:objects a b - block)
      (:init (holding a) (clear b) (clear table))
      (:goal (on a b)))
    """
    assert _problem_findings(problem) == []


def test_the_mmrf_blocks_domain_has_no_findings():
    path = DATA / "pddl" / "mmrf_blocks.pddl"
    parsed = parse(path.read_text(), path)
    assert check_domain(parsed.domain) == []


@pytest.mark.parametrize(
    ("old", "new", "code", "line", "needle", "message"),
    [
        ("?y - block)\n", "?y - blok)\n", "undefined-type", 7, "blok", "did you mean 'block'"),
        ("(clear ?y))", "(clearr ?y))", "undefined-predicate", 8, "(clearr", "'clearr'"),
        ("(on ?x ?y)", "(on ?x floor)", "undefined-constant", 9, "floor", "'floor'"),
        ("(holding ?x) (clear", "(holding ?z) (clear", "undefined-variable", 8, "?z", "'?z'"),
        ("(clear ?y))", "(clear ?y ?x))", "arity", 8, "(clear", "takes 1 argument, got 2"),
        ("(on ?x ?y)", "(on ?x)", "arity", 9, "(on", "takes 2 arguments, got 1"),
        ("table - object)", "table - thing)", "undefined-type", 4, "thing", "'thing'"),
    ],
)
def test_domain_errors_name_the_line(old, new, code, line, needle, message):
    assert old in DOMAIN
    text = DOMAIN.replace(old, new, 1)
    f = _one(_domain_findings(text), code)
    assert (f.line, f.column) == _at(text, line, needle)
    assert message in f.message


def test_quantified_variables_are_in_scope_only_inside_their_quantifier():
    text = DOMAIN.replace(
        "(and (holding ?x) (clear ?y))",
        "(and (holding ?x) (forall (?z - block) (not (on ?z ?y))) (clear ?z))",
    ).replace(":negative-preconditions", ":negative-preconditions :universal-preconditions")
    f = _one(_domain_findings(text), "undefined-variable")
    assert (f.line, f.column) == _at(text, 8, "?z", 2)


def test_undeclared_requirements_are_warnings_at_their_first_use():
    text = DOMAIN.replace(":strips :typing :negative-preconditions", ":strips").replace(
        "(clear ?y))", "(not (on ?y ?x)))", 1
    )
    findings = _domain_findings(text)
    assert [f.severity for f in findings] == ["warning", "warning"]
    typing, negation = findings
    assert ":typing" in typing.message and ":negative-preconditions" in negation.message
    assert (typing.line, typing.column) == _at(text, 3, "(:types")
    assert (negation.line, negation.column) == _at(text, 8, "not")


def test_adl_covers_its_features():
    text = DOMAIN.replace(":strips :typing :negative-preconditions", ":adl").replace(
        "(clear ?y))", "(or (clear ?y) (= ?y ?x)))", 1
    )
    assert _domain_findings(text) == []


def test_a_variable_of_a_disjoint_type_is_a_warning():
    text = (
        DOMAIN.replace("(:types block - object)", "(:types block hand - object)")
        .replace("?y - block)\n", "?y - hand)\n")
        .replace("(on ?x ?y)", "(holding ?y)")
    )
    f = _one(_domain_findings(text), "type-mismatch", "warning")
    assert (f.line, f.column) == _at(text, 9, "?y")


def test_a_type_used_as_a_unary_predicate_is_accepted_in_conditions():
    text = DOMAIN.replace("(and (holding ?x) (clear ?y))", "(and (holding ?x) (block ?y))")
    assert _domain_findings(text) == []


def test_effects_on_derived_predicates_and_equality_are_errors():
    text = """\
    (define (domain d) (:requirements :derived-predicates :equality)
      (:predicates (p ?x) (q ?x))
      (:derived (q ?x) (p ?x))
      (:action a :parameters (?x) :effect (and (q ?x) (= ?x ?x))))
    """
    findings = _domain_findings(text)
    assert sorted((f.line, f.column) for f in findings if f.code == "bad-effect") == [
        _at(text, 4, "(q ?x)"),
        _at(text, 4, "(= ?x"),
    ]


def test_derived_predicate_arity_must_match_its_declaration():
    text = """\
    (define (domain d) (:requirements :derived-predicates)
      (:predicates (p ?x) (q ?x))
      (:derived (q ?x ?y) (p ?x)))
    """
    f = _one(_domain_findings(text), "arity")
    assert (f.line, f.column) == _at(text, 3, "(q ?x ?y)")


def test_a_type_cycle_is_an_error():
    text = "(define (domain d) (:requirements :typing) (:types a - b b - a c))"
    findings = _domain_findings(text)
    cyclic = [f for f in findings if f.code == "type-cycle"]
    assert sorted(f.message.split("'")[1] for f in cyclic) == ["a", "b"]


PROBLEM = """\
(define (problem p) (:domain world)
  (:objects a b - block)
  (:init (holding a) (clear b))
  (:goal (on a b)))
"""


@pytest.mark.parametrize(
    ("old", "new", "code", "line", "needle", "message"),
    [
        ("(:domain world)", "(:domain wrld)", "domain-mismatch", 1, "wrld", "'wrld'"),
        ("a b - block", "a b - blok", "undefined-type", 2, "blok", "'blok'"),
        ("(clear b))", "(clean b))", "undefined-predicate", 3, "(clean", "'clean'"),
        ("(clear b))", "(clear b a))", "arity", 3, "(clear", "takes 1 argument, got 2"),
        ("(holding a)", "(holding c)", "undefined-object", 3, "c)", "'c'"),
        ("(on a b)", "(on a d)", "undefined-object", 4, "d)", "'d'"),
        ("(holding a)", "(holding table)", "type-mismatch", 3, "table", "of type object"),
        ("(on a b)", "(on table b)", "type-mismatch", 4, "table", "expects block"),
        ("(on a b)", "(on ?x b)", "undefined-variable", 4, "?x", "'?x'"),
        ("a b - block", "a b table - block", "duplicate", 2, "table", "already a constant"),
        ("a b - block", "a b a - block", "duplicate", 2, "a -", "declared twice"),
        (
            "(clear b))",
            "(clear b) (not (clear b)))",
            "contradiction",
            3,
            "(clear b)))",
            "both true and false",
        ),
    ],
)
def test_problem_errors_name_the_line(old, new, code, line, needle, message):
    assert old in PROBLEM
    text = PROBLEM.replace(old, new, 1)
    f = _one(_problem_findings(text), code)
    assert (f.line, f.column) == _at(text, line, needle)
    assert message in f.message


def test_quantified_goals_are_checked_with_their_variables():
    problem = PROBLEM.replace("(:goal (on a b))", "(:goal (forall (?v - block) (clear ?v)))")
    assert [f for f in _problem_findings(problem) if f.severity == "error"] == []


def test_problem_requirement_warnings_count_the_domain_requirements():
    problem = PROBLEM.replace("(:goal (on a b))", "(:goal (not (on a b)))")
    assert _problem_findings(problem) == []
    no_negation = DOMAIN.replace(":negative-preconditions", "").replace(
        "(not (holding ?x)) (not (clear ?y))", "(not (holding ?x))"
    )
    findings = _problem_findings(problem, no_negation)
    assert [f.code for f in findings] == ["requirement"]
    assert findings[0].line == 4


def test_fluent_values_are_checked_against_functions():
    domain = """\
    (define (domain c) (:requirements :action-costs)
      (:predicates (p)) (:functions (total-cost) (len ?x ?y))
      (:action a :parameters (?x ?y) :effect (and (p) (increase (total-cost) (len ?x ?y)))))
    """
    problem = """\
    (define (problem q) (:domain c) (:objects u v)
      (:init (= (total-cost) 0) (= (len u v) 3) (= (len u v) 4) (= (width u) 1))
      (:goal (p)) (:metric minimize (total-cost)))
    """
    findings = _problem_findings(problem, domain)
    assert _one(findings, "contradiction").column == _at(problem, 2, "(= (len u v) 4)")[1]
    assert _one(findings, "undefined-function").column == _at(problem, 2, "(width")[1]
