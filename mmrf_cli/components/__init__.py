"""The paper's five components: TAMP Solver, Subtask Scheduler, Subtask Planner, Robot Controller
and State Evaluator.
"""
