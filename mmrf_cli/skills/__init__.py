"""One skill per subtask type (f_target, pi_n, controller body, checks), the samplers, the chain
binding and the independent plan check.
"""
