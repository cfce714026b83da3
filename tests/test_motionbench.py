"""The MotionBenchMaker reader, and its problems solved by the motion planner, each path
re-checked by pybullet at 0.005 rad (``tests/data/mbm``: problems of four scenes, and one
written here with a sphere and a lying cylinder)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from mmrf_cli.core.primitives import Kind
from mmrf_cli.errors import InputError, MmrfError
from mmrf_cli.motion.motion_planner import MotionPlanner
from mmrf_cli.motion.path_sampling import interpolate
from mmrf_cli.scenario.motionbench import read_dataset, read_folder, read_problem, read_scene
from mmrf_cli.sim.primitive_world import PrimitiveWorld

MBM = Path(__file__).parent / "data" / "mbm"
MBM_DEV = Path(__file__).parent / "data" / "mbm-dev"


def test_the_dataset_reads_every_scene_folder_and_problem() -> None:
    data = read_dataset(MBM)
    assert set(data) == {"box_panda", "table_pick_panda", "bookshelf_thin_panda",
                         "primitives_panda"}
    assert [p.number for p in data["box_panda"]] == [1, 2]
    p = data["box_panda"][0]
    assert p.name == "box_panda/0001"
    assert p.start.shape == p.goal.shape == (7,)
    assert p.goal[1] == pytest.approx(1.7628)


def test_primitives_keep_their_kind_size_and_full_orientation() -> None:
    box = {o.name: o for o in read_scene(MBM / "box_panda" / "scene0001.yaml")}
    cap = box["side_cap"]  # a 0.7 x 0.7 x 0.04 lid, tilted
    assert cap.kind is Kind.BOX and cap.dims == pytest.approx((0.35, 0.35, 0.02))
    assert abs(cap.orientation[1]) > 0.3  # turned about y: not a yaw
    can = box["Can1"]  # MoveIt's cylinder is [length, radius]
    assert can.kind is Kind.CYLINDER and can.dims == pytest.approx((0.03, 0.07))
    prims = {o.name: o for o in read_scene(MBM / "primitives_panda" / "scene0001.yaml")}
    assert prims["ball"].kind is Kind.SPHERE and prims["ball"].dims == (0.08,)
    bar = prims["bar"]  # lying along y: its own z turned onto the world's -y
    assert bar.rotation()[:, 2] == pytest.approx([0.0, -1.0, 0.0], abs=1e-9)


def test_a_lying_cylinder_and_a_sphere_are_where_pybullet_puts_them() -> None:
    (problem,) = read_folder(MBM / "primitives_panda")
    with PrimitiveWorld(problem.obstacles) as world:
        assert world.check(problem.start) and world.check(problem.goal)
        line = interpolate(np.vstack([problem.start, problem.goal]), 0.02)
        hit = {c[0] for q in line for c in world.collisions(q)}
    assert hit & {"ball", "bar"}  # the straight line meets them


# Two configurations 0.005 rad apart along a path through the cage (problem 0019): the
# finger passes 0.05 mm from a bar at the second.
GRAZE = ([-0.5186346439569163, 0.394193836754243, 0.47869178562126324, -1.8990639606396114,
          2.764633498436684, 2.429047589052494, -2.238114228967583],
         [-0.5187389551527841, 0.39505723436428347, 0.4789618258203372, -1.8988157797587488,
          2.769571286055162, 2.4302614952331707, -2.24259008483055])


def test_a_check_does_not_depend_on_the_configuration_checked_before() -> None:
    (problem,) = [p for p in read_folder(MBM_DEV / "cage_panda") if p.number == 19]
    before, graze = GRAZE
    with PrimitiveWorld(problem.obstacles) as world:
        alone = world.check(graze)
    with PrimitiveWorld(problem.obstacles) as world:
        assert world.check(before)
        after = world.check(graze)  # a contact point kept from `before` said 0.05 mm deep
    assert alone and after


@pytest.mark.parametrize("scene", ["box_panda", "table_pick_panda", "bookshelf_thin_panda",
                                   "primitives_panda"])
def test_problems_are_solved_and_every_path_is_free_when_checked_exactly(scene: str) -> None:
    for problem in read_folder(MBM / scene):
        with PrimitiveWorld(problem.obstacles) as world:
            assert world.check(problem.start) and world.check(problem.goal)
            solved = 0
            for seed in range(3):
                res = MotionPlanner(world, seed=seed).plan(problem.start, problem.goal,
                                                           budget=2.0)
                if res:
                    solved += 1
                    assert np.allclose(res.path[0], problem.start)
                    assert np.allclose(res.path[-1], problem.goal)
                    assert all(world.check(q) for q in interpolate(res.path, 0.005))
            assert solved >= 2, problem.name


def _reached_in_every_seed(name: str) -> None:
    """MotionBenchMaker problem ``name`` (scene/number) solved in 1 s in seeds 0-4, from its
    start to its goal, and free when checked exactly every 0.005 rad."""
    scene, number = name.split("/")
    (problem,) = [p for p in read_folder(MBM_DEV / scene) if p.number == int(number)]
    with PrimitiveWorld(problem.obstacles) as world:
        for seed in range(5):
            res = MotionPlanner(world, seed=seed).plan(problem.start, problem.goal,
                                                       budget=1.0)
            assert res, (seed, res.detail)
            assert np.allclose(res.path[0], problem.start)
            assert np.allclose(res.path[-1], problem.goal)
            assert all(world.check(q) for q in interpolate(res.path, 0.005))


@pytest.mark.parametrize("name", ["table_under_pick_panda/0013", "table_pick_panda/0027"])
def test_a_goal_in_a_pocket_of_the_model_is_left_and_reached(name: str) -> None:
    """A grasp whose every step of the search meets the model's padding (not one in 400
    random steps of 0.05-1 rad is free from the first of these): the goal's tree is rooted
    again out of the pocket (the hand's retreat, then the longest straight step out that the
    exact check passes), in every seed."""
    _reached_in_every_seed(name)


@pytest.mark.parametrize("name", ["bookshelf_tall_panda/0002", "bookshelf_small_panda/0005"])
def test_a_grasp_deep_in_a_shelf_is_left_by_drawing_the_hand_back(name: str) -> None:
    """The fingers around a can in a shelf, a wrist joint near its limit: random steps out
    are rarely free (at 0.1 rad, 15 in 100 in the exact check, 1 in 400 in the model), and
    the goal's tree did not grow in 5 of 6 seeds. The hand's straight retreat is free."""
    _reached_in_every_seed(name)


def test_the_exact_only_planner_gives_the_same_kind_of_answer() -> None:
    (problem,) = read_folder(MBM / "primitives_panda")
    with PrimitiveWorld(problem.obstacles) as world:
        res = MotionPlanner(world, spheres=False).plan(problem.start, problem.goal, budget=3.0)
        assert res and res.exact_checks == res.checks
        fast = MotionPlanner(world).plan(problem.start, problem.goal, budget=3.0)
        assert fast and fast.exact_checks < fast.checks


def test_a_malformed_file_names_itself_and_what_was_expected(tmp_path: Path) -> None:
    scene = tmp_path / "scene0001.yaml"
    scene.write_text("world:\n  collision_objects:\n    - id: x\n      primitives:\n"
                     "        - {type: cone, dimensions: [1]}\n      primitive_poses:\n"
                     "        - {position: [0, 0, 0], orientation: [0, 0, 0, 1]}\n")
    with pytest.raises(InputError) as err:
        read_scene(scene)
    assert str(scene) in str(err.value) and "cone" in str(err.value)
    assert "sphere [radius]" in str(err.value)
    request = tmp_path / "request0001.yaml"
    request.write_text("start_state: {}\n")
    with pytest.raises(InputError, match="goal_constraints"):
        read_problem(scene, request)
    request.write_text("start_state: [1, 2\n")
    with pytest.raises(InputError, match=r"request0001.yaml:\d"):
        read_problem(scene, request)


def test_a_folder_without_problems_says_so(tmp_path: Path) -> None:
    with pytest.raises(MmrfError, match="no scene folder"):
        read_dataset(tmp_path)
    with pytest.raises(MmrfError, match="not a folder"):
        read_dataset(tmp_path / "missing")
