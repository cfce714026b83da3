"""``mmrf plan``: a scenario's nominal subtask plan from the TAMP Solver, without execution."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from mmrf_cli.cli.options import json_option, seed_option, to_stdout, write_json
from mmrf_cli.logic.symbolic import SEARCHES
from mmrf_cli.motion.planners import DEFAULT_PLANNER, PLANNERS


@click.command()
@click.argument("scenario", type=click.Path(path_type=Path, dir_okay=False))
@seed_option()
@click.option(
    "--search",
    type=click.Choice(sorted(SEARCHES)),
    default="optimal",
    show_default=True,
    help="Fast Downward search configuration.",
)
@click.option(
    "--planner",
    type=click.Choice(sorted(PLANNERS)),
    default=DEFAULT_PLANNER,
    show_default=True,
    help="OMPL motion planner.",
)
@click.option(
    "--start-events",
    is_flag=True,
    help="Apply the scenario's `when: start` interference first (stack_heavy: yellow onto red).",
)
@click.option(
    "--budget",
    type=click.FloatRange(min=0.1, max=3600),
    default=None,
    help="Planning time limit [s] [default: the scenario's limits.planning, 30].",
)
@json_option("the plan as JSON", "the table and the summary")
def plan(
    scenario: Path,
    seed: int | None,
    search: str,
    planner: str,
    start_events: bool,
    budget: float | None,
    json_file: str | None,
) -> None:
    """Plan a scenario's nominal subtask plan (TAMP Solver only, no execution).

    Prints each subtask with its L_P, L_E, path length and planning time. Exit status: 0 planned,
    1 no plan (the reason says which subtask and level), 2 bad input.
    """
    from rich.console import Console

    from mmrf_cli.cli.plan_view import plan_json, plan_summary, plan_table
    from mmrf_cli.components.scenario_plan import plan_scenario
    from mmrf_cli.scenario.loader import load_scenario

    sc = load_scenario(scenario)
    made = plan_scenario(
        sc, seed=seed, search=search, planner=planner, start_events=start_events, budget=budget
    )
    console = Console(stderr=to_stdout(json_file))
    console.print(plan_table(made, f"{sc.name}: nominal plan"))
    for line in plan_summary(made):
        console.print(line, highlight=False)
    if json_file is not None:
        write_json(json_file, plan_json(made, sc.name))
    sys.exit(0 if made.result else 1)
