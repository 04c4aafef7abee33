"""dexplore swarm: N dexplored daemons and a world process on real LCM -> the
files of ``dexplore run`` plus an LCM log of the run."""
from __future__ import annotations

import json
import signal
import sys
from pathlib import Path

from . import HelpFormatter, rebuild_argv
from ..errors import DexploreError


def register(sub) -> None:
    from .run import add_world_size_argument

    p = sub.add_parser(
        "swarm",
        help="run one episode as one dexplored process per robot on real LCM",
        description="Start N dexplored daemons, an lcm-logger and a world process that simulates motion and "
                    "lidar and acts as the radio (each robot transmits on DX<i>_TX_*; the world forwards a "
                    "transmission to DX<j>_RX<i>_* only if robots i and j can talk). Writes DIR/metrics.json, "
                    "DIR/timeseries.csv, DIR/episode.png (as dexplore run), DIR/swarm.lcmlog (replay with "
                    "lcm-logplayer, summarise with dexplore log) and DIR/daemons/ (configs and logs). "
                    "LCM multicast needs a route; --private-net runs everything in a private network namespace.",
        formatter_class=HelpFormatter,
    )
    p.add_argument("--config", metavar="FILE", help="TOML or YAML episode config; flags below override it")
    p.add_argument("--env", help="world: open, forest, urban, tunnel, indoor, or a map file [forest]")
    p.add_argument("--robots", type=int, help="team size: number of dexplored processes [5]")
    p.add_argument("--method", help="exploration method, see `dexplore run --list-methods` [dmce+ppi+mh]")
    p.add_argument("--seed", type=int, help="seed of the world, the starts, the planners and radio loss [1]")
    p.add_argument("--duration", type=float, metavar="SECONDS",
                   help="simulated time limit, seconds [the world's: 450; indoor: from its size]")
    p.add_argument("--start", metavar="X,Y", help="centre of the start area, metres in the map frame")
    p.add_argument("--resolution", type=float, metavar="M", help="grid resolution, metres")
    add_world_size_argument(p)
    p.add_argument("--height-band", metavar="Z_MIN,Z_MAX", help="OctoMap maps: the obstacle height band, metres")
    p.add_argument("--profile", metavar="NAME|FILE", help="robot profile, as for dexplore run")
    p.add_argument("--set", action="append", default=[], metavar="GROUP.KEY=VALUE",
                   help="override a parameter, as for dexplore run (repeatable)")
    p.add_argument("--out", default="runs/swarm", metavar="DIR", help="output directory")
    p.add_argument("--loss", type=float, default=0.0, metavar="P",
                   help="probability that the radio drops a copy of a transmission, [0, 1)")
    p.add_argument("--delay", type=float, default=0.0, metavar="SECONDS", help="radio latency, sim seconds")
    p.add_argument("--restart", action="append", default=[], metavar="ROBOT@SECONDS[:CLOCK_STEP[:KEY_FILE]]",
                   help="kill that robot's daemon then and start it again, its clock stepped by CLOCK_STEP seconds "
                        "(e.g. 1@30:-60), with KEY_FILE as its team key if given (a rotation step, e.g. "
                        "0@20:0:staged.key); needs --key (repeatable)")
    p.add_argument("--kill", action="append", default=[], metavar="ROBOT@SECONDS",
                   help="fault injection: SIGKILL robot ROBOT's daemon at that sim time (repeatable)")
    p.add_argument("--lcm-url", default=None, metavar="URL",
                   help="the radio's LCM provider (TX, RX) [udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304]")
    p.add_argument("--robot-lcm-url", default=None, metavar="URL",
                   help="the robots' own I/O (pose, scan, goal, status), not the radio's "
                        "[udpm://239.255.76.68:7668?ttl=0&recv_buf_size=4194304]")
    p.add_argument("--private-net", action="store_true",
                   help="run inside a private network namespace (unshare -n) with a loopback multicast route")
    p.add_argument("--pace", type=float, default=0.0, metavar="X",
                   help="at most X sim seconds per wall second (1 = real time, e.g. for lcm-spy); 0 = unpaced")
    p.add_argument("--lockstep", action="store_true",
                   help="parity mode: the C++ world of `dexplore run` steps the daemons tick by tick, losing no message "
                        "on the way; metrics.json equals `dexplore run`'s for the same config and seed (wall-clock "
                        "fields aside; --loss/--delay are its radio.loss/delay_s; --clock-skew leaves the episode unchanged)")
    p.add_argument("--key", metavar="FILE",
                   help="authenticate every radio message with this team key file (dexplore keygen FILE)")
    p.add_argument("--rogue", type=int, default=0, metavar="K",
                   help="with --key: also start K rogue nodes without the key that forge plans and map tiles, "
                        "replay captured messages and seal with an old key; metrics.json counts what they sent "
                        "and what the daemons rejected (swarm.rogues)")
    p.add_argument("--clock-skew", type=float, default=0.0, metavar="SECONDS",
                   help="robots' clocks disagree: robot i's runs ahead of the world's by an offset spread evenly "
                        "over [0, 2 x SECONDS] (its scans are stamped with it; its dexplored runs under faketime)")
    p.add_argument("--no-log", action="store_true", help="do not record swarm.lcmlog")
    p.add_argument("--daemon", metavar="PATH", help="dexplored binary [the installed one, or $DEXPLORED]")
    p.add_argument("--daemon-set", action="append", default=[], metavar="KEY=VALUE",
                   help="extra dexplored setting for every robot, e.g. tile_cells=16 (repeatable)")
    p.add_argument("--no-picture", action="store_true", help="skip episode.png")
    p.add_argument("--quiet", action="store_true", help="no progress line")
    p.add_argument("--verbose", action="store_true", help="daemons log their decisions")
    p.set_defaults(func=main, _parser=p)


