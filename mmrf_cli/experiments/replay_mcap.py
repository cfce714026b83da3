"""A run as an MCAP log (``.mcap``) with JSON messages in Foxglove's own schemas, which
Foxglove's 3D, Log and Plot panels show without a plugin. Message times are simulated time
(nanoseconds since execution started).

Channels:
- ``/tf`` (``foxglove.FrameTransform``): per sample, each robot link (``link<k>``), block and
  obstacle frame in ``world``.
- ``/scene`` (``foxglove.SceneUpdate``, once): the table and regions in ``world``; each block
  and obstacle a cube and each link its spheres, in their own frames (frame-locked, so they
  move with ``/tf``).
- ``/plans`` (``foxglove.SceneUpdate``): the grasp-point paths of each nominal plan's motions
  when it was planned (a replan deletes the old ones), and each executed subtask's motion as
  verified when it started.
- ``/executed`` (``foxglove.SceneUpdate``): the measured grasp-point path of each subtask at
  its end.
- ``/events`` (``foxglove.Log``): the event log; ``name`` is the event's level.
- ``/camera<k>/image`` (``foxglove.CompressedImage``), ``/camera<k>/calibration``
  (``foxglove.CameraCalibration``), ``/camera<k>/markers`` (``foxglove.ImageAnnotations``), in
  camera mode: each sensing camera's frames (rendered again from the run's states), its
  pinhole, and the markers its detector finds; its frame ``camera<k>`` is in ``/tf``.
- ``/timeline`` (``mmrf.Timeline``): per change, which lanes are on (subtask, planning,
  replan, hold, retreat, look), the thinking waited for so far [s] and the infeasible
  verdicts so far: plottable; ``/planner`` (``mmrf.Planner``): per sample, the Subtask
  Planner's work so far [s] (beside execution too).
"""

from __future__ import annotations

import bisect
import json
from pathlib import Path
from typing import Any

import numpy as np

from mmrf_cli.experiments.replay_scene import PLOTTED_LANES, ReplayScene, event_severity, jpeg
from mmrf_cli.motion.sphere_kernels import N_LINKS

_VEC3 = {"type": "object", "properties": {k: {"type": "number"} for k in "xyz"}}
_QUAT = {"type": "object", "properties": {k: {"type": "number"} for k in "xyzw"}}
_TIME = {"type": "object", "properties": {"sec": {"type": "integer"},
                                          "nsec": {"type": "integer"}}}  # fmt: skip
_POSE = {"type": "object", "properties": {"position": _VEC3, "orientation": _QUAT}}
_COLOR = {"type": "object", "properties": {k: {"type": "number"} for k in "rgba"}}
_SHAPE = {"type": "object", "properties": {"pose": _POSE, "size": _VEC3, "color": _COLOR}}
_LINE = {"type": "object", "properties": {
    "type": {"type": "integer"}, "pose": _POSE, "thickness": {"type": "number"},
    "scale_invariant": {"type": "boolean"}, "points": {"type": "array", "items": _VEC3},
    "color": _COLOR, "colors": {"type": "array"}, "indices": {"type": "array"}}}  # fmt: skip
_ENTITY = {"type": "object", "properties": {
    "timestamp": _TIME, "frame_id": {"type": "string"}, "id": {"type": "string"},
    "lifetime": _TIME, "frame_locked": {"type": "boolean"}, "metadata": {"type": "array"},
    **{k: {"type": "array", "items": _SHAPE} for k in ("cubes", "spheres", "cylinders")},
    "lines": {"type": "array", "items": _LINE},
    **{k: {"type": "array"} for k in ("arrows", "triangles", "texts", "models")}}}  # fmt: skip
