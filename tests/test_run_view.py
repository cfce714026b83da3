"""The live view of ``mmrf run`` (mmrf_cli.cli.run_view): a window of the plan cut to the
console, checked on rendered text at many sizes and in a real terminal (tmux) while a run goes.

The plans are real: the paper's rearrange task from Fast Downward (tests/scheduler_tasks.py) and
its replan once purple stands on red, as in rearrange_heavy (16 rows kept above 20 new ones).
"""

from __future__ import annotations

import itertools
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
import time

import pytest
from conftest import REPO_ROOT, SCENARIOS
from hypothesis import given, settings
from hypothesis import strategies as st
from rich.console import Console
from scheduler_tasks import DOMAIN, DOMAIN_TEXT, facts, rearrange_task

from mmrf_cli.cli.run_view import event_line, live
from mmrf_cli.core.subtask import Subtask
from mmrf_cli.logic import symbolic
from mmrf_cli.logic.problem import make_problem
from mmrf_cli.logic.subtask_logic import subtasks_of
from mmrf_cli.loop.episode_record import Event, View

TITLE = "rearrange_heavy: mmrf"
PAPER_SCENARIOS = [
    f"{t}_{lv}.yaml" for t in ("stack", "rearrange") for lv in ("slight", "middle", "heavy")
]
TMUX = shutil.which("tmux")


@pytest.fixture(scope="module")
def plans() -> tuple[tuple[Subtask, ...], tuple[Subtask, ...]]:
    """(nominal, replanned): the rearrange task's plan, and the plan from purple on red."""
    task = rearrange_task()
    start = facts("hand-empty", "on purple red", *(f"on-table {b}" for b in task.blocks[:4]))
    problem = make_problem(DOMAIN, task.blocks, task.regions, start, sorted(task.goal, key=str))
    found = symbolic.solve(DOMAIN_TEXT, problem.to_pddl(), search="optimal")
    assert found, found.reason
    return task.nominal, subtasks_of(DOMAIN, found.plan)


def run_view(plans, current: int | None, done: int | None = None) -> View:
    """The view of rearrange_heavy's run: the first plan dropped whole by a replan, then the
    replan's rows done up to row ``current`` (0-based, over all rows), that one running (None:
    ``done`` rows done and none running), with the events such a run logs."""
    first, second = plans
    view = View()
    view.new_nominal(first, replan=False)
    view.events = [Event(0.0, "tamp", f"initial plan: {len(first)} subtasks (1 search, 0.31 s)")]
    view.new_nominal(second, first, replan=True)
    view.events.append(Event(10.4, "tamp", f"replanned: {len(second)} subtasks (1 search)"))
    upto = len(first) + (done if current is None else current - len(first))
    for k, subtask in enumerate(view.nominal[len(first) : upto]):
        view.mark(subtask, "done")
        rest = ", ".join(str(s) for s in view.nominal[len(first) + k + 1 :])
        view.events += [Event(12.0 + 2 * k, "execution", f"{subtask} done (1.9 s)")]
        view.events += [
            Event(12.0 + 2 * k, "logic", f"actual plan: {rest}" if rest else "goal reached")
        ]
    for i in range(len(first), len(view.nominal)):
        view.motion[i] = f"verified {1 + i / 10:.2f} rad"
    if current is not None:
        view.mark(view.nominal[current], "current")
    view.actual = tuple(str(s) for s in view.nominal[upto:])
    view.t, view.wall = 12.0 + 2 * (upto - len(first)), 1.5
    return view


def screen(view: View, width: int, height: int) -> list[str]:
    """The lines ``live`` fills on a console of ``width`` x ``height``."""
    console = Console(width=width, height=height, record=True, force_terminal=True)
    console.print(live(view, TITLE, console.size))
    return console.export_text().splitlines()


def plan_rows(lines: list[str]) -> dict[int, str]:
    """Row number (1-based) -> its line, for the table's numbered rows."""
    found = ((re.match(r"│\s*(\d+) │", line), line) for line in lines)
    return {int(m.group(1)): line for m, line in found if m}


def shown(text: str, width: int) -> str:
    """``text`` as one console line of ``width``: cut with an ellipsis when too long."""
    return text if len(text) <= width else text[: width - 1] + "…"


