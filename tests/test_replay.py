"""Recordings to scrub through: a Rerun recording and an MCAP log of a run, read back with
rerun's and mcap's own readers, agree with the run's JSON record; without the extra, the
options say how to install it."""

from __future__ import annotations

import json
from collections import Counter

import numpy as np
import pyarrow as pa
import pytest
from click.testing import CliRunner
from conftest import SCENARIOS

from mmrf_cli.cli import main
from mmrf_cli.errors import MmrfError
from mmrf_cli.experiments import replay
from mmrf_cli.experiments.replay import check_recording, write_recording
from mmrf_cli.loop.clock import ThinkingClock
from mmrf_cli.loop.episode import Episode
from mmrf_cli.loop.replay_capture import ReplayCapture
from mmrf_cli.scenario import Clock
from mmrf_cli.scenario.loader import load_scenario

pytest.importorskip("mcap", reason="recordings need the replay extra: pip install -e '.[replay]'")


@pytest.fixture(scope="module")
def run():
    """cross_place under MMRF (a hand comes in and goes; the place is tried twice)."""
    scenario = load_scenario(SCENARIOS / "cross_place.yaml")
    capture = ReplayCapture()
    result = Episode(
        scenario, framework="mmrf", clock=ThinkingClock(Clock.MODEL), watcher=capture
    ).run()
    assert result.success, result.failure_reason
    return scenario, result.to_dict(), capture.log()


def _write(kind, tmp_path, run):
    scenario, record, log = run
    suffix = replay.FORMATS[kind].suffix
    return write_recording(kind, tmp_path / f"run{suffix}", record, log, scenario)


def _final_ends(record):
    return {b["name"]: np.array(b["end"]) for b in record["trace"]["scene"]
            if b["kind"] == "block"}  # fmt: skip


def test_a_rerun_recording_reads_back_with_every_event_subtask_and_final_pose(tmp_path, run):
    pytest.importorskip("rerun", reason="rerun-sdk (the replay extra) needs Python 3.11 or newer")
    from rerun.chunk import RrdReader

    _, record, log = run
    path = _write("rerun", tmp_path, run)
    columns: dict[tuple[str, str], list] = {}
    for chunk in RrdReader(path).stream().to_chunks():
        batch = chunk.to_record_batch()
        for name in batch.schema.names:
            col = batch.column(name)
            if pa.types.is_duration(col.type) or pa.types.is_timestamp(col.type):  # as [ns]
                col = col.cast(pa.int64())
            columns.setdefault((str(chunk.entity_path), name), []).extend(col.to_pylist())
    entities = {e for e, _ in columns}
    assert {"/world/table", "/world/blocks/red", "/world/blocks/green",
            "/world/obstacles/hand"} <= entities
    assert {f"/world/robot/link{k}" for k in range(11)} <= entities
    assert {"/plans/nominal/00", "/plans/actual/00", "/executed/00", "/events", "/subtasks",
            "/timeline/subtask", "/planner/pause", "/planner/busy"} <= entities
    # Every event, in order, with its level.
    texts = _flat(columns[("/events", "TextLog:text")])
    assert texts == [e["detail"] for e in record["events"]]
    levels = _flat(columns[("/events", "TextLog:level")])
    assert levels == [e["level"] for e in record["events"]]
    # Every subtask interval: its name at its start, "-" at its end, at the record's times.
    spans = [s for s in record["trace"]["spans"] if s[0] == "subtask"]
    names = _flat(columns[("/subtasks", "TextLog:text")])
    times = [_seconds(t) for t in columns[("/subtasks", "sim_time")]]
    assert names == [x for s in spans for x in (s[3], "-")]
    assert times == pytest.approx([x for s in spans for x in (s[1], s[2])], abs=1e-6)
    # The final block poses: the last transform of each block is where the record ends it.
    for name, end in _final_ends(record).items():
        key = (f"/world/blocks/{name}", "Transform3D:translation")
        assert np.allclose(_flat(columns[key])[-1], end, atol=2e-3)
    assert len(columns[("/world/robot/link7", "sim_time")]) == len(log.times)


def test_an_mcap_log_reads_back_in_foxglove_schemas_with_every_event_and_final_pose(
    tmp_path, run
):
    from mcap.reader import make_reader

    _, record, log = run
    path = _write("mcap", tmp_path, run)
    topics: Counter = Counter()
    schemas = {}
    events, last = [], {}
    with open(path, "rb") as f:
        for schema, channel, message in make_reader(f).iter_messages():
            topics[channel.topic] += 1
            schemas[channel.topic] = (schema.name, schema.encoding, channel.message_encoding)
            data = json.loads(message.data)
            if channel.topic == "/events":
                events.append((message.log_time / 1e9, data["name"], data["message"]))
            if channel.topic == "/tf":
                last[data["child_frame_id"]] = data["translation"]
    assert schemas["/tf"] == ("foxglove.FrameTransform", "jsonschema", "json")
    assert schemas["/scene"][0] == schemas["/plans"][0] == "foxglove.SceneUpdate"
    assert schemas["/events"][0] == "foxglove.Log"
    frames = 11 + len(log.blocks) + len(log.obstacles)
    assert topics["/tf"] == frames * len(log.times)
    assert topics["/scene"] == 1
    assert topics["/planner"] == len(log.times)
    assert events == [(pytest.approx(e["t"], abs=1e-6), e["level"], e["detail"])
                      for e in record["events"]]  # fmt: skip
    for name, end in _final_ends(record).items():
        assert np.allclose([last[name][k] for k in "xyz"], end, atol=2e-3)
    spans = [s for s in record["trace"]["spans"] if s[0] == "subtask"]
    assert topics["/executed"] == len(spans)


