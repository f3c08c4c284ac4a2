"""Console entry point: the ``vesselsim`` command, running the Rust CLI in the extension module."""

import sys

from vesselsim import _native


def main() -> None:
    """Run ``vesselsim`` with ``sys.argv`` and exit with its code."""
    sys.exit(_native.cli_main(["vesselsim", *sys.argv[1:]]))


if __name__ == "__main__":
    main()
