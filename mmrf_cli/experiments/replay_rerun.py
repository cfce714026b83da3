"""A run as a Rerun recording (``.rrd``): open it with ``rerun FILE.rrd`` and scrub the
``sim_time`` timeline.

Entities:
- ``world/table``, ``world/regions/<name>``: static boxes.
- ``world/blocks/<name>``, ``world/obstacles/<name>``: a box each, moved by a transform per
  sample.
- ``world/robot/link<k>``: each link's spheres (the sphere model), moved by its frame.
- ``plans/nominal/<i>``: the grasp-point path of each motion of the current nominal plan P_n,
  from the moment it was planned (a replan clears the old one); ``plans/actual/<i>``: the
  path of each motion an executed subtask followed, as verified, from when it started.
- ``executed/<i>``: the measured grasp-point path of each executed subtask, at its end.
- ``events``: the event log, each entry's level the event's (tamp, logic, motion,
  execution, interference); ``subtasks``: each subtask's name when it starts, "-" at its end.
- ``world/camera<k>`` (camera mode): each sensing camera's pinhole where it stands;
  ``world/camera<k>/image``: its frames (rendered again from the run's states,
  :mod:`mmrf_cli.sim.sensor_frames`), ``.../image/markers``: the markers its detector finds.
- ``timeline/<lane>``: k + 0.8 while the robot is doing that (a subtask, planning, a
  replan, a hold, a retreat, a look), else k, k the lane's row (a Gantt chart as a plot).
- ``planner/busy``: the Subtask Planner's work so far [s] (beside execution too);
  ``planner/pause``: the thinking the robot waited for so far [s]; ``planner/infeasible``:
  the infeasible verdicts so far.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from mmrf_cli.experiments.replay_scene import PLOTTED_LANES, ReplayScene, jpeg
from mmrf_cli.motion.sphere_kernels import N_LINKS

TIMELINE = "sim_time"
#: Colours [0-255] of the planned and executed paths.
NOMINAL_COLOR = (120, 120, 255)
ACTUAL_COLOR = (255, 150, 0)
EXECUTED_COLOR = (20, 160, 60)
ROBOT_COLOR = (235, 235, 240)
#: How long an on/off edge of the timeline's plots takes [s], and how high a lane's "on" is
#: above its row.
EDGE = 1e-3
LANE_HEIGHT = 0.8
#: Where the 3D view looks from and at [m] (the robot's base at the origin, the table ahead).
EYE = (1.15, -0.95, 0.8)
LOOK_AT = (0.45, 0.0, 0.1)
MARKER_COLOR = (255, 40, 200)


def write_rerun(path: Path, scene: ReplayScene, recording_id: str) -> Path:
    """Writes ``scene``'s run to ``path`` (``.rrd``).

    Args:
        path: the file.
        scene: the run's geometry.
        recording_id: names the recording (the scenario, framework and seed).

    Returns:
        ``path``.
    """
    import rerun as rr

    rec = rr.RecordingStream("mmrf", recording_id=recording_id)
    rec.save(str(path), default_blueprint=layout(len(scene.cameras())))
    _scene(rr, rec, scene)
    _robot(rr, rec, scene)
    _plans(rr, rec, scene)
    _timeline(rr, rec, scene)
    _cameras(rr, rec, scene)
    rec.flush()
    rec.disconnect()
    return path


def layout(cameras: int = 0) -> Any:
    """The viewer's layout (a ``rerun.blueprint.Blueprint``): the scene in 3D (and each of
    ``cameras`` cameras' images), beside the event log, the timeline's lanes and the
    planner's plots; paused at the start."""
    import rerun.blueprint as rrb

    eye = rrb.archetypes.EyeControls3D(position=EYE, look_target=LOOK_AT)
    left = [rrb.Spatial3DView(origin="/", contents=["world/**", "plans/**", "executed/**"],
                              name="scene", eye_controls=eye)]  # fmt: skip
    left += [rrb.Spatial2DView(origin=f"world/camera{k}/image", name=f"camera {k}")
             for k in range(cameras)]  # fmt: skip
    right = rrb.Vertical(
        rrb.TextLogView(origin="events", name="events"),
        rrb.TimeSeriesView(origin="timeline", name="what the robot does"),
        rrb.TimeSeriesView(origin="planner", name="planner"),
        row_shares=[2, 1, 1],
    )
    return rrb.Blueprint(
        rrb.Horizontal(right, rrb.Vertical(*left), column_shares=[2, 3]),
        rrb.TimePanel(timeline=TIMELINE, state="collapsed", play_state="paused"),
        collapse_panels=True,
    )


def _entity(kind: str, name: str) -> str:
    group = {"block": "blocks", "obstacle": "obstacles", "region": "regions"}.get(kind)
    return "world/table" if group is None else f"world/{group}/{name}"


def _color(rgba: np.ndarray) -> list[int]:
    return [round(255 * float(c)) for c in rgba]


def _scene(rr, rec, scene: ReplayScene) -> None:
    log = scene.log
    moving = {n: (log.block_poses, i) for i, n in enumerate(log.blocks)}
    moving.update({n: (log.obstacle_poses, i) for i, n in enumerate(log.obstacles)})
    times = rr.TimeColumn(TIMELINE, duration=log.times)
    for box in scene.boxes():
        entity = _entity(box.kind, box.name)
        if box.name in moving and box.kind != "region":
            poses, i = moving[box.name]
            rec.log(entity, rr.Boxes3D(half_sizes=[box.half], colors=[_color(box.color)],
                                       fill_mode="solid"), static=True)  # fmt: skip
            rec.send_columns(
                entity, indexes=[times],
                columns=rr.Transform3D.columns(
                    translation=poses[:, i, :3], quaternion=poses[:, i, 3:]
                ),
            )
        else:
            rec.log(entity, rr.Boxes3D(centers=[box.center], half_sizes=[box.half],
                                       colors=[_color(box.color)]), static=True)  # fmt: skip


