"""Campaigns of episodes (``mmrf compare``), Table I, the results folder and its plot."""
