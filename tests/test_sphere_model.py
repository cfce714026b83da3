"""The sphere model: it covers every collision hull, its frames are pybullet's, and whatever
it calls free is free in pybullet (random scenes, random configurations, held blocks)."""

from __future__ import annotations

import numpy as np
import pytest

from mmrf_cli.core.panda import Q_LOWER, Q_UPPER
from mmrf_cli.core.primitives import Kind, primitive, rpy_quat
from mmrf_cli.core.subtask import Grasp
from mmrf_cli.motion.sphere_filter import sphere_filter
from mmrf_cli.motion.sphere_kernels import frames
from mmrf_cli.motion.sphere_model import (
    MODEL_LINK,
    SphereScene,
    block_spheres,
    panda_model,
)
from mmrf_cli.sim.primitive_world import PrimitiveWorld
from mmrf_cli.sim.sphere_fit import LINK_NAMES, sample_hull
from tests.conftest import random_solids

HOME = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])


def _inside(points: np.ndarray, spheres: np.ndarray) -> np.ndarray:
    d = np.linalg.norm(points[:, None, :] - spheres[None, :, :3], axis=2)
    return np.any(d <= spheres[None, :, 3], axis=1)


@pytest.mark.parametrize("link", sorted(LINK_NAMES))
def test_every_sampled_point_of_a_link_hull_lies_in_one_of_its_spheres(link: int) -> None:
    # Samples drawn afresh (another seed than the fit's): the cover is not fitted to them.
    points = sample_hull(link, 20_000, np.random.default_rng([99, link + 1]))
    spheres = panda_model().link_spheres[MODEL_LINK[link]]
    assert _inside(points, spheres).all()


@pytest.mark.parametrize("half", [0.02, 0.025, 0.03])
def test_the_held_block_is_covered(half: float) -> None:
    rng = np.random.default_rng(1)
    orn = rpy_quat(0.3, -0.2, 1.1)
    spheres = block_spheres(half, (0.0, 0.01, 0.02), orn)
    local = rng.uniform(-half, half, (5000, 3))
    # Faces and corners too, where a cover is thinnest.
    local[:1000, 0] = np.sign(local[:1000, 0]) * half
    local[1000:1008] = np.array(np.meshgrid(*[[-half, half]] * 3)).reshape(3, -1).T
    rot = primitive("b", Kind.BOX, (half,) * 3, (0, 0.01, 0.02), orn).rotation()
    assert _inside(local @ rot.T + np.array([0.0, 0.01, 0.02]), spheres).all()


def test_the_model_frames_are_pybullets() -> None:
    from mmrf_cli.core.primitives import quat_matrix
    from mmrf_cli.sim.client import bullet

    with PrimitiveWorld(()) as world:
        p, cid, robot = bullet(), world.client, world.robot
        rng = np.random.default_rng(2)
        chain = panda_model().chain(np.eye(4))
        for _ in range(30):
            q, d = rng.uniform(Q_LOWER, Q_UPPER), float(rng.uniform(0, 0.04))
            p.resetJointStatesMultiDof(
                robot, [0, 1, 2, 3, 4, 5, 6, 9, 10], [[v] for v in q] + [[d], [d]],
                physicsClientId=cid,
            )
            fr = frames(q, chain, d)
            for link, model_link in [*MODEL_LINK.items(), (11, 11)]:
                if link < 0:
                    continue
                state = p.getLinkState(robot, link, computeForwardKinematics=1,
                                       physicsClientId=cid)
                assert np.allclose(state[4], fr[model_link][:3, 3], atol=1e-6)
                assert np.allclose(quat_matrix(state[5]), fr[model_link][:3, :3], atol=1e-6)


@pytest.mark.parametrize("seed", range(6))
def test_a_configuration_the_model_calls_free_is_free_in_pybullet(seed: int) -> None:
    rng = np.random.default_rng(seed)
    with PrimitiveWorld(random_solids(rng, 8)) as world:
        fast = sphere_filter(world, None, ())
        assert fast is not None
        qs = np.vstack([
            rng.uniform(Q_LOWER, Q_UPPER, (300, 7)),
            np.clip(HOME + rng.normal(0, 0.6, (300, 7)), Q_LOWER, Q_UPPER),
        ])
        free = fast.free(qs)
        exact = np.array([world.check(q) for q in qs])
        assert not np.any(free & ~exact), np.flatnonzero(free & ~exact)
        # The model is not so fat that it calls everything colliding.
        assert free.sum() > 0.3 * exact.sum()


def test_self_collisions_are_never_cleared() -> None:
    rng = np.random.default_rng(7)
    scene = SphereScene([])
    with PrimitiveWorld(()) as world:
        qs = rng.uniform(Q_LOWER, Q_UPPER, (3000, 7))
        free = scene.free(qs)
        exact = np.array([world.check(q) for q in qs])
    assert (~exact).sum() > 50  # the sample does hold self-collisions
    assert not np.any(free & ~exact)