def main(args) -> int:
    from ..swarm import (DEFAULT_LCM_URL, DEFAULT_ROBOT_LCM_URL, SwarmConfig, inside_private_net, parse_kill,
                         parse_restart,
                         run_in_private_net, run_lockstep, run_swarm)
    from .run import config_from_args

    # A SIGTERM (a test's timeout, a parent's terminate()) ends the run like Ctrl-C: the
    # launcher's cleanup stops the daemons (with --private-net, the inner run is killed and its
    # daemons end with it) instead of leaving them behind.
    def terminated(signum, frame):
        raise KeyboardInterrupt(f"dexplore swarm: signal {signum}")

    signal.signal(signal.SIGTERM, terminated)
    if args.private_net and not inside_private_net():
        proc = run_in_private_net([sys.executable, "-m", "dexplore.cli", *rebuild_argv(args, "swarm", ())])
        return proc.returncode
    cfg = SwarmConfig(
        episode=config_from_args(args),
        out_dir=Path(args.out),
        lcm_url=args.lcm_url or DEFAULT_LCM_URL,
        robot_lcm_url=args.robot_lcm_url or DEFAULT_ROBOT_LCM_URL,
        loss=args.loss,
        delay_s=args.delay,
        kills=[parse_kill(k) for k in args.kill],
        restarts=[parse_restart(r) for r in args.restart],
        log=not args.no_log,
        pace=args.pace,
        daemon=args.daemon,
        daemon_sets=list(args.daemon_set),
        picture=not args.no_picture,
        verbose=1 if args.verbose else 0,
        key_file=args.key,
        rogues=args.rogue,
        clock_skew_s=args.clock_skew,
    )
    for item in cfg.daemon_sets:
        if "=" not in item:
            raise DexploreError(f"--daemon-set {item}: expected KEY=VALUE")

    def progress(t: float, coverage: float) -> None:
        if not args.quiet:
            print(f"\r  t = {t:6.1f} / {cfg.episode.duration_s:g} s   coverage {coverage:6.3f}", end="",
                  file=sys.stderr, flush=True)

    if args.lockstep:
        m = run_lockstep(cfg, progress=progress).metrics
        if not args.quiet:
            print(file=sys.stderr)
        summary = {k: m[k] for k in ("method", "env", "robots", "seed", "coverage_final", "t90_s", "t95_s",
                                     "overlap", "knowledge_mean", "payload_kBps", "sim_s", "wall_s")}
        if "rogues" in m["swarm"]:
            summary["rogues"] = m["swarm"]["rogues"]
        print(json.dumps(summary))
        print(f"wrote {Path(args.out) / 'metrics.json'}", file=sys.stderr)
        return 0
    result = run_swarm(cfg, progress=progress)
    if not args.quiet:
        print(file=sys.stderr)
    m = result.metrics
    summary = {k: m[k] for k in ("method", "env", "robots", "seed", "coverage_final", "t90_s", "t95_s", "overlap",
                                 "knowledge_mean", "payload_kBps", "relay_fraction", "sim_s", "wall_s")}
    summary["plans_relayed_out_of_range"] = m["swarm"]["plans_relayed_out_of_range"]
    summary["max_hop_count"] = m["swarm"]["max_hop_count"]
    if "rogues" in m["swarm"]:
        summary["rogues"] = m["swarm"]["rogues"]
    print(json.dumps(summary))
    out = Path(args.out)
    print(f"wrote {out / 'metrics.json'}, {out / 'timeseries.csv'}"
          + ("" if args.no_picture else f", {out / 'episode.png'}")
          + (f", {result.log_path}" if result.log_path else ""), file=sys.stderr)
    return 0
