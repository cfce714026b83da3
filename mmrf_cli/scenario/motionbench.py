"""MotionBenchMaker problems: MoveIt YAML scenes and requests, read into primitives.

A problem is two files with the same number, ``sceneNNNN.yaml`` (``world.collision_objects``:
each object's ``primitives`` and ``primitive_poses``, in the robot base frame) and
``requestNNNN.yaml`` (``start_state.joint_state`` and ``goal_constraints[0]
.joint_constraints``). MoveIt's primitives: a box's ``dimensions`` are its full lengths
[x, y, z]; a cylinder's are [length, radius], its axis along its own z; a sphere's [radius].
Orientations are quaternions (x, y, z, w). A folder of scenes holds one sub-folder per scene,
each with its problems (the layout of MotionBenchMaker's ``problems.tar.bz2`` unpacked).

A malformed file is an :class:`~mmrf_cli.errors.InputError` naming the file, the line where
it is known, and what was expected.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import NamedTuple

import numpy as np
import yaml

from mmrf_cli.core.primitives import Kind, Primitive, primitive
from mmrf_cli.errors import Finding, InputError, MmrfError

ARM_JOINTS = tuple(f"panda_joint{i}" for i in range(1, 8))
_NUMBER = re.compile(r"(?:scene|request)(\d+)\.yaml$")


class MotionProblem(NamedTuple):
    """One motion problem.

    Attributes:
        scene: the scene's name (its folder).
        number: the problem's number in its scene.
        obstacles: the solids, at their poses in the robot base frame.
        start, goal: (7,) joint angles [rad].
    """

    scene: str
    number: int
    obstacles: tuple[Primitive, ...]
    start: np.ndarray
    goal: np.ndarray

    @property
    def name(self) -> str:
        """``scene/NNNN``."""
        return f"{self.scene}/{self.number:04d}"


def _fail(path: Path, message: str, line: int = 0) -> InputError:
    return InputError([Finding(path, line, "", message, code="motionbench")])


def _load(path: Path) -> dict:
    try:
        doc = yaml.safe_load(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise _fail(path, f"cannot read it: {exc.strerror}") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        raise _fail(path, f"not YAML: {getattr(exc, 'problem', exc)}",
                    mark.line + 1 if mark else 0) from None
    if not isinstance(doc, dict):
        raise _fail(path, "expected a mapping at the top (a MoveIt scene or request)")
    return doc


def _solid(path: Path, obj: dict, k: int) -> Primitive:
    name = str(obj.get("id", f"object {k}"))
    try:
        (prim,) = obj["primitives"]
        (pose,) = obj["primitive_poses"]
        kind, dims = prim["type"], [float(v) for v in prim["dimensions"]]
        position, orientation = pose["position"], pose["orientation"]
    except (KeyError, TypeError, ValueError):
        raise _fail(
            path,
            f"collision object {name!r}: expected one of 'primitives' (type, dimensions) "
            "and one of 'primitive_poses' (position, orientation)",
        ) from None
    if kind == "box":
        half = [d / 2 for d in dims]
    elif kind == "cylinder" and len(dims) == 2:
        half = [dims[1], dims[0] / 2]  # MoveIt gives [length, radius]
    elif kind == "sphere":
        half = dims
    else:
        raise _fail(path, f"collision object {name!r}: primitive type {kind!r} with "
                          f"{len(dims)} dimensions; expected box [x, y, z], cylinder "
                          "[length, radius] or sphere [radius]")
    try:
        return primitive(name, Kind(kind), half, position, orientation)
    except MmrfError as exc:
        raise _fail(path, f"collision object {name!r}: {exc}") from None


def read_scene(path: Path) -> tuple[Primitive, ...]:
    """The collision objects of a MoveIt scene file."""
    doc = _load(path)
    objects = (doc.get("world") or {}).get("collision_objects")
    if not isinstance(objects, list):
        raise _fail(path, "no 'world.collision_objects' list: not a MoveIt planning scene")
    return tuple(_solid(path, obj, k) for k, obj in enumerate(objects))


def read_request(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """(start, goal): (7,) joint angles [rad] of a MoveIt motion plan request file."""
    doc = _load(path)
    try:
        js = doc["start_state"]["joint_state"]
        start_of = dict(zip(js["name"], js["position"], strict=True))
        goal_of = {c["joint_name"]: c["position"]
                   for c in doc["goal_constraints"][0]["joint_constraints"]}
        start = np.array([float(start_of[j]) for j in ARM_JOINTS])
        goal = np.array([float(goal_of[j]) for j in ARM_JOINTS])
    except (KeyError, TypeError, IndexError, ValueError):
        raise _fail(path, "expected 'start_state.joint_state' (name, position) and "
                          "'goal_constraints[0].joint_constraints' for panda_joint1..7") from None
    return start, goal


def read_problem(scene: Path, request: Path, scene_name: str = "") -> MotionProblem:
    """One problem from its two files."""
    m = _NUMBER.search(request.name)
    start, goal = read_request(request)
    return MotionProblem(scene_name or scene.parent.name, int(m.group(1)) if m else 0,
                         read_scene(scene), start, goal)


def read_folder(folder: Path) -> list[MotionProblem]:
    """Every problem of one scene's folder, by number (a request without its scene raises)."""
    out = []
    for request in sorted(folder.glob("request*.yaml")):
        scene = folder / request.name.replace("request", "scene")
        if not scene.exists():
            raise _fail(request, f"no {scene.name} beside it")
        out.append(read_problem(scene, request, folder.name))
    return out


def read_dataset(root: Path) -> dict[str, list[MotionProblem]]:
    """Scene name -> its problems, for every sub-folder of ``root`` that holds requests."""
    if not root.is_dir():
        raise MmrfError(f"{root}: not a folder (expected one sub-folder per scene)")
    scenes = {d.name: read_folder(d) for d in sorted(root.iterdir())
              if d.is_dir() and any(d.glob("request*.yaml"))}
    if not scenes:
        raise MmrfError(f"{root}: no scene folder with requestNNNN.yaml files in it")
    return scenes
