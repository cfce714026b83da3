"""PDDL for mmrf: reading domains, problems and plans with line numbers, checking them, and
replaying plans; used by ``mmrf validate``."""
