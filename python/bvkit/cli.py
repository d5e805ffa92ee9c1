"""The bvkit command line: ``bvkit demo``, ``bvkit --version``.

Subcommands parse their own arguments (``bvkit demo --help``).
"""

from __future__ import annotations

import argparse
import sys


def main(argv=None) -> int:
    """Entry point of the ``bvkit`` script; returns the exit status."""
    import bvkit

    parser = argparse.ArgumentParser(prog="bvkit", description="Bounding volumes of 3D point sets.")
    parser.add_argument("--version", action="version", version=f"bvkit {bvkit.__version__}")
    commands = parser.add_subparsers(dest="command", metavar="command")
    commands.add_parser(
        "demo", help="every volume of every shared mesh, with timings", add_help=False
    )
    args, rest = parser.parse_known_args(argv)
    if args.command == "demo":
        from bvkit import demo

        return demo.main(rest)
    if rest:
        parser.error(f"unrecognized arguments: {' '.join(rest)}")
    parser.print_help()
    return 2


if __name__ == "__main__":
    sys.exit(main())
