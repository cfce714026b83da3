"""``mmrf validate``: check PDDL domains, problems, plans and scenario files."""

from __future__ import annotations

import sys
from pathlib import Path

import click

from mmrf_cli.cli.options import JSON_HINT, json_option, to_stdout, write_json

#: Suffixes of the files ``validate`` reads; ``--json`` never overwrites an existing one.
INPUT_SUFFIXES = (".pddl", ".yaml", ".yml")


def _refuse_an_input(json_file: str, inputs: list[Path]) -> None:
    """Stops a ``--json`` FILE that is an input, or an existing PDDL or scenario file.

    Args:
        json_file: the ``--json`` value (not ``-``).
        inputs: the FILES, ``--problem`` and ``--plan``.

    Raises:
        click.BadParameter: ``json_file`` would overwrite an input (a usage error: exit 2).
    """
    target = Path(json_file)
    resolved = target.resolve()
    is_input = any(resolved == p.resolve() for p in inputs)
    if is_input or (target.suffix.lower() in INPUT_SUFFIXES and target.is_file()):
        kind = "one of the files to validate" if is_input else "an existing PDDL or scenario file"
        raise click.BadParameter(f"{json_file!r} is {kind}; {JSON_HINT}.", param_hint="'--json'")


@click.command()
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
@json_option("the findings as one JSON object")
def validate(
    files: tuple[Path, ...],
    problem: Path | None,
    plan: Path | None,
    strict_mmrf: bool,
    json_file: str | None,
) -> None:
    """Check PDDL domains, problems, plans and scenario files (FILES: files or folders).

    A folder is searched recursively for *.pddl, *.yaml and *.yml; a problem is checked against
    the domain beside it. Exit status: 0 all valid, 1 any invalid, 2 usage error or a file
    that cannot be read.
    """
    from mmrf_cli.validation.validator import Validator

    if json_file is not None and not to_stdout(json_file):
        _refuse_an_input(json_file, [*files, *(p for p in (problem, plan) if p is not None)])
    report = Validator(strict_mmrf).validate(list(files), problem, plan)
    if json_file is not None:
        write_json(json_file, report.to_dict())
    if not to_stdout(json_file):
        click.echo("\n".join(report.text_lines()))
    sys.exit(2 if report.unreadable else 0 if report.valid else 1)
