"""dexplore run: one exploration episode -> metrics.json, timeseries.csv, episode.png."""
from __future__ import annotations

import functools
import json
import sys

from . import HelpFormatter
from ..config import EpisodeConfig, param_fields, parse_height_band, parse_start, parse_value, parse_world_size
from ..errors import DexploreError


def register(sub) -> None:
    p = sub.add_parser(
        "run",
        help="run one exploration episode",
        description="Run one deterministic exploration episode and write DIR/metrics.json, "
                    "DIR/timeseries.csv and DIR/episode.png. Same config and seed, same episode.",
        formatter_class=HelpFormatter,
    )
    p.add_argument("--config", metavar="FILE", help="TOML or YAML episode config; flags below override it")
    p.add_argument("--env", help="world: open, forest, urban, tunnel, indoor, or a map file "
                                 "(ROS map_server .yaml, .png/.pgm with --resolution, OctoMap .bt/.ot) [forest]")
    p.add_argument("--robots", type=int, help="team size [5]")
    p.add_argument("--method", help="exploration method, see `dexplore run --list-methods` [dmce+ppi+mh]")
    p.add_argument("--seed", type=int, help="seed of the world, the starts and every planner [1]")
    p.add_argument("--duration", type=float, metavar="SECONDS",
                   help="simulated time limit, seconds [the world's: 450; indoor: from its size, docs/worlds.md]")
    p.add_argument("--start", metavar="X,Y", help="centre of the start area, metres in the map frame "
                                                  "[world default; a loaded map: free spot near its centre]")
    p.add_argument("--resolution", type=float, metavar="M",
                   help="grid resolution in metres (generated worlds: 0.5, urban 0.25, indoor 0.05; required for bare "
                        "PNG maps)")
    add_world_size_argument(p)
    p.add_argument("--height-band", metavar="Z_MIN,Z_MAX",
                   help="OctoMap maps (.bt/.ot): the height band, metres, whose occupied voxels are obstacles "
                        "[0.1,1.0]")
    p.add_argument("--relay-policy", metavar="SPEC",
                   help="multi-hop relay policy: one-hop, flood-latest, hop-limited[:K], byte-budget[:BYTES_PER_S] "
                        "or adaptive-gossip[:RELAYERS] [the method's own]")
    p.add_argument("--profile", metavar="NAME|FILE",
                   help="robot profile: turtlebot3 (Burger, LDS-01), a .toml file of parameter groups, or none "
                        "[the world's: indoor = turtlebot3, else none]")
    p.add_argument("--set", action="append", default=[], metavar="GROUP.KEY=VALUE",
                   help="override a parameter, e.g. --set robot.speed_mps=1.5 --set mcts.gamma=0.8 (repeatable)")
    p.add_argument("--out", default="runs/latest", metavar="DIR", help="output directory")
    p.add_argument("--no-picture", action="store_true", help="skip episode.png")
    p.add_argument("--ppi-snapshot", action="append", default=[], metavar="T[:ROBOT]",
                   help="also save DIR/ppi_t<T>_r<ROBOT>.png: the PPI field robot ROBOT (default 0) planned with "
                        "at sim time T seconds, over its belief map (repeatable; PPI methods only)")
    p.add_argument("--octomap", action="store_true",
                   help="also export the team's final map as DIR/team_map.bt (OctoMap, for octovis)")
    p.add_argument("--record", metavar="FILE.mcap",
                   help="also record the episode for Foxglove: maps, poses, trajectories, plans, radio links, "
                        "events, decisions and metrics (layout: docs/foxglove/)")
    p.add_argument("--record-ppi", type=int, metavar="ROBOT",
                   help="with --record or --live: also the PPI field robot ROBOT plans with (PPI methods)")
    p.add_argument("--live", action="store_true",
                   help="serve the episode to Foxglove while it runs (WebSocket, ws://127.0.0.1:PORT)")
    p.add_argument("--port", type=int, default=8765, help="--live: port (0 picks a free one)")
    p.add_argument("--pace", type=float, default=None, metavar="X",
                   help="--live: run at X times real time (0: as fast as possible) [1]")
    p.add_argument("--animate", metavar="FILE.gif|FILE.mp4",
                   help="also write an animation of the team map, trajectories and plans (mp4 needs ffmpeg)")
    p.add_argument("--key", metavar="FILE",
                   help="authenticate the robots' radio messages with this team key file (dexplore keygen); "
                        "the same as --set gossip.authenticate=true --set gossip.key_file=FILE")
    p.add_argument("--quiet", action="store_true", help="no progress line")
    p.add_argument("--list-methods", action="store_true", help="print the method names and exit")
    p.add_argument("--print-config", action="store_true",
                   help="print the effective config (every parameter, world defaults applied) and exit; "
                        "`dexplore run --config FILE` and `dexplored --config FILE` both read it (every run also "
                        "writes it to DIR/config.toml)")
    p.add_argument("--list-params", action="store_true",
                   help="print every GROUP.KEY for --set and [group] tables, with default, unit, accepted "
                        "values and meaning, and exit")
    p.set_defaults(func=main)


