"""Generated blocks of ``README.md``: the example outputs of ``mmrf plan``, ``mmrf run`` and
``mmrf compare``, from stored runs of those commands."""

from __future__ import annotations

from collections.abc import Callable

from results_format import summary
from results_sources import SOURCES, load


def _example(name: str, keep: Callable[[str], bool] = lambda line: True) -> str:
    data = load(name)
    lines = [line.rstrip() for line in data["output"].rstrip("\n").splitlines() if keep(line)]
    return "\n".join(["```text", f"$ {SOURCES[name].command}", *lines, "```"])


def plan() -> str:
    """``mmrf plan`` on stack heavy with its start events."""
    return _example("readme-plan")


def run() -> str:
    """``mmrf run`` on stack middle, the model clock, without the actual-plan lines."""
    return _example("readme-run", lambda line: "  logic  " not in line or "goal" in line)


def compare() -> str:
    """``mmrf compare``'s Table I and the stack heavy ratio, from the paper campaign."""
    from rich.console import Console

    from mmrf_cli.cli.compare_view import ratio_lines, tables
    from mmrf_cli.experiments.results_folder import settings

    data = load("paper-measured")
    s = summary("paper-measured", ("rc", "rlds", "mmrf"))
    console = Console(width=120, record=True, color_system=None, force_terminal=False)
    with console.capture():
        console.print(tables(s, settings(data["episodes"]))[0])
    table = console.export_text().rstrip("\n").splitlines()
    heavy = [line for line in ratio_lines(s) if "completion time, stack heavy" in line]
    n = len(data["episodes"])
    return "\n".join(
        [
            "```text",
            f"$ {SOURCES['paper-measured'].command}",
            "...",
            *(line.rstrip() for line in table),
            "...",
            *heavy,
            "...",
            f"{n} episodes ({n} run now, 0 resumed) in {data['wall_time']:.0f} s; wrote ...",
            "```",
        ]
    )


BLOCKS: dict[str, Callable[[], str]] = {
    "readme-plan": plan,
    "readme-run": run,
    "readme-compare": compare,
}
