"""Byte-level mutations of the example scenario files, fed to ``mmrf validate`` and ``mmrf run``.

Whatever a mutation does to a file, neither command may crash or hang: ``validate`` exits 0 for
a file still valid, 1 for an invalid one, each problem at ``<file>:<line>``; ``run`` refuses an
invalid file with exit status 2 before any physics starts, naming ``<file>:<line>`` of every
problem. A line is where the problem is: a line of the file (or just past its end). Mutations
are seeded, so every run of the suite tries the same files.
"""

from __future__ import annotations

import random
import re
import signal
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest
from click.testing import CliRunner, Result
from conftest import SCENARIOS

from mmrf_cli.cli.main import main
from mmrf_cli.errors import ScenarioError
from mmrf_cli.scenario.loader import load_scenario

#: Mutations of each kind per scenario file.
PER_FILE = 6
#: Kinds whose files take a second to judge, and how many files they are tried on.
COSTLY = {"alias-bomb": 4, "oversized": 2}
#: Wall seconds one command may take on a mutated file before it counts as a hang.
HANG = 30

FILES = sorted(SCENARIOS.glob("*.yaml"))
Mutation = Callable[[random.Random, bytes], bytes]


def _span(rng: random.Random, data: bytes, longest: int) -> tuple[int, int]:
    start = rng.randrange(len(data))
    return start, min(len(data), start + rng.randint(1, longest))


def _at(rng: random.Random, data: bytes, piece: bytes) -> bytes:
    i = rng.randrange(len(data) + 1)
    return data[:i] + piece + data[i:]


def flip(rng: random.Random, data: bytes) -> bytes:
    """Flips one of the seven low bits of one to three bytes (ASCII stays ASCII)."""
    out = bytearray(data)
    for _ in range(rng.randint(1, 3)):
        out[rng.randrange(len(out))] ^= 1 << rng.randrange(7)
    return bytes(out)


def insert(rng: random.Random, data: bytes) -> bytes:
    """Inserts one to eight printable ASCII characters, YAML's punctuation favoured."""
    alphabet = b"{}[]:,-#&*!|>'\"%@` \n" + bytes(range(0x21, 0x7F))
    return _at(rng, data, bytes(rng.choice(alphabet) for _ in range(rng.randint(1, 8))))


def delete(rng: random.Random, data: bytes) -> bytes:
    """Deletes a span of up to twenty bytes."""
    a, b = _span(rng, data, 20)
    return data[:a] + data[b:]


def duplicate(rng: random.Random, data: bytes) -> bytes:
    """Copies a span of up to eighty bytes to a random place."""
    a, b = _span(rng, data, 80)
    return _at(rng, data, data[a:b])


def truncate(rng: random.Random, data: bytes) -> bytes:
    """Cuts the file short."""
    return data[: rng.randrange(len(data))]


def swap_lines(rng: random.Random, data: bytes) -> bytes:
    """Swaps two lines."""
    lines = data.split(b"\n")
    i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
    lines[i], lines[j] = lines[j], lines[i]
    return b"\n".join(lines)


def control(rng: random.Random, data: bytes) -> bytes:
    """Inserts a control character (NUL, ESC, DEL, ...) or an escape of one in quotes."""
    char = rng.choice([*range(0x00, 0x09), 0x0B, 0x0C, *range(0x0E, 0x20), 0x7F])
    if rng.random() < 0.25:
        return _at(rng, data, f'"\\x{char:02x}"'.encode())
    return _at(rng, data, bytes([char]))


def non_utf8(rng: random.Random, data: bytes) -> bytes:
    """Inserts a byte sequence that is not UTF-8 (a lone continuation byte, a cut sequence,
    an encoded surrogate, an overlong form)."""
    piece = rng.choice([b"\xff", b"\x80", b"\xc3", b"\xe2\x82", b"\xed\xa0\x80", b"\xc0\xaf"])
    return _at(rng, data, piece)


def line_breaks(rng: random.Random, data: bytes) -> bytes:
    """Turns some line ends into CR LF or a lone CR, or inserts another Unicode line break
    (NEL, LINE SEPARATOR, PARAGRAPH SEPARATOR, form feed, vertical tab)."""
    if rng.random() < 0.5:
        ends = [m.start() for m in re.finditer(rb"\n", data)]
        out = bytearray(data)
        for i in sorted(rng.sample(ends, min(len(ends), rng.randint(1, 4))), reverse=True):
            out[i : i + 1] = rng.choice([b"\r\n", b"\r"])
        return bytes(out)
    return _at(rng, data, rng.choice(["\x85", "\u2028", "\u2029", "\x0c", "\x0b"]).encode())


