"""Reading a problem's sections: the domain name, requirements, objects, init, goal and
metric. Timed initial literals, constraints and metrics other than total-cost are named and
skipped."""

from __future__ import annotations

from mmrf_cli.errors import did_you_mean
from mmrf_cli.pddl.domain_reader import DomainReader
from mmrf_cli.pddl.formulas import is_number
from mmrf_cli.pddl.model import (
    TOTAL_COST,
    Atom,
    FunctionTerm,
    FunctionValue,
    Problem,
)
from mmrf_cli.pddl.sexpr import SList, Word, lispify

_UNSUPPORTED_PROBLEM_SECTIONS = {
    ":constraints": ("state-trajectory constraints", ":constraints"),
    ":length": ("plan length bounds (PDDL 1.2)", ":length"),
    ":situation": ("initial situations (PDDL 1.2)", ":situation"),
}
#: Problem sections in the order PDDL (and Fast Downward) requires.
_PROBLEM_ORDER = (":requirements", ":objects", ":init", ":goal", ":metric")


class ProblemReader(DomainReader):
    """The problem grammar (on top of the domain's, for requirements and sections)."""

    def problem(self, name: str, node: SList) -> Problem:
        """The problem ``name`` from its ``(define ...)`` node."""
        items = node.items
        fields: dict[str, object] = {}
        domain_node = items[2] if len(items) > 2 else None
        start = 3
        if (
            type(domain_node) is SList
            and len(domain_node.items) == 2
            and type(domain_node.items[0]) is Word
            and domain_node.items[0].text == ":domain"
            and type(domain_node.items[1]) is Word
        ):
            word = domain_node.items[1]
            fields.update(domain_name=word.text, domain_line=word.line, domain_column=word.column)
        else:
            self.error(domain_node or node, "expected (:domain NAME) after (problem NAME)")
            start = 2
        last = -1
        seen: set[str] = set()
        for keyword, section in self.sections(node, start):
            self.key = keyword
            if keyword in _UNSUPPORTED_PROBLEM_SECTIONS:
                self.unsupported(section, *_UNSUPPORTED_PROBLEM_SECTIONS[keyword])
                continue
            if keyword not in _PROBLEM_ORDER:
                self.error(
                    section.items[0],
                    f"unknown problem section {keyword!r}{did_you_mean(keyword, _PROBLEM_ORDER)}",
                )
                continue
            if keyword in seen:
                self.error(section, f"a second {keyword} section; merge them into one")
                continue
            seen.add(keyword)
            position = _PROBLEM_ORDER.index(keyword)
            if position < last:
                self.error(
                    section,
                    f"{keyword} must come before {_PROBLEM_ORDER[last]} (order: "
                    f"{' '.join(_PROBLEM_ORDER)})",
                    "section-order",
                )
            last = max(last, position)
            if keyword == ":requirements":
                fields["requirements"] = self.requirements(section)
            elif keyword == ":objects":
                fields["objects"] = tuple(
                    self.typed_list(
                        section.items[1:], variables=False, what="object", either="objects"
                    )
                )
            elif keyword == ":init":
                fields.update(self.init(section))
            elif keyword == ":goal":
                if len(section.items) != 2 or type(section.items[1]) is not SList:
                    self.error(section, "expected (:goal CONDITION) with one condition")
                else:
                    fields["goal"] = self.condition(section.items[1])
            else:
                self.metric(section)
        self.key = ""
        for required in (":init", ":goal"):
            if required not in seen:
                self.error(node, f"problem has no {required} section", "missing-section")
        return Problem(
            name,
            uses=tuple(self.uses.values()),
            path=self.path,
            line=node.line,
            column=node.column,
            **fields,
        )

    def init(self, section: SList) -> dict[str, tuple]:
        """``(:init ...)``: true atoms, atoms stated false, and fluent values."""
        true: list[Atom] = []
        false: list[Atom] = []
        values: list[FunctionValue] = []
        for item in section.items[1:]:
            if type(item) is not SList or not item.items:
                self.error(item, f"expected a fact (PREDICATE OBJECT*), got {lispify(item)}")
                continue
            head = item.items[0]
            tag = head.text if type(head) is Word else ""
            if tag == "=":
                value = self.init_value(item)
                if value is not None:
                    values.append(value)
            elif tag == "not":
                inner = item.items[1] if len(item.items) == 2 else None
                atom = self.atom(inner) if type(inner) is SList and inner.items else None
                if atom is None:
                    self.error(item, "expected (not (PREDICATE OBJECT*))")
                else:
                    false.append(atom)
            elif (
                tag == "at"
                and len(item.items) == 3
                and type(item.items[1]) is Word
                and is_number(item.items[1].text)
                and type(item.items[2]) is SList
            ):
                self.unsupported(item, "timed initial literals", f"at {item.items[1].text} ...")
            else:
                atom = self.atom(item)
                if atom is not None:
                    true.append(atom)
        return {"init": tuple(true), "init_negated": tuple(false), "init_values": tuple(values)}

    def init_value(self, item: SList) -> FunctionValue | None:
        """``(= (f o...) N)``; N must be a non-negative integer for Fast Downward."""
        if len(item.items) != 3:
            self.error(item, "expected (= (FUNCTION OBJECT*) NUMBER)")
            return None
        target, value = item.items[1], item.items[2]
        if type(target) is Word:
            fluent = FunctionTerm(target.text, (), target.line, target.column)
        elif target.items and type(target.items[0]) is Word:
            args = self.terms(target.items[1:])
            if args is None:
                return None
            fluent = FunctionTerm(target.items[0].text, args, target.line, target.column)
        else:
            self.error(target, f"expected (FUNCTION OBJECT*), got {lispify(target)}")
            return None
        if type(value) is not Word or not is_number(value.text):
            self.unsupported(item, "object fluents", f"{lispify(item)}; fluent values are numbers")
            return None
        number = self.integer(value)
        if number is None:
            return None
        return FunctionValue(fluent, number, item.line, item.column)

    def metric(self, section: SList) -> None:
        """``(:metric minimize (total-cost))`` is the only metric supported."""
        items = section.items
        ok = (
            len(items) == 3
            and type(items[1]) is Word
            and items[1].text == "minimize"
            and type(items[2]) is SList
            and len(items[2].items) == 1
            and type(items[2].items[0]) is Word
            and items[2].items[0].text == TOTAL_COST
        )
        if not ok:
            self.unsupported(
                section,
                "a metric other than total-cost",
                f"metric {lispify(section)}; only (:metric minimize (total-cost))",
            )