def assert_fits(lines: list[str], view: View, focus: int, width: int, height: int) -> None:
    """The view takes at most ``height`` lines and ``width`` columns, shows row ``focus``
    (0-based) and ends with the newest event."""
    assert len(lines) <= height, "\n".join(lines)
    assert max(map(len, lines)) <= width
    row = plan_rows(lines).get(focus + 1)
    assert row is not None, "\n".join(lines)
    name = str(view.nominal[focus]) + ("  (new)" if str(view.nominal[focus]) in view.added else "")
    cell = row.split("│")[2].strip()  # cut to the column with an ellipsis, on narrow consoles
    assert cell == name or (cell.endswith("…") and name.startswith(cell[:-1])), row
    if view.status.get(focus) == "current":
        assert "▶" in row
    if view.events:
        assert lines[-1].rstrip() == shown(event_line(view.events[-1]), width).rstrip()


# -- Rendered at fixed sizes -----------------------------------------------------------------


def test_at_80x24_the_current_row_and_the_last_events_are_on_screen(plans):
    view = run_view(plans, current=30)  # row 31 of 36, the 16 rows of the first plan dropped
    assert len(view.nominal) == 36
    lines = screen(view, 80, 24)
    assert_fits(lines, view, 30, 80, 24)
    row = plan_rows(lines)[31]
    assert str(view.nominal[30]) in row and "▶ current" in row and "verified" in row
    assert "motion" in lines[3]
    # What is left out is counted: the first plan's 16 dropped rows and the replan's done ones.
    (above,) = (line for line in lines if "earlier" in line)
    first = min(plan_rows(lines))
    assert f"... {first - 1} earlier (16 dropped, {first - 17} done)" in above
    (below,) = (line for line in lines if "more pending" in line)
    assert f"... {36 - max(plan_rows(lines))} more pending" in below
    events = lines[lines.index(next(ln for ln in lines if ln.startswith("actual plan:"))) + 1 :]
    assert len(events) >= 3
    assert all(len(line) <= 80 for line in events) and events[-1].endswith("…")


def test_eighteen_rows_dropped_and_the_current_at_row_31(plans):
    view = run_view(plans, current=30)
    view.status.update({16: "dropped", 17: "dropped"})  # a second replan dropped two more
    lines = screen(view, 80, 24)
    assert_fits(lines, view, 30, 80, 24)
    assert any("(18 dropped, " in line for line in lines)


def test_at_120x40_more_rows_are_shown(plans):
    view = run_view(plans, current=30)
    small, large = screen(view, 80, 24), screen(view, 120, 40)
    assert_fits(large, view, 30, 120, 40)
    assert len(plan_rows(large)) > len(plan_rows(small))
    assert "▶ current" in plan_rows(large)[31]


def test_a_narrow_console_drops_the_motion_column_then_the_state_words(plans):
    view = run_view(plans, current=30)
    at_60 = screen(view, 60, 24)
    assert_fits(at_60, view, 30, 60, 24)
    assert "motion" not in at_60[3] and "state" in at_60[3]
    assert "▶ current" in plan_rows(at_60)[31]
    at_40 = screen(view, 40, 24)
    assert_fits(at_40, view, 30, 40, 24)
    assert "state" not in at_40[3] and "▶" in plan_rows(at_40)[31]


def test_without_a_current_row_the_window_holds_the_first_pending_or_the_end(plans):
    waiting = run_view(plans, current=None, done=12)  # between subtasks: row 29 is next
    assert "current" not in waiting.status.values()
    assert_fits(screen(waiting, 80, 24), waiting, 28, 80, 24)
    finished = run_view(plans, current=None, done=20)
    lines = screen(finished, 80, 24)
    assert_fits(lines, finished, 35, 80, 24)
    assert not any("more" in line for line in lines)


def test_a_plan_that_fits_is_shown_whole_and_the_events_fill_the_rest(plans):
    view = View()
    view.new_nominal(plans[0], replan=False)
    view.events = [Event(float(k), "execution", f"event {k}") for k in range(40)]
    lines = screen(view, 80, 40)
    assert sorted(plan_rows(lines)) == list(range(1, 17))
    assert len(lines) == 40 and lines[-1].strip().endswith("event 39")