#: Foxglove's schemas, the fields used here (https://docs.foxglove.dev/docs/visualization/
#: message-schemas).
SCHEMAS: dict[str, dict[str, Any]] = {
    "foxglove.FrameTransform": {"type": "object", "properties": {
        "timestamp": _TIME, "parent_frame_id": {"type": "string"},
        "child_frame_id": {"type": "string"}, "translation": _VEC3, "rotation": _QUAT}},
    "foxglove.SceneUpdate": {"type": "object", "properties": {
        "deletions": {"type": "array", "items": {"type": "object", "properties": {
            "timestamp": _TIME, "type": {"type": "integer"}, "id": {"type": "string"}}}},
        "entities": {"type": "array", "items": _ENTITY}}},
    "foxglove.Log": {"type": "object", "properties": {
        "timestamp": _TIME, "level": {"type": "integer"}, "message": {"type": "string"},
        "name": {"type": "string"}, "file": {"type": "string"}, "line": {"type": "integer"}}},
    "foxglove.CompressedImage": {"type": "object", "properties": {
        "timestamp": _TIME, "frame_id": {"type": "string"},
        "data": {"type": "string", "contentEncoding": "base64"}, "format": {"type": "string"}}},
    "foxglove.CameraCalibration": {"type": "object", "properties": {
        "timestamp": _TIME, "frame_id": {"type": "string"}, "width": {"type": "integer"},
        "height": {"type": "integer"}, "distortion_model": {"type": "string"},
        **{k: {"type": "array", "items": {"type": "number"}} for k in "DKRP"}}},
    "foxglove.ImageAnnotations": {"type": "object", "properties": {
        "circles": {"type": "array"},
        "points": {"type": "array", "items": {"type": "object", "properties": {
            "timestamp": _TIME, "type": {"type": "integer"},
            "points": {"type": "array", "items": {"type": "object", "properties": {
                "x": {"type": "number"}, "y": {"type": "number"}}}},
            "outline_color": _COLOR, "outline_colors": {"type": "array"},
            "fill_color": _COLOR, "thickness": {"type": "number"}}}},
        "texts": {"type": "array", "items": {"type": "object", "properties": {
            "timestamp": _TIME, "position": {"type": "object", "properties": {
                "x": {"type": "number"}, "y": {"type": "number"}}},
            "text": {"type": "string"}, "font_size": {"type": "number"},
            "text_color": _COLOR, "background_color": _COLOR}}}}},
    "mmrf.Planner": {"type": "object", "properties": {"busy": {"type": "number"}}},
    "mmrf.Timeline": {"type": "object", "properties": {
        **{lane: {"type": "number"} for lane in PLOTTED_LANES},
        "subtask_name": {"type": "string"}, "pause": {"type": "number"},
        "infeasible": {"type": "number"}}},
}  # fmt: skip
CHANNELS = {
    "/tf": "foxglove.FrameTransform",
    "/scene": "foxglove.SceneUpdate",
    "/plans": "foxglove.SceneUpdate",
    "/executed": "foxglove.SceneUpdate",
    "/events": "foxglove.Log",
    "/timeline": "mmrf.Timeline",
    "/planner": "mmrf.Planner",
}
SEPARATORS = (",", ":")  # compact JSON
#: Each camera's channels (k: its index in sensing.cameras), in camera mode.
CAMERA_CHANNELS = {
    "/camera{k}/image": "foxglove.CompressedImage",
    "/camera{k}/calibration": "foxglove.CameraCalibration",
    "/camera{k}/markers": "foxglove.ImageAnnotations",
}
LINE_STRIP = 0  # foxglove.LinePrimitive type
LINE_LOOP = 2  # foxglove.PointsAnnotation type
DELETE_ALL = 1  # foxglove.SceneEntityDeletion type


