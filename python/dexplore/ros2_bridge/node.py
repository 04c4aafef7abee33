"""The rclpy node of the bridge: ``python -m dexplore.ros2_bridge.node --robot-id 1 --namespace tb3_1``.

Needs ROS 2 (rclpy, sensor_msgs, nav_msgs, tf2_msgs, nav2_msgs): a system ROS 2
with Nav2 (source its setup.bash), or the Jazzy wheels from PyPI (pip install
"dexplore[ros2]", then python -m dexplore.ros2_bridge.build_interfaces).
Everything else of dexplore works without it.

ROS arguments follow ``--ros-args`` as for any ROS 2 node, e.g. a Nav2
namespaced layout, where TF lives on the robot's ``tf`` topic:
``... --namespace tb3_1 --ros-args -r /tf:=tf -r /tf_static:=tf_static``.

Threads: the executor thread runs every ROS callback and the bridge core; an
LCM thread only receives the daemon's goals and hands them over through a
queue and a guard condition (rclpy's ActionClient is not safe to use from
another thread: its goal-response futures can then never complete).
"""
from __future__ import annotations

import argparse
import math
import os
import signal
import sys
from typing import Any, Dict, List, Optional, Tuple

from .. import _core
from ..cli import join_signed_values
from .bridge import BridgeConfig
from .convert import LIDAR_MODELS, LidarModel, Pose2D

SIGNED_VALUE_OPTIONS = ("--odom-origin", "--laser-offset")
#: dexplored's robot_lcm_url default: the robot's own channels stay on this host.
DEFAULT_ROBOT_LCM_URL = _core.DEFAULT_ROBOT_LCM_URL


