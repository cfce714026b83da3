"""``mmrf view``: a run in a pybullet window, paced at real time (``mmrf run --gui``)."""

from __future__ import annotations

from pathlib import Path

import click

from mmrf_cli.cli.options import framework_option, seed_option
from mmrf_cli.cli.run import run
from mmrf_cli.cli.run_media import pace_option


@click.command()
@click.argument("scenario", type=click.Path(path_type=Path, dir_okay=False))
@framework_option("Which framework runs the task.")
@seed_option()
@pace_option("Simulated seconds per wall second (1 is real time, 2 twice as fast).")
@click.pass_context
def view(ctx: click.Context, scenario: Path, framework: str, seed: int | None, pace: float) -> None:
    """Watch a scenario run in a pybullet window, paced at real time.

    The same run as `mmrf run SCENARIO --gui` (its table and summary included): it needs a
    desktop (or a virtual one: `xvfb-run mmrf view ...`). Exit status as for `mmrf run`.
    """
    ctx.invoke(run, scenario=scenario, framework=framework, seed=seed, gui=True, pace=pace)
