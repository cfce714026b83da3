"""Plans: reading a plan file and replaying it from a problem's initial state, as VAL does.

The plan format is Fast Downward's ``sas_plan`` (IPC): one ``(action arg...)`` per line, ``;``
comments, and an optional ``; cost = N (...)`` line. A leading ``N:`` step number and a trailing
``[duration]`` are accepted too. The replay stops at the first step that cannot be applied and
names why (unknown action, wrong arity, unknown or ill-typed object, or the precondition literal
that is false); a plan that runs to its end but leaves goal facts unmet names those facts.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from enum import Enum
from pathlib import Path
from typing import NamedTuple

from mmrf_cli.errors import Finding, did_you_mean
from mmrf_cli.pddl.evaluate import Interpretation
from mmrf_cli.pddl.model import Domain, Problem
from mmrf_cli.pddl.signature import Signature

_STEP = re.compile(
    r"^\s*(?:\d+(?:\.\d*)?\s*:\s*)?\(\s*([^\s()]+)((?:\s+[^\s()]+)*)\s*\)\s*(?:\[[^\]]*\])?\s*$"
)
_COST = re.compile(r";\s*cost\s*=\s*(\d+)", re.IGNORECASE)


class PlanStep(NamedTuple):
    """One step of a plan: the action name and its arguments (lower-case), and its line."""

    action: str
    args: tuple[str, ...]
    line: int

    def __str__(self) -> str:
        return "(" + " ".join((self.action, *self.args)) + ")"


class Plan(NamedTuple):
    """A read plan: its steps, the cost it states (None if none) and the syntax findings."""

    steps: tuple[PlanStep, ...]
    stated_cost: int | None
    findings: tuple[Finding, ...]


def read_plan(text: str, path: Path | None = None) -> Plan:
    """Reads a plan file; never raises.

    Args:
        text: the file content.
        path: the file, for the findings.

    Returns:
        The steps in order, the stated cost and one finding per line that is not a step.
    """
    steps: list[PlanStep] = []
    findings: list[Finding] = []
    cost = None
    for number, raw in enumerate(text.splitlines(), start=1):
        body, _, comment = raw.partition(";")
        if comment:
            found = _COST.search(";" + comment)
            if found:
                cost = int(found.group(1))
        if not body.strip():
            continue
        match = _STEP.match(body)
        if match is None:
            column = len(body) - len(body.lstrip()) + 1
            findings.append(
                Finding(
                    path,
                    number,
                    "",
                    f"expected a plan step (ACTION ARG...), got {body.strip()[:60]!r}",
                    "error",
                    column,
                    "plan-syntax",
                )
            )
            continue
        steps.append(
            PlanStep(match.group(1).lower(), tuple(match.group(2).lower().split()), number)
        )
    return Plan(tuple(steps), cost, tuple(findings))


class ReplayStatus(str, Enum):
    """How a replay ended."""

    VALID = "valid"  # every step applied and the goal holds at the end
    BAD_STEP = "bad-step"  # unknown action, wrong arity, unknown or ill-typed object
    PRECONDITION_FAILED = "precondition-failed"
    GOAL_NOT_REACHED = "goal-not-reached"


@dataclass(frozen=True)
class ReplayResult:
    """The outcome of replaying a plan.

    Attributes:
        status: how it ended.
        applied: number of steps applied.
        cost: total cost of the applied steps (1 per step without action costs).
        step: the step that could not be applied (None otherwise).
        reason: why that step could not be applied.
        unmet: the goal facts left unmet, explained (GOAL_NOT_REACHED).
    """

    status: ReplayStatus
    applied: int
    cost: int
    step: PlanStep | None = None
    reason: str = ""
    unmet: tuple[str, ...] = ()

    def __bool__(self) -> bool:
        """Whether the plan is valid."""
        return self.status is ReplayStatus.VALID


def replay(
    domain: Domain,
    problem: Problem,
    steps: tuple[PlanStep, ...],
    signature: Signature | None = None,
) -> ReplayResult:
    """Replays ``steps`` from the problem's initial state.

    Args:
        domain: the domain (checked: no error findings).
        problem: the problem (checked against the domain).
        steps: the plan's steps.
        signature: the domain's signature, if already built.

    Returns:
        The outcome; never raises.
    """
    sig = signature or Signature.of(domain)
    world = Interpretation(sig, problem)
    actions = {a.name: a for a in domain.actions}
    uses_costs = any(f.name == "total-cost" for f in domain.functions)
    state = world.initial_state(problem)
    total = 0
    for index, step in enumerate(steps):
        action = actions.get(step.action)
        if action is None:
            reason = f"unknown action {step.action!r}{did_you_mean(step.action, actions)}"
            return ReplayResult(ReplayStatus.BAD_STEP, index, total, step, reason)
        if len(step.args) != len(action.params):
            reason = (
                f"action {action.name!r} takes {len(action.params)} arguments "
                f"({' '.join(p.name for p in action.params)}), got {len(step.args)}"
            )
            return ReplayResult(ReplayStatus.BAD_STEP, index, total, step, reason)
        for param, arg in zip(action.params, step.args, strict=True):
            types = world.types.get(arg)
            if types is None:
                reason = f"unknown object {arg!r} for {param.name}"
                return ReplayResult(ReplayStatus.BAD_STEP, index, total, step, reason)
            if not sig.is_subtype(types, param.types):
                reason = (
                    f"object {arg!r} is of type {' '.join(types)} but {param.name} "
                    f"expects {' '.join(param.types)}"
                )
                return ReplayResult(ReplayStatus.BAD_STEP, index, total, step, reason)
        binding = {p.name: arg for p, arg in zip(action.params, step.args, strict=True)}
        if action.precondition is not None:
            failed = world.why_not(action.precondition, binding, state)
            if failed is not None:
                return ReplayResult(
                    ReplayStatus.PRECONDITION_FAILED, index, total, step, f"precondition {failed}"
                )
        state, cost = world.apply(action.effect, binding, state)
        total += cost if uses_costs else 1
    unmet = tuple(world.unmet(problem.goal, state)) if problem.goal is not None else ()
    if unmet:
        return ReplayResult(ReplayStatus.GOAL_NOT_REACHED, len(steps), total, unmet=unmet)
    return ReplayResult(ReplayStatus.VALID, len(steps), total)


def replay_findings(result: ReplayResult, plan: Plan, path: Path | None) -> list[Finding]:
    """The replay outcome as findings on the plan file (a note when the plan is valid)."""
    if result.step is not None:
        code = "precondition" if result.status is ReplayStatus.PRECONDITION_FAILED else "bad-step"
        message = f"step {result.applied + 1} {result.step}: {result.reason}"
        return [Finding(path, result.step.line, "", message, "error", 1, code)]
    last_line = plan.steps[-1].line if plan.steps else 0
    if result.status is ReplayStatus.GOAL_NOT_REACHED:
        message = (
            f"the plan ends after {result.applied} steps without reaching the goal: "
            + "; ".join(result.unmet)
        )
        return [Finding(path, last_line, "", message, "error", 0, "goal-not-reached")]
    out = [
        Finding(
            path,
            0,
            "",
            f"plan valid: {result.applied} steps reach the goal, cost {result.cost}",
            "note",
            0,
            "plan-valid",
        )
    ]
    if plan.stated_cost is not None and plan.stated_cost != result.cost:
        out.append(
            Finding(
                path,
                0,
                "",
                f"the plan states cost {plan.stated_cost} but its steps cost {result.cost}",
                "warning",
                0,
                "plan-cost",
            )
        )
    return out
