"""dexplore log: summarise an LCM log (or an MCAP recording) of a dexplore run, or convert a log to MCAP."""
from __future__ import annotations


from . import HelpFormatter


def register(sub) -> None:
    p = sub.add_parser(
        "log",
        help="summarise an LCM log (messages and bytes per channel, plans relayed, hop counts)",
        description="Read an lcm-logger file (e.g. DIR/swarm.lcmlog of dexplore swarm) and print messages and "
                    "bytes per channel and per type, plan traffic (own plans, relays, delivered hop counts) and "
                    "each daemon's last status (decisions, planning time, memory, rejected input).",
        formatter_class=HelpFormatter,
    )
    p.add_argument("logfile", metavar="LOGFILE", help="LCM log file (or a .mcap recording: its channels and counts)")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.add_argument("--mcap", metavar="OUT.mcap",
                   help="convert the LCM log into a Foxglove recording with the same channels as dexplore run "
                        "--record (maps from the broadcast tiles, poses, plans, radio links, events, decisions)")
    p.set_defaults(func=main)


def main(args) -> int:
    import dataclasses
    import json
    import sys

    if args.mcap:
        from ..viz.from_lcmlog import convert

        path, frames, scene = convert(args.logfile, args.mcap)
        if scene.damaged_at is not None:
            print(f"warning: {args.logfile} is damaged at byte {scene.damaged_at}; converted what comes before it",
                  file=sys.stderr)
        skipped = f", {scene.skipped} undecodable messages skipped" if scene.skipped else ""
        print(f"wrote {path} ({frames} frames{skipped})", file=sys.stderr)
        return 0
    if _is_mcap(args.logfile):
        from ..viz.inspect_mcap import summarize as summarize_mcap

        rec = summarize_mcap(args.logfile)
        print(json.dumps(dataclasses.asdict(rec), indent=2, sort_keys=True) if args.json else rec.format())
        return 0
    from ..lcmlog import dumps, summarize

    summary = summarize(args.logfile)
    print(dumps(summary) if args.json else summary.format())
    return 0


#: Every MCAP file starts with these bytes (the MCAP specification's magic).
MCAP_MAGIC = b"\x89MCAP0\r\n"


def _is_mcap(path: str) -> bool:
    """By the file's first bytes, not its name: a recording cut off by kill -9 is FILE.mcap.part."""
    try:
        with open(path, "rb") as f:
            return f.read(len(MCAP_MAGIC)) == MCAP_MAGIC
    except OSError:
        return path.endswith(".mcap")  # let the reader name the problem
