"""ROS 2 bridge for running dexplored on a TurtleBot3-class robot.

It turns the robot's ``/scan`` and ``/odom`` (or ``/map``, with TF) into the
daemon's LCM inputs (``DX<i>_SCAN``, ``DX<i>_POSE``, ``DX<i>_LOCAL_MAP``) and the
daemon's goal (``DX<i>_GOAL``) into a Nav2 ``NavigateToPose`` goal.

- :mod:`.convert`: pure conversion functions (no ROS needed);
- :mod:`.bridge`: the bridge logic, written against a small ROS-layer interface
  (tested with a fake);
- :mod:`.node`: the rclpy node (``python -m dexplore.ros2_bridge.node --help``);
  ``rclpy`` is imported only there, when the node runs.

See docs/robots.md for the three-robot walkthrough.
"""
from .bridge import BridgeConfig, BridgeCore, RosLayer
from .convert import (
    EFFECTIVE_LIDAR_RANGE_M, Pose2D, compose, goal_to_nav2_pose, laserscan_to_scan_t, occupancy_grid_to_patches,
    pose_to_pose_t, quaternion_from_yaw, stamp_to_utime, yaw_from_quaternion,
)

__all__ = [
    "BridgeConfig", "BridgeCore", "EFFECTIVE_LIDAR_RANGE_M", "Pose2D", "RosLayer", "compose", "goal_to_nav2_pose",
    "laserscan_to_scan_t", "occupancy_grid_to_patches", "pose_to_pose_t", "quaternion_from_yaw", "stamp_to_utime",
    "yaw_from_quaternion",
]