def test_before_the_first_plan_only_the_frame_and_the_events_show():
    view = View(events=[Event(0.0, "tamp", "planning")])
    lines = screen(view, 80, 24)
    assert lines[-1].strip().endswith("planning") and len(lines) <= 24
    assert not plan_rows(lines)


def test_live_builds_without_printing(plans, capsys):
    live(run_view(plans, current=30), TITLE, (80, 24))
    assert capsys.readouterr() == ("", "")


def test_the_table_keeps_its_width_as_the_run_goes(plans):
    widths = set()
    for current in range(16, 36):
        view = run_view(plans, current=current)
        lines = screen(view, 80, 24)
        assert_fits(lines, view, current, 80, 24)
        widths.add(len(next(line for line in lines if line.startswith("┏"))))
    assert len(widths) == 1


@settings(max_examples=150, deadline=None)
@given(
    width=st.integers(30, 200),
    height=st.integers(12, 80),
    rows=st.integers(1, 80),
    where=st.floats(0, 1),
    running=st.booleans(),
    events=st.integers(0, 60),
    dropped=st.floats(0, 1),
)
def test_the_view_always_fits_and_shows_the_focus_and_the_newest_event(
    plans, width, height, rows, where, running, events, dropped
):
    subtasks = tuple(itertools.islice(itertools.cycle(plans[1]), rows))
    at = min(int(where * rows), rows - 1)  # the focus: the current row, or the first pending
    gone = int(dropped * at)
    status = {i: "dropped" if i < gone else "done" for i in range(at)}
    status.update({i: "pending" for i in range(at, rows)})
    if running:
        status[at] = "current"
    log = [
        Event(k * 1.5, "logic", f"actual plan: {', '.join(map(str, subtasks[k:]))}")
        for k in range(events)
    ]
    view = View(nominal=subtasks, status=status, events=log, actual=tuple(map(str, subtasks)))
    assert_fits(screen(view, width, height), view, at, width, height)


# -- In a real terminal ----------------------------------------------------------------------


class Tmux:
    """A tmux server of its own (its own socket, no configuration) running one command in a
    detached pane of a fixed size."""

    def __init__(self, command: list[str], width: int, height: int) -> None:
        self.home = tempfile.TemporaryDirectory(prefix="mmrf-tmux-")
        self.socket = os.path.join(self.home.name, "socket")
        # The pane stays open after the command, and says how it ended.
        shell = f"{shlex.join(command)}; echo __EXIT__ $?; sleep 120"
        # The pane inherits the server's environment: UTF-8, for the table's box lines.
        env = {**os.environ, "LANG": "C.UTF-8", "LC_ALL": "C.UTF-8"}
        size = ("-x", str(width), "-y", str(height))
        try:
            self._tmux(
                "new-session", "-d", *size, "-s", "view", "-c", str(REPO_ROOT), shell, env=env
            )
        except subprocess.CalledProcessError as e:
            self.home.cleanup()
            pytest.skip(f"tmux cannot start a session here: {e.stderr.strip()}")

    def _tmux(self, *args: str, env: dict[str, str] | None = None) -> str:
        run = subprocess.run(
            [TMUX, "-u", "-S", self.socket, "-f", os.devnull, *args],
            capture_output=True,
            text=True,
            timeout=30,
            env=env,
            check=True,
        )
        return run.stdout

    def capture(self) -> list[str]:
        """The pane's visible lines, without their trailing blanks."""
        return [
            line.rstrip() for line in self._tmux("capture-pane", "-p", "-t", "view").splitlines()
        ]

    def resize(self, width: int, height: int) -> None:
        """Makes the pane ``width`` x ``height``, as a terminal window resized."""
        self._tmux("resize-window", "-t", "view", "-x", str(width), "-y", str(height))

    def close(self) -> None:
        subprocess.run([TMUX, "-S", self.socket, "kill-server"], capture_output=True, timeout=30)
        self.home.cleanup()  # the socket, which the server leaves behind


