"""dexplore keygen: a team key file for authenticated gossip."""
from __future__ import annotations

import argparse
import sys

from . import HelpFormatter


def register(sub) -> None:
    p = sub.add_parser(
        "keygen",
        help="create a team key file for authenticated gossip, or rotate its key in two phases",
        description="Write a team key file (mode 0600): 32 random bytes with a key id. Give every robot the same "
                    "file (dexplored --key FILE, dexplore swarm --key FILE, --set gossip.key_file=FILE). "
                    "Rotation has two phases, so the team never splits: --stage adds a new key that robots "
                    "accept but do not seal with yet (give every robot that file); --activate makes it the "
                    "current key and keeps the old one accepted (give every robot that file); --retire drops "
                    "the old key once every robot has the activated file.",
        formatter_class=HelpFormatter,
    )
    p.add_argument("file", metavar="FILE", help="key file to create (or rotate)")
    step = p.add_mutually_exclusive_group()
    step.add_argument("--stage", action="store_const", const="stage", dest="step",
                      help="phase 1: add a new key that robots accept, not yet used to seal")
    step.add_argument("--activate", action="store_const", const="activate", dest="step",
                      help="phase 2: the staged key becomes current; the old one is still accepted")
    step.add_argument("--retire", action="store_const", const="retire", dest="step",
                      help="drop every key but the current one")
    step.add_argument("--rotate", action="store_const", const="rotate", dest="step", help=argparse.SUPPRESS)
    p.set_defaults(func=main, step="new")


def main(args) -> int:
    from ..auth import write_key_file
    from ..errors import DexploreError

    if args.step == "rotate":
        raise DexploreError("--rotate is gone: rotation has two phases, --stage (every robot then accepts the new "
                            "key) and --activate (robots then seal with it), so the team never splits")
    keys = write_key_file(args.file, step=args.step)
    accepted = f", accepted {', '.join(str(k.id) for k in keys[1:])}" if len(keys) > 1 else ""
    print(f"wrote {args.file}: current key id {keys[0].id}{accepted} (mode 0600)", file=sys.stderr)
    return 0
