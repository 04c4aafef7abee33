"""dexplore bench: measured throughputs as one JSON object (numbers, never asserted in tests)."""
from __future__ import annotations

import json

from . import HelpFormatter


def register(sub) -> None:
    p = sub.add_parser(
        "bench",
        help="print measured throughputs as JSON",
        description="Measure throughputs on this machine and print one JSON object: scan_per_s (360 beams, "
                    "8 m, 0.1 m grid), octomap_scan_per_s (OctoMap insertPointCloud of the same scans), and "
                    "whatever else the built core measures.",
        formatter_class=HelpFormatter,
    )
    p.add_argument("--seconds", type=float, default=2.0, help="wall time per measurement, seconds")
    p.add_argument("--only", default=None,
                   help="comma-separated subset: scan, mcts, auth (HMAC vs Ed25519 per message), episode, realistic "
                        "(the indoor TurtleBot3 episode with every imperfection on), teams "
                        "(50 and 100 robots), rl (the RL "
                        "environment's decisions/s; "
                        "needs the rl extra), record (what --record adds to a 450 s episode's wall time, and the "
                        "file's size; needs the viz extra), daemon (opt-in: a real 5-robot dexplored swarm for "
                        "120 s in a private network namespace; needs root), fuzz (opt-in, about a minute: about "
                        "10^6 invalid messages against a live daemon). An unknown name is an error.")
    p.set_defaults(func=main)


def main(args) -> int:
    from ..bench import run_benchmarks

    only = set(args.only.split(",")) if args.only else None
    print(json.dumps(run_benchmarks(seconds=args.seconds, only=only), indent=2, sort_keys=True))
    return 0
