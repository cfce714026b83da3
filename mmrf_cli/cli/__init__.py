"""The ``mmrf`` command line: one module per command, shared options, the views. The only layer
that prints or picks exit codes.
"""

from mmrf_cli.cli.main import main

__all__ = ["main"]
