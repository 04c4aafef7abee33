"""dexplore keygen: a team key file for authenticated gossip."""
from __future__ import annotations

import sys

from . import HelpFormatter


def register(sub) -> None:
    p = sub.add_parser(
        "keygen",
        help="create (or rotate) a team key file for authenticated gossip",
        description="Write a team key file (mode 0600): 32 random bytes with a key id. Give every robot the same "
                    "file (dexplored --key FILE, dexplore swarm --key FILE, --set gossip.key_file=FILE). "
                    "--rotate makes a new current key and keeps the old one as the previous key, which robots "
                    "still accept: update the robots one by one, then rotate again to retire the old key.",
        formatter_class=HelpFormatter,
    )
    p.add_argument("file", metavar="FILE", help="key file to create (or rotate)")
    p.add_argument("--rotate", action="store_true", help="new current key; the old current key becomes the previous")
    p.set_defaults(func=main)


def main(args) -> int:
    from ..auth import write_key_file

    keys = write_key_file(args.file, rotate=args.rotate)
    prev = f", previous key id {keys[1].id}" if len(keys) > 1 else ""
    print(f"wrote {args.file}: current key id {keys[0].id}{prev} (mode 0600)", file=sys.stderr)
    return 0
