"""dexplore log: summarise an LCM log of a dexplore run."""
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
    p.add_argument("logfile", metavar="LOGFILE", help="LCM log file")
    p.add_argument("--json", action="store_true", help="print the summary as JSON")
    p.set_defaults(func=main)


def main(args) -> int:
    from ..lcmlog import dumps, summarize

    summary = summarize(args.logfile)
    print(dumps(summary) if args.json else summary.format())
    return 0
