"""An end-to-end run of the ROS 2 bridge over real rclpy and DDS: ``python ros2_scenario.py CONFIG_JSON``.

Run inside a private network namespace (LCM multicast and DDS discovery stay on
its loopback). It starts a real ``dexplored`` and the bridge's ``main()`` as a
process (``python -m dexplore.ros2_bridge.node``), and plays the robot's side in
this process:

- a TurtleBot3: Odometry on ``<ns>/odom``, LDS-01-shaped LaserScan on
  ``<ns>/scan`` (0.0 for no return) from a simulated forest, prefixed frames,
  TF ``odom -> base_footprint`` and the static ``base_footprint -> base_scan``
  on the configured TF topics, and, when it "localises" (as AMCL would),
  ``map -> odom`` at 10 Hz on the dynamic TF topic; ``/clock`` with sim time;
- Nav2: a NavigateToPose action server on ``<ns>/navigate_to_pose`` that
  accepts goals, drives the robot to them, preempts a running goal when a new
  one arrives (aborting the old one, as Nav2's action server does), aborts the
  goals it is told to, and sends feedback and results. In the last
  ``freeze_last_s`` it lets no goal end, so one is running when the bridge stops.

The map frame is the world's shifted by ``map_offset`` (world = map + offset),
so a robot can start at negative map coordinates. ``{odom_origin}`` in the
bridge's arguments becomes the robot's start pose in the map (``X,Y,YAW``).

It prints one JSON line: what Nav2 saw (goals, cancels, preemptions), what
the daemon said (statuses, goals, results from the bridge), the bridge's poses
and scans against the true poses at their stamps, and how the bridge ended.
"""
from __future__ import annotations

import json
import math
import os
import signal
import subprocess
import sys
import threading
import time

import lcm
import numpy as np
import rclpy
from builtin_interfaces.msg import Time
from geometry_msgs.msg import TransformStamped
from nav2_msgs.action import NavigateToPose
from nav_msgs.msg import Odometry
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import LaserScan
from tf2_msgs.msg import TFMessage

from dexplore import _core, make_world
from dexplore.msgs import goal_result_t, goal_t, pose_t, scan_t, status_t
from dexplore.swarm.binaries import daemon_env, find_dexplored

SPEED_MPS, TURN_RADPS = 0.15, 1.5  # slower than the daemon thinks (0.22): it changes its mind en route
LASER_OFFSET_X = -0.032  # TurtleBot3 burger: the LDS sits 32 mm behind the base centre


def quaternion(yaw):
    return 0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2)


class Robot:
    """The TurtleBot3's body: a pose in the world, driven towards a target by turning and going."""

    def __init__(self, world, start_world):
        self.world = world
        self.pose = np.array([start_world[0], start_world[1], 0.0])
        self.target = None  # world x, y
        self.lock = threading.Lock()

    def free(self, x, y):
        g = self.world.truth.geometry
        c = g.world_to_cell(np.array([x, y]))
        return 0 <= c[0] < g.width and 0 <= c[1] < g.height and self.world.truth.cells()[c[1], c[0]] == 1

    def step(self, dt):
        with self.lock:
            if self.target is None:
                return
            dx, dy = self.target[0] - self.pose[0], self.target[1] - self.pose[1]
            if math.hypot(dx, dy) < 0.05:
                return
            heading = math.atan2(dy, dx)
            turn = math.atan2(math.sin(heading - self.pose[2]), math.cos(heading - self.pose[2]))
            if abs(turn) > 0.2:
                self.pose[2] += max(-TURN_RADPS * dt, min(TURN_RADPS * dt, turn))
                return
            self.pose[2] += turn
            step = min(SPEED_MPS * dt, math.hypot(dx, dy))
            nx, ny = self.pose[0] + step * math.cos(self.pose[2]), self.pose[1] + step * math.sin(self.pose[2])
            if self.free(nx, ny):
                self.pose[0], self.pose[1] = nx, ny

    def distance_to_target(self):
        with self.lock:
            if self.target is None:
                return math.inf
            return math.hypot(self.target[0] - self.pose[0], self.target[1] - self.pose[1])