def check_frame(lines: list[str]) -> bool:
    """Asserts that a frame of the live view is whole on screen: the clock line (its top), one
    table with one line per row or marker, the actual plan and the events below it, nothing
    cut by the live display's overflow (its ``...`` line). Returns whether a row is current
    with at least one event line under it."""
    text = "\n".join(lines)
    clocks = [i for i, line in enumerate(lines) if line.startswith("t = ") and "simulated" in line]
    assert len(clocks) == 1, text
    top = clocks[0]
    assert lines[top + 2].startswith("┏") and lines[top + 4].startswith("┡"), text
    bottom = next(i for i, line in enumerate(lines) if line.startswith("└"))
    assert lines[bottom + 1].startswith("actual plan:"), text
    assert "..." not in (line.strip() for line in lines), text
    body = lines[top + 5 : bottom]
    for line in body:
        assert re.match(r"│\s*\d+ │", line) or re.match(r"│\s+│ \.\.\. \d+ ", line), text
    numbers = list(plan_rows(body))
    assert numbers == list(range(numbers[0], numbers[0] + len(numbers))), text
    below = [line for line in lines[bottom + 2 :] if line]
    events = [line for line in below if re.match(r"\s*\d+\.\d\d s  \w", line)]
    assert events == below, text
    return any("▶ current" in line for line in body) and bool(events)


def watch(
    scenario: str, width: int, height: int, resize: tuple[int, int] | None = None
) -> tuple[int, int, list[str]]:
    """Runs ``mmrf run scenario --clock model`` in a ``width`` x ``height`` tmux pane and
    checks every settled frame of the live view; with ``resize``, the pane takes that size
    after the first frame, and only views made after that count. Returns (frames checked,
    frames with a current row and an event, the last screen)."""
    command = [sys.executable, "-m", "mmrf_cli.cli", "run", str(SCENARIOS / scenario)]
    pane = Tmux([*command, "--clock", "model"], width, height)
    checked = current = 0
    # Until its next update the display keeps a view made for the old size: the clock lines on
    # screen while the live display redraws a few times after the resize are of such views.
    stale: set[str] = set()
    settle = 0.0
    try:
        previous: list[str] = []
        deadline = time.monotonic() + 180
        while time.monotonic() < deadline:
            lines = pane.capture()
            assert len(lines) <= height
            if any(line.startswith("__EXIT__") for line in lines):
                return checked, current, lines
            summary = any("(mmrf, seed" in line for line in lines)
            clock = next((line for line in lines if line.startswith("t = ")), None)
            if clock is not None and time.monotonic() < settle:
                stale.add(clock)
            # A frame seen twice in a row is whole: a capture may land while one is drawn.
            elif lines == previous and not summary and clock is not None:
                if resize is not None:
                    pane.resize(*resize)
                    (width, height), resize = resize, None
                    settle = time.monotonic() + 0.5
                    stale.add(clock)
                elif clock not in stale:
                    checked += 1
                    current += check_frame(lines)
                    assert max(map(len, lines)) <= width
            previous = lines
            time.sleep(0.05)
        pytest.fail(f"{scenario} did not end within 180 s")
    finally:
        pane.close()


@pytest.mark.skipif(TMUX is None, reason="tmux is not installed (apt-get install tmux)")
@pytest.mark.parametrize("size", [(80, 24), (120, 40)], ids=lambda s: f"{s[0]}x{s[1]}")
@pytest.mark.parametrize("scenario", PAPER_SCENARIOS)
def test_in_a_terminal_the_current_subtask_and_the_events_stay_on_screen(scenario, size):
    checked, current, last = watch(scenario, *size)
    assert "__EXIT__ 0" in last, "\n".join(last)
    assert checked >= 3 and current >= 1, (checked, current)


@pytest.mark.skipif(TMUX is None, reason="tmux is not installed (apt-get install tmux)")
def test_a_terminal_made_smaller_mid_run_gets_a_view_of_its_new_size():
    checked, current, last = watch("rearrange_heavy.yaml", 120, 40, resize=(80, 24))
    assert "__EXIT__ 0" in last, "\n".join(last)
    assert checked >= 3 and current >= 1, (checked, current)