def add_world_size_argument(p) -> None:
    p.add_argument("--world-size", metavar="WxH",
                   help="size of a generated indoor world, metres, each side 10..200 (e.g. 15x10, 60x40) [30x20]")


def config_from_args(args) -> EpisodeConfig:
    cfg = EpisodeConfig.load(args.config) if args.config else EpisodeConfig()
    for flag, field in (("env", "env"), ("robots", "robots"), ("method", "method"), ("seed", "seed"),
                        ("duration", "duration_s"), ("resolution", "resolution_m")):
        value = getattr(args, flag)
        if value is not None:
            setattr(cfg, field, value)
    if args.start is not None:
        cfg.start = parse_start(args.start)
    if getattr(args, "height_band", None) is not None:
        cfg.height_band_m = parse_height_band(args.height_band)
    if getattr(args, "world_size", None) is not None:
        cfg.world_size_m = parse_world_size(args.world_size)
    if getattr(args, "relay_policy", None):
        cfg.relay_policy = args.relay_policy
    if getattr(args, "profile", None):
        cfg.profile = args.profile
    for item in args.set:
        if "=" not in item:
            raise DexploreError(f"--set {item}: expected GROUP.KEY=VALUE")
        key, value = item.split("=", 1)
        cfg.set(key.strip(), parse_value(value))
    if getattr(args, "key", None):
        from pathlib import Path

        from ..auth import load_keys

        load_keys(args.key)  # mode and format, with the daemon's messages
        cfg.set("gossip.authenticate", True)
        cfg.set("gossip.key_file", str(Path(args.key).resolve()))
    cfg.validate()
    return cfg


def main(args) -> int:
    from .. import _core
    from ..episode import run_episode

    if args.list_methods:
        print("\n".join(_core.method_names()))
        return 0
    if args.list_params:
        for f in param_fields():
            unit = f" [{f['unit']}]" if f["unit"] else ""
            check = f"; must be {f['check']}" if f["check"] else ""
            print(f"{f['group']}.{f['name']} = {f['default']!r}{unit}  {f['doc']}{check}")
        return 0
    cfg = config_from_args(args)
    from ..episode import effective_config_text
    from ..io import write_atomic

    if args.print_config:
        sys.stdout.write(effective_config_text(cfg))
        return 0

    def progress(t: float, coverage: float) -> None:
        if not args.quiet:
            print(f"\r  t = {t:6.1f} / {cfg.duration_s:g} s   coverage {coverage:6.3f}", end="", file=sys.stderr,
                  flush=True)

    snapshots = {}
    for spec in args.ppi_snapshot:
        t_s, robot = parse_snapshot(spec, cfg)
        snapshots[f"{t_s:g}:{robot}"] = (t_s, functools.partial(capture_ppi, robot=robot))
    observers = viewers_from_args(args)
    result = run_episode(cfg, progress=progress, snapshot_at=snapshots, observers=observers)
    if not args.quiet:
        print(file=sys.stderr)
    for obs in observers:
        written = getattr(obs, "written", None) or getattr(obs, "path", None)
        if written is not None:
            print(f"wrote {written}", file=sys.stderr)
    out = result.save(args.out)
    write_atomic(out / "config.toml", effective_config_text(cfg, result.world, result.episode_params))
    if not args.no_picture:
        from ..plots import plot_episode

        plot_episode(result, out / "episode.png")
    if args.octomap:
        from .. import _core

        truth = result.world.truth
        team = _core.OccupancyGrid(result.team_map, result.belief_resolution_m, truth.geometry.origin)
        _core.export_octomap(team, str(out / "team_map.bt"))
        print(f"wrote {out / 'team_map.bt'}", file=sys.stderr)
    if result.snapshots:
        from ..plots import plot_ppi_snapshot

        for key, snap in result.snapshots.items():
            path = out / f"ppi_t{snap['time_s']:g}_r{snap['robot']}.png"
            plot_ppi_snapshot(result, snap, path)
            print(f"wrote {path}", file=sys.stderr)
    summary = {k: result.metrics[k] for k in ("method", "env", "robots", "seed", "coverage_final", "t90_s",
                                              "t95_s", "overlap", "knowledge_mean", "payload_kBps",
                                              "relay_fraction", "sim_s", "wall_s")}
    print(json.dumps(summary))
    print(f"wrote {out / 'metrics.json'}, {out / 'timeseries.csv'}"
          + (f", {out / 'decisions.csv'}" if result.decisions else "")
          + ("" if args.no_picture else f", {out / 'episode.png'}") + f", {out / 'config.toml'}", file=sys.stderr)
    return 0


