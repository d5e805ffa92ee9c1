"""The ``bvkit`` command line and its tooling (bench, paper tables, plots,
render, export, demo); the library itself is the package above, which never
imports this one. The parser and the subcommands are in _main."""

from bvkit.cli._main import build_parser, main

__all__ = ["build_parser", "main"]