def test_a_recording_file_needs_its_suffix(tmp_path):
    with pytest.raises(MmrfError, match=r"--rerun .*run.mcap: the file must end in .rrd"):
        check_recording("rerun", tmp_path / "run.mcap")
    with pytest.raises(MmrfError, match="unknown recording format 'video'; choose one of"):
        check_recording("video", tmp_path / "run.mp4")


@pytest.mark.parametrize(("option", "module"), [("--rerun", "rerun"), ("--mcap", "mcap")])
def test_without_the_extra_a_recording_option_exits_2_naming_the_install(
    tmp_path, monkeypatch, option, module
):
    real = replay.importlib.util.find_spec
    monkeypatch.setattr(replay.importlib.util, "find_spec",
                        lambda name, *a: None if name == module else real(name, *a))  # fmt: skip
    suffix = ".rrd" if module == "rerun" else ".mcap"
    out = CliRunner().invoke(main, ["run", str(SCENARIOS / "stack_none.yaml"), "--clock",
                                    "model", option, str(tmp_path / f"x{suffix}")])  # fmt: skip
    assert out.exit_code == 2, out.output
    assert f"{option} needs the {module} package" in out.output
    assert "pip install -e '.[replay]'" in out.output
    assert "Traceback" not in out.output
    assert not (tmp_path / f"x{suffix}").exists()


def _flat(values):
    """A column's rows, each a one-element list, as the elements."""
    return [v[0] if isinstance(v, list) and len(v) == 1 else v for v in values]


def _seconds(ns: int) -> float:
    return ns / 1e9


def test_a_comparison_writes_one_recording_per_episode_named_after_it(tmp_path):
    from mcap.reader import make_reader

    out = CliRunner().invoke(main, [
        "compare", "rlds", "--scenarios", str(SCENARIOS / "cross_place.yaml"), "--trials", "1",
        "--clock", "model", "--jobs", "1", "--out", str(tmp_path / "out"),
        "--mcap", str(tmp_path / "logs")])  # fmt: skip
    assert out.exit_code == 0, out.output
    assert [p.name for p in (tmp_path / "logs").iterdir()] == ["cross_place_rlds_seed0.mcap"]
    record = json.loads((tmp_path / "out" / "episodes.jsonl").read_text().splitlines()[0])
    with open(tmp_path / "logs" / "cross_place_rlds_seed0.mcap", "rb") as f:
        logged = [m for _, c, m in make_reader(f).iter_messages() if c.topic == "/events"]
    assert len(logged) == len(record["events"])


def test_recordings_of_a_comparison_on_ray_are_refused_before_anything_runs(tmp_path):
    out = CliRunner().invoke(main, [
        "compare", "rlds", "--scenarios", str(SCENARIOS / "cross_place.yaml"),
        "--backend", "ray", "--out", str(tmp_path / "out"), "--rerun", str(tmp_path / "r")])
    assert out.exit_code == 2
    assert "use --backend local" in out.output
    assert not (tmp_path / "out" / "episodes.jsonl").exists()


def test_the_link_rotations_logged_as_quaternions_are_the_frames_rotations():
    from mmrf_cli.core.geometry import quat_rotate
    from mmrf_cli.experiments.replay_mcap import _matrix_quat

    rng = np.random.default_rng(0)
    q = rng.normal(size=(200, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    v = rng.normal(size=3)
    # the matrix of each quaternion, column by column
    mats = np.stack([np.stack([quat_rotate(qi, e) for e in np.eye(3)], axis=1) for qi in q])
    back = _matrix_quat(mats)
    for qi, bi in zip(q, back, strict=True):
        assert np.allclose(quat_rotate(bi, v), quat_rotate(qi, v), atol=1e-9)


@pytest.mark.slow
def test_a_camera_run_records_the_cameras_frames_and_the_markers_found_in_them(tmp_path):
    from mcap.reader import make_reader

    from mmrf_cli.experiments.replay import capture_for

    scenario = load_scenario(SCENARIOS / "camera" / "stack_slight.yaml")
    capture = capture_for(scenario)
    result = Episode(
        scenario, framework="mmrf", clock=ThinkingClock(Clock.MODEL), watcher=capture
    ).run()
    log = capture.log()
    assert result.success and len(log.states) >= 10
    path = write_recording("mcap", tmp_path / "cam.mcap", result.to_dict(), log, scenario)
    images, found = 0, []
    with open(path, "rb") as f:
        for _, channel, message in make_reader(f).iter_messages():
            if channel.topic == "/camera0/image":
                images += 1
                assert json.loads(message.data)["format"] == "jpeg"
            if channel.topic == "/camera0/markers":
                found.append({t["text"] for t in json.loads(message.data)["texts"]})
    assert images == len(found) == len(log.states)
    blocks = {b.name for b in scenario.blocks}
    assert found[0] == blocks  # at the start every block is in view
    assert set().union(*found) <= blocks
