"""``docs/results.md`` and the README's example outputs (benchmarks/results.py): every generated
block is what the stored measurements in ``docs/data`` give, every block has a generator and
every generator a block, every source is stored, and the prose between the blocks of
docs/results.md carries no measured number of its own."""

from __future__ import annotations

import json
import re
import sys

import pytest
from conftest import REPO_ROOT

sys.path.insert(0, str(REPO_ROOT / "benchmarks"))
import results
import results_sources

DOC = REPO_ROOT / "docs" / "results.md"


@pytest.fixture(scope="module")
def page() -> str:
    return DOC.read_text()


@pytest.mark.parametrize("path", results.PAGES, ids=lambda p: p.name)
def test_every_generated_block_is_what_the_stored_results_give(path) -> None:
    stale = results.stale(path.read_text())
    assert not stale, f"{path.name}: out of date: {stale}; run python benchmarks/results.py"


def test_the_blocks_of_the_pages_are_exactly_the_generators() -> None:
    names = []
    for path in results.PAGES:
        text = path.read_text()
        found = list(results.blocks_in(text))
        # Markers that do not pair up would leave a block unchecked.
        starts = re.findall(r"^<!-- generated: ", text, re.M)
        ends = re.findall(r"^<!-- end: ", text, re.M)
        assert len(starts) == len(ends) == len(found), path.name
        names += found
    assert len(names) == len(set(names)), "a block appears twice"
    assert set(names) == set(results.BLOCKS)


def test_every_source_is_stored_and_says_how_it_was_made() -> None:
    for source in results_sources.SOURCES.values():
        data = json.loads(source.path.read_text())
        assert data["date"], source.name
        if source.kind == "compare":
            assert data["command"] == source.command
            assert data["episodes"] and all("success" in e for e in data["episodes"])
        elif source.kind == "bench":
            assert data["command"].split()[:2] == list(source.argv[:2])
            assert data["results"]
        elif source.kind == "output":
            assert data["command"] == source.command and data["output"]
        else:
            assert data["how"]


def _prose(page: str) -> str:
    """The page without its generated blocks, code blocks and code spans."""
    text = results.BLOCK.sub("", page)
    text = re.sub(r"```.*?```", "", text, flags=re.S)
    return re.sub(r"`[^`]*`", "", text)


@pytest.mark.parametrize("name", ["results.md", "motion.md"])
def test_the_prose_quotes_no_measured_number(name) -> None:
    # A decimal number or a percentage in the prose would be typed by hand and go stale.
    text = (REPO_ROOT / "docs" / name).read_text()
    found = re.findall(r"(?<![\w.])\d+\.\d+(?![\w.])|\d+ ?%", _prose(text))
    assert not found, f"{name}: numbers outside the generated blocks: {found[:10]}"


def test_a_changed_result_makes_its_block_stale(page, monkeypatch) -> None:
    real = results_sources.load

    def altered(name: str):
        data = real(name)
        if name == "paper-measured":
            data = {**data, "episodes": [dict(e) for e in data["episodes"]]}
            for e in data["episodes"]:
                if e["framework"] == "mmrf" and e.get("success"):
                    e["completion_time"] = float(e["completion_time"]) + 1.0
        return data

    for module in (
        "results_format",
        "results_paper",
        "results_more",
        "results_bench",
        "results_scale",
        "results_readme",
    ):
        if hasattr(sys.modules[module], "load"):
            monkeypatch.setattr(sys.modules[module], "load", altered)
    stale = results.stale(page)
    assert "table-i" in stale and "ratios" in stale
