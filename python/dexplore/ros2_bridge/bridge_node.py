"""The rclpy node around :class:`.bridge.BridgeCore`; :mod:`.node` parses the command line and runs it.

Importing this module imports rclpy and the message packages, so only
:func:`.node.main` does, once the arguments are checked.
"""
from __future__ import annotations

import collections
import threading
import time
from typing import TYPE_CHECKING, Any, Callable, Dict, List, Optional, Set, Tuple

from geometry_msgs.msg import TransformStamped
from nav2_msgs.action import NavigateToPose
from nav_msgs.msg import OccupancyGrid, Odometry
from rclpy.action import ActionClient
from rclpy.context import Context
from rclpy.executors import Executor, ExternalShutdownException
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy, qos_profile_sensor_data
from sensor_msgs.msg import LaserScan
from tf2_msgs.msg import TFMessage

from .bridge import BridgeConfig, BridgeCore
from .convert import Pose2D, quaternion_from_yaw

if TYPE_CHECKING:
    import lcm

NODE_NAME = "dexplore_bridge"
TIMER_PERIOD_S = 0.2
SPIN_TIMEOUT_S = 0.1
CANCEL_WAIT_S = 1.0  # wall clock on exit: /clock may have stopped
MAX_QUEUED_GOALS = 64
ERRORS_LOGGED_PER_CALLBACK = 3


