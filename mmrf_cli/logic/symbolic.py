"""Symbolic planning with Fast Downward, from the ``up-fast-downward`` wheel.

Each search runs in a temporary folder of its own (Fast Downward writes ``output.sas`` and
``sas_plan`` into its working directory), under a wall-clock timeout. A configuration given by
search options is translated in this process by the wheel's own translator (one Python start
less, 0.1 s on this machine), and its search binary then runs as a subprocess. An alias
(``lama-first``) goes through the wheel's driver, which knows what the alias means. Search
configurations are registered by name in :data:`SEARCHES`.
"""

from __future__ import annotations

import contextlib
import importlib
import importlib.util
import io
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass
from enum import Enum
from functools import lru_cache
from pathlib import Path
from typing import Any, NamedTuple

from mmrf_cli.errors import MmrfError, UnknownNameError

#: Search configurations by name: arguments given to the Fast Downward driver before the files.
SEARCHES: dict[str, tuple[str, ...]] = {
    "lama-first": ("--alias", "lama-first"),  # greedy, fast, not optimal (default)
    "optimal": ("--search", "astar(hmax())"),  # A* with h_max: shortest plans
    "ff-greedy": ("--evaluator", "h=ff()", "--search", "lazy_greedy([h], preferred=[h])"),
    "blind": ("--search", "astar(blind())"),  # uninformed, optimal; for tiny problems and tests
}
DEFAULT_SEARCH = "lama-first"

# Fast Downward's exit codes (driver/returncodes.py of the wheel).
_UNSOLVABLE_CODES = {10, 11, 12, 13}
_OUT_OF_TIME_CODES = {21, 23, 24}
_OUT_OF_MEMORY_CODES = {20, 22}


class SearchStatus(str, Enum):
    """Outcome of a symbolic search."""

    SOLVED = "solved"
    UNSOLVABLE = "unsolvable"  # proved: no plan exists
    TIMEOUT = "timeout"
    ERROR = "error"  # bad input or a crash; ``reason`` says which


class GroundAction(NamedTuple):
    """One step of a symbolic plan, e.g. ``GroundAction("pick", ("blue",))``."""

    name: str
    args: tuple[str, ...]

    def __str__(self) -> str:
        return " ".join((self.name, *self.args))


@dataclass(frozen=True)
class SearchResult:
    """What a symbolic search returned.

    Attributes:
        status: the outcome.
        plan: the ground actions, in order (empty unless SOLVED).
        cost: plan cost as Fast Downward reports it (number of steps without action costs).
        time: wall time of the call [s].
        search: the configuration name used.
        reason: for a failure, what went wrong (Fast Downward's last output lines for errors).
    """

    status: SearchStatus
    plan: tuple[GroundAction, ...] = ()
    cost: float = 0.0
    time: float = 0.0
    search: str = DEFAULT_SEARCH
    reason: str = ""

    def __bool__(self) -> bool:
        """Whether a plan was found."""
        return self.status is SearchStatus.SOLVED


@lru_cache(maxsize=1)
def fast_downward_driver() -> Path:
    """Path of ``fast-downward.py`` inside the installed ``up-fast-downward`` wheel.

    Raises:
        MmrfError: when the wheel is not installed or carries no driver.
    """
    spec = importlib.util.find_spec("up_fast_downward")
    if spec is None or not spec.submodule_search_locations:
        raise MmrfError(
            "Fast Downward not found: the package 'up-fast-downward' is not installed "
            "(install the project with: pip install -e .)"
        )
    driver = Path(next(iter(spec.submodule_search_locations))) / "downward" / "fast-downward.py"
    if not driver.is_file():
        raise MmrfError(f"Fast Downward driver missing at {driver}; reinstall 'up-fast-downward'")
    return driver


def solve(
    domain: str,
    problem: str,
    *,
    search: str = DEFAULT_SEARCH,
    timeout: float = 20.0,
    options: tuple[str, ...] | None = None,
) -> SearchResult:
    """Searches a plan for a PDDL problem.

    Args:
        domain: PDDL domain text.
        problem: PDDL problem text.
        search: a key of :data:`SEARCHES`.
        timeout: wall-clock limit of the whole call [s].
        options: Fast Downward options to run instead of ``SEARCHES[search]`` (the result
            still names ``search``), e.g. a search that suits a compiled task.

    Returns:
        The result; a missing plan is a status, not an exception.

    Raises:
        UnknownNameError: ``search`` is not a registered configuration.
        MmrfError: Fast Downward is not installed, or ``timeout`` is not positive.
    """
    if search not in SEARCHES:
        raise UnknownNameError("search configuration", search, SEARCHES)
    if not timeout > 0:
        raise MmrfError(f"timeout must be > 0 s, got {timeout!r}")
    config = SEARCHES[search] if options is None else tuple(options)
    return _solve(fast_downward_driver(), domain, problem, search, config, timeout)