def _pose(text: str) -> Pose2D:
    try:
        x, y, yaw = (float(v) for v in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected X,Y,YAW (metres, metres, radians), got {text!r}") from None
    if not all(math.isfinite(v) for v in (x, y, yaw)):
        raise argparse.ArgumentTypeError(f"X,Y,YAW must be finite, got {text!r}")
    return Pose2D(x, y, yaw)


def _positive(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be a positive number, got {text!r}")
    return value


def _non_negative(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not (math.isfinite(value) and value >= 0):
        raise argparse.ArgumentTypeError(f"must be a number >= 0, got {text!r}")
    return value


def split_ros_args(argv: List[str]) -> Tuple[List[str], List[str]]:
    """(the bridge's own arguments, the ROS arguments): as rcl reads them, every ``--ros-args`` block up to
    a ``--`` or the end is ROS's (the markers are kept, so rclpy.init can take the list)."""
    own: List[str] = []
    ros: List[str] = []
    inside = False
    for a in argv:
        if a == "--ros-args":
            inside = True
            ros.append(a)
        elif inside and a == "--":
            inside = False
            ros.append(a)
        elif inside:
            ros.append(a)
        else:
            own.append(a)
    return own, ros


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m dexplore.ros2_bridge.node", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--robot-id", type=int, required=True, help="the robot's index in the team (the daemon's robot_id)")
    p.add_argument("--namespace", default="", help="ROS namespace of the robot, e.g. tb3_1 (topics /tb3_1/scan ...)")
    p.add_argument("--frame-prefix", default=None,
                   help="prefix of the robot's TF frames [namespace + '/' if a namespace is given; '' for none]")
    p.add_argument("--map-frame", default="map", help="the team's shared frame, not prefixed [map]")
    p.add_argument("--no-tf", action="store_true",
                   help="no localisation: map -> odom is --odom-origin, published on /tf_static for Nav2")
    p.add_argument("--odom-origin", type=_pose, default=Pose2D(), metavar="X,Y,YAW",
                   help="with --no-tf: the robot's start pose in the shared map, metres and radians [0,0,0]")
    p.add_argument("--laser-offset", type=_pose, default=BridgeConfig.laser_offset, metavar="X,Y,YAW",
                   help="base -> laser until TF has it [-0.032,0,0: TurtleBot3 burger]")
    p.add_argument("--lidar", choices=sorted(LIDAR_MODELS), default=None,
                   help="the lidar's quirks: lds-01 (0.0 is no return), lds-02 (range_min 0, range_max 100) or "
                        "generic [from $LDS_MODEL as TurtleBot3 sets it, else generic]")
    p.add_argument("--range-floor", type=_non_negative, default=None, metavar="M",
                   help="readings below this carry no information [the --lidar model's]")
    p.add_argument("--max-range", type=_positive, default=None, metavar="M",
                   help="clamp the scan's range_max to this [the --lidar model's]")
    p.add_argument("--zero-means", choices=("no-return", "invalid"), default=None,
                   help="a 0.0 reading: free up to the effective range, or no information [the --lidar model's]")
    p.add_argument("--effective-range", type=_positive, default=BridgeConfig.effective_range_m, metavar="M",
                   help="lidar range trusted for mapping, metres [1.5: TurtleBot3 LDS]")
    p.add_argument("--input", choices=("scan", "map"), default="scan", help="send /scan or /map to the daemon [scan]")
    p.add_argument("--map-grid", metavar="W,H,RES,X0,Y0",
                   help="the daemon's grid (its map.*): needed for --input map; goals outside it are refused")
    p.add_argument("--use-sim-time", action="store_true", help="use /clock (same as --ros-args -p use_sim_time:=true)")
    p.add_argument("--robot-lcm-url", default=DEFAULT_ROBOT_LCM_URL, metavar="URL",
                   help="the daemon's robot-side LCM (its robot_lcm_url): host-local, never the radio's "
                        f"[{DEFAULT_ROBOT_LCM_URL}]")
    p.add_argument("--lcm-url", default=None, metavar="URL", help=argparse.SUPPRESS)  # the old flag: refused
    p.add_argument("--max-goal-distance", type=_positive, default=BridgeConfig.max_goal_distance_m, metavar="M",
                   help="refuse daemon goals farther than this from the robot, metres "
                        f"[{BridgeConfig.max_goal_distance_m:g}]; with --map-grid also goals outside the map")
    p.add_argument("--daemon-timeout", type=_non_negative, default=BridgeConfig.daemon_timeout_s, metavar="S",
                   help="no status or goal from the daemon for S seconds (node clock): cancel navigation, the "
                        f"robot stops until the daemon is back; 0 = never [{BridgeConfig.daemon_timeout_s:g}]")
    p.add_argument("--channel-prefix", default=_core.DEFAULT_CHANNEL_PREFIX,
                   help=f"LCM channel prefix [{_core.DEFAULT_CHANNEL_PREFIX}]")
    return p


def lidar_model(args: argparse.Namespace, environ: Optional[Dict[str, str]] = None) -> LidarModel:
    """The --lidar preset (or $LDS_MODEL's), with --range-floor / --max-range / --zero-means on top."""
    environ = os.environ if environ is None else environ
    name = args.lidar
    if name is None:
        env = environ.get("LDS_MODEL", "").strip().lower()
        name = env if env in LIDAR_MODELS else "generic"
    model = LIDAR_MODELS[name]
    changes: Dict[str, Any] = {}
    if args.range_floor is not None:
        changes["range_floor_m"] = args.range_floor
    if args.max_range is not None:
        changes["max_range_m"] = args.max_range
    if args.zero_means is not None:
        changes["zero_is_no_return"] = args.zero_means == "no-return"
    return LidarModel(**{**model.__dict__, **changes})


def parse_args(argv: Optional[List[str]] = None) -> Tuple[argparse.Namespace, List[str]]:
    """(the bridge's options, the ROS arguments for rclpy.init)."""
    own, ros = split_ros_args(list(sys.argv[1:] if argv is None else argv))
    args = build_parser().parse_args(join_signed_values(own, SIGNED_VALUE_OPTIONS))
    if args.map_grid is not None:
        try:
            w, h, res, x0, y0 = args.map_grid.split(",")
            args.map_grid = (int(w), int(h), float(res), float(x0), float(y0))
        except ValueError:
            build_parser().error(f"--map-grid: expected W,H,RES,X0,Y0, got {args.map_grid!r}")
    if args.lcm_url is not None:
        build_parser().error("--lcm-url is the radio's, and the bridge never talks on the radio: give the daemon's "
                             f"robot-side URL with --robot-lcm-url (default {DEFAULT_ROBOT_LCM_URL})")
    if args.input == "map" and args.map_grid is None:
        build_parser().error("--input map needs --map-grid W,H,RES,X0,Y0 (the daemon's map.* settings)")
    return args, ros


def config_from_args(args: argparse.Namespace) -> BridgeConfig:
    ns = args.namespace.strip("/")
    prefix = args.frame_prefix if args.frame_prefix is not None else (f"{ns}/" if ns else "")
    cfg = BridgeConfig(robot_id=args.robot_id, map_frame=args.map_frame, odom_frame=f"{prefix}odom",
                       base_frame=f"{prefix}base_footprint", laser_frame=f"{prefix}base_scan",
                       use_tf=not args.no_tf, odom_origin=args.odom_origin, laser_offset=args.laser_offset,
                       effective_range_m=args.effective_range, lidar=lidar_model(args), input=args.input,
                       channel_prefix=args.channel_prefix, max_goal_distance_m=args.max_goal_distance,
                       daemon_timeout_s=args.daemon_timeout)
    if args.map_grid is not None:
        cfg.map_width, cfg.map_height, cfg.map_resolution = args.map_grid[0], args.map_grid[1], args.map_grid[2]
        cfg.map_origin = (args.map_grid[3], args.map_grid[4])
        cfg.__post_init__()
    return cfg


def ttl_is_zero(url: str) -> bool:
    """Whether an LCM udpm URL keeps its multicast on the host (ttl=0; LCM's own default is 0 too)."""
    if not url.startswith("udpm://"):
        return True  # memq:// and file:// never leave the process
    query = url.partition("?")[2]
    options = dict(item.partition("=")[::2] for item in query.split("&") if item)
    return options.get("ttl", "0") == "0"


def _fail(text: str) -> int:
    print(f"dexplore ros2_bridge: {text}", file=sys.stderr)
    return 2


def main(argv: Optional[List[str]] = None) -> int:
    """Run one robot's bridge until SIGINT or SIGTERM (then cancel its Nav2 goals) or until ROS shuts down;
    2 for bad arguments, no ROS 2 or no LCM."""
    args, ros_args = parse_args(argv)
    try:
        cfg = config_from_args(args)
    except ValueError as err:
        return _fail(str(err))
    try:
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.signals import SignalHandlerOptions

        from .bridge_node import NODE_NAME, BridgeNode
    except ImportError as err:
        return _fail(f"ROS 2 is not available ({err}). Source your ROS 2 setup.bash, or install the wheels: "
                     'pip install "dexplore[ros2]" && python -m dexplore.ros2_bridge.build_interfaces')
    import lcm

    if not ttl_is_zero(args.robot_lcm_url):
        print(f"dexplore ros2_bridge: warning: --robot-lcm-url {args.robot_lcm_url} has no ttl=0: the robot's scans "
              "and goals may leave this host", file=sys.stderr)
    try:
        lcm_bus = lcm.LCM(args.robot_lcm_url)
    except (IOError, OSError, RuntimeError, ValueError) as err:
        return _fail(f"cannot open LCM at {args.robot_lcm_url!r}: {err}")

    # Our own SIGINT/SIGTERM handling: rclpy's would shut the context down before the goal can be cancelled.
    context = rclpy.Context()
    rclpy.init(args=[NODE_NAME, *ros_args], context=context, signal_handler_options=SignalHandlerOptions.NO)
    node = BridgeNode(cfg, lcm_bus, lcm_url=args.robot_lcm_url, context=context, namespace=args.namespace,
                      use_sim_time=args.use_sim_time)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    signal.signal(signal.SIGINT, node.request_stop)
    signal.signal(signal.SIGTERM, node.request_stop)
    try:
        node.spin(executor)
    finally:
        node.shutdown(executor)
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown(context=context)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
