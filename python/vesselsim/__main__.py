"""``python -m vesselsim`` is the ``vesselsim`` command."""

from vesselsim._cli import main

main()