def viewers_from_args(args) -> list:
    """The episode observers --record, --live and --animate ask for (checked before the episode runs)."""
    observers = []
    if args.record_ppi is not None and not (args.record or args.live):
        raise DexploreError("--record-ppi needs --record FILE.mcap or --live")
    if args.pace is not None and not args.live:
        raise DexploreError("--pace paces the --live view; add --live, or drop --pace")
    if args.record:
        from ..viz.record import EpisodeRecorder

        observers.append(EpisodeRecorder(args.record, ppi_robot=args.record_ppi))
    if args.live:
        from ..viz.live import LiveServer

        pace = 1.0 if args.pace is None else args.pace
        observers.append(LiveServer(port=args.port, pace=pace, ppi_robot=args.record_ppi,
                                    announce=not args.quiet))  # it prints its address once it listens
    if args.animate:
        from ..viz.animate import EpisodeAnimator

        observers.append(EpisodeAnimator(args.animate))
    return observers


def parse_snapshot(spec: str, cfg: EpisodeConfig):
    """'T' or 'T:ROBOT' -> (seconds, robot index), checked against the config."""
    head, _, tail = spec.partition(":")
    try:
        t_s = float(head)
        robot = int(tail) if tail else 0
    except ValueError:
        raise DexploreError(f"--ppi-snapshot {spec}: expected T or T:ROBOT, e.g. 120 or 120:2") from None
    if not 0 <= t_s <= cfg.duration_s:
        raise DexploreError(f"--ppi-snapshot {spec}: time must be within [0, {cfg.duration_s:g}] s")
    if not 0 <= robot < cfg.robots:
        raise DexploreError(f"--ppi-snapshot {spec}: robot must be in [0, {cfg.robots - 1}]")
    from .. import _core

    if not _core.method_traits(cfg.method).ppi:
        with_ppi = [m for m in _core.method_names() if _core.method_traits(m).ppi]
        raise DexploreError(f"--ppi-snapshot: method {cfg.method} has no PPI field; use {' or '.join(with_ppi)}")
    return t_s, robot


def capture_ppi(episode, robot: int) -> dict:
    """What a PPI snapshot shows: the field, the robot's belief and plan, the peer plans it holds."""
    from .. import _core

    return {
        "time_s": round(episode.time_s, 3),
        "robot": robot,
        "field": _core.ppi_field(episode, robot),
        "belief": episode.belief(robot).cells(),
        "resolution": episode.belief_geometry.resolution,
        "position": episode.position(robot),
        "plan": episode.current_plan(robot),
        "peer_plans": [(p.source_id, p.hop_count, round(episode.time_s - p.generation_time_s, 2), p.waypoints)
                       for p in episode.peer_plans(robot)],
    }
