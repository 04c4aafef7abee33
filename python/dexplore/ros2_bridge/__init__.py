"""ROS 2 bridge for running dexplored on a TurtleBot3-class robot.

It turns the robot's ``scan`` and ``odom`` (or ``map``, with TF) into the
daemon's LCM inputs (``DX<i>_SCAN``, ``DX<i>_POSE``, ``DX<i>_LOCAL_MAP``), the
daemon's goal (``DX<i>_GOAL``) into a Nav2 ``NavigateToPose`` goal, and Nav2's
result into ``DX<i>_GOAL_RESULT`` (an aborted goal is unreachable).

- :mod:`.convert`: pure conversion functions (no ROS needed);
- :mod:`.tf_buffer`: a planar TF buffer (tf2_ros is not on PyPI);
- :mod:`.bridge`: the bridge logic, written against a small ROS-layer interface
  (tested with a fake, and over real DDS);
- :mod:`.bridge_node`: the rclpy node, ``BridgeNode``, around the bridge logic;
  ``rclpy`` is imported only there, when the node runs;
- :mod:`.node`: its command line (``python -m dexplore.ros2_bridge.node --help``);
- :mod:`.build_interfaces`: generates tf2_msgs and nav2_msgs for the PyPI wheels.

See docs/robots.md for the TurtleBot3 / Nav2 walkthrough.
"""
from .bridge import BridgeConfig, BridgeCore, RosLayer
from .convert import (
    EFFECTIVE_LIDAR_RANGE_M, LIDAR_MODELS, LidarModel, Pose2D, compose, goal_to_nav2_pose, invert,
    laserscan_to_scan_t, occupancy_grid_to_patches, pose_to_pose_t, quaternion_from_yaw, stamp_to_utime,
    yaw_from_quaternion,
)
from .tf_buffer import TfBuffer

__all__ = [
    "BridgeConfig", "BridgeCore", "EFFECTIVE_LIDAR_RANGE_M", "LIDAR_MODELS", "LidarModel", "Pose2D", "RosLayer",
    "TfBuffer", "compose", "goal_to_nav2_pose", "invert", "laserscan_to_scan_t", "occupancy_grid_to_patches",
    "pose_to_pose_t", "quaternion_from_yaw", "stamp_to_utime", "yaw_from_quaternion",
]
