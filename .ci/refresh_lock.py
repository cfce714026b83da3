"""Rewrites constraints.txt, the lock that the README's install and .ci/run use.

For each Python given, it clones the committed HEAD (as .ci/run does, so that what is tested is
what is committed) and makes a scratch virtual environment, installs the clone with every extra
CI installs at the newest versions pyproject.toml allows (the lock is not used), runs the quick
tests (``-m "not slow"``) and records what was installed. Only when every Python's tests
pass is constraints.txt rewritten: a version pinned for all of them on one line, a version that
differs between them once per Python, with a ``python_version`` marker.

    python .ci/refresh_lock.py                        # the Python running this script
    python .ci/refresh_lock.py --python python3.10 --python python3.11 --python python3.12
    python .ci/refresh_lock.py --python python3.12 --keep   # add one, keep the others' pins
    python .ci/refresh_lock.py --dry-run              # what would change: no tests, no writing

Then run ``.ci/run`` (which installs with the new lock) and commit constraints.txt.
"""

from __future__ import annotations

import argparse
import datetime
import platform
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
LOCK = ROOT / "constraints.txt"
#: The extras .ci/run installs; the lock must cover all of them.
EXTRAS = "test,ray,camera,replay"
#: The project itself is installed from the checkout, never pinned.
PROJECT = "mmrf"


def _run(cmd: list[str], **kwargs) -> subprocess.CompletedProcess:
    print("+", " ".join(cmd), flush=True)
    return subprocess.run(cmd, check=True, text=True, **kwargs)


def resolve(python: str, *, tests: bool) -> tuple[str, dict[str, str]]:
    """Installs the newest allowed versions for ``python`` in a scratch venv (and tests them).

    Returns:
        The interpreter's ``major.minor`` and the installed distributions, name -> version.

    Raises:
        subprocess.CalledProcessError: the install or the quick tests failed.
    """
    scratch = Path(tempfile.mkdtemp(prefix="mmrf-lock-"))
    src = scratch / "src"
    try:
        _run(["git", "clone", "--quiet", str(ROOT), str(src)])
        _run([python, "-m", "venv", str(scratch / "venv")])
        py = str(scratch / "venv" / "bin" / "python")
        _run([py, "-m", "pip", "install", "--quiet", "--upgrade", "pip"])
        t0 = time.monotonic()
        _run([py, "-m", "pip", "install", "--quiet", "-e", f"{src}[{EXTRAS}]"], cwd=src)
        print(f"installed in {time.monotonic() - t0:.0f} s", flush=True)
        if tests:
            t0 = time.monotonic()
            _run([py, "-m", "pytest", "-q", "-m", "not slow", "-p", "no:cacheprovider"], cwd=src)
            print(f"quick tests passed in {time.monotonic() - t0:.0f} s", flush=True)
        version = _run(
            [py, "-c", "import sys; print(f'{sys.version_info[0]}.{sys.version_info[1]}')"],
            capture_output=True,
        ).stdout.strip()
        frozen = _run(
            [py, "-m", "pip", "freeze", "--exclude-editable", "--all"], capture_output=True
        ).stdout
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    pins = {}
    for line in frozen.splitlines():
        name, sep, ver = line.partition("==")
        if sep and name.lower() not in (PROJECT, "pip", "setuptools", "wheel"):
            pins[name] = ver
    return version, pins


def _by_version(pythons: dict[str, object]) -> list[str]:
    """The ``major.minor`` keys in version order (3.9 before 3.10)."""
    return sorted(pythons, key=lambda py: tuple(map(int, py.split("."))))


def merge(found: dict[str, dict[str, str]]) -> list[str]:
    """The lock's lines: one per package pinned alike everywhere, else one per Python."""
    names = sorted({n for pins in found.values() for n in pins}, key=str.lower)
    lines = []
    for name in names:
        versions = {py: pins.get(name) for py, pins in found.items()}
        if len(set(versions.values())) == 1:
            lines.append(f"{name}=={next(iter(versions.values()))}")
            continue
        for py in _by_version(versions):
            ver = versions[py]
            if ver is not None:
                lines.append(f'{name}=={ver} ; python_version == "{py}"')
    return lines


def read_lock(lines: list[str]) -> dict[str, dict[str, str]]:
    """The pins of an existing lock, per Python (the inverse of :func:`merge`)."""
    pythons: list[str] = []
    for line in lines:
        if line.startswith("#") and "for Python " in line:
            pythons = line.split("for Python ", 1)[1].rstrip(".").replace(" ", "").split(",")
    found: dict[str, dict[str, str]] = {py: {} for py in pythons}
    for line in lines:
        if not line.strip() or line.startswith("#"):
            continue
        spec, _, marker = line.partition(";")
        name, _, ver = spec.strip().partition("==")
        where = [marker.split('"')[1]] if marker else pythons
        for py in where:
            found.setdefault(py, {})[name] = ver
    return found


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument(
        "--python",
        action="append",
        help="an interpreter to lock for (repeatable) [default: the one running this script]",
    )
    parser.add_argument(
        "--keep",
        action="store_true",
        help="keep the lock's pins for the Pythons not given (default: lock only those given)",
    )
    parser.add_argument(
        "--dry-run", action="store_true", help="print what would change; no tests, no writing"
    )
    args = parser.parse_args()
    pythons = args.python or [sys.executable]
    old = LOCK.read_text().splitlines() if LOCK.exists() else []
    found = read_lock(old) if args.keep else {}
    for python in pythons:
        version, pins = resolve(python, tests=not args.dry_run)
        found[version] = pins
    header = [
        "# The lock: the exact versions the quick tests passed with, for the README's install",
        "# and .ci/run (pip install -e '.[test,ray,camera,replay]' -c constraints.txt). pyproject.toml",
        "# keeps its ranges loose; this file is what makes a fresh clone install what was tested.",
        f"# Written by .ci/refresh_lock.py on {datetime.date.today().isoformat()}, on "
        f"{platform.system()} {platform.machine()}, for Python {', '.join(_by_version(found))}.",
        "# Another Python installs the newest versions pyproject.toml allows.",
    ]
    new = [*header, *merge(found)]
    changed = sorted(set(new[len(header) :]) ^ {ln for ln in old if not ln.startswith("#")})
    if not args.dry_run:
        LOCK.write_text("\n".join(new) + "\n")
    print(
        f"{'would write' if args.dry_run else 'wrote'} {LOCK.name}: {len(new) - len(header)} pins"
    )
    for line in changed:
        print(("+ " if line in new else "- ") + line)
    return 0


if __name__ == "__main__":
    sys.exit(main())
