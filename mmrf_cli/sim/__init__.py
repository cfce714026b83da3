"""The simulation: the only layer that imports pybullet. The client owner, the scene, the physics
world, the planning world, Panda kinematics, interference, the settled start.
"""
