"""The types of a replayed log (dexplore.logs): scans with their poses, and the one error type."""
from __future__ import annotations

import dataclasses
from typing import Dict, List, Tuple

import numpy as np

from ..errors import DexploreError


class LogError(DexploreError):
    """A log that cannot be read; the message names the file (line, topic or message) and the fix."""


@dataclasses.dataclass(frozen=True)
class Pose2D:
    """A planar pose: x, y in metres, yaw in radians (counter-clockwise from the frame's x axis)."""

    x: float = 0.0
    y: float = 0.0
    yaw: float = 0.0


@dataclasses.dataclass(frozen=True)
class LaserScan:
    """One planar scan and where it was taken. Beam i points along sensor.yaw + angle_min + i * angle_increment.

    Ranges keep the log's values (metres): NaN is no reading, -inf (REP 117: too close) and readings below
    range_min carry no information, +inf and readings at or beyond range_max are "no return" (the beam saw
    nothing up to range_max): the robots' scan insertion reads them so (dexplore._core.insert_scan)."""

    stamp_s: float
    """Time of the scan, seconds (the log's clock: Unix time for CARMEN's ipc_timestamp and ROS stamps)."""
    sensor: Pose2D
    """Pose of the laser in the log's frame."""
    base: Pose2D
    """Pose of the robot's base in the same frame (the sensor pose when the log gives no offset)."""
    angle_min: float
    angle_increment: float
    range_min: float
    range_max: float
    ranges: np.ndarray
    """float32, one per beam, metres."""


@dataclasses.dataclass
class LaserLog:
    """Every scan of a log with its pose, in log order."""

    path: str
    format: str
    """"carmen", "rosbag2 (sqlite3)" or "rosbag2 (mcap)"."""
    scans: List[LaserScan]
    odometry: np.ndarray
    """(n, 4) float64: time s, x, y, yaw of every odometry pose the log holds (ODOM lines, Odometry messages,
    or the odom -> base transforms of /tf)."""
    skipped: Dict[str, int] = dataclasses.field(default_factory=dict)
    """What was read and not used, by kind (a CARMEN message type, "comment", "scans without pose", ...)."""
    warnings: List[str] = dataclasses.field(default_factory=list)
    source: str = ""
    """Where the scans and poses came from (message types, topics), one line."""

    def trajectory(self) -> np.ndarray:
        """(n, 2) metres: the robot's base at each scan."""
        return np.array([[s.base.x, s.base.y] for s in self.scans], dtype=float).reshape(-1, 2)


def wrap_angle(a: float) -> float:
    """a in (-pi, pi]."""
    return float(np.arctan2(np.sin(a), np.cos(a)))


def compose(a: Pose2D, b: Pose2D) -> Pose2D:
    """a * b: pose b given in frame a, expressed in a's parent frame (e.g. odom_T_base * base_T_laser)."""
    c, s = np.cos(a.yaw), np.sin(a.yaw)
    return Pose2D(float(a.x + c * b.x - s * b.y), float(a.y + s * b.x + c * b.y), wrap_angle(a.yaw + b.yaw))


def scan_bounds(scans: List[LaserScan]) -> Tuple[np.ndarray, np.ndarray, float]:
    """(lower-left, upper-right) of the sensor positions (metres) and the largest range_max of the scans."""
    xy = np.array([[s.sensor.x, s.sensor.y] for s in scans], dtype=float)
    return xy.min(axis=0), xy.max(axis=0), max(float(s.range_max) for s in scans)
