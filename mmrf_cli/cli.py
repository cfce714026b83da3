"""The ``mmrf`` command line. Only this module prints and chooses exit codes."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from mmrf_cli import __version__


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="mmrf")
def main() -> None:
    """mmrf: online TAMP replanning (MMRF, Lin et al. RA-L 2024) in headless PyBullet."""


@main.command()
@click.argument("files", nargs=-1, required=True, type=click.Path(path_type=Path))
@click.option(
    "--problem",
    type=click.Path(path_type=Path),
    help="A problem to check against the domain file (objects, init and goal consistent with it).",
)
@click.option(
    "--plan",
    type=click.Path(path_type=Path),
    help="A plan (sas_plan format) to replay from the problem's init; needs --problem.",
)
@click.option(
    "--mmrf",
    "strict_mmrf",
    is_flag=True,
    help="Strict MMRF readiness: actions without a subtask type and predicates without a State "
    "Evaluator rule are errors.",
)
@click.option("--json", "as_json", is_flag=True, help="Print the findings as one JSON object.")
def validate(
    files: tuple[Path, ...],
    problem: Path | None,
    plan: Path | None,
    strict_mmrf: bool,
    as_json: bool,
) -> None:
    """Check PDDL domains, problems, plans and scenario files (FILES: files or folders).

    A folder is searched recursively for *.pddl, *.yaml and *.yml; a problem is checked against
    the domain beside it. Exit status: 0 all valid, 1 any invalid, 2 usage error or a file
    that cannot be read.
    """
    import json

    from mmrf_cli.errors import MmrfError
    from mmrf_cli.validation.validator import Validator

    try:
        report = Validator(strict_mmrf).validate(list(files), problem, plan)
    except MmrfError as e:
        click.echo(f"error: {e}", err=True)
        sys.exit(2)
    if as_json:
        click.echo(json.dumps(report.to_dict(), indent=1))
    else:
        click.echo("\n".join(report.text_lines()))
    sys.exit(2 if report.unreadable else 0 if report.valid else 1)


if __name__ == "__main__":
    main()
