"""Generates the numbers of ``docs/results.md`` (and the README's example outputs) from the
stored measurements in ``docs/data``.

Every table and every measured figure of those pages sits between markers::

    <!-- generated: NAME -->
    ...
    <!-- end: NAME -->

and is rewritten from its stored source(s) by this command (the prose around the blocks carries
no measured number). ``tests/test_results_doc.py`` fails when a block differs from what the
stored results give, so the pages cannot go stale silently.

Run:
    python benchmarks/results.py                    # rewrite both pages' blocks from docs/data
    python benchmarks/results.py --check            # exit 1 if a block is out of date
    python benchmarks/results.py --run paper-model  # run sources again, store them, rewrite
    python benchmarks/results.py --run all          # every source (about an hour on 2 cores)
    python benchmarks/results.py --list             # the sources, their commands and dates

Sources marked quiet measure wall time (the measured clock, benchmarks of speed): run them
with nothing else on the machine; ``--run all`` runs the others first.
"""

from __future__ import annotations

import argparse
import re
import subprocess
import sys
from collections.abc import Callable

import results_bench
import results_more
import results_motion
import results_moving
import results_paper
import results_readme
import results_scale
import results_stress
from results_sources import ROOT, SOURCES, load, run

DOC = ROOT / "docs" / "results.md"
#: The pages with generated blocks.
PAGES = (DOC, ROOT / "docs" / "motion.md", ROOT / "README.md")
BLOCK = re.compile(
    r"(<!-- generated: (?P<name>[\w-]+) -->\n)(?P<body>.*?)\n?(<!-- end: (?P=name) -->)", re.S
)

#: Every generated block, by name: the function that writes it.
BLOCKS: dict[str, Callable[[], str]] = {
    "machine": results_paper.machine,
    "campaigns": results_paper.campaigns,
    "table-i": results_paper.table_i,
    "cells": results_paper.cells,
    "ratios": results_paper.ratios,
    "paths": results_paper.paths,
    "fig7": results_paper.fig7,
    "findings": results_paper.findings,
    "ablations": results_paper.ablations,
    "ablations-30": results_paper.ablations_30,
    "attribution": results_paper.attribution,
    "scale-2": results_paper.scale_2,
    **results_bench.BLOCKS,
    **results_motion.BLOCKS,
    **results_scale.BLOCKS,
    **results_stress.BLOCKS,
    **results_moving.BLOCKS,
    "obstacles": results_more.obstacles,
    "obstacles-ratios": results_more.obstacles_ratios,
    "obstacles-totals": results_more.obstacles_totals,
    "scale-runs": results_more.scale_runs,
    "push": results_more.push,
    "push-measured": results_more.push_measured,
    "camera": results_more.camera,
    "camera-misreads": results_more.camera_misreads,
    "camera-measured": results_more.camera_measured,
    **results_readme.BLOCKS,
}


def blocks_in(text: str) -> dict[str, str]:
    """The generated blocks of a page: name -> body."""
    return {m["name"]: m["body"] for m in BLOCK.finditer(text)}


def render(text: str) -> str:
    """The page with every generated block rewritten from the stored results.

    Raises:
        KeyError: a block whose name has no generator.
    """

    def fill(m: re.Match[str]) -> str:
        return m.group(1) + BLOCKS[m["name"]]().rstrip("\n") + "\n" + m.group(4)

    return BLOCK.sub(fill, text)


def stale(text: str) -> list[str]:
    """The names of the page's blocks that differ from what the stored results give."""
    fresh = blocks_in(render(text))
    return [name for name, body in blocks_in(text).items() if fresh[name] != body]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--run",
        nargs="+",
        metavar="SOURCE",
        default=[],
        help=f"run these sources again first (or all): {', '.join(SOURCES)}",
    )
    parser.add_argument("--check", action="store_true", help="exit 1 if a block is stale")
    parser.add_argument("--list", action="store_true", help="list the sources and stop")
    args = parser.parse_args()
    if args.list:
        for s in SOURCES.values():
            date = load(s.name).get("date", "?") if s.path.exists() else "never run"
            quiet = " (quiet)" if s.quiet else ""
            print(f"{s.name:<16} {date:<11} {s.command or '(measured once, kept)'}{quiet}")
        return 0
    names = list(SOURCES) if args.run == ["all"] else args.run
    unknown = [n for n in names if n not in SOURCES]
    if unknown:
        parser.error(f"unknown source {unknown[0]!r}; choose from: all, {', '.join(SOURCES)}")
    # The quiet ones last: what runs before them has finished by then. A source that fails
    # keeps its stored result; the others still run.
    failed = []
    for name in sorted(names, key=lambda n: SOURCES[n].quiet):
        if SOURCES[name].kind != "static":
            print(f"running {name}: {SOURCES[name].command}", flush=True)
            try:
                run(SOURCES[name])
            except subprocess.CalledProcessError as e:
                print(f"{name} failed (exit status {e.returncode}); its result is kept as it was")
                failed.append(name)
    out_of_date = 0
    for page in PAGES:
        text = page.read_text()
        if args.check:
            for name in stale(text):
                out_of_date += 1
                print(f"{page}: block {name!r} is out of date; run python benchmarks/results.py")
            continue
        new = render(text)
        page.write_text(new)
        changed = [n for n, b in blocks_in(text).items() if blocks_in(new)[n] != b]
        print(f"rewrote {len(blocks_in(new))} blocks of {page} ({len(changed)} changed)")
    return 1 if out_of_date or failed else 0


if __name__ == "__main__":
    sys.exit(main())
