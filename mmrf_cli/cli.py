"""The ``mmrf`` command line. Only this module prints and chooses exit codes."""

from __future__ import annotations

import click

from mmrf_cli import __version__


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="mmrf")
def main() -> None:
    """mmrf: online TAMP replanning (MMRF, Lin et al. RA-L 2024) in headless PyBullet."""


if __name__ == "__main__":
    main()
