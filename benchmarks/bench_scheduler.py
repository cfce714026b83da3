"""Subtask Scheduler refine time against the length of the nominal plan.

Run: python benchmarks/bench_scheduler.py [--repeats N] [--seed S] [--max-nodes M] [--json FILE]
Target: ``paper`` under 1 ms at 100 nominal subtasks.

Nominal plans chain real move_free / pick / move_hold / place subtasks (L_P and L_E from
``pddl/blocks.pddl``) over many blocks: towers of four blocks on the table and blocks put into
two regions, in turn; a plan of n subtasks has n // 4 such chains (and a final ``move_free``,
``pick`` when n is not a multiple of 4, the goal then also holding that block). Two states:
``start`` (the state the plan was made from: nothing interfered) and ``restore`` (half the
plan done, then the block placed last put back on the table: the paper's middle interference).
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path
from typing import Any

import numpy as np
from bench_json import add_json_option, write_json

from mmrf_cli.components.subtask_scheduler import DEFAULT_MAX_NODES, SubtaskScheduler, refine_paper
from mmrf_cli.core.predicates import PREDICATE_SIGNATURES, Fact
from mmrf_cli.logic.subtask_logic import SymbolicReplay, subtasks_of
from mmrf_cli.logic.symbolic import GroundAction
from mmrf_cli.pddl.parser import parse

DOMAIN = parse((Path(__file__).resolve().parent.parent / "pddl" / "blocks.pddl").read_text()).domain
PAPER_SIZES = (10, 100, 1000)
OPTIMAL_SIZES = (10, 20, 40, 100)
REGIONS = ("r0", "r1")
PAPER_MS = 1.0  # target: ``paper`` under this at 100 nominal subtasks [ms]


def nominal_plan(n: int) -> tuple[list[GroundAction], list[Fact], list[Fact], list[str]]:
    """(ground actions, start facts, goal facts, block names) of a plan of ``n`` subtasks."""
    actions: list[GroundAction] = []
    goal: list[Fact] = []
    blocks: list[str] = []
    chains, rest = divmod(n, 4)
    base = None
    for c in range(chains):
        b = f"b{len(blocks)}"
        blocks.append(b)
        if c % 2:  # into a region
            target, place, fact = f"r{c % 4 // 2}", "place_in", "in"
        else:  # onto the tower being built, a new one every four blocks
            if base is None or c % 8 == 0:
                base = f"b{len(blocks)}"
                blocks.append(base)
            target, place, fact = base, "place", "on"
        actions += [
            GroundAction("move_free", (b,)),
            GroundAction("pick", (b,)),
            GroundAction("move_hold", (b, target)),
            GroundAction(place, (b, target)),
        ]
        goal.append(Fact(fact, (b, target)))
        if fact == "on":
            base = b
    if rest:
        b = f"b{len(blocks)}"
        blocks.append(b)
        actions += [GroundAction("move_free", (b,)), GroundAction("pick", (b,))][:rest]
        goal.append(Fact("holding", (b,)) if rest >= 2 else Fact("gripper-on", (b,)))
    start = [Fact("hand-empty")] + [Fact("on-table", (b,)) for b in blocks]
    return actions[:n], start, goal, blocks


def replay_of(n: int) -> SymbolicReplay:
    _, _, _, blocks = nominal_plan(n)
    return SymbolicReplay(
        DOMAIN, {b: ("block",) for b in blocks} | {r: ("region",) for r in REGIONS}
    )


def with_clear(logic: frozenset[Fact], n: int) -> frozenset[Fact]:
    """``logic`` with the ``clear`` facts the TAMP Solver states."""
    _, _, _, blocks = nominal_plan(n)
    covered = {f.args[1] for f in logic if f.predicate == "on"}
    held = {f.args[0] for f in logic if f.predicate == "holding"}
    clear = [b for b in blocks if b not in covered | held] + list(REGIONS)
    return logic | {Fact("clear", (s,)) for s in clear}


def states(n: int) -> dict[str, frozenset[Fact]]:
    """The ``start`` and ``restore`` logic states of the plan of ``n`` subtasks."""
    actions, start, _, _ = nominal_plan(n)
    replay = replay_of(n)
    atoms = replay.to_atoms(with_clear(frozenset(start), n))
    done = (n // 2) // 4 * 4  # whole chains
    for a in actions[:done]:
        atoms = replay.apply_atoms(atoms, a)
    half = frozenset(f for f in replay.to_facts(atoms) if f.predicate in PREDICATE_SIGNATURES)
    if done:
        moved = actions[done - 1].args[0]
        half = frozenset(
            f for f in half if f.predicate not in ("on", "in") or f.args[0] != moved
        ) | {Fact("on-table", (moved,))}
    return {"start": frozenset(start), "restore": half}


def valid_with_deletes(n: int, logic: frozenset[Fact], goal: list[Fact], plan) -> bool:
    """Whether ``plan`` runs with delete effects (every L_P holds) and reaches the goal."""
    replay = replay_of(n)
    state = with_clear(logic, n)
    for st in plan:
        if not st.pre <= state:
            return False
        state = replay.apply(state, GroundAction(st.action, st.args))
    return set(goal) <= state


def median_ms(repeats: int, fn, *args) -> float:
    """Median wall time of ``fn(*args)`` over ``repeats`` calls after one warm-up [ms]."""
    fn(*args)  # warm-up (fills the vocabulary's caches)
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn(*args)
        times.append(time.perf_counter() - t0)
    return statistics.median(times) * 1e3


def refine_fresh(max_nodes: int, current, goal, nominal):
    """One optimal refine by a new scheduler (a scheduler remembers its last answer)."""
    return SubtaskScheduler("optimal", domain=DOMAIN, max_nodes=max_nodes).refine(
        current, goal, nominal
    )


def literal_algorithm_1(current, goal, nominal):
    """Algorithm 1 transcribed line by line, for comparison."""
    temp, cumu, plan = list(reversed(nominal)), set(current), []
    while not set(goal) <= cumu:
        for tau in temp:
            if tau.pre <= cumu:
                temp.remove(tau)
                plan.append(tau)
                cumu |= tau.eff
                break
        else:
            return None
    return plan


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=51, help="refines per case")
    parser.add_argument("--seed", type=int, default=0, help="seed of the order of the cases")
    parser.add_argument("--max-nodes", type=int, default=DEFAULT_MAX_NODES)
    add_json_option(parser)
    args = parser.parse_args()
    started = time.perf_counter()
    rng = np.random.default_rng(args.seed)
    print(f"Subtask Scheduler, median over {args.repeats} refines, seed {args.seed}")
    cases = [("paper", n, s) for n in PAPER_SIZES for s in ("start", "restore")]
    cases += [("literal", n, s) for n in PAPER_SIZES for s in ("start", "restore")]
    cases += [("optimal", n, s) for n in OPTIMAL_SIZES for s in ("start", "restore")]
    rows: dict[tuple[str, int, str], dict[str, Any]] = {}
    for i in rng.permutation(len(cases)):  # shuffled, so no case always runs on a cold cache
        name, n, which = cases[i]
        actions, _, goal, _ = nominal_plan(n)
        nominal = subtasks_of(DOMAIN, actions)
        current = states(n)[which]
        reps = args.repeats if name == "paper" else max(3, args.repeats // 10)
        fallback = False
        if name == "paper":
            ms = median_ms(reps, refine_paper, current, goal, nominal)
            plan, nodes, note = refine_paper(current, goal, nominal), 0, ""
        elif name == "literal":
            ms = median_ms(reps, literal_algorithm_1, current, goal, nominal)
            plan, nodes, note = literal_algorithm_1(current, goal, nominal), 0, "O(n^2) scans"
        else:
            ms = median_ms(reps, refine_fresh, args.max_nodes, current, goal, nominal)
            result = refine_fresh(args.max_nodes, current, goal, nominal)
            plan, nodes = result.plan, result.nodes
            note = f"node limit {args.max_nodes}"
            fallback = bool(result.fallback)
            if fallback:
                note += ", hit: " + result.reason.split("; the plan is ")[1].split(",")[0]
        rows[cases[i]] = {
            "scheduler": name,
            "subtasks": n,
            "state": which,
            "repeats": reps,
            "median_ms": ms,
            "plan_length": None if plan is None else len(plan),
            "valid": None if plan is None else valid_with_deletes(n, current, goal, plan),
            "nodes": nodes,
            "fallback": fallback,
            "note": note,
        }
    print("scheduler  subtasks  state    median_ms  plan  valid  nodes  note")
    for case in cases:
        row = rows[case]
        length = "-" if row["plan_length"] is None else str(row["plan_length"])
        valid = "-" if row["valid"] is None else "yes" if row["valid"] else "no"
        print(
            f"{row['scheduler']:<9}  {row['subtasks']:>8}  {row['state']:<7}  "
            f"{row['median_ms']:>9.3f}  {length:>4}  {valid:>5}  {row['nodes']:>5}  {row['note']}"
        )
    print("valid: the plan runs with delete effects (every L_P holds in turn) and reaches the goal")
    paper_100 = max(rows["paper", 100, which]["median_ms"] for which in ("start", "restore"))
    results = {
        "repeats": args.repeats,
        "seed": args.seed,
        "max_nodes": args.max_nodes,
        "cases": [rows[case] for case in cases],
        "paper_100_ms": paper_100,
        "paper_100_target_ms": PAPER_MS,
        "paper_100_met": paper_100 < PAPER_MS,
    }
    write_json(args.json, results, started)


if __name__ == "__main__":
    main()
