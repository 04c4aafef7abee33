"""Real 2-D laser logs: CARMEN text logs and ROS 2 bags (rosbag2: sqlite3 .db3, .mcap), read into one form.

A :class:`LaserLog` is the scans of one laser, each with the pose of the sensor and of the robot's base in
one planar frame (the log's odometry or corrected frame), plus every odometry pose the log holds. Readers
follow the formats' specifications and tolerate what real logs contain (comments, message types they do
not use, a last line cut off mid-write); what they cannot read is a :class:`LogError` naming the file (and
line or message) and the fix. ``read_log`` tells the formats apart by content, not by name.
"""
from __future__ import annotations

from pathlib import Path
from typing import Optional

from .types import LaserLog, LaserScan, LogError, Pose2D, compose, scan_bounds, wrap_angle

__all__ = ["LaserLog", "LaserScan", "LogError", "Pose2D", "compose", "detect_format", "read_log", "scan_bounds",
           "wrap_angle"]

#: The first bytes of an SQLite 3 database (rosbag2's sqlite3 storage) and of an MCAP file.
SQLITE_MAGIC = b"SQLite format 3\x00"
MCAP_MAGIC = b"\x89MCAP0\r\n"
#: ... and of a gzip file (the Radish datasets ship their CARMEN logs as .log.gz).
GZIP_MAGIC = b"\x1f\x8b"


def read_log(path: "str | Path", *, max_range: Optional[float] = None, scan_topic: Optional[str] = None,
             odom_topic: Optional[str] = None) -> LaserLog:
    """Reads a CARMEN log, a rosbag2 directory (metadata.yaml) or a single .db3 / .mcap storage file.

    ``max_range`` (metres) is the range limit of CARMEN's FLASER lines, which do not carry one
    (carmen.DEFAULT_FLASER_MAX_RANGE_M when None); ``scan_topic`` and ``odom_topic`` pick a bag's topics
    (auto-detected by message type when None)."""
    p = Path(path)
    kind = detect_format(p)
    if kind == "carmen":
        if scan_topic or odom_topic:
            raise LogError(f"{p}: --scan-topic and --odom-topic are for ROS 2 bags; this is a CARMEN log")
        from .carmen import DEFAULT_FLASER_MAX_RANGE_M, read_carmen

        return read_carmen(p, flaser_max_range=DEFAULT_FLASER_MAX_RANGE_M if max_range is None else max_range)
    if max_range is not None:
        raise LogError(f"{p}: --max-range is for CARMEN FLASER lines; a bag's LaserScan carries its own range_max")
    from .rosbag import read_bag

    return read_bag(p, storage=kind, scan_topic=scan_topic, odom_topic=odom_topic)


def detect_format(p: Path) -> str:
    """"carmen" (text, or gzipped text), "bagdir", "sqlite3" or "mcap", by content; a LogError for anything else."""
    if p.is_dir():
        if (p / "metadata.yaml").is_file():
            return "bagdir"
        raise LogError(f"{p}: a directory without metadata.yaml is not a rosbag2 bag; give the bag directory, "
                       "its .db3 / .mcap file, or a CARMEN log")
    if not p.is_file():
        raise LogError(f"log not found: {p}; check the path")
    with open(p, "rb") as f:
        head = f.read(4096)
    if head.startswith(SQLITE_MAGIC):
        return "sqlite3"
    if head.startswith(MCAP_MAGIC):
        return "mcap"
    if head.startswith(GZIP_MAGIC) or _looks_like_text(head):
        return "carmen"
    raise LogError(f"{p}: unknown log format (neither text nor an SQLite or MCAP file); give a CARMEN log, "
                   "a rosbag2 directory, or its .db3 / .mcap file")


def _looks_like_text(head: bytes) -> bool:
    if b"\x00" in head:
        return False
    try:
        head.decode("utf-8")
    except UnicodeDecodeError as err:  # a multi-byte character cut at the end of the sample is still text
        return err.start >= len(head) - 3
    return True
