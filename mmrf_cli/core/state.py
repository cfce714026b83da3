"""The numeric state chi: what the State Evaluator reads and the planners start from.

Arrays are numpy and treated as read-only; a NumericState is a value, never mutated.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np


@dataclass(frozen=True, eq=False)
class NumericState:
    """The measured numeric state of the scene.

    Attributes:
        blocks: block names, in scenario order; index i of every per-block array.
        positions: (N, 3) block centres [m].
        orientations: (N, 4) block orientations, quaternions (x, y, z, w).
        sizes: (N,) block edge lengths [m].
        q: (7,) arm joint angles [rad].
        gripper_position: (3,) grasp-target point between the fingertips [m].
        gripper_orientation: (4,) grasp-target orientation, quaternion (x, y, z, w).
        gripper_width: distance between the fingers [m].
        regions: region names; index j of every per-region array.
        region_centers: (R, 2) region centres (x, y) [m].
        region_sizes: (R, 2) region extents (x, y) [m].
        table_center: (2,) table centre (x, y) [m]; its top is z = 0.
        table_size: (2,) table extent (x, y) [m].
        time: simulated time the state was measured at [s].
        obstacles: obstacle names, in scenario order; index k of every per-obstacle array.
        obstacle_positions: (M, 3) obstacle centres [m].
        obstacle_orientations: (M, 4) obstacle orientations, quaternions (x, y, z, w).
    """

    blocks: tuple[str, ...]
    positions: np.ndarray
    orientations: np.ndarray
    sizes: np.ndarray
    q: np.ndarray
    gripper_position: np.ndarray
    gripper_orientation: np.ndarray
    gripper_width: float
    regions: tuple[str, ...] = ()
    region_centers: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    region_sizes: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    table_center: np.ndarray = field(default_factory=lambda: np.array([0.4, 0.0]))
    table_size: np.ndarray = field(default_factory=lambda: np.array([1.2, 1.6]))
    time: float = 0.0
    obstacles: tuple[str, ...] = ()
    obstacle_positions: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    obstacle_orientations: np.ndarray = field(default_factory=lambda: np.zeros((0, 4)))

    def obstacle_poses(self) -> dict[str, tuple[tuple[float, ...], tuple[float, ...]]]:
        """Obstacle name -> measured ((x, y, z) [m], quaternion)."""
        return {
            name: (
                tuple(map(float, self.obstacle_positions[k])),
                tuple(map(float, self.obstacle_orientations[k])),
            )
            for k, name in enumerate(self.obstacles)
        }

    def index(self, block: str) -> int:
        """Index of ``block`` in the per-block arrays; raises UnknownNameError otherwise."""
        try:
            return self.blocks.index(block)
        except ValueError:
            from mmrf_cli.errors import UnknownNameError

            raise UnknownNameError("block", block, self.blocks) from None

    def position(self, block: str) -> np.ndarray:
        """(3,) centre of ``block`` [m]."""
        return self.positions[self.index(block)]

    def with_positions(self, positions: np.ndarray) -> NumericState:
        """A copy with the block positions replaced, e.g. by noisy measurements."""
        return replace(self, positions=np.asarray(positions, dtype=float).reshape(-1, 3))
