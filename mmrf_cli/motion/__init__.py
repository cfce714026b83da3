"""Joint-space motion: OMPL planners by name, the motion planner, time parameterization and
tracking laws.
"""
