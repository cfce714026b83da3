"""``python -m mmrf_cli.cli``: the ``mmrf`` command."""

from mmrf_cli.cli.main import main

main()
