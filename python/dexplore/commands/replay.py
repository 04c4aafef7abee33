"""dexplore replay: a real 2-D laser log (CARMEN text log, ROS 2 bag) through the robots' mapping, or into
a real dexplored."""
from __future__ import annotations

import sys

from . import HelpFormatter, rebuild_argv


def register(sub) -> None:
    p = sub.add_parser(
        "replay",
        help="map a real laser log (CARMEN log, ROS 2 bag) with the robots' scan insertion, or play it into dexplored",
        description="Read a CARMEN text log (FLASER, ROBOTLASER1, ODOM lines) or a ROS 2 bag (a rosbag2 directory, "
                    "or its .db3 / .mcap file: a LaserScan topic plus Odometry or /tf, /tf_static for the laser's "
                    "mounting), insert every scan at its pose into a belief grid with the robots' own scan "
                    "insertion, and write DIR/map.yaml + map.png (map_server), DIR/replay.png (the map with the "
                    "trajectory) and DIR/replay.json. With --daemon, also play the log into a real dexplored over "
                    "LCM and record the goals it sends in DIR/goals.csv. Bags need the replay extra "
                    "(pip install 'dexplore[replay]': rosbags).",
        formatter_class=HelpFormatter,
    )
    p.add_argument("log", metavar="LOG", help="CARMEN log, rosbag2 directory, or a .db3 / .mcap bag file")
    p.add_argument("--out", default="runs/replay", metavar="DIR", help="output directory")
    p.add_argument("--resolution", type=float, default=0.05, metavar="M", help="cell size of the map, metres")
    p.add_argument("--size", metavar="W,H",
                   help="map extent, metres, centred on the trajectory (default: the trajectory's bounding box "
                        "plus the largest maximum range on every side)")
    p.add_argument("--max-range", type=float, metavar="M",
                   help="range limit of CARMEN FLASER lines, which carry none: readings at or beyond it are no "
                        "return [80: a SICK LMS 2xx in its 80 m mode]")
    p.add_argument("--scan-topic", metavar="TOPIC", help="bags: the LaserScan topic (default: the only one)")
    p.add_argument("--odom-topic", metavar="TOPIC",
                   help="bags: an Odometry topic, or a TFMessage topic such as /tf (default: the only Odometry "
                        "topic, else /tf)")
    p.add_argument("--octomap", action="store_true", help="also export the map as DIR/map.bt (OctoMap)")
    p.add_argument("--no-picture", action="store_true", help="do not draw DIR/replay.png")
    d = p.add_argument_group("playing into a daemon")
    d.add_argument("--daemon", action="store_true",
                   help="also play the log into a real dexplored over LCM (pose_t + scan_t on its robot-side URL) "
                        "and record the goals it sends in DIR/goals.csv (its decisions in DIR/decisions.csv)")
    d.add_argument("--rate", type=float, default=1.0, metavar="X", help="play X times faster than the log's pace")
    d.add_argument("--method", default="dmce+ppi+mh", help="the daemon's exploration method")
    d.add_argument("--seed", type=int, default=1, help="the daemon's planner seed")
    d.add_argument("--daemon-resolution", type=float, default=0.25, metavar="M",
                   help="cell size of the daemon's belief and planning map, metres")
    d.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", dest="daemon_sets",
                   help="a dexplored key for the daemon (see dexplored --list-keys), repeatable")
    d.add_argument("--lcm-url", help="the daemon's radio LCM URL [the swarm's loopback default]")
    d.add_argument("--robot-lcm-url", help="the daemon's robot-side LCM URL [the swarm's loopback default]")
    d.add_argument("--private-net", action="store_true",
                   help="run inside a private network namespace (unshare -n) with a loopback multicast route")
    p.set_defaults(func=main, _parser=p)


def _parse_size(text):
    from ..errors import DexploreError

    try:
        w, h = (float(v) for v in text.split(","))
    except ValueError:
        raise DexploreError(f"--size {text}: expected W,H in metres, e.g. 60,40") from None
    return w, h


def main(args) -> int:
    from ..errors import DexploreError

    if args.private_net:
        from ..swarm.netns import inside_private_net, run_in_private_net

        if not args.daemon:
            raise DexploreError("--private-net is for --daemon (LCM multicast); drop it or add --daemon")
        if not inside_private_net():
            argv = rebuild_argv(args, "replay", [args.log])
            return run_in_private_net([sys.executable, "-m", "dexplore.cli", *argv]).returncode
    import json

    from ..io import write_atomic
    from ..logs import read_log
    from ..replay import build_map, summary, write_outputs

    size = _parse_size(args.size) if args.size else None
    log = read_log(args.log, max_range=args.max_range, scan_topic=args.scan_topic, odom_topic=args.odom_topic)
    for warning in log.warnings:
        print(f"dexplore replay: warning: {warning}", file=sys.stderr)
    rmap = build_map(log, args.resolution, size)
    paths = write_outputs(rmap, args.out, octomap=args.octomap, picture=not args.no_picture)
    s = summary(rmap, paths)
    line = (f"replay: {s['log']} ({s['format']}): {s['scans']} scans, {s['poses']} poses, "
            f"{s['cells_known']} cells known ({s['cells_occupied']} occupied) at {args.resolution} m")
    if log.skipped:
        line += "; skipped " + ", ".join(f"{k} {v}" for k, v in sorted(log.skipped.items()))
    if args.daemon:
        from ..replay.daemon import replay_into_daemon

        result = replay_into_daemon(log, rmap.box, args.out, rate=args.rate, method=args.method, seed=args.seed,
                                    lcm_url=args.lcm_url, robot_lcm_url=args.robot_lcm_url,
                                    daemon_resolution=args.daemon_resolution, sets=args.daemon_sets)
        st = result.status or {}
        line += (f"; daemon: {result.scans_sent} scans sent in {result.wall_s:.1f} s, {len(result.goals)} goals, "
                 f"{st.get('ticks', 0)} ticks, {st.get('rejects', 0)} rejected, exit {result.exit_code}")
        paths["goals"] = result.goals_csv
        s["daemon"] = {"scans_sent": result.scans_sent, "goals": len(result.goals), "wall_s": round(result.wall_s, 3),
                       "rate": args.rate, "method": args.method, "status": result.status,
                       "exit_code": result.exit_code, "goals_csv": str(result.goals_csv)}
        write_atomic(paths["summary"], json.dumps(s, indent=2, sort_keys=True) + "\n")
    outputs = ", ".join(str(paths[k]) for k in ("map_yaml", "map_png", "octomap", "picture", "goals") if k in paths)
    print(f"{line}; wrote {outputs}")
    return 0
