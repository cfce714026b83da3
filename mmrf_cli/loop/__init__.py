"""The MMRF loop: the episode on one simulated clock, the frameworks, the price of thinking, the
interference timeline and the episode's record.
"""
