"""The ``dexplore`` console script: a thin layer over the Python API.

Each subcommand lives in ``dexplore/commands/<name>.py`` with ``register(subparsers)``
(adds its parser and sets ``func``); add new ones to COMMANDS.
"""
from __future__ import annotations

import argparse
import importlib
import sys
from typing import List, Optional

from .errors import DexploreError

#: Subcommand modules under dexplore.commands, in --help order.
COMMANDS = ("run", "bench", "sweep", "report", "swarm", "log")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="dexplore",
        description="Decentralized multi-robot exploration: DMCE, PPI, multi-hop plan gossip, baselines.",
    )
    parser.add_argument("--version", action="store_true", help="print the version and exit")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        importlib.import_module(f"dexplore.commands.{name}").register(sub)
    return parser


def main(argv: Optional[List[str]] = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.version:
        from . import __version__

        print(__version__)
        return 0
    if not getattr(args, "func", None):
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except DexploreError as err:
        print(f"dexplore {args.command}: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"dexplore {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
