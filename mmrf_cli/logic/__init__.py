"""The logic level: Fast Downward search, PDDL problems from logic states, subtasks from ground
actions, and the delete-aware search over a nominal plan.
"""
