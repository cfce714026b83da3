"""``mmrf validate``: judging PDDL and scenario files, one report per file.

``Validator`` (in :mod:`mmrf_cli.validation.validator`) turns paths into a ``ValidationReport``
(:mod:`mmrf_cli.validation.report`); scenario files go through
:mod:`mmrf_cli.validation.scenario`.
"""