def test_batched_and_single_checks_agree() -> None:
    rng = np.random.default_rng(3)
    scene = SphereScene([(s, 0) for s in random_solids(rng, 6)])
    qs = rng.uniform(Q_LOWER, Q_UPPER, (200, 7))
    batch = scene.free(qs)
    assert batch.tolist() == [bool(scene.free(q)[0]) for q in qs]
    first = scene.free(qs, stop_at_first=True)
    k = int(np.argmin(batch)) if not batch.all() else len(batch)
    assert first[:k].all() and not first[k:].any()


def test_the_planning_world_holding_a_block_is_cleared_only_where_pybullet_agrees() -> None:
    from mmrf_cli.scenario.loader import load_scenario
    from mmrf_cli.sim.planning_world import PlanningWorld
    from tests.conftest import SCENARIOS

    rng = np.random.default_rng(4)
    scenario = load_scenario(SCENARIOS / "stack_wall_none.yaml")
    with PlanningWorld(scenario) as world:
        block = scenario.blocks[0].name
        held = Grasp(block, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))
        for grasp in (None, held):
            fast = sphere_filter(world, grasp, ())
            qs = np.clip(HOME + rng.normal(0, 0.7, (300, 7)), Q_LOWER, Q_UPPER)
            free = fast.free(qs)
            exact = np.array([world.check(q, grasp) for q in qs])
            assert not np.any(free & ~exact)
            assert free.any()


@pytest.mark.parametrize("seed", range(3))
def test_the_compiled_kernels_decide_as_the_plain_numpy_check(seed: int) -> None:
    from mmrf_cli.motion.sphere_reference import reference_free

    rng = np.random.default_rng(10 + seed)
    scene = SphereScene([(s, 0) for s in random_solids(rng, 6)])
    qs = rng.uniform(Q_LOWER, Q_UPPER, (400, 7))
    assert scene.free(qs).tolist() == reference_free(scene, qs).tolist()
    held = (0.025, (0.0, 0.0, 0.01), (0.0, 0.0, 0.3826834, 0.9238795))
    assert (scene.free(qs, finger=0.025, held=held).tolist()
            == reference_free(scene, qs, 0.025, held).tolist())


@pytest.mark.parametrize("held", [False, True])
def test_links_spared_the_obstacles_they_cannot_reach_decide_as_before(held: bool) -> None:
    rng = np.random.default_rng(21)
    solids = random_solids(rng, 10)
    # A shelf across the room: only the links far along the chain can reach it.
    solids.append(primitive("far", Kind.BOX, (0.05, 0.3, 0.3), (1.05, 0.0, 0.4)))
    scene = SphereScene([(s, 0) for s in solids])
    grasp = (0.025, (0.0, 0.0, 0.01), (0.0, 0.0, 0.0, 1.0)) if held else None
    culled = scene.kernel_scene(0.04, grasp)[7]
    spared = culled[:, 1].astype(int) & ~scene.obstacles[:, 1].astype(int)
    assert spared[-1] & 0b110 == 0b110 and not spared[-1] & (1 << 8)  # links 1-2; not the hand
    qs = np.vstack([rng.uniform(Q_LOWER, Q_UPPER, (300, 7)),
                    np.clip(HOME + rng.normal(0, 0.6, (300, 7)), Q_LOWER, Q_UPPER)])
    with_culling = scene.free(qs, held=grasp)
    for key in scene._culled:  # the masks as given
        scene._culled[key] = scene.obstacles
    assert scene.kernel_scene(0.04, grasp)[7] is scene.obstacles
    assert scene.free(qs, held=grasp).tolist() == with_culling.tolist()
    assert 0 < with_culling.sum() < len(qs)


@pytest.mark.parametrize("held", [False, True])
def test_the_groups_split_each_link_and_hold_their_spheres(held: bool) -> None:
    """The kernels skip a group's spheres when its sphere meets nothing: each group must hold
    its spheres, and a link's groups must take all of that link's spheres, once each."""
    spheres, starts, _, groups, gstarts = panda_model().packed(
        block_spheres(0.025, (0.0, 0.0, 0.01), (0.0, 0.0, 0.0, 1.0)) if held else None)
    for link in range(len(starts) - 1):
        own = groups[gstarts[link]:gstarts[link + 1]]
        spans = own[:, 4:].astype(int)
        assert spans.ravel().tolist() == sorted(spans.ravel().tolist())
        assert (spans[0, 0] if len(own) else starts[link]) == starts[link]
        assert (spans[-1, 1] if len(own) else starts[link]) == starts[link + 1]
        assert np.all(spans[1:, 0] == spans[:-1, 1])
        for g, (first, end) in zip(own, spans, strict=True):
            s = spheres[first:end]
            assert np.all(np.linalg.norm(s[:, :3] - g[:3], axis=1) + s[:, 3] <= g[3] + 1e-12)
