"""The physics world: the scenario's scene in a headless pybullet client at 240 Hz.

Blocks are real rigid bodies with their mass and friction; the Panda is torque-capable
(inertia from the URDF) and position-controlled here; grasps hold by friction alone. The world
keeps the simulated clock, measures the numeric state, and can be snapshotted and restored
exactly (see :meth:`World.snapshot`). Interference actions are applied with :meth:`World.apply`;
the obstacles move and their contacts with the robot are counted by
:class:`~mmrf_cli.sim.obstacle_driver.ObstacleDriver`.
"""

from __future__ import annotations

import itertools
import math
import os
from collections.abc import Sequence

import numpy as np

from mmrf_cli.core.geometry import Pose
from mmrf_cli.core.panda import (
    FINGER_MAX_FORCE,
    FINGER_OPEN,
    GRASP_LINK,
    HOME_Q,
    MOVABLE_JOINTS,
)
from mmrf_cli.core.snapshot import Hand, MotorCommand, Vec3
from mmrf_cli.core.state import NumericState
from mmrf_cli.errors import MmrfError
from mmrf_cli.scenario import Action, ActionKind, Scenario
from mmrf_cli.scenario.sensing import SensingMode
from mmrf_cli.sim.client import ClientOwner, bullet
from mmrf_cli.sim.interference import apply_interference
from mmrf_cli.sim.markers import marker_ids, texture_file
from mmrf_cli.sim.obstacle_driver import ObstacleDriver
from mmrf_cli.sim.robot_commands import RobotCommands
from mmrf_cli.sim.scene import SceneBodies, add_box, build_scene, parking_spot, start_poses
from mmrf_cli.sim.sensed_poses import SensedPoses
from mmrf_cli.sim.world_snapshot import Snapshots

TIME_STEP = 1.0 / 240.0  # [s]
#: Constraint solver iterations per step. With pybullet's default of 50, a tower of 12 5 cm
#: blocks standing untouched topples within 10 s; with 100 it stands (3 mm in 20 s), and small
#: scenes cost the same, as the solver stops at its residual threshold first.
SOLVER_ITERATIONS = 100
_SERIALS = itertools.count(1)
GRAVITY = -9.81  # [m/s^2]
#: Thickness of the "hand" box that blocks a grasp [m].
HAND_THICKNESS = 0.03


