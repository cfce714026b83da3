"""PDDL requirements: which ones the tool supports, which constructs it does not, and which
requirement declares each language feature.

The supported set is what Fast Downward's translator accepts (STRIPS, ADL, derived predicates
and action costs); every other requirement of PDDL 1.2 to 3.1 and PDDL+ names a construct the
tool cannot plan with.
"""

from __future__ import annotations

#: Requirements the tool supports.
SUPPORTED_REQUIREMENTS: frozenset[str] = frozenset(
    {
        ":strips",
        ":adl",
        ":typing",
        ":negation",
        ":equality",
        ":negative-preconditions",
        ":disjunctive-preconditions",
        ":existential-preconditions",
        ":universal-preconditions",
        ":quantified-preconditions",
        ":conditional-effects",
        ":derived-predicates",
        ":action-costs",
    }
)

#: Requirements of PDDL 1.2-3.1 and PDDL+ the tool does not support -> the construct they name.
UNSUPPORTED_REQUIREMENTS: dict[str, str] = {
    ":durative-actions": "durative actions",
    ":duration-inequalities": "duration inequalities",
    ":continuous-effects": "continuous effects",
    ":fluents": "numeric fluents",
    ":numeric-fluents": "numeric fluents",
    ":object-fluents": "object fluents",
    ":preferences": "preferences",
    ":constraints": "state-trajectory constraints",
    ":timed-initial-literals": "timed initial literals",
    ":goal-utilities": "goal utilities (net-benefit planning)",
    ":time": "processes and events (PDDL+)",
    ":domain-axioms": "domain axioms (PDDL 1.2)",
    ":safety-constraints": "safety constraints (PDDL 1.2)",
    ":expression-evaluation": "expression evaluation (PDDL 1.2)",
    ":open-world": "open-world semantics (PDDL 1.2)",
    ":true-negation": "true negation (PDDL 1.2)",
    ":ucpop": "UCPOP extensions (PDDL 1.2)",
    ":action-expansions": "action expansions (PDDL 1.2)",
    ":foreach-expansions": "foreach expansions (PDDL 1.2)",
    ":dag-expansions": "DAG expansions (PDDL 1.2)",
    ":subgoals-through-axioms": "subgoals through axioms (PDDL 1.2)",
}

#: Features the parser records -> the requirements that declare them (any one suffices).
FEATURE_REQUIREMENTS: dict[str, frozenset[str]] = {
    "typing": frozenset({":typing", ":adl"}),
    "negative-preconditions": frozenset({":negative-preconditions", ":negation", ":adl"}),
    "disjunctive-preconditions": frozenset({":disjunctive-preconditions", ":adl"}),
    "existential-preconditions": frozenset(
        {":existential-preconditions", ":quantified-preconditions", ":adl"}
    ),
    "universal-preconditions": frozenset(
        {":universal-preconditions", ":quantified-preconditions", ":adl"}
    ),
    "conditional-effects": frozenset({":conditional-effects", ":adl"}),
    "equality": frozenset({":equality", ":adl"}),
    "derived-predicates": frozenset({":derived-predicates"}),
    "action-costs": frozenset({":action-costs"}),
}

#: How each feature is written, for the undeclared-requirement warning.
FEATURE_SYNTAX: dict[str, str] = {
    "typing": "types (- type)",
    "negative-preconditions": "a negative condition (not ...)",
    "disjunctive-preconditions": "a disjunctive condition (or/imply ...)",
    "existential-preconditions": "an existential condition (exists ...)",
    "universal-preconditions": "a universal condition (forall ...)",
    "conditional-effects": "a conditional or universal effect (when/forall ...)",
    "equality": "equality (= ...)",
    "derived-predicates": "a derived predicate (:derived ...)",
    "action-costs": "action costs (total-cost)",
}
