"""Command line: ``rbk-sym show``, ``verify``, ``generate``, ``simulate``, ``nmpc``, ``identify``.

One module per subcommand, each with ``add_parser(sub)``; user mistakes give one line on
stderr and exit status 2.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from rbk_sym.cli import generate, identify, nmpc, show, simulate, verify
from rbk_sym.cli.common import EXIT_USAGE, Parser, cli_message

__all__ = ["build_parser", "main"]

#: The subcommands, in the order ``rbk-sym --help`` lists them.
SUBCOMMANDS = (show, verify, generate, simulate, nmpc, identify)


def build_parser() -> argparse.ArgumentParser:
    """The ``rbk-sym`` parser with every subcommand."""
    p = Parser(prog="rbk-sym", description=__doc__)
    sub = p.add_subparsers(dest="command", required=True, parser_class=Parser)
    for command in SUBCOMMANDS:
        command.add_parser(sub)
    return p


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``rbk-sym`` console script and ``python -m rbk_sym``."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args))
    except ValueError as e:
        msg = cli_message(str(e), getattr(args, "flags", {}))
        print(f"rbk-sym {args.command}: error: {msg}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print(f"rbk-sym {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
