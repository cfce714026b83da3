"""What the commands share: the ``--seed``, ``--clock`` and ``--json`` options, the framework
names, writing JSON to a file or standard output, and the one error boundary (stops included).

Only light modules are imported here (the registries hold names, not back-ends), so that
``mmrf --help`` stays instant; json is imported when JSON is written.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, NoReturn, TypeVar

import click

from mmrf_cli.cli import stops
from mmrf_cli.errors import MmrfError, ScenarioError
from mmrf_cli.loop.frameworks import DEFAULT_FRAMEWORK, FRAMEWORKS

F = TypeVar("F", bound=Callable[..., Any])

#: The framework names ``--framework`` and ``mmrf compare FRAMEWORK...`` choose from.
FRAMEWORK_NAMES: list[str] = sorted(FRAMEWORKS)

#: The ``--json`` value that means standard output.
STDOUT = "-"
#: Worker processes an option may ask for at most: more is a typo, not a machine.
MAX_PROCESSES = 64
#: Added to every complaint about a ``--json`` value.
JSON_HINT = "--json takes the file to write the JSON to (use --json - for standard output)"


class MmrfGroup(click.Group):
    """The ``mmrf`` group; its :meth:`invoke` is the one error boundary of every command."""

    def __call__(self, *args: Any, **kwargs: Any) -> Any:
        """``mmrf`` run as a program (the console script, ``python -m mmrf_cli.cli``).

        The process's stop signals become the command's (:mod:`mmrf_cli.cli.stops`); tests
        call :meth:`main`, which leaves their process's handlers alone.
        """
        stops.install()
        try:
            return self.main(*args, **kwargs)
        finally:
            stops.exiting()

    def make_context(
        self,
        info_name: str | None,
        args: list[str],
        parent: click.Context | None = None,
        **extra: Any,
    ) -> click.Context:
        """The group's context; Ctrl-C while the command line is read stops like any other."""
        try:
            return super().make_context(info_name, args, parent, **extra)
        except KeyboardInterrupt:
            raise click.exceptions.Exit(stops.tell(stops.word())) from None

    def invoke(self, ctx: click.Context) -> Any:
        """Runs the command; bad input the library reports becomes a message and exit 2.

        A :class:`ScenarioError` prints each of its findings on its own line on stderr; any
        other :class:`MmrfError` prints ``error: <message>`` on stderr. Ctrl-C (and SIGTERM,
        run as a program) prints ``interrupted`` (``terminated``) and exits 130 (143), where
        the command did not say more itself.

        Args:
            ctx: the group's context.

        Returns:
            What the command returned.
        """
        try:
            return super().invoke(ctx)
        except ScenarioError as e:
            for finding in e.findings:
                click.echo(str(finding), err=True)
        except MmrfError as e:
            click.echo(f"error: {e}", err=True)
        except KeyboardInterrupt:
            ctx.exit(stops.tell(stops.word()))
        ctx.exit(2)


class JsonPath(click.Path):
    """A ``--json`` FILE: a file path or ``-``; a complaint says how to get standard output."""

    def __init__(self) -> None:
        super().__init__(allow_dash=True, dir_okay=False)

    def fail(
        self, message: str, param: click.Parameter | None = None, ctx: click.Context | None = None
    ) -> NoReturn:
        """Raises click's usage error for a bad value, with :data:`JSON_HINT` added.

        Args:
            message: what is wrong with the value.
            param: the option.
            ctx: the command's context.

        Raises:
            click.BadParameter: always.
        """
        super().fail(f"{message.rstrip('.')}; {JSON_HINT}.", param, ctx)


def framework_option(help_text: str) -> Callable[[F], F]:
    """``--framework NAME``: which framework runs the task (default MMRF)."""
    return click.option(
        "--framework",
        type=click.Choice(FRAMEWORK_NAMES),
        default=DEFAULT_FRAMEWORK,
        show_default=True,
        help=help_text,
    )


def seed_option() -> Callable[[F], F]:
    """``--seed N``, the same for ``plan``, ``run`` and ``compare``."""
    return click.option(
        "--seed",
        type=click.IntRange(min=0, max=2**32 - 1),
        default=None,
        help="World and sampler seed; for compare the base seed, trial i using seed + i "
        "(mod 2^32) [default: the scenario's].",
    )


def clock_option(default: str) -> Callable[[F], F]:
    """``--clock``: how thinking is charged.

    Args:
        default: words for the help saying what is charged when the option is not given.
    """
    return click.option(
        "--clock",
        "clock_mode",
        type=click.Choice(["measured", "model"]),
        default=None,
        help=f"How thinking is charged on the simulated clock [default: {default}].",
    )


def json_option(what: str, elsewhere: str = "") -> Callable[[F], F]:
    """``--json FILE``: write JSON to FILE, ``-`` meaning standard output.

    Args:
        what: what is written to FILE, for the help ("the plan as JSON").
        elsewhere: what goes to standard error instead with ``--json -`` ("the table");
            empty when the JSON is then the only output.
    """
    moved = f"; {elsewhere} then go to standard error" if elsewhere else ""
    return click.option(
        "--json",
        "json_file",
        type=JsonPath(),
        metavar="FILE",
        help=f"Write {what} to FILE (- for standard output{moved}).",
    )


def to_stdout(json_file: str | None) -> bool:
    """Whether ``--json`` asked for standard output."""
    return json_file == STDOUT


def write_json(json_file: str, data: Any) -> None:
    """Writes ``data`` as indented JSON to the ``--json`` target.

    Args:
        json_file: a file path, or ``-`` for standard output.
        data: JSON-ready data.

    Raises:
        MmrfError: the file cannot be written.
    """
    import json

    text = json.dumps(data, indent=1)
    if to_stdout(json_file):
        click.echo(text)
        return
    try:
        with open(json_file, "w", encoding="utf-8") as f:
            f.write(text)
    except OSError as e:
        raise MmrfError(f"--json {json_file}: cannot write: {e.strerror}") from e
