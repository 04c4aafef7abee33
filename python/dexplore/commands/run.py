"""dexplore run: one exploration episode -> metrics.json, timeseries.csv, episode.png."""
from __future__ import annotations

import argparse
import json
import sys

from ..config import EpisodeConfig, parse_start, parse_value
from ..errors import DexploreError


def register(sub) -> None:
    p = sub.add_parser(
        "run",
        help="run one exploration episode",
        description="Run one deterministic exploration episode and write DIR/metrics.json, "
                    "DIR/timeseries.csv and DIR/episode.png. Same config and seed, same episode.",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    p.add_argument("--config", metavar="FILE", help="TOML or YAML episode config; flags below override it")
    p.add_argument("--env", help="world: open, forest, urban, tunnel, or a map file "
                                 "(ROS map_server .yaml, .png/.pgm with --resolution, OctoMap .bt/.ot) [forest]")
    p.add_argument("--robots", type=int, help="team size [5]")
    p.add_argument("--method", help="exploration method, see `dexplore run --list-methods` [dmce+ppi+mh]")
    p.add_argument("--seed", type=int, help="seed of the world, the starts and every planner [1]")
    p.add_argument("--duration", type=float, metavar="SECONDS", help="simulated time limit, seconds [450]")
    p.add_argument("--start", metavar="X,Y", help="centre of the start area, metres in the map frame "
                                                  "[world default; a loaded map: free spot near its centre]")
    p.add_argument("--resolution", type=float, metavar="M",
                   help="grid resolution in metres (generated worlds: 0.5, urban 0.25; required for bare PNG maps)")
    p.add_argument("--set", action="append", default=[], metavar="GROUP.KEY=VALUE",
                   help="override a parameter, e.g. --set robot.speed_mps=1.5 --set mcts.gamma=0.8 (repeatable)")
    p.add_argument("--out", default="runs/latest", metavar="DIR", help="output directory")
    p.add_argument("--no-picture", action="store_true", help="skip episode.png")
    p.add_argument("--quiet", action="store_true", help="no progress line")
    p.add_argument("--list-methods", action="store_true", help="print the method names and exit")
    p.set_defaults(func=main)


def config_from_args(args) -> EpisodeConfig:
    cfg = EpisodeConfig.load(args.config) if args.config else EpisodeConfig()
    for flag, field in (("env", "env"), ("robots", "robots"), ("method", "method"), ("seed", "seed"),
                        ("duration", "duration_s"), ("resolution", "resolution_m")):
        value = getattr(args, flag)
        if value is not None:
            setattr(cfg, field, value)
    if args.start is not None:
        cfg.start = parse_start(args.start)
    for item in args.set:
        if "=" not in item:
            raise DexploreError(f"--set {item}: expected GROUP.KEY=VALUE")
        key, value = item.split("=", 1)
        cfg.set(key.strip(), parse_value(value))
    cfg.validate()
    return cfg


def main(args) -> int:
    from .. import _core
    from ..episode import run_episode

    if args.list_methods:
        print("\n".join(_core.method_names()))
        return 0
    cfg = config_from_args(args)

    def progress(t: float, coverage: float) -> None:
        if not args.quiet:
            print(f"\r  t = {t:6.1f} / {cfg.duration_s:g} s   coverage {coverage:6.3f}", end="", file=sys.stderr,
                  flush=True)

    result = run_episode(cfg, progress=progress)
    if not args.quiet:
        print(file=sys.stderr)
    out = result.save(args.out, picture=not args.no_picture)
    summary = {k: result.metrics[k] for k in ("method", "env", "robots", "seed", "coverage_final", "t90_s",
                                              "t95_s", "overlap", "knowledge_mean", "payload_kBps",
                                              "relay_fraction", "sim_s", "wall_s")}
    print(json.dumps(summary))
    print(f"wrote {out / 'metrics.json'}, {out / 'timeseries.csv'}"
          + ("" if args.no_picture else f", {out / 'episode.png'}"), file=sys.stderr)
    return 0
