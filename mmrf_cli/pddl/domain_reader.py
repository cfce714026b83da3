"""Reading a domain's sections: requirements, types, constants, predicates, functions,
actions and derived predicates. Sections the tool does not support are named and skipped."""

from __future__ import annotations

from mmrf_cli.errors import did_you_mean
from mmrf_cli.pddl.features import SUPPORTED_REQUIREMENTS, UNSUPPORTED_REQUIREMENTS
from mmrf_cli.pddl.formulas import FormulaReader
from mmrf_cli.pddl.model import (
    TOTAL_COST,
    Action,
    Derived,
    Domain,
    Function,
    Predicate,
    Requirement,
    TypedName,
)
from mmrf_cli.pddl.sexpr import Node, SList, Word, lispify

#: Domain sections the tool does not support -> (construct, syntax).
_UNSUPPORTED_DOMAIN_SECTIONS = {
    ":durative-action": ("durative actions", ":durative-action"),
    ":process": ("processes (PDDL+)", ":process"),
    ":event": ("events (PDDL+)", ":event"),
    ":constraints": ("state-trajectory constraints", ":constraints"),
    ":axiom": ("domain axioms (PDDL 1.2)", ":axiom"),
    ":timeless": ("timeless facts (PDDL 1.2)", ":timeless"),
    ":safety": ("safety constraints (PDDL 1.2)", ":safety"),
    ":extends": ("domain extension (PDDL 1.2)", ":extends"),
    ":domain-variables": ("domain variables (PDDL 1.2)", ":domain-variables"),
}
_DOMAIN_SECTIONS = (
    ":requirements",
    ":types",
    ":constants",
    ":predicates",
    ":functions",
    ":action",
    ":derived",
)
_ACTION_KEYS = (":parameters", ":precondition", ":effect")