def _solve(
    driver: Path, domain: str, problem: str, search: str, config: tuple[str, ...], timeout: float
) -> SearchResult:
    start = time.perf_counter()

    def done(status: SearchStatus, **kw: object) -> SearchResult:
        return SearchResult(status, time=time.perf_counter() - start, search=search, **kw)  # type: ignore[arg-type]

    with tempfile.TemporaryDirectory(prefix="mmrf-fd-") as tmp:
        folder = Path(tmp)
        (folder / "domain.pddl").write_text(domain)
        (folder / "problem.pddl").write_text(problem)
        stdin: contextlib.AbstractContextManager[Any] = contextlib.nullcontext(subprocess.DEVNULL)
        if config[0] == "--alias":  # the alias must come before the files
            cmd = [sys.executable, str(driver), *config, "domain.pddl", "problem.pddl"]
        else:
            failure = _translate(driver, folder)
            if failure:
                return done(SearchStatus.ERROR, reason=f"Fast Downward's translator: {failure}")
            cmd = [str(_bin_dir(driver) / "downward"), *config, "--internal-plan-file", "sas_plan"]
            stdin = (folder / "output.sas").open()
        try:
            with stdin as sas:
                proc = subprocess.run(
                    cmd,
                    cwd=folder,
                    stdin=sas,
                    capture_output=True,
                    text=True,
                    timeout=max(timeout - (time.perf_counter() - start), 0.05),
                    check=False,
                )
        except subprocess.TimeoutExpired:
            return done(SearchStatus.TIMEOUT, reason=f"no plan within {timeout:g} s")
        code = proc.returncode
        if code in (0, 1, 2, 3) and (folder / "sas_plan").is_file():
            plan, cost = parse_plan((folder / "sas_plan").read_text())
            return done(SearchStatus.SOLVED, plan=plan, cost=cost)
        if code in _UNSOLVABLE_CODES:
            return done(SearchStatus.UNSOLVABLE, reason="the goal cannot be reached (proved)")
        if code in _OUT_OF_TIME_CODES:
            return done(SearchStatus.TIMEOUT, reason="Fast Downward ran out of time")
        if code in _OUT_OF_MEMORY_CODES:
            return done(SearchStatus.ERROR, reason="Fast Downward ran out of memory")
        tail = "\n".join((proc.stdout + proc.stderr).strip().splitlines()[-5:])
        return done(SearchStatus.ERROR, reason=f"Fast Downward exit code {code}: {tail}")


#: The translator keeps its options in a module global: one translation at a time.
_TRANSLATING = threading.Lock()


def _bin_dir(driver: Path) -> Path:
    """The wheel's build folder: the search binary and the translator's package."""
    return driver.parent / "builds" / "release" / "bin"


def _translate(driver: Path, folder: Path) -> str:
    """Translates ``folder``'s domain.pddl and problem.pddl into its output.sas with the
    wheel's translator, in this process; "" when done, else what went wrong."""
    bin_dir = str(_bin_dir(driver))
    if bin_dir not in sys.path:
        sys.path.append(bin_dir)
    files = [str(folder / "domain.pddl"), str(folder / "problem.pddl")]
    with _TRANSLATING, contextlib.redirect_stdout(io.StringIO()) as out:
        try:
            options = importlib.import_module("fast_downward.translate.options")
            main = importlib.import_module("fast_downward.translate.main")
            options.set_options([*files, "--sas-file", str(folder / "output.sas")])
            main.main()
        except SystemExit as e:  # the translator's own exit codes
            return f"exit code {e.code}: {out.getvalue().strip()[-300:]}"
        except Exception as e:  # a translator crash is reported, not raised
            return f"{type(e).__name__}: {e}"
    return ""


def parse_plan(text: str) -> tuple[tuple[GroundAction, ...], float]:
    """Parses a ``sas_plan`` file: one ``(name arg ...)`` per line, ``; cost = N`` at the end.

    Returns:
        The actions, lower-cased as Fast Downward writes them, and the cost (steps if absent).
    """
    actions: list[GroundAction] = []
    cost: float | None = None
    for raw in text.splitlines():
        line = raw.strip()
        if line.startswith(";"):
            if "cost" in line and "=" in line:
                with contextlib.suppress(ValueError, IndexError):
                    cost = float(line.split("=", 1)[1].split()[0])
            continue
        if line.startswith("(") and line.endswith(")"):
            name, *args = line[1:-1].split()
            actions.append(GroundAction(name.lower(), tuple(a.lower() for a in args)))
    return tuple(actions), float(len(actions)) if cost is None else cost
