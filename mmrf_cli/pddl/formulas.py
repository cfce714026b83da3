"""Reading typed lists, conditions and effects from s-expressions into the PDDL model.

:class:`FormulaReader` is the base of the domain and problem parsers: it collects findings
(never raises) and the first use of each language feature. Constructs the tool does not support
(numeric fluents beyond action costs, preferences, timed conditions, object fluents) become
``unsupported`` findings and are left out of the model.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from pathlib import Path

from mmrf_cli.errors import Finding
from mmrf_cli.pddl.model import (
    OBJECT,
    TOTAL_COST,
    And,
    Atom,
    CostEffect,
    Formula,
    FunctionTerm,
    Imply,
    Not,
    Or,
    Quantified,
    Term,
    TypedName,
    Use,
    When,
)
from mmrf_cli.pddl.sexpr import Node, SList, Word, lispify

_NUMBER = re.compile(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")
_NUMERIC_COMPARISONS = frozenset({"<", ">", "<=", ">="})
_NUMERIC_UPDATES = frozenset({"increase", "decrease", "assign", "scale-up", "scale-down"})
_ARITHMETIC = frozenset({"+", "-", "*", "/"})
_TIME_SPECIFIERS = frozenset({"start", "end", "all"})
_CONDITION_ONLY = frozenset({"or", "imply", "exists", "preference", "<", ">", "<=", ">="})


def is_number(text: str) -> bool:
    """Whether a word is a number literal (``3``, ``-2``, ``0.5``)."""
    return _NUMBER.match(text) is not None


class FormulaReader:
    """Shared state and the formula grammar of the domain and problem parsers.

    Attributes:
        path: the file, for the findings.
        findings: what was found so far.
        uses: first use of each language feature (feature -> Use).
        key: the current location for the findings, e.g. "action pick".
    """

    def __init__(self, path: Path | None) -> None:
        self.path = path
        self.findings: list[Finding] = []
        self.uses: dict[str, Use] = {}
        self.key = ""

    # -- findings ----------------------------------------------------------------------------

    def error(self, node: Node, message: str, code: str = "syntax") -> None:
        """Records an error at ``node``."""
        self.findings.append(
            Finding(self.path, node.line, self.key, message, "error", node.column, code)
        )

    def warning(self, node: Node, message: str, code: str = "") -> None:
        """Records a warning at ``node``."""
        self.findings.append(
            Finding(self.path, node.line, self.key, message, "warning", node.column, code)
        )

    def unsupported(self, node: Node, construct: str, syntax: str) -> None:
        """Records that a construct the tool cannot plan with is used at ``node``."""
        self.findings.append(
            Finding(
                self.path,
                node.line,
                self.key,
                f"unsupported: {construct} ({syntax})",
                "error",
                node.column,
                "unsupported",
            )
        )

    def use(self, feature: str, node: Node) -> None:
        """Notes the first use of a language feature."""
        if feature not in self.uses:
            self.uses[feature] = Use(feature, node.line, node.column)

    # -- lists ------------------------------------------------------------------------------

    def typed_list(
        self,
        items: Sequence[Node],
        *,
        variables: bool,
        what: str,
        either: str = "",
    ) -> list[TypedName]:
        """Reads ``a b - t c - (either u v) d``.

        Args:
            items: the list's items.
            variables: whether the names must be variables (``?x``) or must not be.
            what: what the names are, for messages ("parameter", "object", ...).
            either: "" to allow ``(either ...)``; else the context it is unsupported in.

        Names without a type are of type ``object``.

        Returns:
            The typed names, in order.
        """
        result: list[TypedName] = []
        pending: list[Word] = []
        i = 0
        while i < len(items):
            item = items[i]
            i += 1
            if type(item) is SList:
                self.error(item, f"expected a {what} name, got the list {lispify(item)}")
                continue
            if item.text == "-":
                if i >= len(items):
                    self.error(item, f"type missing after '-' in the {what} list")
                    break
                type_node = items[i]
                i += 1
                types = self._type_spec(type_node, either)
                self.use("typing", item)
                if not pending:
                    self.warning(item, f"'-' with no {what} name before it", "empty-group")
                result.extend(
                    TypedName(p.text, types, p.line, p.column, type_node.line, type_node.column)
                    for p in pending
                )
                pending = []
                continue
            if variables != item.text.startswith("?"):
                expected = "a variable (?name)" if variables else "a name (not a ?variable)"
                self.error(item, f"expected {expected} as {what}, got {item.text!r}")
                continue
            pending.append(item)
        result.extend(TypedName(p.text, (OBJECT,), p.line, p.column) for p in pending)
        return result

    def _type_spec(self, node: Node, either: str) -> tuple[str, ...]:
        """The type after '-': a word or ``(either t...)``."""
        if type(node) is Word:
            return (node.text,)
        words = node.items
        if words and type(words[0]) is Word and words[0].text == "either":
            names = tuple(w.text for w in words[1:] if type(w) is Word)
            if len(names) != len(words) - 1 or not names:
                self.error(node, f"expected (either TYPE...), got {lispify(node)}")
                return (OBJECT,)
            if either:
                self.unsupported(
                    node,
                    f"'either' types in {either}",
                    "Fast Downward accepts (either ...) only in :predicates",
                )
            return names
        self.error(node, f"expected a type name or (either TYPE...), got {lispify(node)}")
        return (OBJECT,)

    def terms(self, items: Sequence[Node]) -> tuple[Term, ...] | None:
        """The arguments of an atom; None (and findings) if one is not a plain name."""
        out: list[Term] = []
        for item in items:
            if type(item) is SList:
                self.unsupported(
                    item, "object fluents (a function term as argument)", lispify(item)
                )
                return None
            out.append(Term(item.text, item.line, item.column))
        return tuple(out)

    def atom(self, node: SList) -> Atom | None:
        """``(predicate term...)``; None (and findings) if malformed."""
        head = node.items[0]
        if type(head) is not Word:
            self.error(head, f"expected a predicate name, got the list {lispify(head)}")
            return None
        if is_number(head.text):
            self.error(head, f"expected a predicate name, got the number {head.text}")
            return None
        args = self.terms(node.items[1:])
        if args is None:
            return None
        return Atom(head.text, args, node.line, node.column)

    # -- conditions -------------------------------------------------------------------------

    def condition(self, node: Node) -> Formula:
        """Reads a condition (precondition, goal, derived body, ``when`` condition)."""
        if type(node) is Word:
            self.error(node, f"expected a condition in parentheses, got {node.text!r}")
            return And((), node.line, node.column)
        items = node.items
        if not items:
            return And((), node.line, node.column)
        head = items[0]
        if type(head) is not Word:
            self.error(
                head,
                "expected a predicate or and/or/not/imply/exists/forall, got the "
                f"list {lispify(head)}",
            )
            return And((), node.line, node.column)
        tag, args = head.text, items[1:]
        if tag == "and":
            return And(tuple(self.condition(a) for a in args), node.line, node.column)
        if tag == "or":
            self.use("disjunctive-preconditions", head)
            return Or(tuple(self.condition(a) for a in args), node.line, node.column)
        if tag == "not":
            if len(args) != 1:
                self.error(node, f"'not' takes exactly one condition, got {len(args)}")
                return And((), node.line, node.column)
            body = self.condition(args[0])
            if type(body) is not Atom or body.predicate != "=":  # (not (= ..)) is just :equality
                self.use("negative-preconditions", head)
            return Not(body, node.line, node.column)
        if tag == "imply":
            self.use("disjunctive-preconditions", head)
            if len(args) != 2:
                self.error(node, f"'imply' takes exactly two conditions, got {len(args)}")
                return And((), node.line, node.column)
            return Imply(self.condition(args[0]), self.condition(args[1]), node.line, node.column)
        if tag in ("exists", "forall"):
            self.use(
                "existential-preconditions" if tag == "exists" else "universal-preconditions", head
            )
            variables = self._quantified_variables(node, tag)
            if variables is None:
                return And((), node.line, node.column)
            return Quantified(tag, variables, self.condition(args[1]), node.line, node.column)
        if tag == "preference":
            self.unsupported(node, "preferences", "preference")
            return And((), node.line, node.column)
        if tag in _NUMERIC_COMPARISONS or (tag == "=" and self._numeric_equality(args)):
            self.unsupported(node, "numeric fluents", f"numeric comparison ({tag} ...)")
            return And((), node.line, node.column)
        if (
            tag in ("at", "over")
            and args
            and type(args[0]) is Word
            and args[0].text in _TIME_SPECIFIERS
        ):
            self.unsupported(node, "durative actions", f"timed condition ({tag} {args[0].text})")
            return And((), node.line, node.column)
        if tag == "=":
            self.use("equality", head)
            if len(args) != 2:
                self.error(node, f"'=' takes exactly two terms, got {len(args)}")
        atom = self.atom(node)
        return atom if atom is not None else And((), node.line, node.column)

    def _numeric_equality(self, args: Sequence[Node]) -> bool:
        return any(type(a) is SList or is_number(a.text) for a in args)

    def _quantified_variables(self, node: SList, tag: str) -> tuple[TypedName, ...] | None:
        args = node.items[1:]
        if len(args) != 2:
            self.error(node, f"'{tag}' takes a variable list and a body, got {len(args)} parts")
            return None
        if type(args[0]) is not SList or not args[0].items:
            self.error(args[0], f"'{tag}' expects a non-empty variable list like (?x - type)")
            return None
        return tuple(
            self.typed_list(
                args[0].items, variables=True, what="variable", either="quantified variables"
            )
        )

    # -- effects ----------------------------------------------------------------------------

    def effect(self, node: Node) -> Formula:
        """Reads an effect: literals, and, forall, when, and total-cost increases."""
        if type(node) is Word:
            self.error(node, f"expected an effect in parentheses, got {node.text!r}")
            return And((), node.line, node.column)
        items = node.items
        if not items:
            return And((), node.line, node.column)
        head = items[0]
        if type(head) is not Word:
            self.error(
                head,
                f"expected a predicate, and, not, forall or when, got the list {lispify(head)}",
            )
            return And((), node.line, node.column)
        tag, args = head.text, items[1:]
        if tag == "and":
            return And(tuple(self.effect(a) for a in args), node.line, node.column)
        if tag == "not":
            if len(args) != 1 or type(args[0]) is not SList or not args[0].items:
                self.error(node, "a negative effect is (not (PREDICATE ARGUMENTS*))")
                return And((), node.line, node.column)
            inner = self.effect(args[0])
            if type(inner) is not Atom:
                if type(inner) is not And or inner.parts:
                    self.error(args[0], "only an atom can be negated in an effect")
                return And((), node.line, node.column)
            return Not(inner, node.line, node.column)
        if tag == "forall":
            self.use("conditional-effects", head)
            variables = self._quantified_variables(node, tag)
            if variables is None:
                return And((), node.line, node.column)
            return Quantified(tag, variables, self.effect(args[1]), node.line, node.column)
        if tag == "when":
            self.use("conditional-effects", head)
            if len(args) != 2:
                self.error(node, f"'when' takes a condition and an effect, got {len(args)} parts")
                return And((), node.line, node.column)
            return When(self.condition(args[0]), self.effect(args[1]), node.line, node.column)
        if tag in _CONDITION_ONLY:
            self.error(
                head,
                f"'{tag}' is not allowed in an effect (only and, not, forall, when, "
                "increase and atoms)",
            )
            return And((), node.line, node.column)
        if tag in _NUMERIC_UPDATES:
            cost = self._cost_effect(node, tag, args)
            return cost if cost is not None else And((), node.line, node.column)
        if tag == "at" and args and type(args[0]) is Word and args[0].text in _TIME_SPECIFIERS:
            self.unsupported(node, "durative actions", f"timed effect (at {args[0].text})")
            return And((), node.line, node.column)
        atom = self.atom(node)
        return atom if atom is not None else And((), node.line, node.column)

    def _cost_effect(self, node: SList, tag: str, args: Sequence[Node]) -> CostEffect | None:
        target = args[0] if args else None
        on_total_cost = (
            type(target) is SList
            and len(target.items) == 1
            and type(target.items[0]) is Word
            and target.items[0].text == TOTAL_COST
        )
        if not on_total_cost or tag != "increase":
            fluent = lispify(target) if target is not None else "?"
            self.unsupported(
                node,
                "numeric fluents",
                f"{tag} of {fluent}; only (increase (total-cost) N) action costs are supported",
            )
            return None
        self.use("action-costs", node.items[0])
        if len(args) != 2:
            self.error(node, f"'increase' takes a fluent and an amount, got {len(args)} parts")
            return None
        amount = self.cost_amount(args[1])
        return None if amount is None else CostEffect(amount, node.line, node.column)

    def cost_amount(self, node: Node) -> int | FunctionTerm | None:
        """An action cost: a non-negative integer or a static fluent ``(f args)``."""
        if type(node) is Word:
            if not is_number(node.text):
                return FunctionTerm(node.text, (), node.line, node.column)
            return self.integer(node)
        items = node.items
        if not items or type(items[0]) is not Word:
            self.error(node, f"expected a number or (FUNCTION ARGUMENTS*), got {lispify(node)}")
            return None
        if items[0].text in _ARITHMETIC:
            self.unsupported(
                node,
                "numeric fluents",
                f"arithmetic {lispify(node)}; an action cost is a number or a fluent",
            )
            return None
        args = self.terms(items[1:])
        if args is None:
            return None
        return FunctionTerm(items[0].text, args, node.line, node.column)

    def integer(self, node: Word) -> int | None:
        """A non-negative integer literal; findings otherwise."""
        text = node.text
        if text.isdigit():
            return int(text)
        if text.startswith("-"):
            self.error(node, f"negative number {text}: costs and fluent values must be >= 0")
        else:
            self.unsupported(
                node,
                "fractional numbers",
                f"{text}; Fast Downward takes integer costs and fluent values",
            )
        return None
