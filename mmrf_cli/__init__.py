"""mmrf: the Modular Multi-Level Replanning TAMP Framework (Lin et al., RA-L 2024) in PyBullet."""

__version__ = "0.1.0"