class TurtleBot(Node):
    """Odometry, scans and TF of one TurtleBot3, at sim time from /clock."""

    def __init__(self, cfg, robot, world):
        super().__init__("fake_turtlebot", namespace=cfg["namespace"])
        self.cfg, self.robot, self.world = cfg, robot, world
        self.prefix = cfg["namespace"] + "/"
        self.sim_t = float(cfg["sim_start_s"])
        self.offset = np.array(cfg["map_offset"])  # world = map + offset
        self.odom_origin = np.array(cfg["odom_origin"])  # map_T_odom (x, y, yaw)
        self.lidar = _core.Lidar(_core.LidarParams(360, 3.5), world.truth.geometry)
        sensor = QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT)
        self.odom_pub = self.create_publisher(Odometry, "odom", 10)   # reliable, as turtlebot3_node
        self.scan_pub = self.create_publisher(LaserScan, "scan", sensor)
        self.tf_pub = self.create_publisher(TFMessage, cfg["tf_topic"], 100)
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.tf_static_pub = self.create_publisher(TFMessage, cfg["tf_static_topic"], latched)
        self.clock_pub = self.create_publisher(Clock, "/clock", 10)
        self.statics_seen = []
        self.create_subscription(TFMessage, "/tf_static", self.on_static, latched)
        if cfg["namespace"]:
            self.create_subscription(TFMessage, "tf_static", self.on_static, latched)
        self.truth_base, self.truth_laser = {}, {}  # utime -> map pose at that stamp
        msg = TFMessage(transforms=[self.transform(self.prefix + "base_footprint", self.prefix + "base_scan",
                                                   LASER_OFFSET_X, 0.0, 0.0, self.stamp())])
        self.tf_static_pub.publish(msg)
        # One (mutually exclusive) callback group: a scan never sees a half-updated pose.
        self.create_timer(1 / 30, self.on_odom_tick)
        self.create_timer(1 / 5, self.on_scan_tick)
        if cfg["localisation"]:
            self.create_timer(1 / 10, self.on_localisation_tick)

    def stamp(self):
        ns = int(round(self.sim_t * 1e9))
        return Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000)

    def transform(self, parent, child, x, y, yaw, stamp):
        t = TransformStamped()
        t.header.stamp, t.header.frame_id, t.child_frame_id = stamp, parent, child
        t.transform.translation.x, t.transform.translation.y = float(x), float(y)
        r = t.transform.rotation
        r.x, r.y, r.z, r.w = quaternion(yaw)
        return t

    def on_static(self, msg):
        for t in msg.transforms:
            q = t.transform.rotation
            yaw = math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z))
            self.statics_seen.append([t.header.frame_id, t.child_frame_id, t.transform.translation.x,
                                      t.transform.translation.y, yaw])

    def on_localisation_tick(self):
        x, y, yaw = self.odom_origin
        self.tf_pub.publish(TFMessage(transforms=[self.transform("map", self.prefix + "odom", x, y, yaw,
                                                                 self.stamp())]))

    def map_pose(self):
        with self.robot.lock:
            x, y, yaw = self.robot.pose
        return x - self.offset[0], y - self.offset[1], yaw

    def odom_pose(self):
        """The base in the odom frame: odom_T_base = (map_T_odom)^-1 map_T_base."""
        x, y, yaw = self.map_pose()
        ox, oy, oyaw = self.odom_origin
        c, s = math.cos(oyaw), math.sin(oyaw)
        dx, dy = x - ox, y - oy
        return c * dx + s * dy, -s * dx + c * dy, yaw - oyaw

    def on_odom_tick(self):
        self.sim_t += 1 / 30
        self.clock_pub.publish(Clock(clock=self.stamp()))
        self.robot.step(1 / 30)
        x, y, yaw = self.odom_pose()
        stamp = self.stamp()
        m = Odometry()
        m.header.stamp, m.header.frame_id, m.child_frame_id = stamp, self.prefix + "odom", self.prefix + "base_footprint"
        m.pose.pose.position.x, m.pose.pose.position.y = x, y
        o = m.pose.pose.orientation
        o.x, o.y, o.z, o.w = quaternion(yaw)
        self.odom_pub.publish(m)
        self.tf_pub.publish(TFMessage(transforms=[self.transform(self.prefix + "odom", self.prefix + "base_footprint",
                                                                 x, y, yaw, stamp)]))
        self.truth_base[stamp.sec * 1_000_000 + stamp.nanosec // 1000] = self.map_pose()

    def on_scan_tick(self):
        with self.robot.lock:
            wx, wy, yaw = self.robot.pose
        laser = np.array([wx + LASER_OFFSET_X * math.cos(yaw), wy + LASER_OFFSET_X * math.sin(yaw)])
        ranges = self.lidar.ranges(self.world.truth, laser)  # beam k at world angle 2 pi k / 360
        ranges = np.where(ranges >= 3.5 - 1e-9, 0.0, ranges)  # LDS-01: no return reads 0.0
        m = LaserScan()
        m.header.stamp, m.header.frame_id = self.stamp(), self.prefix + "base_scan"
        self.truth_laser[m.header.stamp.sec * 1_000_000 + m.header.stamp.nanosec // 1000] = (
            laser[0] - self.offset[0], laser[1] - self.offset[1], yaw)
        m.angle_increment = 2 * math.pi / 360
        m.angle_min = -yaw  # beam k points along world angle 2 pi k / 360 whatever the heading
        m.angle_max = m.angle_min + 359 * m.angle_increment
        m.range_min, m.range_max = 0.12, 3.5
        m.ranges = ranges.astype(np.float32).tolist()
        self.scan_pub.publish(m)


class Nav2(Node):
    """NavigateToPose as bt_navigator serves it, reduced to what the bridge sees."""

    def __init__(self, cfg, robot):
        super().__init__("fake_bt_navigator", namespace=cfg["namespace"])
        self.cfg, self.robot = cfg, robot
        self.offset = np.array(cfg["map_offset"])
        self.lock = threading.Lock()
        self.goals, self.cancels, self.events = [], [], []
        self.active = None  # index into goals
        self.abort_goals = set(cfg["abort_goals"])
        self.freeze_at = time.monotonic() + cfg["duration_s"] - cfg["freeze_last_s"]
        self.server = ActionServer(self, NavigateToPose, "navigate_to_pose", execute_callback=self.execute,
                                   goal_callback=self.on_goal, cancel_callback=self.on_cancel,
                                   handle_accepted_callback=self.on_accepted, callback_group=ReentrantCallbackGroup())

    def on_goal(self, request):
        p = request.pose
        with self.lock:
            self.goals.append({"x": p.pose.position.x, "y": p.pose.position.y, "frame": p.header.frame_id,
                               "stamp_s": p.header.stamp.sec + p.header.stamp.nanosec * 1e-9,
                               "while_active": self.active is not None, "outcome": None})
        return GoalResponse.ACCEPT

    def on_accepted(self, handle):
        with self.lock:
            index = len(self.goals) - 1
            if self.active is not None:
                self.goals[self.active]["preempted"] = True
            self.active = index
            g = self.goals[index]
            with self.robot.lock:
                self.robot.target = (g["x"] + self.offset[0], g["y"] + self.offset[1])
        handle.index = index
        handle.execute()

    def on_cancel(self, handle):
        with self.lock:
            self.cancels.append({"goal": getattr(handle, "index", None), "t": time.monotonic(),
                                 "active": self.active})
        return CancelResponse.ACCEPT

    def execute(self, handle):
        index = handle.index
        result = NavigateToPose.Result()
        while True:
            with self.lock:
                g = self.goals[index]
                preempted = g.get("preempted", False)
            if preempted:
                handle.abort()  # Nav2's action server ends the old goal when a new one preempts it
                g["outcome"] = "preempted"
                return result
            if handle.is_cancel_requested:
                handle.canceled()
                g["outcome"] = "canceled"
                with self.lock:
                    if self.active == index:
                        self.active = None
                        with self.robot.lock:
                            self.robot.target = None
                return result
            frozen = time.monotonic() > self.freeze_at
            if index in self.abort_goals and not frozen:
                result.error_code, result.error_msg = 9000, "fake bt_navigator: no valid path"
                handle.abort()
                g["outcome"] = "aborted"
                with self.lock:
                    self.active = None
                return result
            remaining = self.robot.distance_to_target()
            if remaining < 0.15 and not frozen:
                handle.succeed()
                g["outcome"] = "succeeded"
                with self.lock:
                    if self.active == index:
                        self.active = None
                return result
            feedback = NavigateToPose.Feedback()
            feedback.distance_remaining = float(remaining)
            handle.publish_feedback(feedback)
            time.sleep(0.1)


def errors(received, truth):
    """[matched, max position error (m), max heading error (rad)] of the bridge's poses against the truth."""
    matched, dp, dyaw = 0, 0.0, 0.0
    for utime, x, y, yaw in received:
        t = truth.get(utime)
        if t is None:
            continue
        matched += 1
        dp = max(dp, math.hypot(x - t[0], y - t[1]))
        dyaw = max(dyaw, abs(math.atan2(math.sin(yaw - t[2]), math.cos(yaw - t[2]))))
    return [matched, dp, dyaw]


def main():
    cfg = json.loads(sys.argv[1])
    world = make_world("forest", seed=1)
    g = world.truth.geometry
    url = _core.DEFAULT_ROBOT_LCM_URL  # the daemon's robot side: the bridge never talks on the radio
    offset = np.array(cfg["map_offset"])
    start_map = np.array(world.default_start) - offset
    cfg["odom_origin"] = [float(start_map[0]), float(start_map[1]), float(cfg.get("odom_yaw", 0.0))]
    env = dict(os.environ)
    daemon = subprocess.Popen(
        [str(find_dexplored()), "--robot-lcm-url", url, "--set", f"map.width={g.width}", "--set", f"map.height={g.height}",
         "--set", f"map.resolution={g.resolution}", "--set", f"map.origin_x={-offset[0]}",
         "--set", f"map.origin_y={-offset[1]}", "--set", "radio=direct", "--set", "method=dmce+ppi+mh",
         "--set", "clock=sim",  # the scenario's ROS clock is a simulator's (use_sim_time), from 1000 s
         "--set", "robot.speed_mps=0.22", "--set", "robot.diameter_m=0.3", *cfg.get("daemon_args", [])],
        env=daemon_env(env), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    lc = lcm.LCM(url)
    seen = {"status": [], "goals": [], "results": [], "poses": [], "scans": []}

    def on_pose(channel, data):
        m = pose_t.decode(data)
        seen["poses"].append([m.utime, m.x, m.y, m.yaw])

    def on_scan(channel, data):
        m = scan_t.decode(data)
        seen["scans"].append([m.utime, m.x, m.y, m.yaw])

    lc.subscribe("DX0_POSE", on_pose)
    lc.subscribe("DX0_SCAN", on_scan)

    def on_status(channel, data):
        s = status_t.decode(data)
        seen["status"].append({"ticks": s.ticks, "known": s.known_cells, "decisions": s.decisions, "errors": s.errors,
                               "unreachable": s.goals_unreachable, "rejects": list(s.rejects), "utime": s.utime})

    lc.subscribe("DX0_STATUS", on_status)
    lc.subscribe("DX0_GOAL", lambda ch, d: seen["goals"].append(
        (lambda m: {"sequence": m.sequence, "state": m.state, "x": m.x, "y": m.y, "t": time.monotonic()})(
            goal_t.decode(d))))
    lc.subscribe("DX0_GOAL_RESULT", lambda ch, d: seen["results"].append(
        (lambda m: {"sequence": m.sequence, "outcome": m.outcome, "code": m.error_code, "reason": m.reason,
                    "utime": m.utime})(goal_result_t.decode(d))))
    stop = threading.Event()

    def lcm_loop():
        while not stop.is_set():
            lc.handle_timeout(50)

    threading.Thread(target=lcm_loop, daemon=True).start()
    origin = ",".join(f"{v:g}" for v in cfg["odom_origin"])
    bridge_cmd = [sys.executable, "-m", "dexplore.ros2_bridge.node", "--robot-id", "0", "--namespace",
                  cfg["namespace"], "--robot-lcm-url", url, "--effective-range", "3.5",
                  *(a.replace("{odom_origin}", origin) for a in cfg["bridge_args"])]
    bridge = subprocess.Popen(bridge_cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)

    rclpy.init()
    robot = Robot(world, world.default_start)
    bot, nav = TurtleBot(cfg, robot, world), Nav2(cfg, robot)
    executor = MultiThreadedExecutor(num_threads=4)
    executor.add_node(bot)
    executor.add_node(nav)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    died = {}
    if "kill_daemon_at_s" in cfg:
        # The daemon dies without a word (SIGKILL) while Nav2 drives to its goal: the bridge's watchdog must stop
        # the robot. Killed once a goal is active (waiting at most 10 s more for one).
        begin = time.monotonic()
        time.sleep(cfg["kill_daemon_at_s"])
        deadline = time.monotonic() + 10.0
        while time.monotonic() < deadline:
            with nav.lock:
                if nav.active is not None:
                    break
            time.sleep(0.05)
        with nav.lock:
            died["active_at_kill"] = nav.active
        died["kill_t"] = time.monotonic()
        daemon.kill()
        time.sleep(max(0.0, cfg["duration_s"] - (time.monotonic() - begin) - 1.0))
        with robot.lock:
            pose_before = robot.pose.copy()
        time.sleep(1.0)
        with robot.lock:
            died["target_at_end"] = robot.target
            died["moved_last_s"] = float(np.hypot(*(robot.pose[:2] - pose_before[:2])))
    else:
        time.sleep(cfg["duration_s"])
    with nav.lock:
        cancels_before_shutdown = list(nav.cancels)
        active_at_shutdown = nav.active
    shutdown_t = time.monotonic()
    bridge.send_signal(signal.SIGINT)
    try:
        bridge_out, _ = bridge.communicate(timeout=15)
    except subprocess.TimeoutExpired:
        bridge.kill()
        bridge_out, _ = bridge.communicate()
    time.sleep(0.5)  # the cancel's execute loop ends
    daemon.send_signal(signal.SIGINT)
    try:
        _, daemon_err = daemon.communicate(timeout=10)
    except subprocess.TimeoutExpired:
        daemon.kill()
        _, daemon_err = daemon.communicate()
    stop.set()
    with nav.lock:
        report = {
            "nav_goals": nav.goals, "cancels": nav.cancels, "cancels_before_shutdown": cancels_before_shutdown,
            "active_at_shutdown": active_at_shutdown, "shutdown_t": shutdown_t, "statics_seen": bot.statics_seen,
            "odom_origin": cfg["odom_origin"], "pose_errors": errors(seen["poses"], bot.truth_base),
            "scan_errors": errors(seen["scans"], bot.truth_laser),
            "status": seen["status"], "daemon_goals": seen["goals"], "results": seen["results"],
            "bridge_rc": bridge.returncode, "bridge_out": bridge_out[-4000:], "daemon_err": daemon_err[-4000:],
            "sim_start_s": cfg["sim_start_s"], "sim_end_s": bot.sim_t, "daemon_rc": daemon.returncode, **died,
        }
    executor.shutdown()
    spinner.join(timeout=5.0)
    rclpy.try_shutdown()
    print(json.dumps(report), flush=True)
    # No interpreter teardown: under load rclpy's executor threads can still be winding down at
    # exit and abort the process ("terminate called without an active exception") after the report.
    os._exit(0)


if __name__ == "__main__":
    main()
