"""The goal of a scenario: logic facts that must hold at the end.

Goal predicates are the State Evaluator's (:data:`PREDICATE_SIGNATURES`), written ``on green red``,
``in blue left``, ``on-table red``, ``holding red`` or ``hand-empty``; spellings such as
``HandEmpty`` or ``on_table`` are accepted (:func:`normalize_predicate`). A goal that cannot hold
(a block on two things, two blocks on one, a circle of blocks, ...) is an error.
"""

from __future__ import annotations

from mmrf_cli.core.predicates import PREDICATE_SIGNATURES, Fact, normalize_predicate
from mmrf_cli.errors import did_you_mean
from mmrf_cli.scenario.names import Names, form
from mmrf_cli.scenario.yaml_lines import Fields, describe


class GoalReader:
    """Reads the ``goal`` list, reporting to ``fields``."""

    def __init__(self, fields: Fields, names: Names) -> None:
        self.f, self.names = fields, names

    def read(self, value: object) -> tuple[Fact, ...]:
        """Reads the goal list and checks it is not contradictory."""
        if not isinstance(value, list) or not value:
            self.f.error(
                "goal",
                f"expected a list of predicates such as 'on green red', got {describe(value)}",
                "type",
            )
            return ()
        facts: list[tuple[Fact, str]] = []
        for i, item in enumerate(value):
            fact = self._fact(item, f"goal[{i}]")
            if fact is not None:
                facts.append((fact, f"goal[{i}]"))
        self._contradictions(facts)
        return tuple(f for f, _ in facts)

    def _fact(self, item: object, key: str) -> Fact | None:
        forms = ", ".join(repr(form(p, s)) for p, s in PREDICATE_SIGNATURES.items())
        if not isinstance(item, str) or not item.split():
            self.f.error(
                key, f"expected a predicate written as one of {forms}, got {describe(item)}", "type"
            )
            return None
        word, *args = item.split()
        predicate = normalize_predicate(word)
        if predicate not in PREDICATE_SIGNATURES:
            self.f.error(
                key,
                f"unknown predicate {word!r}{did_you_mean(predicate, PREDICATE_SIGNATURES)}",
                "unknown-name",
            )
            return None
        kinds = PREDICATE_SIGNATURES[predicate]
        if len(args) != len(kinds):
            self.f.error(
                key,
                f"{predicate} takes {len(kinds)} argument{'s' if len(kinds) != 1 else ''}"
                f" ('{form(predicate, kinds)}'), got {len(args)} in {item!r}",
                "arity",
            )
            return None
        written = " ".join([predicate, *args])
        if not all(
            [self.names.argument(a, k, key, written) for a, k in zip(args, kinds, strict=True)]
        ):
            return None
        return Fact(predicate, tuple(args))

    def _contradictions(self, facts: list[tuple[Fact, str]]) -> None:
        seen: dict[Fact, str] = {}
        support: dict[str, tuple[Fact, str]] = {}  # block -> its on / on-table goal
        carried: dict[str, tuple[Fact, str]] = {}  # block -> the on goal putting a block on it
        region: dict[str, tuple[Fact, str]] = {}
        holding: list[tuple[Fact, str]] = []

        def clash(key: str, fact: Fact, other: tuple[Fact, str], why: str) -> None:
            if self.f.line(other[1]) > self.f.line(key):  # report at the later of the two
                (fact, key), other = other, (fact, key)
            self.f.error(
                key,
                f"'{fact}' contradicts {other[1]} '{other[0]}' (line "
                f"{self.f.line(other[1])}): {why}; keep one of them",
                "contradiction",
            )

        for fact, key in facts:
            p, args = fact.predicate, fact.args
            if fact in seen:
                self.f.error(
                    key,
                    f"'{fact}' is already {seen[fact]} (line {self.f.line(seen[fact])}); "
                    "give each goal once",
                    "duplicate-goal",
                )
                continue
            seen[fact] = key
            if p == "on" and args[0] == args[1]:
                self.f.error(
                    key,
                    f"'{fact}': a block cannot be on itself; name another block",
                    "contradiction",
                )
            elif p in ("on", "on-table") and args[0] in support:
                clash(key, fact, support[args[0]], f"{args[0]} can stand on one thing only")
            elif p == "on" and args[1] in carried:
                clash(key, fact, carried[args[1]], f"only one block fits on {args[1]}")
            elif p == "in" and args[0] in region:
                clash(key, fact, region[args[0]], f"{args[0]} can be in one region only")
            elif p in ("holding", "hand-empty") and holding:
                clash(key, fact, holding[0], "the gripper holds at most one block")
            else:
                if p in ("on", "on-table"):
                    support[args[0]] = (fact, key)
                if p == "on":
                    carried[args[1]] = (fact, key)
                if p == "in":
                    region[args[0]] = (fact, key)
                if p in ("holding", "hand-empty"):
                    holding.append((fact, key))
        for fact, key in holding:
            if fact.predicate == "holding":
                held = fact.args[0]
                for table in (support, region, carried):
                    if held in table:
                        clash(table[held][1], table[held][0], (fact, key), f"{held} is held")
        self._circles(support)

    def _circles(self, support: dict[str, tuple[Fact, str]]) -> None:
        """Reports 'on' goals that form a circle, at the last goal of the circle."""

        def chain_from(block: str) -> list[str]:
            chain = [block]
            while chain[-1] in support and support[chain[-1]][0].predicate == "on":
                chain.append(support[chain[-1]][0].args[1])
                if chain[-1] in chain[:-1]:
                    break
            return chain

        circled: set[str] = set()
        for block in support:
            chain = chain_from(block)
            if chain[-1] != block or len(chain) < 3 or block in circled:
                continue
            circled.update(chain)
            last = max(chain[:-1], key=lambda b: self.f.line(support[b][1]))
            self.f.error(
                support[last][1],
                f"the 'on' goals form a circle ({' on '.join(chain_from(last))}); one of "
                "these blocks must stand on the table",
                "contradiction",
            )
