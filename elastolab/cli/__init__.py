"""Command line: ``python -m elastolab <command> ...``; every value in SI units.

Commands: ``residual`` (one design's residual acceleration), ``compare`` (the
paper's experiments), ``train`` (a Double DQN agent).  Errors in the
arguments print one line on stderr naming the option and exit with code 2;
Ctrl-C exits with code 130 without a traceback.
"""

from __future__ import annotations

import argparse
import json
import sys

from .compare import add_compare_parser
from .residual import add_residual_parser
from .train import add_train_command

__all__ = ["main", "build_parser"]


class _Parser(argparse.ArgumentParser):
    """argparse with a one-line error message (exit code 2)."""

    def error(self, message):
        self.exit(2, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="python -m elastolab", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)
    add_residual_parser(commands)
    add_compare_parser(commands)
    add_train_command(commands)
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        result = args.run(args)
    except ValueError as error:
        print(f"{parser.prog} {args.command}: error: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:  # Ctrl-C: no traceback; a command that keeps partial work says where
        print(f"{parser.prog} {args.command}: interrupted", file=sys.stderr)
        return 130
    if getattr(args, "json", False):
        print(json.dumps(result, indent=2))
    elif result is not None:
        args.show(result)
    return 0
