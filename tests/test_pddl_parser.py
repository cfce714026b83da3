"""The PDDL parser: the model it builds, syntax errors with line and column, and every
construct the tool does not support named as such."""

from __future__ import annotations

import random
import textwrap

import pytest
from conftest import DATA
from hypothesis import given, settings
from hypothesis import strategies as st

from mmrf_cli.pddl.model import And, Atom, CostEffect, FunctionTerm, Not, Quantified, When
from mmrf_cli.pddl.parser import parse, sniff_kind

BLOCKS = DATA / "pddl" / "mmrf_blocks.pddl"


def _errors(text: str):
    return [f for f in parse(textwrap.dedent(text)).findings if f.severity == "error"]


def test_mmrf_blocks_domain_is_read_into_the_model():
    parsed = parse(BLOCKS.read_text(), BLOCKS)
    assert parsed.kind == "domain" and parsed.findings == ()
    d = parsed.domain
    assert d.name == "mmrf-blocks"
    assert [r.name for r in d.requirements][:3] == [":strips", ":typing", ":negative-preconditions"]
    assert [(t.name, t.types) for t in d.types] == [
        ("surface", ("object",)),
        ("block", ("surface",)),
        ("region", ("surface",)),
    ]
    assert [p.name for p in d.predicates] == [
        "holding",
        "hand-empty",
        "gripper-on",
        "on",
        "in",
        "on-table",
    ]
    on = d.predicates[3]
    assert [(p.name, p.types) for p in on.params] == [("?top", ("block",)), ("?bottom", ("block",))]
    assert [a.name for a in d.actions] == ["move_free", "pick", "move_hold", "place"]
    pick = d.actions[1]
    assert (pick.line, pick.column) == (22, 3)
    clauses = pick.precondition.parts
    assert clauses[0] == Atom("hand-empty", (), 24, 24)
    assert type(clauses[2]) is Not and type(clauses[2].body) is Quantified
    place = d.actions[3]
    assert any(type(p) is When for p in place.effect.parts)


def test_problem_is_read_with_objects_init_and_goal():
    path = DATA / "pddl" / "mmrf_blocks_stack.pddl"
    parsed = parse(path.read_text(), path)
    assert parsed.kind == "problem" and parsed.findings == ()
    p = parsed.problem
    assert (p.name, p.domain_name) == ("mmrf-blocks-stack", "mmrf-blocks")
    assert [(o.name, o.types) for o in p.objects][-1] == ("left", ("region",))
    assert str(p.init[1]) == "(on-table red)"
    assert [str(a) for a in p.goal.parts] == ["(on green red)", "(hand-empty)"]


def test_action_costs_are_read():
    (action,) = parse(
        textwrap.dedent("""\
        (define (domain c) (:requirements :action-costs)
          (:predicates (p)) (:functions (total-cost) (len ?x))
          (:action a :parameters (?x) :effect (and (p) (increase (total-cost) (len ?x)))))
        """)
    ).domain.actions
    cost = action.effect.parts[1]
    assert type(cost) is CostEffect and type(cost.amount) is FunctionTerm
    assert cost.amount.name == "len"


def test_kind_is_judged_by_content():
    assert sniff_kind("; (define (problem x))\n(DEFINE (Domain x))") == "domain"
    assert sniff_kind("(define (problem x) (:domain y))") == "problem"
    assert sniff_kind("hello") == "unknown"


@pytest.mark.parametrize(
    ("text", "line", "column", "message"),
    [
        (
            "(define (domain d)\n  (:predicates (p))\n  (:action a :effect (p))",
            1,
            1,
            "never closed",
        ),
        ("(define (domain d))\n  (:predicates (p)))", 2, 20, "')' closes nothing"),
        (
            "(define (domain d)\n  (:predicates (p))\n  (:action a :effect (p))\n  oops)",
            4,
            3,
            "oops",
        ),
        ("(define (domain d)\n  (:action a\n    :parameters (x)\n    :effect (p)))", 3, 18, "'x'"),
        ("(define (domain d)\n  (:action a\n    :effect (p)\n    :cost 3))", 4, 5, "':cost'"),
        ("(define (domain d)\n  (:predicates (p ?x -)))", 2, 22, "type missing after '-'"),
        ("(define (domain d)\n  (:typez a))", 2, 4, "unknown domain section ':typez'"),
        ("(define (domain d)\n  (:action a :parameters (?x)))", 2, 3, "no :effect"),
        ("(define (domain d)\n  (:action a :effect (and (p) foo)))", 2, 31, "got 'foo'"),
        (
            "(define (domain d)\n  (:action a :precondition (not (p) (q)) :effect ()))",
            2,
            28,
            "'not'",
        ),
        ("(in-package :x)\n(define (domain d))", 1, 1, "outside the (define ...)"),
        ("(define (problem p)\n  (:domain d)\n  (:goal (p))\n  (:init))", 4, 3, "before :goal"),
        ("(define (problem p)\n  (:domain d)\n  (:init))", 1, 1, "no :goal"),
        ("(define (problem p) (:domain d) (:init (p)) (:goal (p) (q)))", 1, 45, "one condition"),
        ("(define (frob x))", 1, 9, "(domain NAME) or (problem NAME)"),
    ],
)
def test_syntax_errors_name_line_and_column(text, line, column, message):
    errors = _errors(text)
    assert any((f.line, f.column) == (line, column) and message in f.message for f in errors), [
        (f.line, f.column, f.message) for f in errors
    ]