def unicode(rng: random.Random, data: bytes) -> bytes:
    """Inserts a non-ASCII character: a byte order mark, a zero-width or bidirectional
    control, a combining mark, an accented letter, an emoji, or an escaped lone surrogate."""
    piece = rng.choice(
        ["\ufeff", "\u200b", "\u202e", "\u0301", "é", "\U0001f9f1", '"\\ud800"', "\ufffe"]
    )
    at_start = rng.random() < 0.2
    return piece.encode() + data if at_start else _at(rng, data, piece.encode())


def tag(rng: random.Random, data: bytes) -> bytes:
    """Puts a YAML tag (a Python object, a binary, an unknown local tag) before a value."""
    piece = rng.choice([b"!!python/object:os.system ", b"!!binary ", b"!local ", b"!!set "])
    colons = [m.end() for m in re.finditer(rb": ", data)]
    i = rng.choice(colons) if colons else 0
    return data[:i] + piece + data[i:]


def emptied(rng: random.Random, data: bytes) -> bytes:
    """Leaves nothing, blanks, a comment, or a document marker."""
    return rng.choice([b"", b"\n", b"   \n\n", b"# nothing\n", b"---\n", b"...\n", b"~\n"])


def oversized(rng: random.Random, data: bytes) -> bytes:
    """Grows the file past the size limit with a long comment or a long value."""
    filler = (
        b"#" + b"x" * 1_100_000 + b"\n"
        if rng.random() < 0.5
        else b"description: " + b"y" * 1_100_000 + b"\n"
    )
    return filler + data


NUMBER = re.compile(rb"-?\d+(?:\.\d+)?")


def huge_number(rng: random.Random, data: bytes) -> bytes:
    """Replaces a number by one too large or too long for a float, or not finite."""
    hits = list(NUMBER.finditer(data))
    big = rng.choice([b"1e400", b"-1e309", b"9" * 400, b"1" + b"0" * 5000, b".inf", b".nan"])
    if not hits:
        return _at(rng, data, big)
    m = rng.choice(hits)
    return data[: m.start()] + big + data[m.end() :]


def deep_nesting(rng: random.Random, data: bytes) -> bytes:
    """Replaces a value after a colon by lists or mappings nested far too deep."""
    depth = rng.choice([40, 300])
    nest = (
        b"[" * depth + b"0" + b"]" * depth
        if rng.random() < 0.5
        else b"{a: " * depth + b"0" + b"}" * depth
    )
    colons = [m.end() for m in re.finditer(rb": ", data)]
    i = rng.choice(colons) if colons else 0
    end = data.find(b"\n", i)
    end = len(data) if end < 0 else end
    return data[:i] + nest + data[end:]


def alias_bomb(rng: random.Random, data: bytes) -> bytes:
    """Puts an alias bomb (each level nine aliases of the one before) in place of a value."""
    levels = rng.randint(5, 9)
    bomb = [b"bomb:", b"  - &a0 [x, x, x, x, x, x, x, x, x]"]
    for k in range(1, levels):
        bomb.append(b"  - &a%d [" % k + b", ".join([b"*a%d" % (k - 1)] * 9) + b"]")
    where = rng.choice([b"description:", b"goal:", b"interference:", b"blocks:"])
    text = data.replace(where, b"\n".join(bomb) + b"\n" + where, 1)
    return text if text != data else b"\n".join(bomb) + b"\n" + data


MUTATIONS: dict[str, Mutation] = {
    f.__name__.replace("_", "-"): f
    for f in (
        flip,
        insert,
        delete,
        duplicate,
        truncate,
        swap_lines,
        control,
        non_utf8,
        huge_number,
        deep_nesting,
        alias_bomb,
        line_breaks,
        unicode,
        tag,
        emptied,
        oversized,
    )
}


@contextmanager
def time_limit(seconds: int) -> Iterator[None]:
    """Raises TimeoutError in the block after ``seconds`` wall seconds."""

    def hang(signum: int, frame: object) -> None:
        raise TimeoutError(f"still running after {seconds} s")

    old = signal.signal(signal.SIGALRM, hang)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


def invoke(*args: str) -> Result:
    """Runs ``mmrf ARGS`` in-process, a hang turned into an exception of the result."""
    with time_limit(HANG):
        return CliRunner().invoke(main, list(args))


def crash(result: Result) -> str:
    """Why the command did not end by exiting, or ""."""
    if result.exception is None or isinstance(result.exception, SystemExit):
        if "Traceback" in result.output:
            return "printed a traceback"
        return ""
    return f"raised {type(result.exception).__name__}: {result.exception}"


