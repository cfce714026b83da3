"""Leaf types: poses and geometry, the Panda's numbers, subtasks and grasps, facts and predicates,
numeric states, world snapshots, path length. No pybullet, no planning.
"""
