"""The rclpy node of the bridge: ``python -m dexplore.ros2_bridge.node --robot-id 1 --namespace tb3_1``.

Needs a ROS 2 installation (rclpy, tf2_ros, nav2_msgs; e.g. Humble with the
TurtleBot3 and Nav2 packages); everything else of dexplore works without it.
"""
from __future__ import annotations

import argparse
import sys
import threading
from typing import List, Optional

from .bridge import BridgeConfig, BridgeCore
from .convert import Pose2D, yaw_from_quaternion


def _pose(text: str) -> Pose2D:
    x, y, yaw = (float(v) for v in text.split(","))
    return Pose2D(x, y, yaw)


def parse_args(argv: Optional[List[str]] = None) -> argparse.Namespace:
    p = argparse.ArgumentParser(prog="python -m dexplore.ros2_bridge.node", description=__doc__,
                                formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--robot-id", type=int, required=True, help="the robot's index in the team (the daemon's robot_id)")
    p.add_argument("--namespace", default="", help="ROS namespace of the robot, e.g. tb3_1 (topics /tb3_1/scan ...)")
    p.add_argument("--frame-prefix", default=None,
                   help="prefix of the robot's TF frames [namespace + '/' if a namespace is given]")
    p.add_argument("--map-frame", default="map", help="the team's shared frame (not prefixed)")
    p.add_argument("--no-tf", action="store_true", help="no map->odom TF: use --odom-origin")
    p.add_argument("--odom-origin", type=_pose, default=Pose2D(), metavar="X,Y,YAW",
                   help="without TF: the robot's start pose in the shared map, metres and radians")
    p.add_argument("--effective-range", type=float, default=1.5, metavar="M",
                   help="lidar range trusted for mapping, metres (TurtleBot3 LDS: 1.5)")
    p.add_argument("--input", choices=("scan", "map"), default="scan", help="send /scan or /map to the daemon")
    p.add_argument("--map-grid", metavar="W,H,RES,X0,Y0", help="the daemon's grid, for --input map")
    p.add_argument("--lcm-url", default="udpm://239.255.76.67:7667?ttl=1", help="LCM URL (ttl=1: the robots' LAN)")
    p.add_argument("--channel-prefix", default="DX")
    return p.parse_args(argv)


def main(argv: Optional[List[str]] = None) -> int:  # pragma: no cover - needs ROS 2
    args = parse_args(argv)
    try:
        import rclpy
        from nav2_msgs.action import NavigateToPose
        from nav_msgs.msg import OccupancyGrid, Odometry
        from rclpy.action import ActionClient
        from rclpy.node import Node
        from rclpy.qos import qos_profile_sensor_data
        from sensor_msgs.msg import LaserScan
        from tf2_ros import Buffer, TransformListener
    except ImportError as err:
        print(f"dexplore ros2_bridge: ROS 2 is not available ({err}); source your ROS 2 setup.bash", file=sys.stderr)
        return 2
    import lcm

    ns = args.namespace.strip("/")
    prefix = args.frame_prefix if args.frame_prefix is not None else (f"{ns}/" if ns else "")
    cfg = BridgeConfig(robot_id=args.robot_id, map_frame=args.map_frame, odom_frame=f"{prefix}odom",
                       base_frame=f"{prefix}base_footprint", laser_frame=f"{prefix}base_scan", use_tf=not args.no_tf,
                       odom_origin=args.odom_origin, effective_range_m=args.effective_range, input=args.input,
                       channel_prefix=args.channel_prefix)
    if args.map_grid:
        w, h, res, x0, y0 = args.map_grid.split(",")
        cfg.map_width, cfg.map_height, cfg.map_resolution, cfg.map_origin = int(w), int(h), float(res), (float(x0), float(y0))

    rclpy.init()
    node = Node("dexplore_bridge", namespace=ns or None)
    tf_buffer = Buffer()
    TransformListener(tf_buffer, node)
    nav = ActionClient(node, NavigateToPose, "navigate_to_pose")
    lc = lcm.LCM(args.lcm_url)

    class Layer:
        def now(self):
            t = node.get_clock().now().to_msg()
            return t.sec, t.nanosec

        def lookup_pose(self, target, source):
            try:
                tf = tf_buffer.lookup_transform(target, source, rclpy.time.Time())
            except Exception:  # noqa: BLE001 - tf2 raises several types; all mean "not yet"
                return None
            t, q = tf.transform.translation, tf.transform.rotation
            return Pose2D(t.x, t.y, yaw_from_quaternion(q.x, q.y, q.z, q.w))

        def send_goal(self, pose):
            goal = NavigateToPose.Goal()
            goal.pose.header.frame_id = pose["frame_id"]
            goal.pose.header.stamp.sec, goal.pose.header.stamp.nanosec = pose["sec"], pose["nanosec"]
            goal.pose.pose.position.x, goal.pose.pose.position.y, goal.pose.pose.position.z = pose["position"]
            o = goal.pose.pose.orientation
            o.x, o.y, o.z, o.w = pose["orientation"]
            if not nav.wait_for_server(timeout_sec=0.5):
                node.get_logger().warning("navigate_to_pose is not available; is Nav2 running?")
            return nav.send_goal_async(goal)

        def cancel_goal(self, handle):
            def cancel(future):
                goal_handle = future.result()
                if goal_handle is not None and goal_handle.accepted:
                    goal_handle.cancel_goal_async()
            handle.add_done_callback(cancel)

        def log(self, text):
            node.get_logger().info(text)

    lock = threading.Lock()
    core = BridgeCore(cfg, Layer(), lambda channel, data: lc.publish(channel, data))

    def guarded(fn):
        def call(msg):
            with lock:
                fn(msg)
        return call

    node.create_subscription(Odometry, "odom", guarded(core.on_odom), 20)
    node.create_subscription(LaserScan, "scan", guarded(core.on_scan), qos_profile_sensor_data)
    if cfg.input == "map":
        node.create_subscription(OccupancyGrid, "map", guarded(core.on_map), 1)
    lc.subscribe(core.channels["goal"], lambda channel, data: guarded(core.on_goal)(data))
    stop = threading.Event()

    def lcm_loop():
        while not stop.is_set():
            lc.handle_timeout(100)

    thread = threading.Thread(target=lcm_loop, daemon=True)
    thread.start()
    node.get_logger().info(f"bridging robot {cfg.robot_id} ({ns or 'no namespace'}) to LCM {args.lcm_url}")
    try:
        rclpy.spin(node)
    except KeyboardInterrupt:
        pass
    finally:
        stop.set()
        thread.join(timeout=1.0)
        node.destroy_node()
        rclpy.shutdown()
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
