"""The bridge logic between one robot's ROS 2 graph and its dexplored, written
against a small ROS-layer interface (time, the Nav2 action) so it runs
unchanged under rclpy (:mod:`.bridge_node`) and under a fake in tests.

Everything here runs on one thread (the node's executor): ROS callbacks,
goals from the daemon (handed over from the LCM thread) and the action's
responses. Messages are duck-typed: anything with the fields of
nav_msgs/Odometry, sensor_msgs/LaserScan, nav_msgs/OccupancyGrid or
tf2_msgs/TFMessage works.

Goals. The daemon names its start in every goal (goal_t.instance_id, random per
start): within one instance only a higher sequence is a new goal, and one more
than ``max_sequence_jump`` ahead is refused (a forged 2^63-1 cannot silence the
daemon's later goals); a new instance id is a restarted daemon, whose sequences
start over. A goal outside the shared map (``map_width`` ... from --map-grid),
or farther than ``max_goal_distance_m`` from the robot, is refused and counted:
the robot is not driven there. Each new goal from the daemon becomes a NavigateToPose goal sent
without cancelling the previous one: Nav2 preempts a running goal itself, and
a cancel right before a new goal stops the robot (and can end the new goal
too). A goal whose point did not move (the daemon re-plans its path to the
same point) is not re-sent. Goals are cancelled only on an idle or stop goal
and on shutdown; a goal that follows a cancel waits for the cancelled goal's
result (Nav2 ends every goal it holds when a cancel completes). Results are read: an aborted goal is reported to the daemon
as unreachable (DX<i>_GOAL_RESULT; the daemon blacklists it and decides
again). A goal that finds no server waits for it; a rejected goal (Nav2 rejects
while it is not active yet) is re-sent with a growing back-off, never reported
unreachable; a goal whose response or result is lost, or whose server
disappeared, is sent again. Cancels reach every goal Nav2 may still hold, not
only the newest.

Poses. The bridge keeps its own planar TF buffer (:mod:`.tf_buffer`): odometry
goes in as odom -> base, TF messages as they come, and without TF the
configured map -> odom and base -> laser as static transforms. A scan is placed
at the laser's pose at the scan's stamp (odometry interpolated), not at the
latest pose: at 1 rad/s a 0.1 s error smears a wall at 1.5 m by 15 cm. A scan
newer than the newest odometry waits for it (`scan_wait_s` of message time),
then is dropped. Time going back (a simulator reset, a looping bag) clears the
pose history instead of silencing the bridge.

Watchdog. The daemon publishes a status at least every 0.5 s (DX<i>_STATUS;
dexplored's heartbeat) and its goal every second. If neither has come for
`daemon_timeout_s` (node clock) after the daemon was first heard, it is taken
for dead or hung: the bridge cancels every goal Nav2 holds, so the robot stops
instead of driving on to a goal nobody stands behind, and logs it once. When
the daemon is heard again its next goal (a repeat included) is followed.

Bad input never stops the bridge: an undecodable goal, a malformed map, a
scan with unusable limits or a wrong frame is counted and logged once.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Any, Callable, Dict, List, Optional, Protocol, Tuple

from .. import _core
from ..msgs import goal_result_t, goal_t, status_t
from .convert import (
    EFFECTIVE_LIDAR_RANGE_M, LidarModel, Pose2D, compose, goal_to_nav2_pose, laserscan_to_scan_t,
    occupancy_grid_to_patches, pose_to_pose_t, stamp_to_utime, yaw_from_quaternion,
)
from .tf_buffer import TfBuffer, strip_frame

# action_msgs/GoalStatus values (the ROS layer passes the number through).
STATUS_SUCCEEDED, STATUS_CANCELED, STATUS_ABORTED = 4, 5, 6


class RosLayer(Protocol):
    """What the bridge needs from ROS. send_goal / cancel_goal return at once; the node calls back
    BridgeCore.on_goal_response and on_goal_result (on the same thread) as the action answers."""

    def now(self) -> "tuple[int, int]":
        """Current ROS time (sec, nanosec): the node clock, so use_sim_time applies."""

    def server_ready(self) -> bool:
        """Whether the NavigateToPose server is there (never blocks)."""

    def send_goal(self, token: int, pose: Dict[str, Any]) -> None:
        """Send a NavigateToPose goal (fields as goal_to_nav2_pose returns), known by `token` from now on."""

    def cancel_goal(self, token: int) -> None:
        """Cancel the goal sent with `token` (once its response has come, if it has not yet)."""

    def log(self, text: str) -> None:
        """Log one line."""


@dataclasses.dataclass
class BridgeConfig:
    """One robot's bridge. Frames follow REP 105; with a namespace (e.g. ``tb3_1``)
    the node prefixes topics and, by TurtleBot3 convention, frames (``tb3_1/odom``)."""

    robot_id: int
    map_frame: str = "map"
    """The team's shared frame, the daemon's map frame."""
    odom_frame: str = "odom"
    base_frame: str = "base_footprint"
    laser_frame: str = "base_scan"
    use_tf: bool = True
    """Take map->odom and base->laser from TF (SLAM / AMCL running); else the static values below, which the
    node also publishes on /tf_static so Nav2 can place goals given in the map frame."""
    odom_origin: Pose2D = Pose2D()
    """map_T_odom without TF: where the robot's odometry started in the shared map (its start pose)."""
    laser_offset: Pose2D = Pose2D(-0.032, 0.0, 0.0)
    """base_T_laser until TF has it (TurtleBot3 burger: LDS 32 mm behind the base centre)."""
    effective_range_m: float = EFFECTIVE_LIDAR_RANGE_M
    lidar: LidarModel = LidarModel()
    input: str = "scan"
    """"scan": /scan + /odom -> DX<i>_SCAN, DX<i>_POSE. "map": /map + pose -> DX<i>_LOCAL_MAP, DX<i>_POSE
    (start the daemon with input = "map")."""
    channel_prefix: str = _core.DEFAULT_CHANNEL_PREFIX
    pose_rate_hz: float = 10.0
    """Pose messages are sent at most this often (the daemon ticks on poses with input = "map")."""
    scan_wait_s: float = 0.25
    """A scan newer than the newest odometry waits this long (message time) for it, then is dropped."""
    odom_tolerance_s: float = 0.02
    """A scan at most this much newer than the newest odometry uses it as is (odometry runs at ~30 Hz)."""
    resend_distance_m: float = 0.05
    """A new daemon goal closer than this to the one Nav2 has is not re-sent (only its path changed). Keep it
    below the daemon's agent.goal_tolerance_m (0.25 m): results name the point Nav2 was sent."""
    retry_s: float = 1.0
    """First wait before re-sending a rejected goal, seconds (node clock); doubles per rejection up to 8 s."""
    response_timeout_s: float = 5.0
    """A goal whose response has not come this long after sending is sent again, seconds (node clock)."""
    cancel_wait_s: float = 2.0
    """A goal after a cancel waits at most this long for the cancelled goal's result, seconds (node clock)."""
    map_width: int = 0
    map_height: int = 0
    map_resolution: float = 0.05
    map_origin: "tuple[float, float]" = (0.0, 0.0)
    """The daemon's shared grid (input = "map" resamples /map into it)."""
    tile_cells: int = 32
    max_goal_distance_m: float = 100.0
    """A goal farther than this from the robot's pose in the map is refused (counted, logged once), metres."""
    max_sequence_jump: int = 100_000
    """Within one daemon instance a goal sequence more than this ahead of the last one is refused (the daemon
    counts one per new goal, at most a few per second: this is hours of lost goals)."""
    daemon_timeout_s: float = 2.0
    """No status or goal from the daemon for this long (node clock) after it was first heard: cancel Nav2's
    goals (the robot stops) until it is back, seconds; 0 = no watchdog."""

    def __post_init__(self) -> None:
        if self.input not in ("scan", "map"):
            raise ValueError(f"input must be 'scan' or 'map', got {self.input!r}")
        if self.input == "map" and (self.map_width < 1 or self.map_height < 1):
            raise ValueError("input = 'map' needs the daemon's grid: map_width, map_height, map_resolution, map_origin")
        if self.max_sequence_jump < 1:
            raise ValueError(f"max_sequence_jump must be >= 1, got {self.max_sequence_jump}")
        for name in ("effective_range_m", "pose_rate_hz", "retry_s", "response_timeout_s", "max_goal_distance_m"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be positive, got {getattr(self, name)}")
        for name in ("scan_wait_s", "odom_tolerance_s", "resend_distance_m", "cancel_wait_s", "daemon_timeout_s"):
            if not getattr(self, name) >= 0:
                raise ValueError(f"{name} must be >= 0, got {getattr(self, name)}")
        if not all(math.isfinite(v) for p in (self.odom_origin, self.laser_offset) for v in (p.x, p.y, p.yaw)):
            raise ValueError("odom_origin and laser_offset must be finite")
        for name in ("map_frame", "odom_frame", "base_frame", "laser_frame"):
            setattr(self, name, strip_frame(getattr(self, name)))


@dataclasses.dataclass
class _Goal:
    """The goal Nav2 has (or is about to get)."""

    token: int
    sequence: int  # the daemon's goal sequence it answers (updated when only the path changed)
    instance_id: int  # the daemon instance that sent it (goal_result_t echoes it)
    x: float
    y: float
    yaw: float
    state: str = "unsent"  # unsent -> sent -> accepted; back to unsent for a re-send
    rejections: int = 0
    retry_at_s: float = -math.inf
    sent_at_s: float = -math.inf

MAX_RETRY_S = 8.0
JUMP_BACK_US = 1_000_000  # time going back more than this is a reset, not reordering


class BridgeCore:
    """Callbacks: on_odom, on_scan, on_map, on_tf (ROS side), on_goal (LCM side), on_goal_response and
    on_goal_result (the action), on_timer (periodic), shutdown."""

    def __init__(self, config: BridgeConfig, ros: RosLayer, publish: Callable[[str, bytes], None]):
        self.cfg = config
        self.ros = ros
        self.publish = publish
        names, me = _core.ChannelNames(config.channel_prefix), config.robot_id
        self.channels = {"pose": names.pose(me), "scan": names.scan(me), "map": names.local_map(me),
                         "goal": names.goal(me), "goal_result": names.goal_result(me), "status": names.status(me)}
        self.tf = TfBuffer()
        if not config.use_tf:
            self.tf.set_transform(config.map_frame, config.odom_frame, 0, config.odom_origin, static=True)
            self.tf.set_transform(config.base_frame, config.laser_frame, 0, config.laser_offset, static=True)
        self.base_in_map: Optional[Pose2D] = None
        self.goal: Optional[_Goal] = None
        self.goal_sequence = -1
        self.goal_instance: Optional[int] = None  # the daemon instance whose sequences goal_sequence counts
        self.patch_sequence = 0
        self._next_token = 1
        self._cancelling: Dict[int, float] = {}  # token -> until when a new goal waits for its result (node clock)
        self._live: Dict[int, str] = {}  # tokens Nav2 may hold: "sent" or "accepted", until their result
        self.closed = False
        self._last_pose_utime = -10**18
        self._newest_odom_utime: Optional[int] = None
        self._pending_scans: List[Any] = []
        self._warned: set = set()
        self._daemon_heard_s: Optional[float] = None  # node clock of the daemon's last status or goal
        self.daemon_silent = False  # the watchdog fired and the daemon has not been heard since
        self.counts: Dict[str, int] = {k: 0 for k in (
            "poses", "scans", "patches", "goals_sent", "goals_resent", "goals_cancelled", "goals_accepted",
            "goals_rejected", "goals_succeeded", "goals_aborted", "goals_lost", "goals_unreachable_reported",
            "ignored_goals", "goals_out_of_bounds", "goals_sequence_jump", "daemon_restarts", "scans_without_pose",
            "scans_dropped", "scans_wrong_frame", "maps_wrong_frame", "maps_malformed", "odom_wrong_frame",
            "tf_transforms", "time_jumps", "ignored_statuses", "daemon_timeouts")}

    # -- frames ------------------------------------------------------------------
    def static_transforms(self) -> List[Tuple[str, str, Pose2D]]:
        """(parent, child, pose) the node must publish on /tf_static: without TF, map -> odom, so Nav2 can
        transform goals given in the map frame. (base -> laser is robot_state_publisher's.)"""
        if self.cfg.use_tf:
            return []
        return [(self.cfg.map_frame, self.cfg.odom_frame, self.cfg.odom_origin)]

    def _warn_once(self, key: str, text: str) -> None:
        if key not in self._warned:
            self._warned.add(key)
            self.ros.log(text)

    def on_tf(self, msg, static: bool = False) -> None:
        """tf2_msgs/TFMessage from /tf (or /tf_static, static=True)."""
        if not self.cfg.use_tf:
            return  # the configured statics rule; odometry comes from /odom
        self.counts["tf_transforms"] += self.tf.set_from_msg(msg, static)
        self._process_pending_scans()

    def _map_T_odom(self) -> Optional[Pose2D]:
        """Latest map -> odom: localisation runs slower than odometry and changes it slowly."""
        return self.tf.lookup(self.cfg.map_frame, self.cfg.odom_frame)

    def _odom_T_laser(self, utime: int, laser_frame: str) -> Optional[Pose2D]:
        tol = int(self.cfg.odom_tolerance_s * 1e6)
        odom_T_base = self.tf.lookup(self.cfg.odom_frame, self.cfg.base_frame, utime, tolerance_us=tol)
        if odom_T_base is None:
            return None
        base_T_laser = self.tf.lookup(self.cfg.base_frame, laser_frame)
        if base_T_laser is None:
            if self.cfg.use_tf:
                self._warn_once("laser_tf", f"no TF {self.cfg.base_frame} -> {laser_frame} yet (robot_state_publisher "
                                            f"not running?): using --laser-offset {self.cfg.laser_offset}")
            base_T_laser = self.cfg.laser_offset
        return compose(odom_T_base, base_T_laser)

    # -- ROS -> daemon -------------------------------------------------------------
    def on_odom(self, msg) -> None:
        """nav_msgs/Odometry (pose of base in odom) -> the odometry history, and DX<i>_POSE in the map frame."""
        frame = strip_frame(msg.header.frame_id)
        child = strip_frame(getattr(msg, "child_frame_id", "") or "")
        if (frame and frame != self.cfg.odom_frame) or (child and child != self.cfg.base_frame):
            self._warn_once("odom_frame", f"odometry is {frame!r} -> {child!r}, expected {self.cfg.odom_frame!r} -> "
                                          f"{self.cfg.base_frame!r} (check --namespace / --frame-prefix); "
                                          "taking it as the configured frames")
            self.counts["odom_wrong_frame"] += 1
        p, q = msg.pose.pose.position, msg.pose.pose.orientation
        odom_T_base = Pose2D(float(p.x), float(p.y), yaw_from_quaternion(q.x, q.y, q.z, q.w))
        utime = stamp_to_utime(msg.header.stamp.sec, msg.header.stamp.nanosec)
        if self._newest_odom_utime is not None and utime < self._newest_odom_utime - JUMP_BACK_US:
            self._time_jumped_back(self._newest_odom_utime - utime)
        if not self.tf.set_transform(self.cfg.odom_frame, self.cfg.base_frame, utime, odom_T_base):
            return  # non-finite pose
        self._newest_odom_utime = utime if self._newest_odom_utime is None else max(self._newest_odom_utime, utime)
        self._process_pending_scans()
        map_T_odom = self._map_T_odom()
        if map_T_odom is None:
            self._warn_once("no_map_odom", f"no TF {self.cfg.map_frame} -> {self.cfg.odom_frame} yet (localisation "
                                           "not running? without it use --no-tf --odom-origin X,Y,YAW)")
            return
        base = compose(map_T_odom, odom_T_base)
        self.base_in_map = base
        if utime - self._last_pose_utime < 1e6 / self.cfg.pose_rate_hz:
            return
        self._last_pose_utime = utime
        self.publish(self.channels["pose"], pose_to_pose_t(self.cfg.robot_id, utime, base).encode())
        self.counts["poses"] += 1

    def _time_jumped_back(self, by_us: int) -> None:
        """A simulator reset or a looping bag: start the pose history over (as tf2 does)."""
        self.counts["time_jumps"] += 1
        self.ros.log(f"odometry time went back by {by_us * 1e-6:.1f} s: clearing the pose history")
        self.tf.clear_dynamic()
        self._newest_odom_utime = None
        self._last_pose_utime = -10**18
        self._pending_scans.clear()

    def on_scan(self, msg) -> None:
        """sensor_msgs/LaserScan -> DX<i>_SCAN, from the laser's pose in the map frame at the scan's stamp."""
        if self.cfg.input != "scan":
            return
        self._pending_scans.append(msg)
        self._process_pending_scans()

    def _process_pending_scans(self) -> None:
        """Scans go out in order once odometry has reached their stamp; one that waited `scan_wait_s` (by the
        stamps of the scans after it) is dropped."""
        while self._pending_scans:
            msg = self._pending_scans[0]
            utime = stamp_to_utime(msg.header.stamp.sec, msg.header.stamp.nanosec)
            newest = self._newest_odom_utime
            if newest is not None and utime <= newest + self.cfg.odom_tolerance_s * 1e6:
                self._pending_scans.pop(0)
                self._send_scan(msg, utime)
                continue
            last = self._pending_scans[-1].header.stamp
            if stamp_to_utime(last.sec, last.nanosec) - utime > self.cfg.scan_wait_s * 1e6:
                self._pending_scans.pop(0)
                self.counts["scans_dropped"] += 1
                continue
            return

    def _send_scan(self, msg, utime: int) -> None:
        frame = strip_frame(getattr(msg.header, "frame_id", "") or "") or self.cfg.laser_frame
        if frame != self.cfg.laser_frame:
            self.counts["scans_wrong_frame"] += 1
            self._warn_once("scan_frame", f"scans are in frame {frame!r}, expected {self.cfg.laser_frame!r} (check "
                                          "--namespace / --frame-prefix); placing them by TF of their own frame")
        map_T_odom = self._map_T_odom()
        odom_T_laser = self._odom_T_laser(utime, frame if self.cfg.use_tf else self.cfg.laser_frame)
        if map_T_odom is None or odom_T_laser is None:
            self.counts["scans_without_pose"] += 1
            return
        sensor = compose(map_T_odom, odom_T_laser)
        try:
            scan = laserscan_to_scan_t(self.cfg.robot_id, utime, sensor, msg.angle_min, msg.angle_increment,
                                       msg.range_min, msg.range_max, msg.ranges, self.cfg.effective_range_m,
                                       self.cfg.lidar)
        except ValueError as err:
            self._warn_once("scan_limits", f"dropping scans: {err}; set --lidar or --range-floor/--max-range")
            self.counts["scans_dropped"] += 1
            return
        self.publish(self.channels["scan"], scan.encode())
        self.counts["scans"] += 1

    def on_map(self, msg) -> None:
        """nav_msgs/OccupancyGrid in the map frame -> DX<i>_LOCAL_MAP tiles of the daemon's grid."""
        if self.cfg.input != "map":
            return
        frame = strip_frame(msg.header.frame_id)
        if frame != self.cfg.map_frame:
            # Merging a map from another frame would put every wall in the wrong place.
            self.counts["maps_wrong_frame"] += 1
            self._warn_once(f"map_frame:{frame}", f"ignoring /map in frame {frame!r}: the team's frame is "
                                                  f"{self.cfg.map_frame!r} (--map-frame)")
            return
        info = msg.info
        o, q = info.origin.position, info.origin.orientation
        problem = None
        if not (int(info.width) > 0 and int(info.height) > 0):
            problem = f"size {info.width} x {info.height}"
        elif len(msg.data) != int(info.width) * int(info.height):
            problem = f"{len(msg.data)} cells for {info.width} x {info.height}"
        elif not (math.isfinite(info.resolution) and info.resolution > 0):
            problem = f"resolution {info.resolution}"
        elif not all(math.isfinite(v) for v in (o.x, o.y, q.x, q.y, q.z, q.w)):
            problem = "a non-finite origin"
        if problem is not None:
            self.counts["maps_malformed"] += 1
            self._warn_once("map_malformed", f"ignoring a malformed /map ({problem})")
            return
        utime = stamp_to_utime(msg.header.stamp.sec, msg.header.stamp.nanosec)
        patches = occupancy_grid_to_patches(
            self.cfg.robot_id, utime, msg.data, info.width, info.height, info.resolution,
            Pose2D(o.x, o.y, yaw_from_quaternion(q.x, q.y, q.z, q.w)), self.cfg.map_width, self.cfg.map_height,
            self.cfg.map_resolution, self.cfg.map_origin, self.cfg.tile_cells, first_sequence=self.patch_sequence)
        for m in patches:
            self.publish(self.channels["map"], m.encode())
        self.patch_sequence += len(patches)
        self.counts["patches"] += len(patches)

    # -- daemon -> Nav2 ---------------------------------------------------------------
    def on_goal(self, data: bytes) -> None:
        """DX<i>_GOAL: a new goal (sequence) becomes a NavigateToPose goal (preempting the old one); idle or
        stop cancels the goals Nav2 has."""
        if self.closed:
            return
        try:
            g = goal_t.decode(data)
        except Exception:  # noqa: BLE001 - lcm-gen decoders raise ValueError, struct.error, ...: all bad bytes
            self.counts["ignored_goals"] += 1
            return
        if g.robot_id != self.cfg.robot_id:
            self.counts["ignored_goals"] += 1
            return
        self._daemon_heard()
        if g.instance_id != self.goal_instance:
            # Another daemon start: its sequences start over (whatever the clock says).
            if self.goal_instance is not None:
                self.counts["daemon_restarts"] += 1
                self.ros.log(f"goals from a new daemon instance ({g.instance_id}, was {self.goal_instance}): it "
                             "restarted; following it")
            self.goal_instance, self.goal_sequence = g.instance_id, -1
        elif g.sequence <= self.goal_sequence:
            return  # a republished copy, or an old one
        elif g.sequence - self.goal_sequence > self.cfg.max_sequence_jump and self.goal_sequence >= 0:
            self.counts["goals_sequence_jump"] += 1
            self._warn_once("sequence_jump", f"refusing goal sequence {g.sequence} after {self.goal_sequence} of the "
                                             f"same daemon instance (more than {self.cfg.max_sequence_jump} ahead: "
                                             "forged, or corrupt)")
            return
        if g.state == goal_t.STATE_ACTIVE and not all(math.isfinite(v) for v in (g.x, g.y, g.yaw)):
            self.counts["ignored_goals"] += 1
            return
        if g.state == goal_t.STATE_ACTIVE and not self._goal_in_bounds(g.x, g.y):
            return
        self.goal_sequence = g.sequence
        if g.state != goal_t.STATE_ACTIVE:
            self.cancel_active()
            return
        current = self.goal
        if current is not None and math.hypot(g.x - current.x, g.y - current.y) <= self.cfg.resend_distance_m:
            current.sequence, current.instance_id = g.sequence, g.instance_id  # same point, new path: Nav2 plans its own
            return
        self.goal = _Goal(self._take_token(), g.sequence, g.instance_id, float(g.x), float(g.y), float(g.yaw))
        self._send_if_ready()

    def _goal_in_bounds(self, x: float, y: float) -> bool:
        """Whether (x, y) lies inside the shared map grid (when the bridge knows it: --map-grid) and within
        max_goal_distance_m of the robot (when it has a pose); else counted and logged once."""
        c = self.cfg
        problem = None
        if c.map_width > 0 and c.map_height > 0:
            x0, y0 = c.map_origin
            if not (x0 <= x < x0 + c.map_width * c.map_resolution and y0 <= y < y0 + c.map_height * c.map_resolution):
                problem = (f"outside the map grid ({x0:g}, {y0:g}) + {c.map_width * c.map_resolution:g} x "
                           f"{c.map_height * c.map_resolution:g} m")
        if problem is None and self.base_in_map is not None:
            distance = math.hypot(x - self.base_in_map.x, y - self.base_in_map.y)
            if distance > c.max_goal_distance_m:
                problem = f"{distance:.1f} m from the robot (--max-goal-distance {c.max_goal_distance_m:g})"
        if problem is None:
            return True
        self.counts["goals_out_of_bounds"] += 1
        self._warn_once("goal_bounds", f"refusing goal ({x:.2f}, {y:.2f}): {problem}; not driving there")
        return False

    def on_status(self, data: bytes) -> None:
        """DX<i>_STATUS: the daemon's heartbeat (for the watchdog only)."""
        if self.closed:
            return
        try:
            s = status_t.decode(data)
        except Exception:  # noqa: BLE001 - as on_goal: any undecodable bytes
            self.counts["ignored_statuses"] += 1
            return
        if s.robot_id != self.cfg.robot_id:
            self.counts["ignored_statuses"] += 1
            return
        self._daemon_heard()

    def _daemon_heard(self) -> None:
        self._daemon_heard_s = self._now_s()
        if self.daemon_silent:
            self.daemon_silent = False
            # Its goals are followed again from the next one, even a repeat of the goal cancelled.
            self.goal_sequence = -1
            self.ros.log("the daemon is back: following its goals again")

    def _check_daemon(self) -> None:
        """The watchdog (see the module docstring)."""
        timeout, heard = self.cfg.daemon_timeout_s, self._daemon_heard_s
        if timeout <= 0 or heard is None or self.daemon_silent:
            return
        now = self._now_s()
        if now < heard:  # the clock went back (a simulator reset): count from now
            self._daemon_heard_s = now
            return
        if now - heard <= timeout:
            return
        self.daemon_silent = True
        self.counts["daemon_timeouts"] += 1
        self.ros.log(f"no status or goal from the daemon for {now - heard:.1f} s (daemon_timeout_s "
                     f"{timeout:g}): cancelling navigation, the robot stops until the daemon is back")
        self.cancel_active()

    def _take_token(self) -> int:
        token = self._next_token
        self._next_token += 1
        return token

    def _now_s(self) -> float:
        sec, nanosec = self.ros.now()
        return sec + nanosec * 1e-9

    def _send_if_ready(self) -> None:
        g = self.goal
        if self.closed or g is None or g.state != "unsent":
            return
        now = self._now_s()
        # Deadlines further ahead than they can be: the clock went back (sim reset); they are void.
        self._cancelling = {t: until for t, until in self._cancelling.items()
                            if now < until <= now + self.cfg.cancel_wait_s}
        if g.retry_at_s > now + MAX_RETRY_S:
            g.retry_at_s = now
        if now < g.retry_at_s or self._cancelling:
            return  # a back-off, or a cancel completing (Nav2 would end this goal with it)
        if not self.ros.server_ready():
            self._warn_once("no_server", "navigate_to_pose is not available (is Nav2 running, in this namespace?); "
                                         "the goal is sent when it appears")
            return
        sec, nanosec = self.ros.now()
        g.state, g.sent_at_s = "sent", now
        self._live[g.token] = "sent"
        self.ros.send_goal(g.token, goal_to_nav2_pose(g.x, g.y, g.yaw, self.cfg.map_frame, sec, nanosec))
        self.counts["goals_sent" if g.rejections == 0 else "goals_resent"] += 1

    def _resend_later(self, g: _Goal, delay_s: float) -> None:
        """The goal goes out again (with a new token) after `delay_s`."""
        g.state, g.token = "unsent", self._take_token()
        g.retry_at_s = self._now_s() + delay_s
        self._send_if_ready()

    def cancel_active(self) -> None:
        """Cancel every goal Nav2 may hold (idle, stop, shutdown): the newest, and any older one whose result has
        not come (a goal still running while its successor is unanswered)."""
        self.goal = None
        until = self._now_s() + self.cfg.cancel_wait_s
        for token in sorted(self._live):
            if token in self._cancelling:
                continue
            self.ros.cancel_goal(token)
            self._cancelling[token] = until
            self.counts["goals_cancelled"] += 1

    def on_goal_response(self, token: int, accepted: bool) -> None:
        g = self.goal
        if not accepted:
            self._live.pop(token, None)
            self._cancelling.pop(token, None)  # nothing to wait for
        elif token in self._live:
            self._live[token] = "accepted"
        if g is None or g.token != token:
            return  # an older goal's answer
        if accepted:
            g.state = "accepted"
            self.counts["goals_accepted"] += 1
            return
        # Nav2 rejects goals while it is not active yet (e.g. costmaps waiting for TF): not the goal's fault.
        self.counts["goals_rejected"] += 1
        g.rejections += 1
        self._warn_once("rejected", f"Nav2 rejected goal {g.sequence} (not active yet?); re-sending with back-off")
        self._resend_later(g, min(self.cfg.retry_s * 2 ** (g.rejections - 1), MAX_RETRY_S))

    def on_goal_result(self, token: int, status: int, error_code: int = 0, error_msg: str = "") -> None:
        """The action's result for `token`: a GoalStatus value (SUCCEEDED, CANCELED, ABORTED), or 0 if the result
        was lost (its request failed)."""
        self._live.pop(token, None)
        if self._cancelling.pop(token, None) is not None:
            self._send_if_ready()  # the cancel completed: a goal waiting for it can go
        g = self.goal
        if g is None or g.token != token:
            return  # a preempted or cancelled goal ends too (Nav2 aborts the old one on preemption)
        if status not in (STATUS_SUCCEEDED, STATUS_ABORTED, STATUS_CANCELED):
            self.counts["goals_lost"] += 1
            self._resend_later(g, self.cfg.retry_s)
            return
        self.goal = None
        if status == STATUS_SUCCEEDED:
            self.counts["goals_succeeded"] += 1
            self._report(g, goal_result_t.OUTCOME_REACHED, error_code, error_msg)
        elif status == STATUS_ABORTED:
            self.counts["goals_aborted"] += 1
            self.ros.log(f"Nav2 aborted goal {g.sequence} at ({g.x:.2f}, {g.y:.2f}) (code {error_code}"
                         f"{': ' + error_msg if error_msg else ''}): reporting it unreachable")
            self._report(g, goal_result_t.OUTCOME_UNREACHABLE, error_code, error_msg)
        else:
            self._report(g, goal_result_t.OUTCOME_CANCELED, error_code, error_msg)

    def _report(self, g: _Goal, outcome: int, error_code: int, reason: str) -> None:
        m = goal_result_t()
        sec, nanosec = self.ros.now()
        m.utime, m.robot_id, m.sequence, m.outcome = stamp_to_utime(sec, nanosec), self.cfg.robot_id, g.sequence, outcome
        m.instance_id = g.instance_id
        m.x, m.y = g.x, g.y
        m.error_code = max(-2**31, min(2**31 - 1, int(error_code)))
        m.reason = str(reason)[:256]
        self.publish(self.channels["goal_result"], m.encode())
        if outcome == goal_result_t.OUTCOME_UNREACHABLE:
            self.counts["goals_unreachable_reported"] += 1

    def on_timer(self) -> None:
        """Periodic (the node calls it at a few Hz): a goal waiting for the server or a retry goes out; a goal
        whose response never came, or whose server went away, is sent again; a silent daemon stops the robot."""
        if self.closed:
            return
        self._check_daemon()
        g = self.goal
        if g is None:
            return
        now = self._now_s()
        if g.state == "sent" and now - g.sent_at_s > self.cfg.response_timeout_s:
            self.counts["goals_lost"] += 1
            self._live.pop(g.token, None)
            self._warn_once("no_response", f"no response to goal {g.sequence} in {self.cfg.response_timeout_s:g} s; "
                                           "sending it again")
            self._resend_later(g, 0.0)
        elif g.state == "accepted" and not self.ros.server_ready():
            self.counts["goals_lost"] += 1  # Nav2 went away (restarted): the goal went with it
            self._live.pop(g.token, None)
            self._resend_later(g, 0.0)
        self._send_if_ready()

    def shutdown(self) -> None:
        """On exit: cancel the goals Nav2 has, so the robot does not drive on without its daemon; nothing is sent
        after this."""
        self.cancel_active()
        self.closed = True