class DomainReader(FormulaReader):
    """The domain grammar; the problem reader and the parser build on it."""

    def sections(self, node: SList, start: int) -> list[tuple[str, SList]]:
        """The ``(:keyword ...)`` sections of a define from item ``start`` on."""
        out = []
        for item in node.items[start:]:
            if type(item) is not SList or not item.items or type(item.items[0]) is not Word:
                self.error(item, f"expected a section like (:keyword ...), got {lispify(item)}")
                continue
            out.append((item.items[0].text, item))
        return out

    def requirements(self, section: SList) -> tuple[Requirement, ...]:
        """``(:requirements :r...)``: unsupported and unknown ones are reported."""
        out = []
        for item in section.items[1:]:
            if type(item) is not Word:
                self.error(item, f"expected a requirement like :strips, got {lispify(item)}")
                continue
            out.append(Requirement(item.text, item.line, item.column))
            if item.text in UNSUPPORTED_REQUIREMENTS:
                self.unsupported(
                    item, UNSUPPORTED_REQUIREMENTS[item.text], f"{item.text} requirement"
                )
            elif item.text not in SUPPORTED_REQUIREMENTS:
                hint = did_you_mean(item.text, SUPPORTED_REQUIREMENTS)
                self.error(item, f"unknown requirement {item.text!r}{hint}", "unknown-requirement")
        return tuple(out)

    def domain(self, name: str, node: SList) -> Domain:
        """The domain ``name`` from its ``(define ...)`` node."""
        fields: dict[str, object] = {}
        actions: list[Action] = []
        derived: list[Derived] = []
        seen: set[str] = set()
        for keyword, section in self.sections(node, 2):
            self.key = ""
            if keyword in _UNSUPPORTED_DOMAIN_SECTIONS:
                self.key = self._entry_key(keyword, section)
                self.unsupported(section, *_UNSUPPORTED_DOMAIN_SECTIONS[keyword])
                continue
            if keyword not in _DOMAIN_SECTIONS:
                self.error(
                    section.items[0],
                    f"unknown domain section {keyword!r}{did_you_mean(keyword, _DOMAIN_SECTIONS)}",
                )
                continue
            if keyword in seen and keyword not in (":action", ":derived"):
                self.error(section, f"a second {keyword} section; merge them into one")
                continue
            seen.add(keyword)
            if keyword == ":requirements":
                fields["requirements"] = self.requirements(section)
            elif keyword == ":types":
                fields["types"] = self.types(section)
            elif keyword == ":constants":
                fields["constants"] = tuple(
                    self.typed_list(
                        section.items[1:], variables=False, what="constant", either="constants"
                    )
                )
            elif keyword == ":predicates":
                fields["predicates"] = self.predicates(section)
            elif keyword == ":functions":
                fields["functions"] = self.functions(section)
            elif keyword == ":action":
                action = self.action(section)
                if action is not None:
                    actions.append(action)
            else:
                axiom = self.derived(section)
                if axiom is not None:
                    derived.append(axiom)
        self.key = ""
        return Domain(
            name,
            actions=tuple(actions),
            derived=tuple(derived),
            uses=tuple(self.uses.values()),
            path=self.path,
            line=node.line,
            column=node.column,
            **fields,
        )

    def _entry_key(self, keyword: str, section: SList) -> str:
        second = section.items[1] if len(section.items) > 1 else None
        return f"{keyword.lstrip(':')} {second.text}" if type(second) is Word else keyword

    def types(self, section: SList) -> tuple[TypedName, ...]:
        """``(:types a b - parent ...)``; each type's ``types`` are its parents."""
        if len(section.items) > 1:
            self.use("typing", section)
        types = self.typed_list(
            section.items[1:], variables=False, what="type", either="the :types hierarchy"
        )
        for t in types:
            if t.name == "number":
                self.error(
                    Word(t.name, t.line, t.column),
                    "type 'number' is reserved for "
                    "numeric fluents and cannot be declared; rename it",
                    "reserved-type",
                )
        return tuple(types)

    def predicates(self, section: SList) -> tuple[Predicate, ...]:
        """``(:predicates (p ?x - t) ...)``; ``either`` types are allowed here."""
        out = []
        for item in section.items[1:]:
            head = item.items[0] if type(item) is SList and item.items else None
            if type(head) is not Word:
                self.error(item, f"expected (PREDICATE ?var - type ...), got {lispify(item)}")
                continue
            params = self.typed_list(item.items[1:], variables=True, what="parameter")
            out.append(Predicate(head.text, tuple(params), item.line, item.column))
        return tuple(out)

    def functions(self, section: SList) -> tuple[Function, ...]:
        """``(:functions (f ?x - t) - number ...)``; other value types are object fluents."""
        out = []
        items = section.items[1:]
        pending: list[SList] = []
        i = 0
        while i < len(items):
            item = items[i]
            i += 1
            if (
                type(item) is Word
                and item.text == "-"
                and i < len(items)
                and type(items[i]) is Word
            ):
                out.extend(self._function(p, items[i]) for p in pending)
                pending = []
                i += 1
            elif type(item) is SList and item.items and type(item.items[0]) is Word:
                pending.append(item)
            else:
                self.error(
                    item, f"expected (FUNCTION ?var - type ...) [- number], got {lispify(item)}"
                )
        out.extend(self._function(p, None) for p in pending)
        return tuple(out)

    def _function(self, node: SList, type_word: Word | None) -> Function:
        name = node.items[0].text
        kind = type_word.text if type_word is not None else "number"
        if kind != "number":
            self.unsupported(type_word, "object fluents", f"function {name} - {kind}")
        if name == TOTAL_COST:
            self.use("action-costs", node)
        params = self.typed_list(
            node.items[1:], variables=True, what="parameter", either="function parameters"
        )
        return Function(name, tuple(params), kind, node.line, node.column)

    def action(self, section: SList) -> Action | None:
        """``(:action NAME :parameters (...) :precondition C :effect E)``."""
        items = section.items
        name = items[1] if len(items) > 1 else None
        if type(name) is not Word:
            self.error(
                section, "expected (:action NAME :parameters (...) :precondition ... :effect ...)"
            )
            return None
        self.key = f"action {name.text}"
        values: dict[str, Node] = {}
        i = 2
        while i < len(items):
            key = items[i]
            if type(key) is not Word or not key.text.startswith(":"):
                self.error(key, f"expected one of {', '.join(_ACTION_KEYS)}, got {lispify(key)}")
                i += 1
                continue
            if i + 1 >= len(items):
                self.error(key, f"{key.text} has no value")
                break
            if key.text == ":vars":
                self.unsupported(
                    key,
                    "action variables (PDDL 1.2)",
                    ":vars; move them into :parameters or use exists",
                )
            elif key.text not in _ACTION_KEYS:
                self.error(
                    key, f"unknown action key {key.text!r}{did_you_mean(key.text, _ACTION_KEYS)}"
                )
            elif key.text in values:
                self.error(key, f"a second {key.text} in one action")
            else:
                values[key.text] = items[i + 1]
            i += 2
        params: list[TypedName] = []
        if ":parameters" in values:
            node = values[":parameters"]
            if type(node) is SList:
                params = self.typed_list(
                    node.items, variables=True, what="parameter", either="action parameters"
                )
            else:
                self.error(node, f"expected a parameter list (?x - type ...), got {node.text!r}")
        precondition = None
        if ":precondition" in values:
            precondition = self.condition(values[":precondition"])
        effect = None
        if ":effect" in values:
            effect = self.effect(values[":effect"])
        else:
            self.error(section, "action has no :effect", "missing-effect")
        return Action(name.text, tuple(params), precondition, effect, section.line, section.column)

    def derived(self, section: SList) -> Derived | None:
        """``(:derived (p ?x - t) CONDITION)``."""
        self.use("derived-predicates", section)
        items = section.items
        head = items[1] if len(items) > 1 else None
        if (
            len(items) != 3
            or type(head) is not SList
            or not head.items
            or type(head.items[0]) is not Word
        ):
            self.error(section, "expected (:derived (PREDICATE ?var - type ...) CONDITION)")
            return None
        self.key = f"derived {head.items[0].text}"
        params = self.typed_list(head.items[1:], variables=True, what="parameter")
        predicate = Predicate(head.items[0].text, tuple(params), head.line, head.column)
        return Derived(predicate, self.condition(items[2]), section.line, section.column)
