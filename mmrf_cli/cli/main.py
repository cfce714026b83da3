"""The ``mmrf`` group: the version option and the five commands, under the one error boundary
(:class:`mmrf_cli.cli.options.MmrfGroup`)."""

from __future__ import annotations

import click

from mmrf_cli import __version__
from mmrf_cli.cli.compare import compare
from mmrf_cli.cli.options import MmrfGroup
from mmrf_cli.cli.plan import plan
from mmrf_cli.cli.run import run
from mmrf_cli.cli.validate import validate
from mmrf_cli.cli.view import view


@click.group(cls=MmrfGroup, context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="mmrf")
def main() -> None:
    """mmrf: online TAMP replanning (MMRF, Lin et al. RA-L 2024) in headless PyBullet."""


main.add_command(validate)
main.add_command(plan)
main.add_command(run)
main.add_command(compare)
main.add_command(view)