def test_missing_paren_in_an_ipc_domain_points_at_the_action(ipc_corpus):
    text = (ipc_corpus / "ipc-2000" / "blocks-strips-typed" / "domain.pddl").read_text()
    lines = text.splitlines()
    # the :action pick-up's effect line ends its action: drop one ')'
    index = next(i for i, ln in enumerate(lines) if "(:action pick-up" in ln)
    end = next(i for i in range(index, len(lines)) if lines[i].rstrip().endswith(")))"))
    lines[end] = lines[end].rstrip()[:-1]
    errors = _errors("\n".join(lines))
    assert len(errors) == 1, errors
    assert errors[0].line == index + 1 and "lacks its ')'" in errors[0].message
    assert errors[0].code == "unbalanced-parentheses"


@pytest.mark.parametrize(
    ("text", "line", "construct"),
    [
        (
            "(define (domain d)\n  (:durative-action a :parameters () :duration (= ?duration 1)))",
            2,
            "unsupported: durative actions (:durative-action)",
        ),
        (
            "(define (domain d) (:requirements\n  :durative-actions))",
            2,
            "unsupported: durative actions (:durative-actions requirement)",
        ),
        (
            "(define (domain d) (:requirements :strips\n  :fluents))",
            2,
            "unsupported: numeric fluents (:fluents requirement)",
        ),
        ("(define (domain d) (:requirements :time))\n", 1, "processes and events (PDDL+)"),
        (
            "(define (domain d)\n  (:process p :parameters () :precondition () :effect ()))",
            2,
            "unsupported: processes (PDDL+)",
        ),
        (
            "(define (domain d)\n  (:event e :parameters () :precondition () :effect ()))",
            2,
            "unsupported: events (PDDL+)",
        ),
        (
            "(define (domain d) (:functions (fuel))\n  (:action a :precondition\n"
            "   (>= (fuel) 1) :effect ()))",
            3,
            "unsupported: numeric fluents (numeric comparison (>= ...))",
        ),
        (
            "(define (domain d) (:functions (fuel))\n  (:action a :effect\n"
            "   (decrease (fuel) 1)))",
            3,
            "unsupported: numeric fluents (decrease of (fuel)",
        ),
        (
            "(define (domain d) (:functions (fuel))\n  (:action a :effect\n"
            "   (increase (fuel) 1)))",
            3,
            "unsupported: numeric fluents (increase of (fuel)",
        ),
        (
            "(define (domain d) (:functions (f))\n  (:action a :effect (assign (f) 2)))",
            2,
            "unsupported: numeric fluents (assign of (f)",
        ),
        (
            "(define (domain d) (:functions (total-cost))\n  (:action a :effect\n"
            "   (increase (total-cost) (+ 1 2))))",
            3,
            "unsupported: numeric fluents (arithmetic",
        ),
        (
            "(define (domain d) (:functions (total-cost))\n  (:action a :effect\n"
            "   (increase (total-cost) 2.5)))",
            3,
            "unsupported: fractional numbers (2.5",
        ),
        (
            "(define (domain d) (:functions\n  (loc ?x) - place))",
            2,
            "unsupported: object fluents (function loc - place)",
        ),
        (
            "(define (domain d) (:predicates (p ?x))\n  (:action a :effect (p (f ?x))))",
            2,
            "unsupported: object fluents (a function term as argument)",
        ),
        (
            "(define (domain d) (:predicates (p))\n  (:action a :precondition\n"
            "   (preference p1 (p)) :effect ()))",
            3,
            "unsupported: preferences",
        ),
        (
            "(define (domain d)\n  (:constraints (always (p))))",
            2,
            "unsupported: state-trajectory constraints (:constraints)",
        ),
        (
            "(define (domain d) (:types a b)\n"
            "  (:action x :parameters (?v - (either a b)) :effect ()))",
            2,
            "unsupported: 'either' types in action parameters",
        ),
        (
            "(define (domain d)\n  (:action a :parameters (?x)\n   :vars (?y) :effect ()))",
            3,
            "unsupported: action variables (PDDL 1.2) (:vars",
        ),
        (
            "(define (domain d)\n  (:axiom :vars (?x) :context (p ?x) :implies (q ?x)))",
            2,
            "unsupported: domain axioms (PDDL 1.2)",
        ),
        (
            "(define (domain d) (:predicates (p))\n  (:action a :precondition\n"
            "   (at start (p)) :effect ()))",
            3,
            "unsupported: durative actions (timed condition",
        ),
        (
            "(define (problem p) (:domain d) (:init\n  (at 10 (p))) (:goal (p)))",
            2,
            "unsupported: timed initial literals (at 10 ...)",
        ),
        (
            "(define (problem p) (:domain d) (:init) (:goal (p))\n  (:constraints (always (p))))",
            2,
            "unsupported: state-trajectory constraints (:constraints)",
        ),
        (
            "(define (problem p) (:domain d) (:init) (:goal (p))\n"
            "  (:metric minimize (total-time)))",
            2,
            "unsupported: a metric other than total-cost",
        ),
        (
            "(define (problem p) (:domain d) (:init\n  (= (f) 1.5)) (:goal (p)))",
            2,
            "unsupported: fractional numbers (1.5",
        ),
        (
            "(define (problem p) (:domain d) (:init) (:goal\n  (preference g (p))))",
            2,
            "unsupported: preferences",
        ),
    ],
)
def test_unsupported_constructs_are_named(text, line, construct):
    errors = _errors(text)
    hits = [f for f in errors if construct in f.message]
    assert hits, [f.message for f in errors]
    assert hits[0].line == line and hits[0].code == "unsupported"