def located(lines: list[str], path: Path, data: bytes) -> list[str]:
    """The lines of ``lines`` that do not start with ``<path>:<line>:`` naming a line of the
    file; empty when every line does."""
    pattern = re.compile(rf"^{re.escape(str(path))}:(\d+)(?::\d+)?: ")
    text = data.decode("utf-8", "replace")
    last = max(data.count(b"\n"), len(text.splitlines())) + 1  # any line break counted
    bad = []
    for line in lines:
        m = pattern.match(line)
        if m is None or not 1 <= int(m.group(1)) <= last:
            bad.append(line)
    return bad


def check_mutated(path: Path, data: bytes) -> list[str]:
    """What goes wrong when ``validate`` and ``run`` read the mutated file at ``path``."""
    path.write_bytes(data)
    problems = []
    checked = invoke("validate", str(path))
    if why := crash(checked):
        return [f"validate {why}"]
    if checked.exit_code == 0:
        try:
            load_scenario(path)
        except ScenarioError as e:
            problems.append(f"validate says valid, the loader refuses: {e.findings[0]}")
        return problems  # still a valid scenario: running it would start physics
    if checked.exit_code not in (1, 2):
        problems.append(f"validate exits {checked.exit_code}")
    summary = re.compile(rf"^{re.escape(str(path))}: (?:valid|invalid|unreadable)\b")
    findings = [
        ln
        for ln in checked.stdout.splitlines()
        if ln.startswith(f"{path}:") and not summary.match(ln)
    ]
    for line in located(findings, path, data):
        problems.append(f"validate: not at {path.name}:<line>: {line[:200]!r}")
    try:
        load_scenario(path)
    except ScenarioError:
        pass
    except Exception as e:
        return [*problems, f"the loader raised {type(e).__name__}: {e}"]
    else:
        return [*problems, "validate refuses the file, the loader accepts it"]
    ran = invoke("run", str(path), "--clock", "model")
    if why := crash(ran):
        return [*problems, f"run {why}"]
    if ran.exit_code != 2:
        problems.append(f"run exits {ran.exit_code}, not 2")
    if ran.stdout:
        problems.append(f"run started: {ran.stdout.splitlines()[0][:200]}")
    err = ran.stderr.splitlines()
    if not err:
        problems.append("run says nothing on stderr")
    for line in located(err, path, data):
        problems.append(f"run: not at {path.name}:<line>: {line[:200]!r}")
    return problems


@pytest.mark.parametrize("kind", sorted(MUTATIONS))
def test_a_mutated_scenario_file_is_refused_at_its_file_and_line(kind: str, tmp_path: Path) -> None:
    mutate = MUTATIONS[kind]
    files = FILES[:: -(-len(FILES) // COSTLY[kind])] if kind in COSTLY else FILES
    failures = []
    for source in files:
        original = source.read_bytes()
        for k in range(1 if kind in COSTLY else PER_FILE):
            rng = random.Random(f"{kind}/{source.name}/{k}")
            data = mutate(rng, original)
            path = tmp_path / source.name
            for problem in check_mutated(path, data):
                failures.append(f"{source.name} #{k}: {problem}")
    assert not failures, f"{len(failures)} problems:\n" + "\n".join(failures)


#: Characters YAML 1.1 reads as line breaks and no editor does (NEL, LINE SEPARATOR,
#: PARAGRAPH SEPARATOR); the format's line breaks are LF, CRLF and a lone CR.
NOT_LINE_BREAKS = {"nel": "\x85", "line-separator": "\u2028", "paragraph-separator": "\u2029"}


@pytest.mark.parametrize("char", sorted(NOT_LINE_BREAKS))
def test_a_finding_is_at_the_line_an_editor_shows_whatever_characters_come_before(
    char: str, tmp_path: Path
) -> None:
    """A comment holding NEL, U+2028 or U+2029 before a problem leaves its line as counted by
    line ends: the number the user looks for in an editor or with ``grep -n``."""
    failures = []
    for source in FILES:
        text = source.read_text(encoding="utf-8").rstrip("\n")
        text = f"# a note{NOT_LINE_BREAKS[char]}\n{text}\nno_such_key: 1\n"
        expected = text.count("\n")  # the last line, as counted by line ends
        path = tmp_path / source.name
        path.write_text(text, encoding="utf-8")
        ran = invoke("run", str(path), "--clock", "model")
        wanted = f"{path}:{expected}: no_such_key:"
        if crash(ran) or not any(ln.startswith(wanted) for ln in ran.stderr.split("\n")):
            failures.append(f"{source.name}: wanted {wanted!r}, got {ran.stderr[:300]!r}")
    assert not failures, "\n".join(failures)
