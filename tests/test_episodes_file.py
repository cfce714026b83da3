"""The episodes file: a torn or damaged line is set aside, never glued onto or fatal."""

from __future__ import annotations

import json

import pytest

from mmrf_cli.errors import MmrfError
from mmrf_cli.experiments.episodes_file import (
    EPISODES_FILE,
    UNREADABLE_SUFFIX,
    append,
    load_records,
)


def record(seed: int, **extra) -> dict:
    base = {
        "scenario_digest": "abc",
        "framework": "mmrf",
        "seed": seed,
        "clock": "model",
        "compute_scale": 1.0,
        "success": True,
        "completion_time": 15.0,
    }
    return {**base, **extra}


def lines(*records) -> bytes:
    return b"".join(json.dumps(r).encode() + b"\n" for r in records)


def test_a_torn_last_line_is_set_aside_and_the_next_append_starts_clean(tmp_path):
    path = tmp_path / EPISODES_FILE
    path.write_bytes(lines(record(0), record(1)) + b'{"scenario_digest": "abc", "fra')
    records, bad = load_records(path)
    assert [r["seed"] for r in records] == [0, 1] and bad == 1
    with path.open("a") as sink:
        append(sink, record(2))
    again, bad = load_records(path)
    assert [r["seed"] for r in again] == [0, 1, 2] and bad == 0
    assert (tmp_path / (EPISODES_FILE + UNREADABLE_SUFFIX)).read_bytes().startswith(b'{"scen')


@pytest.mark.parametrize(
    "damage",
    [
        b"\xff\xfe not utf-8\n",
        b"\x00" * 40 + b"\n",
        json.dumps({"framework": "mmrf"}).encode() + b"\n",  # keys missing
        json.dumps(record(7, completion_time="soon")).encode() + b"\n",
        b'{"scenario_digest": "abc", "framework": "mmrf", "seed": 7, "clock": "model", '
        b'"compute_scale": 1.0, "completion_time": NaN}\n',
        b"[1, 2, 3]\n",
    ],
)
def test_a_damaged_line_is_counted_and_its_episode_runs_again(tmp_path, damage):
    path = tmp_path / EPISODES_FILE
    path.write_bytes(lines(record(0)) + damage + lines(record(1)))
    records, bad = load_records(path)
    assert [r["seed"] for r in records] == [0, 1] and bad == 1
    assert load_records(path) == (records, 0)  # set aside once, for good


def test_an_episodes_file_that_is_a_folder_is_named(tmp_path):
    (tmp_path / EPISODES_FILE).mkdir()
    with pytest.raises(MmrfError, match="is a folder"):
        load_records(tmp_path / EPISODES_FILE)
