"""The bridge logic between one robot's ROS 2 graph and its dexplored, written
against a small ROS-layer interface (time, TF lookups, the Nav2 action) so it
runs unchanged under rclpy (:mod:`.node`) and under a fake in tests.

Messages are duck-typed: anything with the fields of nav_msgs/Odometry,
sensor_msgs/LaserScan or nav_msgs/OccupancyGrid works.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Any, Callable, Dict, Optional, Protocol

from ..msgs import goal_t
from .convert import (
    EFFECTIVE_LIDAR_RANGE_M, Pose2D, compose, goal_to_nav2_pose, laserscan_to_scan_t, occupancy_grid_to_patches,
    pose_to_pose_t, stamp_to_utime, yaw_from_quaternion,
)


class RosLayer(Protocol):
    """What the bridge needs from ROS."""

    def now(self) -> "tuple[int, int]":
        """Current ROS time (sec, nanosec)."""

    def lookup_pose(self, target_frame: str, source_frame: str) -> Optional[Pose2D]:
        """Latest pose of source_frame in target_frame from TF (planar part), or None if unknown."""

    def send_goal(self, pose: Dict[str, Any]) -> Any:
        """Send a NavigateToPose goal (fields as goal_to_nav2_pose returns); returns a handle."""

    def cancel_goal(self, handle: Any) -> None:
        """Cancel a goal sent earlier."""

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
    """Take map->odom and base->laser from TF (SLAM / AMCL running); else the static values below."""
    odom_origin: Pose2D = Pose2D()
    """map_T_odom without TF: where the robot's odometry started in the shared map (its start pose)."""
    laser_offset: Pose2D = Pose2D(-0.032, 0.0, 0.0)
    """base_T_laser without TF (TurtleBot3 burger: LDS 32 mm behind the base centre)."""
    effective_range_m: float = EFFECTIVE_LIDAR_RANGE_M
    input: str = "scan"
    """"scan": /scan + /odom -> DX<i>_SCAN, DX<i>_POSE. "map": /map + pose -> DX<i>_LOCAL_MAP, DX<i>_POSE
    (start the daemon with input = "map")."""
    channel_prefix: str = "DX"
    pose_rate_hz: float = 10.0
    """Pose messages are sent at most this often (the daemon ticks on poses with input = "map")."""
    map_width: int = 0
    map_height: int = 0
    map_resolution: float = 0.05
    map_origin: "tuple[float, float]" = (0.0, 0.0)
    """The daemon's shared grid (input = "map" resamples /map into it)."""
    tile_cells: int = 32


class BridgeCore:
    """Callbacks: on_odom, on_scan, on_map (ROS side) and on_goal (LCM side)."""

    def __init__(self, config: BridgeConfig, ros: RosLayer, publish: Callable[[str, bytes], None]):
        if config.input not in ("scan", "map"):
            raise ValueError(f"input must be 'scan' or 'map', got {config.input!r}")
        if config.input == "map" and (config.map_width < 1 or config.map_height < 1):
            raise ValueError("input = 'map' needs the daemon's grid: map_width, map_height, map_resolution, map_origin")
        self.cfg = config
        self.ros = ros
        self.publish = publish
        p = f"{config.channel_prefix}{config.robot_id}"
        self.channels = {"pose": f"{p}_POSE", "scan": f"{p}_SCAN", "map": f"{p}_LOCAL_MAP", "goal": f"{p}_GOAL"}
        self.base_in_map: Optional[Pose2D] = None
        self.goal_handle: Any = None
        self.goal_sequence = -1
        self.patch_sequence = 0
        self._last_pose_utime = -10**18
        self.counts: Dict[str, int] = {k: 0 for k in ("poses", "scans", "patches", "goals_sent", "goals_cancelled",
                                                      "scans_without_pose", "ignored_goals")}

    # -- frames ------------------------------------------------------------------
    def _map_T_odom(self) -> Optional[Pose2D]:
        if not self.cfg.use_tf:
            return self.cfg.odom_origin
        return self.ros.lookup_pose(self.cfg.map_frame, self.cfg.odom_frame)

    def _base_T_laser(self) -> Pose2D:
        if self.cfg.use_tf:
            found = self.ros.lookup_pose(self.cfg.base_frame, self.cfg.laser_frame)
            if found is not None:
                return found
        return self.cfg.laser_offset

    # -- ROS -> daemon -------------------------------------------------------------
    def on_odom(self, msg) -> None:
        """nav_msgs/Odometry (pose of base in odom) -> DX<i>_POSE in the map frame."""
        map_T_odom = self._map_T_odom()
        if map_T_odom is None:
            return  # no localisation yet
        p, q = msg.pose.pose.position, msg.pose.pose.orientation
        base = compose(map_T_odom, Pose2D(p.x, p.y, yaw_from_quaternion(q.x, q.y, q.z, q.w)))
        self.base_in_map = base
        utime = stamp_to_utime(msg.header.stamp.sec, msg.header.stamp.nanosec)
        if utime - self._last_pose_utime < 1e6 / self.cfg.pose_rate_hz:
            return
        self._last_pose_utime = utime
        self.publish(self.channels["pose"], pose_to_pose_t(self.cfg.robot_id, utime, base).encode())
        self.counts["poses"] += 1

    def on_scan(self, msg) -> None:
        """sensor_msgs/LaserScan -> DX<i>_SCAN, from the laser's pose in the map frame."""
        if self.cfg.input != "scan":
            return
        if self.base_in_map is None:
            self.counts["scans_without_pose"] += 1
            return
        sensor = compose(self.base_in_map, self._base_T_laser())
        utime = stamp_to_utime(msg.header.stamp.sec, msg.header.stamp.nanosec)
        scan = laserscan_to_scan_t(self.cfg.robot_id, utime, sensor, msg.angle_min, msg.angle_increment,
                                   msg.range_min, msg.range_max, msg.ranges, self.cfg.effective_range_m)
        self.publish(self.channels["scan"], scan.encode())
        self.counts["scans"] += 1

    def on_map(self, msg) -> None:
        """nav_msgs/OccupancyGrid in the map frame -> DX<i>_LOCAL_MAP tiles of the daemon's grid."""
        if self.cfg.input != "map":
            return
        info = msg.info
        o, q = info.origin.position, info.origin.orientation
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
        """DX<i>_GOAL: each new goal (sequence) becomes one NavigateToPose goal; idle/stop cancels."""
        try:
            g = goal_t.decode(data)
        except ValueError:
            self.counts["ignored_goals"] += 1
            return
        if g.robot_id != self.cfg.robot_id or g.sequence <= self.goal_sequence:
            if g.robot_id != self.cfg.robot_id:
                self.counts["ignored_goals"] += 1
            return  # someone else's, or a republished copy
        self.goal_sequence = g.sequence
        if self.goal_handle is not None:
            self.ros.cancel_goal(self.goal_handle)
            self.goal_handle = None
            self.counts["goals_cancelled"] += 1
        if g.state != goal_t.STATE_ACTIVE:
            return
        if not all(math.isfinite(v) for v in (g.x, g.y, g.yaw)):
            self.counts["ignored_goals"] += 1
            return
        sec, nanosec = self.ros.now()
        self.goal_handle = self.ros.send_goal(goal_to_nav2_pose(g.x, g.y, g.yaw, self.cfg.map_frame, sec, nanosec))
        self.counts["goals_sent"] += 1