def test_declaring_the_number_type_is_an_error():
    (error,) = _errors("(define (domain d)\n  (:types number agent))")
    assert (error.line, error.column, error.code) == (2, 11, "reserved-type")


def test_unknown_requirement_suggests_the_closest():
    (error,) = _errors("(define (domain d) (:requirements :strips\n  :typeing))")
    assert (error.line, error.column) == (2, 3)
    assert "unknown requirement ':typeing'" in error.message and "':typing'" in error.message


def test_equality_and_at_predicate_are_not_mistaken_for_unsupported_constructs():
    text = """\
    (define (domain d) (:requirements :equality)
      (:predicates (at ?x ?y))
      (:action a :parameters (?x ?y) :precondition (and (at ?x ?y) (not (= ?x ?y)))
       :effect (at ?y ?x)))
    """
    assert _errors(text) == []


_TOKENS = [
    "(",
    ")",
    " ",
    "\n",
    "-",
    "?x",
    "and",
    "not",
    "forall",
    "when",
    "either",
    "=",
    "1.5",
    ":action",
    ":parameters",
    ":effect",
    "increase",
    "(total-cost)",
    ":types",
    "at",
    "10",
    "(either a b)",
    "exists",
    "(?x - t)",
    "imply",
    ":derived",
    "\x00",
    "\u00e9",
    ";",
]


@given(st.lists(st.sampled_from(_TOKENS), max_size=120))
@settings(max_examples=300, deadline=None)
def test_parser_never_raises_on_random_token_soup(tokens):
    for head in ("(define (domain d) ", "(define (problem p) (:domain d) ", ""):
        parse(head + " ".join(tokens))


@given(st.integers(0, 2**32 - 1))
@settings(max_examples=150, deadline=None)
def test_parser_never_raises_on_mutated_ipc_files(seed):
    from conftest import IPC_CORPUS

    files = sorted(IPC_CORPUS.glob("*/*/*.pddl"))
    if not files:
        pytest.fail(f"IPC corpus not found at {IPC_CORPUS}")
    rng = random.Random(seed)
    text = rng.choice(files).read_text(encoding="latin-1")
    for _ in range(rng.randint(1, 8)):
        i = rng.randrange(len(text) + 1)
        op = rng.random()
        if op < 0.4:
            text = text[:i] + rng.choice(_TOKENS) + text[i:]
        elif op < 0.8:
            text = text[:i] + text[i + rng.randint(1, 30) :]
        else:
            text = text[:i]
    parsed = parse(text)
    assert parsed.kind in ("domain", "problem", "unknown")
    assert all(f.line >= 0 for f in parsed.findings)


def test_empty_effect_and_precondition_are_fine():
    d = parse("(define (domain d) (:action a :precondition () :effect ()))").domain
    assert d.actions[0].effect == And((), 1, 56)


def test_kind_is_judged_after_a_comment_ended_by_a_lone_carriage_return():
    assert sniff_kind("; domain of old Mac\r(define (domain d))") == "domain"