def _robot(rr, rec, scene: ReplayScene) -> None:
    fr = scene.link_frames
    times = rr.TimeColumn(TIMELINE, duration=scene.log.times)
    for link in range(N_LINKS - 1):  # the last frame is the grasp point, no body
        entity = f"world/robot/link{link}"
        spheres = scene.link_spheres.get(link)
        if spheres is not None and len(spheres):
            rec.log(entity, rr.Points3D(spheres[:, :3], radii=spheres[:, 3],
                                        colors=[ROBOT_COLOR]), static=True)  # fmt: skip
        rec.send_columns(
            entity, indexes=[times],
            columns=rr.Transform3D.columns(
                translation=fr[:, link, :3, 3], mat3x3=fr[:, link, :3, :3]
            ),
        )


def _plans(rr, rec, scene: ReplayScene) -> None:
    for t, motions in scene.nominal_plans():
        rec.set_time(TIMELINE, duration=t)
        rec.log("plans/nominal", rr.Clear(recursive=True))
        for i, m in enumerate(motions):
            rec.log(f"plans/nominal/{i:02d}", rr.LineStrips3D(
                [scene.grasp_path(m.path)], colors=[NOMINAL_COLOR], labels=[m.subtask],
                show_labels=False))
    for i, m in enumerate(scene.actual_motions()):
        rec.set_time(TIMELINE, duration=m.t)
        rec.log(f"plans/actual/{i:02d}", rr.LineStrips3D(
            [scene.grasp_path(m.path)], colors=[ACTUAL_COLOR], labels=[m.subtask],
            show_labels=False))
    for i, (start, end, label) in enumerate(scene.spans("subtask")):
        points = scene.executed_path(start, end)
        if len(points) >= 2:
            rec.set_time(TIMELINE, duration=end)
            rec.log(f"executed/{i:02d}", rr.LineStrips3D(
                [points], colors=[EXECUTED_COLOR], labels=[label], show_labels=False))


def _timeline(rr, rec, scene: ReplayScene) -> None:
    for e in scene.record["events"]:
        rec.set_time(TIMELINE, duration=e["t"])
        rec.log("events", rr.TextLog(e["detail"], level=e["level"]))
    for start, end, label in scene.spans("subtask"):
        rec.set_time(TIMELINE, duration=start)
        rec.log("subtasks", rr.TextLog(label, level="subtask"))
        rec.set_time(TIMELINE, duration=end)
        rec.log("subtasks", rr.TextLog("-", level="subtask"))
    for row, lane in enumerate(PLOTTED_LANES):
        # Exact steps: no averaging of the points a pixel holds, and each edge drawn upright;
        # each lane on its own row, as in a Gantt chart.
        rec.log(f"timeline/{lane}", rr.SeriesLines(names=[lane], aggregation_policy="off"),
                static=True)  # fmt: skip
        off, on = float(row), row + LANE_HEIGHT
        rec.set_time(TIMELINE, duration=0.0)
        rec.log(f"timeline/{lane}", rr.Scalars(off))
        for start, end, _ in scene.spans(lane):
            for t, before, after in ((start, off, on), (end, on, off)):
                rec.set_time(TIMELINE, duration=max(0.0, t - EDGE))
                rec.log(f"timeline/{lane}", rr.Scalars(before))
                rec.set_time(TIMELINE, duration=t)
                rec.log(f"timeline/{lane}", rr.Scalars(after))
    if len(scene.log.busy):
        times = rr.TimeColumn(TIMELINE, duration=scene.log.times)
        rec.send_columns("planner/busy", indexes=[times],
                         columns=rr.Scalars.columns(scalars=scene.log.busy))  # fmt: skip
    verdicts = [(t, float(k)) for k, t in enumerate(scene.infeasible_times(), start=1)]
    for entity, values in (("planner/pause", scene.pause_totals()),
                           ("planner/infeasible", verdicts)):  # fmt: skip
        for t, value in [(0.0, 0.0), *values]:
            rec.set_time(TIMELINE, duration=t)
            rec.log(entity, rr.Scalars(value))


def _cameras(rr, rec, scene: ReplayScene) -> None:
    for k, cam in enumerate(scene.cameras()):
        entity = f"world/camera{k}"
        rec.log(entity, rr.Transform3D(translation=cam.eye, mat3x3=cam.rotation), static=True)
        rec.log(entity, rr.Pinhole(focal_length=cam.focal, width=cam.width, height=cam.height,
                                   camera_xyz=rr.ViewCoordinates.RDF), static=True)  # fmt: skip
    for frame in scene.camera_frames:
        entity = f"world/camera{frame.camera}/image"
        rec.set_time(TIMELINE, duration=frame.t)
        rec.log(entity, rr.EncodedImage(contents=jpeg(frame.rgb), media_type="image/jpeg"))
        if frame.markers:
            rec.log(f"{entity}/markers", rr.LineStrips2D(
                [np.vstack([c, c[:1]]) for _, c in frame.markers],
                labels=[name for name, _ in frame.markers], colors=[MARKER_COLOR]))
        else:
            rec.log(f"{entity}/markers", rr.Clear(recursive=False))