def _stamp(t: float) -> dict[str, int]:
    ns = round(t * 1e9)
    return {"sec": ns // 1_000_000_000, "nsec": ns % 1_000_000_000}


def _vec(v) -> dict[str, float]:
    return {k: float(x) for k, x in zip("xyz", v, strict=True)}


def _quat(q) -> dict[str, float]:
    return {k: float(x) for k, x in zip("xyzw", q, strict=True)}


def _rgba(c) -> dict[str, float]:
    return {k: float(x) for k, x in zip("rgba", c, strict=True)}


_IDENTITY = {"position": _vec((0, 0, 0)), "orientation": _quat((0, 0, 0, 1))}


def _line(t: float, ident: str, points: np.ndarray, color) -> dict[str, Any]:
    return {"timestamp": _stamp(t), "frame_id": "world", "id": ident, "lifetime": _stamp(0),
            "frame_locked": False, "metadata": [], "lines": [{
                "type": LINE_STRIP, "pose": _IDENTITY, "thickness": 0.004,
                "scale_invariant": False, "points": [_vec(p) for p in points],
                "color": _rgba(color), "colors": [], "indices": []}]}  # fmt: skip


def write_mcap(path: Path, scene: ReplayScene) -> Path:
    """Writes ``scene``'s run to ``path`` (``.mcap``); returns ``path``."""
    from mcap.writer import CompressionType, Writer

    with open(path, "wb") as f:
        writer = Writer(f, compression=CompressionType.ZSTD)
        writer.start(profile="", library="mmrf")
        schema_ids = {
            name: writer.register_schema(name, "jsonschema", json.dumps(s).encode())
            for name, s in SCHEMAS.items()
        }
        topics = dict(CHANNELS)
        for k in range(len(scene.cameras())):
            topics.update({t.format(k=k): name for t, name in CAMERA_CHANNELS.items()})
        channel = {
            topic: writer.register_channel(topic, "json", schema_ids[schema])
            for topic, schema in topics.items()
        }
        messages = sorted(_messages(scene), key=lambda m: m[1])
        for seq, (topic, t, msg) in enumerate(messages):
            ns = round(t * 1e9)
            if not isinstance(msg, bytes):
                msg = json.dumps(msg, separators=SEPARATORS).encode()
            writer.add_message(channel[topic], log_time=ns, publish_time=ns, sequence=seq,
                               data=msg)
        writer.finish()
    return path


def _messages(scene: ReplayScene) -> list[tuple[str, float, dict[str, Any] | bytes]]:
    """Every message: (topic, simulated time [s], the message, or its JSON already)."""
    out: list[tuple[str, float, dict[str, Any] | bytes]] = []
    out += _transforms(scene)
    out.append(("/scene", 0.0, _scene(scene)))
    for t, motions in scene.nominal_plans():
        lines = [_line(t, f"nominal {i:02d} {m.subtask}", scene.grasp_path(m.path),
                       (0.47, 0.47, 1.0, 1.0)) for i, m in enumerate(motions)]  # fmt: skip
        out.append(("/plans", t, {
            "deletions": [{"timestamp": _stamp(t), "type": DELETE_ALL, "id": ""}],
            "entities": lines}))  # fmt: skip
    for i, m in enumerate(scene.actual_motions()):
        out.append(("/plans", m.t, {"deletions": [], "entities": [
            _line(m.t, f"actual {i:02d} {m.subtask}", scene.grasp_path(m.path),
                  (1.0, 0.59, 0.0, 1.0))]}))  # fmt: skip
    for i, (start, end, label) in enumerate(scene.spans("subtask")):
        points = scene.executed_path(start, end)
        if len(points) >= 2:
            out.append(("/executed", end, {"deletions": [], "entities": [
                _line(end, f"executed {i:02d} {label}", points, (0.08, 0.63, 0.24, 1.0))]}))
    for e in scene.record["events"]:
        out.append(("/events", e["t"], {
            "timestamp": _stamp(e["t"]), "level": event_severity(e["level"], e["detail"]),
            "message": e["detail"], "name": e["level"], "file": "", "line": 0}))  # fmt: skip
    out += _timeline(scene)
    out += [("/planner", t, {"busy": b})
            for t, b in zip(scene.log.times.tolist(), scene.log.busy.tolist(), strict=True)]
    out += _cameras(scene)
    return out


def _cameras(scene: ReplayScene) -> list[tuple[str, float, dict[str, Any] | bytes]]:
    """Each camera's frame in /tf, its calibration, its frames and the markers found."""
    import base64

    out: list[tuple[str, float, dict[str, Any] | bytes]] = []
    for k, cam in enumerate(scene.cameras()):
        f, w, h = cam.focal, cam.width, cam.height
        out.append(("/tf", 0.0, {"timestamp": _stamp(0.0), "parent_frame_id": "world",
                                 "child_frame_id": f"camera{k}", "translation": _vec(cam.eye),
                                 "rotation": _quat(_matrix_quat(cam.rotation))}))  # fmt: skip
        out.append((f"/camera{k}/calibration", 0.0, {
            "timestamp": _stamp(0.0), "frame_id": f"camera{k}", "width": w, "height": h,
            "distortion_model": "plumb_bob", "D": [0.0] * 5,
            "K": [f, 0.0, w / 2, 0.0, f, h / 2, 0.0, 0.0, 1.0],
            "R": [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
            "P": [f, 0.0, w / 2, 0.0, 0.0, f, h / 2, 0.0, 0.0, 0.0, 1.0, 0.0]}))  # fmt: skip
    pink = _rgba((1.0, 0.16, 0.78, 1.0))
    for fr in scene.camera_frames:
        stamp = _stamp(fr.t)
        out.append((f"/camera{fr.camera}/image", fr.t, {
            "timestamp": stamp, "frame_id": f"camera{fr.camera}",
            "data": base64.b64encode(jpeg(fr.rgb)).decode(), "format": "jpeg"}))  # fmt: skip
        out.append((f"/camera{fr.camera}/markers", fr.t, {"circles": [], "points": [
            {"timestamp": stamp, "type": LINE_LOOP,
             "points": [{"x": float(u), "y": float(v)} for u, v in corners],
             "outline_color": pink, "outline_colors": [], "fill_color": _rgba((0, 0, 0, 0)),
             "thickness": 2.0} for _, corners in fr.markers],
            "texts": [{"timestamp": stamp, "position": {"x": float(c[0, 0]), "y": float(c[0, 1])},
                       "text": name, "font_size": 14.0, "text_color": pink,
                       "background_color": _rgba((0, 0, 0, 0.5))}
                      for name, c in fr.markers]}))  # fmt: skip
    return out


def _transforms(scene: ReplayScene) -> list[tuple[str, float, dict[str, Any] | bytes]]:
    log = scene.log
    fr = scene.link_frames[:, : N_LINKS - 1]  # the last frame is the grasp point, no body
    names = [f"link{j}" for j in range(N_LINKS - 1)] + [*log.blocks, *log.obstacles]
    # (N, F, 3) and (N, F, 4), every frame of every sample, as plain floats at once
    where = np.concatenate([fr[..., :3, 3], log.block_poses[..., :3],
                            log.obstacle_poses[..., :3]], axis=1).tolist()  # fmt: skip
    turn = np.concatenate([_matrix_quat(fr[..., :3, :3]), log.block_poses[..., 3:],
                           log.obstacle_poses[..., 3:]], axis=1).tolist()  # fmt: skip
    out: list[tuple[str, float, dict[str, Any] | bytes]] = []
    for k, t in enumerate(log.times.tolist()):
        stamp = json.dumps(_stamp(t), separators=SEPARATORS)
        for child, (x, y, z), (qx, qy, qz, qw) in zip(names, where[k], turn[k], strict=True):
            # Formatted directly: json.dumps of ~10^4 such dicts is most of a file's cost.
            out.append(("/tf", t, (
                f'{{"timestamp":{stamp},"parent_frame_id":"world","child_frame_id":"{child}",'
                f'"translation":{{"x":{x!r},"y":{y!r},"z":{z!r}}},'
                f'"rotation":{{"x":{qx!r},"y":{qy!r},"z":{qz!r},"w":{qw!r}}}}}'
            ).encode()))
    return out


def _scene(scene: ReplayScene) -> dict[str, Any]:
    log = scene.log
    moving = set(log.blocks) | set(log.obstacles)
    entities = []
    for box in scene.boxes():
        own = box.name in moving and box.kind != "region"
        pose = _IDENTITY if own else {"position": _vec(box.center),
                                      "orientation": _quat((0, 0, 0, 1))}  # fmt: skip
        entities.append({"timestamp": _stamp(0), "frame_id": box.name if own else "world",
                         "id": f"{box.kind} {box.name}", "lifetime": _stamp(0),
                         "frame_locked": own, "metadata": [],
                         "cubes": [{"pose": pose, "size": _vec(2 * box.half),
                                    "color": _rgba(box.color)}]})  # fmt: skip
    for link, spheres in scene.link_spheres.items():
        entities.append({"timestamp": _stamp(0), "frame_id": f"link{link}",
                         "id": f"robot link{link}", "lifetime": _stamp(0),
                         "frame_locked": True, "metadata": [],
                         "spheres": [{"pose": {"position": _vec(s[:3]),
                                               "orientation": _quat((0, 0, 0, 1))},
                                      "size": _vec([2 * s[3]] * 3),
                                      "color": _rgba((0.92, 0.92, 0.94, 1.0))}
                                     for s in spheres]})  # fmt: skip
    return {"deletions": [], "entities": entities}


def _timeline(scene: ReplayScene) -> list[tuple[str, float, dict[str, Any]]]:
    changes: list[tuple[float, str, float, str]] = []  # (t, lane, value, subtask name)
    for lane in PLOTTED_LANES:
        for start, end, label in scene.spans(lane):
            changes += [(start, lane, 1.0, label), (end, lane, 0.0, "-")]
    pauses = scene.pause_totals()
    paused_at = [t for t, _ in pauses]
    infeasible = scene.infeasible_times()
    times = sorted({0.0, *(c[0] for c in changes), *paused_at, *infeasible})
    state = {lane: 0.0 for lane in PLOTTED_LANES}
    name = "-"
    out = []
    by_t: dict[float, list[tuple[str, float, str]]] = {}
    for t, lane, v, label in sorted(changes, key=lambda c: (c[0], c[2])):
        by_t.setdefault(t, []).append((lane, v, label))
    for t in times:
        for lane, v, label in by_t.get(t, []):
            state[lane] = v
            if lane == "subtask":
                name = label
        k = bisect.bisect_right(paused_at, t + 1e-9)
        paused = pauses[k - 1][1] if k else 0.0
        count = bisect.bisect_right(infeasible, t + 1e-9)
        out.append(("/timeline", t, {**state, "subtask_name": name, "pause": paused,
                                     "infeasible": float(count)}))  # fmt: skip
    return out


def _matrix_quat(r: np.ndarray) -> np.ndarray:
    """(..., 4) the quaternions (x, y, z, w) of (..., 3, 3) rotation matrices."""
    m = np.asarray(r, dtype=float)
    d0, d1, d2 = m[..., 0, 0], m[..., 1, 1], m[..., 2, 2]
    w = np.sqrt(np.maximum(0.0, 1.0 + d0 + d1 + d2)) / 2
    x = np.copysign(np.sqrt(np.maximum(0.0, 1.0 + d0 - d1 - d2)) / 2, m[..., 2, 1] - m[..., 1, 2])
    y = np.copysign(np.sqrt(np.maximum(0.0, 1.0 - d0 + d1 - d2)) / 2, m[..., 0, 2] - m[..., 2, 0])
    z = np.copysign(np.sqrt(np.maximum(0.0, 1.0 - d0 - d1 + d2)) / 2, m[..., 1, 0] - m[..., 0, 1])
    return np.stack([x, y, z, w], axis=-1)