class World(ClientOwner, RobotCommands, Snapshots):
    """The physics world of one scenario trial.

    Args:
        scenario: what to build.
        seed: seed of the layout jitter and of the sensor noise.
        time_step: physics step [s].
        gui: in a pybullet window (needs a display), the robot with its visual meshes.

    Example:
        >>> with World(scenario, seed=3) as world:
        ...     world.step(240)
        ...     state = world.numeric_state()
    """

    def __init__(
        self,
        scenario: Scenario,
        seed: int = 0,
        *,
        time_step: float = TIME_STEP,
        gui: bool = False,
    ) -> None:
        self._p = bullet()
        self.scenario = scenario
        self.seed = seed
        self.time_step = time_step
        layout_seq, noise_seq, camera_seq = np.random.SeedSequence(seed).spawn(3)
        self._noise = np.random.default_rng(noise_seq)
        self.start_poses: dict[str, Pose] = start_poses(scenario, np.random.default_rng(layout_seq))
        super().__init__(gui=gui)
        p, cid = self._p, self.client
        p.setGravity(0, 0, GRAVITY, physicsClientId=cid)
        p.setPhysicsEngineParameter(
            fixedTimeStep=time_step,
            numSolverIterations=SOLVER_ITERATIONS,
            deterministicOverlappingPairs=1,
            physicsClientId=cid,
        )
        camera = scenario.sensing.mode is SensingMode.CAMERA
        textures = {n: texture_file(i) for n, i in marker_ids(scenario).items()} if camera else None
        self.bodies: SceneBodies = build_scene(
            cid, scenario, self.start_poses, planning=False, visuals=gui, markers=textures
        )
        #: The camera's view of the blocks (``sensing.mode: camera``), else None.
        self.camera = (
            SensedPoses(cid, scenario, np.random.default_rng(camera_seq)) if camera else None
        )
        size = max((b.size for b in scenario.blocks), default=0.05)
        self.hand_half_extents: Vec3 = (size / 2 + 0.03, size / 2 + 0.03, HAND_THICKNESS / 2)
        self._hands = [add_box(cid, self.hand_half_extents) for _ in scenario.blocks or (0,)]
        self._hands_present: dict[int, Hand] = {}
        self._driver = ObstacleDriver(cid, scenario, self.bodies.obstacles, self.bodies.robot)
        self._next_expiry = math.inf
        self._steps = 0
        self._motors = MotorCommand(tuple(HOME_Q), (0.0,) * 7, FINGER_OPEN, FINGER_MAX_FORCE)
        self._send_motors()
        self._origin = (os.getpid(), next(_SERIALS))

    # ----- clock ----------------------------------------------------------------------------
    @property
    def time(self) -> float:
        """Simulated time since the world was built [s]."""
        return self._steps * self.time_step

    @property
    def steps(self) -> int:
        """Physics steps taken since the world was built."""
        return self._steps

    def step(self, n: int = 1) -> None:
        """Advances physics by ``n`` steps; hands whose time is up withdraw.

        Args:
            n: number of steps (>= 0).
        """
        if n < 0:
            raise MmrfError(f"cannot step a negative number of times ({n})")
        step, cid, drive = self._p.stepSimulation, self.client, self._driver
        watch = bool(drive.bodies)
        for _ in range(n):
            if drive.moving:
                drive.advance((self._steps + 1) * self.time_step)
            step(physicsClientId=cid)
            self._steps += 1
            if watch:
                drive.touch(self.time)
            if self.time >= self._next_expiry:
                self._expire_hands()
            if self.camera is not None and self.camera.due(self.time):
                self._capture()

    def run(self, duration: float) -> None:
        """Advances physics by ``duration`` [s], rounded to whole steps."""
        self.step(round(duration / self.time_step))

    # ----- measuring ------------------------------------------------------------------------
    def _capture(self) -> None:
        """The camera's frame now (``sensing.mode: camera``)."""
        assert self.camera is not None
        poses = [self.block_pose(n) for n in self.block_names()]
        joints, _ = self.joint_state()
        self.camera.capture(self.time, poses, self.grasp_pose()[0], float(joints[7:].sum()))

    def block_names(self) -> tuple[str, ...]:
        """Block names, in scenario order."""
        return tuple(self.bodies.blocks)

    def block_id(self, name: str) -> int:
        """Body id of block ``name``; raises UnknownNameError otherwise."""
        try:
            return self.bodies.blocks[name]
        except KeyError:
            self.scenario.block(name)  # raises UnknownNameError with the choices
            raise

    def block_pose(self, name: str) -> Pose:
        """True ((x, y, z) [m], quaternion) of block ``name``."""
        pos, orn = self._p.getBasePositionAndOrientation(
            self.block_id(name), physicsClientId=self.client
        )
        return tuple(pos), tuple(orn)  # type: ignore[return-value]

    def block_aabb(self, name: str) -> tuple[Vec3, Vec3]:
        """Axis-aligned bounds ((x, y, z) low, (x, y, z) high) of block ``name`` [m]."""
        lo, hi = self._p.getAABB(self.block_id(name), physicsClientId=self.client)
        return tuple(lo), tuple(hi)  # type: ignore[return-value]

    def obstacle_pose(self, name: str) -> Pose:
        """True ((x, y, z) [m], quaternion) of obstacle ``name``."""
        if name not in self.bodies.obstacles:
            self.scenario.obstacle(name)  # raises UnknownNameError with the choices
        pos, orn = self._p.getBasePositionAndOrientation(
            self.bodies.obstacles[name], physicsClientId=self.client
        )
        return tuple(pos), tuple(orn)  # type: ignore[return-value]

    def measure_obstacles(self, *, noise: bool = True) -> tuple[np.ndarray, np.ndarray]:
        """(M, 3) measured centres [m] and (M, 4) quaternions of the obstacles, in scenario
        order; with ``noise``, the scenario's sensor noise on the centres (as blocks have it)."""
        poses = [self.obstacle_pose(n) for n in self.bodies.obstacles]
        positions = np.array([pp for pp, _ in poses], dtype=float).reshape(-1, 3)
        std = self.scenario.sensing.position_noise
        if noise and std > 0 and poses:
            positions = positions + self._noise.normal(0.0, std, positions.shape)
        return positions, np.array([o for _, o in poses], dtype=float).reshape(-1, 4)

    @property
    def obstacle_contacts(self) -> tuple[tuple[float, str, int], ...]:
        """Every robot-obstacle contact begun so far: (time [s], obstacle, robot link)."""
        return tuple(self._driver.contact_log)

    def joint_state(self) -> tuple[np.ndarray, np.ndarray]:
        """(9,) positions and (9,) velocities of the movable joints (7 arm, 2 fingers)."""
        states = self._p.getJointStates(
            self.bodies.robot, MOVABLE_JOINTS, physicsClientId=self.client
        )
        return np.array([s[0] for s in states]), np.array([s[1] for s in states])

    @property
    def q(self) -> np.ndarray:
        """(7,) arm joint angles [rad]."""
        return self.joint_state()[0][:7]

    @property
    def gripper_width(self) -> float:
        """Distance between the fingers: the sum of the two finger joints [m]."""
        return float(self.joint_state()[0][7:].sum())

    def grasp_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """(3,) position [m] and (4,) quaternion of the grasp target (link 11)."""
        s = self._p.getLinkState(
            self.bodies.robot, GRASP_LINK, computeForwardKinematics=1, physicsClientId=self.client
        )
        return np.array(s[4]), np.array(s[5])

    def numeric_state(self, *, noise: bool = True) -> NumericState:
        """Measures the numeric state.

        Args:
            noise: measure as the scenario's sensing says: Gaussian noise (std
                ``scenario.sensing.position_noise`` [m]) on the block and obstacle positions,
                or, with ``sensing.mode: camera``, the blocks' poses as the camera last saw
                them (:mod:`mmrf_cli.sim.sensed_poses`); joint readings are exact. False:
                the ground truth.

        Returns:
            The state at the present simulated time.
        """
        names = self.block_names()
        poses = [self.block_pose(n) for n in names]
        positions = np.array([pp for pp, _ in poses], dtype=float).reshape(-1, 3)
        orientations = np.array([o for _, o in poses], dtype=float).reshape(-1, 4)
        std = self.scenario.sensing.position_noise
        joints, _ = self.joint_state()
        gpos, gorn = self.grasp_pose()
        if noise and self.camera is not None:
            if self.camera.frames == 0:
                self._capture()
            width = float(joints[7:].sum())
            positions, orientations = self.camera.poses(self.time, gpos, width)
        elif noise and std > 0:
            positions = positions + self._noise.normal(0.0, std, positions.shape)
        o_positions, o_orientations = self.measure_obstacles(noise=noise)
        regions = self.scenario.regions
        return NumericState(
            blocks=names,
            positions=positions,
            orientations=orientations,
            sizes=np.array([self.scenario.block(n).size for n in names], dtype=float),
            q=joints[:7].copy(),
            gripper_position=gpos,
            gripper_orientation=gorn,
            gripper_width=float(joints[7:].sum()),
            regions=tuple(r.name for r in regions),
            region_centers=np.array([r.center for r in regions], dtype=float).reshape(-1, 2),
            region_sizes=np.array([r.size for r in regions], dtype=float).reshape(-1, 2),
            table_center=np.array(self.scenario.table.center, dtype=float),
            table_size=np.array(self.scenario.table.size, dtype=float),
            time=self.time,
            obstacles=tuple(self.bodies.obstacles),
            obstacle_positions=o_positions,
            obstacle_orientations=o_orientations,
        )

    # ----- changing the scene ---------------------------------------------------------------
    def set_block_pose(
        self, name: str, position: Sequence[float], orientation: Sequence[float]
    ) -> None:
        """Teleports block ``name`` to a pose, at rest.

        Args:
            name: the block.
            position: (3,) centre [m].
            orientation: (4,) quaternion.
        """
        body, p, cid = self.block_id(name), self._p, self.client
        p.resetBasePositionAndOrientation(
            body, list(position), list(orientation), physicsClientId=cid
        )
        p.resetBaseVelocity(body, (0, 0, 0), (0, 0, 0), physicsClientId=cid)

    @property
    def hands(self) -> tuple[Hand, ...]:
        """The hands held over blocks now."""
        return tuple(self._hands_present.values())

    def add_hand(self, block: str, position: Sequence[float], duration: float) -> Hand:
        """Holds a static "hand" box (:attr:`hand_half_extents`) at ``position`` for ``duration``.

        One hand per block: a new one over the same block replaces the old one.

        Args:
            block: the block it is held over.
            position: (3,) centre of the box [m].
            duration: how long it stays [s] (> 0); :meth:`step` removes it afterwards.

        Returns:
            The hand.
        """
        self.block_id(block)
        if not duration > 0:
            raise MmrfError(f"a hand needs a duration > 0 s, got {duration}")
        slot = self.block_names().index(block) if self.scenario.blocks else 0
        x, y, z = (float(v) for v in position)
        ob = Hand(block, (x, y, z), self.hand_half_extents, self.time + duration)
        self._place_hand(slot, ob)
        return ob

    def _place_hand(self, slot: int, ob: Hand | None) -> None:
        p, cid = self._p, self.client
        hand = self._hands[slot]
        pos = parking_spot(hand) if ob is None else ob.position
        p.resetBasePositionAndOrientation(hand, pos, (0, 0, 0, 1), physicsClientId=cid)
        if ob is None:
            self._hands_present.pop(slot, None)
        else:
            self._hands_present[slot] = ob
        self._next_expiry = min((o.until for o in self._hands_present.values()), default=math.inf)

    def _expire_hands(self) -> None:
        for slot, ob in list(self._hands_present.items()):
            if ob.until <= self.time:
                self._place_hand(slot, None)

    def apply(self, action: Action, *, settle: float = 0.2) -> str:
        """Applies an interference action as a person would (see :mod:`mmrf_cli.sim.interference`).

        Args:
            action: what to do.
            settle: physics time to let the scene settle afterwards [s]; it advances the clock.

        ``move`` and ``reach`` start the obstacle's motion and return at once: it goes on with
        every :meth:`step` (``settle`` does not apply).

        Returns:
            A short description for the event log.
        """
        if action.kind in (ActionKind.MOVE, ActionKind.REACH):
            motion = self._driver.start(action, self.time)
            return f"{action} (for {motion.until - self.time:.1f} s)"
        return apply_interference(self, action, settle=settle)

    # ----- snapshots ------------------------------------------------------------------------