class BridgeNode(Node):
    """One robot's bridge as a ROS 2 node: the constructor wires topics, the Nav2 action client, the timer and
    the LCM goal channel to a :class:`BridgeCore`, and the callbacks hand their messages to it. The node is also
    the core's :class:`.bridge.RosLayer` (clock, action client, logging).

    Threads: the executor runs every ROS callback and the core; the LCM thread (started by :meth:`spin`) only
    queues the daemon's goals and triggers a guard condition, because rclpy's ActionClient is not safe to use
    from another thread. A callback that raises is logged and counted, never propagated: the bridge must live
    on to cancel its goals on exit.
    """

    def __init__(self, config: BridgeConfig, lcm_bus: "lcm.LCM", *, lcm_url: str, context: Context,
                 namespace: str = "", use_sim_time: bool = False):
        """`lcm_bus` is open on `lcm_url` (which the start-up line names); `context` is initialised, without
        rclpy's signal handlers (see :meth:`request_stop`)."""
        namespace = namespace.strip("/")
        # The settings are the command line's (in `config`); the only ROS parameter the node sets is use_sim_time.
        overrides = [Parameter("use_sim_time", Parameter.Type.BOOL, True)] if use_sim_time else []
        super().__init__(NODE_NAME, namespace=namespace or None, context=context, parameter_overrides=overrides)
        self._lcm = lcm_bus
        self._callback_failures: Dict[str, int] = {}
        self._goal_handles: Dict[int, Any] = {}  # token -> ClientGoalHandle of an accepted goal, until its result
        self._cancel_on_accept: Set[int] = set()  # tokens cancelled before their response came
        self._cancel_futures: List[Any] = []
        self._navigate_to_pose = ActionClient(self, NavigateToPose, "navigate_to_pose")
        self._core = BridgeCore(config, self, lcm_bus.publish)

        # Daemon goals: received on the LCM thread, taken on the executor's.
        self._queued_goals: "collections.deque[bytes]" = collections.deque(maxlen=MAX_QUEUED_GOALS)
        self._goals_waiting = self.create_guard_condition(self._logging_errors("goal", self._take_queued_goals))
        lcm_bus.subscribe(self._core.channels["goal"], self._on_lcm_goal)
        # The daemon's heartbeat, for the core's watchdog: only the newest matters.
        self._latest_status: Optional[bytes] = None
        lcm_bus.subscribe(self._core.channels["status"], self._on_lcm_status)
        self._stop = threading.Event()
        self._lcm_thread = threading.Thread(target=self._receive_lcm, name="lcm", daemon=True)

        # Sensors: best effort matches both best-effort and reliable publishers.
        self.create_subscription(Odometry, "odom", self._logging_errors("odom", self._core.on_odom),
                                 qos_profile_sensor_data)
        if config.input == "scan":
            self.create_subscription(LaserScan, "scan", self._logging_errors("scan", self._core.on_scan),
                                     qos_profile_sensor_data)
        else:
            # map_server and slam_toolbox publish once, latched: only a transient-local subscription gets it.
            latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                                 durability=DurabilityPolicy.TRANSIENT_LOCAL)
            self.create_subscription(OccupancyGrid, "map", self._logging_errors("map", self._core.on_map), latched)
        # TF as tf2_ros' TransformListener: absolute /tf and /tf_static (remap them for a namespaced Nav2).
        self.create_subscription(TFMessage, "/tf", self._logging_errors("tf", self._on_tf), QoSProfile(depth=100))
        static_qos = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE,
                                durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.create_subscription(TFMessage, "/tf_static", self._logging_errors("tf_static", self._on_tf_static),
                                 static_qos)
        statics = self._core.static_transforms()
        if statics:
            self._publish_static_transforms(statics, static_qos)
        self.create_timer(TIMER_PERIOD_S, self._logging_errors("timer", self._core.on_timer))
        self.get_logger().info(f"bridging robot {config.robot_id} ({namespace or 'no namespace'}; frames "
                               f"{config.odom_frame}, {config.base_frame}, {config.laser_frame} in "
                               f"{config.map_frame}) to LCM {lcm_url}")

    # -- running ---------------------------------------------------------------------------------------------
    def spin(self, executor: Executor) -> None:
        """Start the LCM thread and spin `executor` (which has this node) until :meth:`request_stop` or until
        ROS shuts down (e.g. a launch file). Call :meth:`shutdown` after it, also when it raises."""
        self._lcm_thread.start()
        try:
            while not self._stop.is_set() and self.context.ok():
                executor.spin_once(timeout_sec=SPIN_TIMEOUT_S)
        except ExternalShutdownException:
            pass  # someone else shut ROS down: nothing left to cancel with

    def request_stop(self, signum: Any = None, frame: Any = None) -> None:  # noqa: ARG002
        """Make :meth:`spin` return; safe from a signal handler (signal.signal(SIGINT, node.request_stop))."""
        self._stop.set()
        self._goals_waiting.trigger()

    def shutdown(self, executor: Executor) -> None:
        """On exit: stop taking goals from the daemon, cancel the goals Nav2 has (spinning `executor` up to
        CANCEL_WAIT_S for the cancels to go out and be answered), log the counts. The node stays to be
        destroyed."""
        self._stop.set()
        if self._lcm_thread.is_alive():
            self._lcm_thread.join(timeout=1.0)
        if self.context.ok():
            self._core.shutdown()
            deadline = time.monotonic() + CANCEL_WAIT_S
            try:
                while self.context.ok() and self._cancels_pending() and time.monotonic() < deadline:
                    executor.spin_once(timeout_sec=0.05)
            except ExternalShutdownException:
                pass
        self.get_logger().info("stopping: " + ", ".join(f"{k} {v}" for k, v in self._core.counts.items() if v))

    def _cancels_pending(self) -> bool:
        return bool(self._cancel_on_accept) or any(not f.done() for f in self._cancel_futures)

    # -- RosLayer: what the core calls ---------------------------------------------------------------------
    def now(self) -> Tuple[int, int]:
        """The node clock's time (sec, nanosec): sim time with use_sim_time."""
        sec, nanosec = self.get_clock().now().seconds_nanoseconds()
        return int(sec), int(nanosec)

    def server_ready(self) -> bool:
        """Whether Nav2's navigate_to_pose server is there."""
        return self._navigate_to_pose.server_is_ready()

    def send_goal(self, token: int, pose: Dict[str, Any]) -> None:
        """Send a NavigateToPose goal; its response and result go to the core under `token`."""
        goal = NavigateToPose.Goal()
        goal.pose.header.frame_id = pose["frame_id"]
        goal.pose.header.stamp.sec, goal.pose.header.stamp.nanosec = pose["sec"], pose["nanosec"]
        goal.pose.pose.position.x, goal.pose.pose.position.y, goal.pose.pose.position.z = pose["position"]
        o = goal.pose.pose.orientation
        o.x, o.y, o.z, o.w = pose["orientation"]
        on_response = self._logging_errors("goal response", lambda f: self._on_goal_response(token, f))
        self._navigate_to_pose.send_goal_async(goal).add_done_callback(on_response)

    def cancel_goal(self, token: int) -> None:
        """Cancel the goal sent with `token`, or, if Nav2 has not answered it yet, as soon as it accepts it."""
        handle = self._goal_handles.get(token)
        if handle is None:
            self._cancel_on_accept.add(token)
        else:
            self._cancel(handle)

    def log(self, text: str) -> None:
        """Log one line at info level."""
        self.get_logger().info(text)

    # -- callbacks -------------------------------------------------------------------------------------------
    def _logging_errors(self, what: str, fn: Callable[..., Any]) -> Callable[..., Any]:
        """`fn` as a callback that logs (the first few) and counts its exceptions instead of raising them."""
        def call(*args):
            try:
                return fn(*args)
            except Exception as err:  # noqa: BLE001
                self._callback_failures[what] = self._callback_failures.get(what, 0) + 1
                if self._callback_failures[what] <= ERRORS_LOGGED_PER_CALLBACK:
                    self.get_logger().error(f"{what}: {type(err).__name__}: {err} "
                                            f"(ignored; {self._callback_failures[what]} so far)")
        return call

    def _on_tf(self, msg: TFMessage) -> None:
        self._core.on_tf(msg, static=False)

    def _on_tf_static(self, msg: TFMessage) -> None:
        self._core.on_tf(msg, static=True)

    def _receive_lcm(self) -> None:
        """The LCM thread."""
        while not self._stop.is_set():
            self._lcm.handle_timeout(100)

    def _on_lcm_goal(self, channel: str, data: bytes) -> None:  # noqa: ARG002 - on the LCM thread
        self._queued_goals.append(data)
        self._goals_waiting.trigger()

    def _on_lcm_status(self, channel: str, data: bytes) -> None:  # noqa: ARG002 - on the LCM thread
        self._latest_status = data
        self._goals_waiting.trigger()

    def _take_queued_goals(self) -> None:
        status, self._latest_status = self._latest_status, None
        if status is not None:
            self._core.on_status(status)
        while self._queued_goals:
            self._core.on_goal(self._queued_goals.popleft())

    def _on_goal_response(self, token: int, future: Any) -> None:
        try:
            handle = future.result()
        except Exception as err:  # noqa: BLE001 - a failed request is a rejection to the core
            self.get_logger().warning(f"sending goal failed: {err}")
            handle = None
        accepted = handle is not None and handle.accepted
        if accepted:
            self._goal_handles[token] = handle
            if token in self._cancel_on_accept:
                self._cancel(handle)
            on_result = self._logging_errors("goal result", lambda f: self._on_goal_result(token, f))
            handle.get_result_async().add_done_callback(on_result)
        self._cancel_on_accept.discard(token)
        self._core.on_goal_response(token, accepted)

    def _on_goal_result(self, token: int, future: Any) -> None:
        self._goal_handles.pop(token, None)
        try:
            response = future.result()
        except Exception as err:  # noqa: BLE001 - the core re-sends a goal whose result is lost
            self.get_logger().warning(f"goal result failed: {err}")
            self._core.on_goal_result(token, 0)
            return
        result = response.result  # Humble's result is std_msgs/Empty: no error_code, no error_msg
        self._core.on_goal_result(token, int(response.status), int(getattr(result, "error_code", 0)),
                                  str(getattr(result, "error_msg", "")))

    def _cancel(self, handle: Any) -> None:
        self._cancel_futures[:] = [f for f in self._cancel_futures if not f.done()]
        self._cancel_futures.append(handle.cancel_goal_async())

    def _publish_static_transforms(self, statics: List[Tuple[str, str, Pose2D]], qos: QoSProfile) -> None:
        """Once, latched (the publisher stays with the node): without TF, map -> odom for Nav2."""
        publisher = self.create_publisher(TFMessage, "/tf_static", qos)
        msg = TFMessage()
        stamp = self.get_clock().now().to_msg()
        for parent, child, pose in statics:
            t = TransformStamped()
            t.header.stamp, t.header.frame_id, t.child_frame_id = stamp, parent, child
            t.transform.translation.x, t.transform.translation.y = pose.x, pose.y
            r = t.transform.rotation
            r.x, r.y, r.z, r.w = quaternion_from_yaw(pose.yaw)
            msg.transforms.append(t)
        publisher.publish(msg)
