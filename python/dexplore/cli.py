"""The ``dexplore`` console script: a thin layer over the Python API.

Each subcommand lives in ``dexplore/commands/<name>.py`` with ``register(subparsers)``
(adds its parser and sets ``func``); add new ones to COMMANDS.
"""
from __future__ import annotations

import argparse
import importlib
import sys
from typing import List, Optional, Sequence

from .errors import DexploreError

#: Subcommand modules under dexplore.commands, in --help order.
COMMANDS = ("run", "bench", "sweep", "report", "swarm", "log", "replay", "keygen", "train")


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


#: Options whose value may start with a minus sign (a coordinate pair such as -5,2.5).
SIGNED_VALUE_OPTIONS = ("--start",)


def join_signed_values(argv: List[str], options: Sequence[str] = SIGNED_VALUE_OPTIONS) -> List[str]:
    """`--start -5,2.5` -> `--start=-5,2.5`: argparse would take "-5,2.5" for an option."""
    out: List[str] = []
    i = 0
    while i < len(argv):
        a = argv[i]
        if a == "--":  # everything after it is positional
            out.extend(argv[i:])
            break
        nxt = argv[i + 1] if i + 1 < len(argv) else ""
        if a in options and nxt[:1] == "-" and (nxt[1:2].isdigit() or (nxt[1:2] == "." and nxt[2:3].isdigit())):
            out.append(f"{a}={argv[i + 1]}")
            i += 2
            continue
        out.append(a)
        i += 1
    return out


def main(argv: Optional[List[str]] = None) -> int:
    parser = build_parser()
    args = parser.parse_args(join_signed_values(list(sys.argv[1:] if argv is None else argv)))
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
