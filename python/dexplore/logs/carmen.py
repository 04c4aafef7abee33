"""CARMEN text logs (the Radish and Freiburg datasets): one message per line, fields separated by blanks.

The lines used (every message ends with ``ipc_timestamp ipc_hostname logger_timestamp``; the scan's time
is its ipc_timestamp, seconds)::

    FLASER num_readings r_1 .. r_n x y theta odom_x odom_y odom_theta ...
    ROBOTLASER1 laser_type start_angle field_of_view angular_resolution maximum_range accuracy
                remission_mode num_readings r_1 .. r_n num_remissions rem_1 .. rem_m
                laser_pose_x laser_pose_y laser_pose_theta robot_pose_x robot_pose_y robot_pose_theta
                laser_tv laser_rv forward_safety_dist side_safety_dist turn_axis ...
    ODOM x y theta tv rv accel ...

FLASER's x y theta is the front laser's pose; it has no range limit and no angles: by convention its n
beams span 180 degrees from -90 degrees, beam i at -90 + i * 180 / n degrees, and the range limit is the
caller's (``flaser_max_range``; DEFAULT_FLASER_MAX_RANGE_M). ROBOTLASER1 carries its own limit and
angles, and the laser pose beside the robot's (the laser's offset on the base). Readings at or beyond the
limit are "no return". Ranges, angles and distances are metres and radians.

A gzipped log (``.log.gz``, as the Radish datasets ship them) is read as it is. Tolerated: blank lines,
``#`` comments, and every other message type (PARAM, SYNC, RLASER, RAWLASER1, TRUEPOS, old LASER lines,
...), which are skipped and counted by type; a malformed *last* line (a log cut off mid-write) is skipped
with a warning. A malformed line anywhere else is a LogError naming the file and line number.
"""
from __future__ import annotations

import math
import zlib
from pathlib import Path
from typing import Callable, Dict, List, Tuple

import numpy as np

from .types import LaserLog, LaserScan, LogError, Pose2D

#: The first bytes of a gzip file.
GZIP_MAGIC = b"\x1f\x8b"

#: FLASER lines carry no range limit: a SICK LMS 2xx (the scanner of the classic datasets) in its 80 m
#: mode. Readings at or beyond it are no return; lower it (--max-range) for logs of its 8 m mode.
DEFAULT_FLASER_MAX_RANGE_M = 80.0
#: Readings shorter than this carry no information: a SICK that failed to measure a beam logs 0.
RANGE_MIN_M = 0.01
#: More beams than any planar scanner has: a larger count is a corrupt line, not a scan.
MAX_READINGS = 100_000


class _Malformed(Exception):
    """A line that does not parse; the text says what is wrong with it."""


class _Fields:
    """The blank-separated fields of one line, read in order with their meaning."""

    def __init__(self, tokens: List[str]):
        self.tokens = tokens
        self.at = 1  # after the message type

    def number(self, what: str) -> float:
        if self.at >= len(self.tokens):
            raise _Malformed(f"ends after {len(self.tokens)} fields, before {what} (field {self.at + 1})")
        tok = self.tokens[self.at]
        try:
            value = float(tok)
        except ValueError:
            raise _Malformed(f"{what} (field {self.at + 1}) is {tok!r}, not a number") from None
        self.at += 1
        return value

    def count(self, what: str) -> int:
        value = self.number(what)
        if not (value.is_integer() and 0 <= value <= MAX_READINGS):
            raise _Malformed(f"{what} (field {self.at}) is {self.tokens[self.at - 1]!r}, not a count "
                             f"in 0..{MAX_READINGS}")
        return int(value)

    def numbers(self, n: int, what: str) -> np.ndarray:
        end = self.at + n
        if end > len(self.tokens):
            raise _Malformed(f"has {len(self.tokens) - self.at} of its {n} {what} (ends at field {len(self.tokens)})")
        try:
            values = np.array([float(t) for t in self.tokens[self.at:end]], dtype=np.float64)
        except ValueError:
            bad = next(i for i, t in enumerate(self.tokens[self.at:end]) if not _is_number(t))
            raise _Malformed(f"{what} field {self.at + bad + 1} is {self.tokens[self.at + bad]!r}, "
                             "not a number") from None
        self.at = end
        return values

    def pose(self, what: str) -> Pose2D:
        x, y, theta = (self.number(f"{what} {c}") for c in ("x", "y", "theta"))
        return Pose2D(x, y, theta)


def _is_number(t: str) -> bool:
    try:
        float(t)
    except ValueError:
        return False
    return True


def _flaser(f: _Fields, max_range: float) -> LaserScan:
    n = f.count("num_readings")
    ranges = f.numbers(n, "readings")
    laser = f.pose("laser pose")
    f.pose("odometry pose")
    stamp = f.number("ipc_timestamp")
    increment = math.pi / n if n else 0.0
    return LaserScan(stamp_s=stamp, sensor=laser, base=laser, angle_min=-math.pi / 2, angle_increment=increment,
                     range_min=RANGE_MIN_M, range_max=max_range, ranges=ranges.astype(np.float32))


def _robotlaser1(f: _Fields, _max_range: float) -> LaserScan:
    f.number("laser_type")
    start_angle = f.number("start_angle")
    f.number("field_of_view")
    resolution = f.number("angular_resolution")
    max_range = f.number("maximum_range")
    f.number("accuracy")
    f.number("remission_mode")
    n = f.count("num_readings")
    ranges = f.numbers(n, "readings")
    f.numbers(f.count("num_remissions"), "remissions")
    laser = f.pose("laser pose")
    robot = f.pose("robot pose")
    for what in ("laser_tv", "laser_rv", "forward_safety_dist", "side_safety_dist", "turn_axis"):
        f.number(what)
    stamp = f.number("ipc_timestamp")
    if not (math.isfinite(max_range) and max_range > 0):
        raise _Malformed(f"maximum_range is {max_range}; it must be a positive number of metres")
    if not (math.isfinite(start_angle) and math.isfinite(resolution)):
        raise _Malformed(f"start_angle {start_angle} or angular_resolution {resolution} is not finite")
    return LaserScan(stamp_s=stamp, sensor=laser, base=robot, angle_min=start_angle, angle_increment=resolution,
                     range_min=RANGE_MIN_M, range_max=max_range, ranges=ranges.astype(np.float32))


def _odom(f: _Fields) -> Tuple[float, float, float, float]:
    pose = f.pose("odometry")
    for what in ("tv", "rv", "accel"):
        f.number(what)
    return f.number("ipc_timestamp"), pose.x, pose.y, pose.yaw


_SCANS: Dict[str, Callable[[_Fields, float], LaserScan]] = {"FLASER": _flaser, "ROBOTLASER1": _robotlaser1}


def read_carmen(path: "str | Path", flaser_max_range: float = DEFAULT_FLASER_MAX_RANGE_M) -> LaserLog:
    """Every FLASER and ROBOTLASER1 scan of a CARMEN log with its poses, and its ODOM poses."""
    p = Path(path)
    if not (math.isfinite(flaser_max_range) and flaser_max_range > 0):
        raise LogError(f"--max-range must be a positive number of metres, got {flaser_max_range}")
    try:
        data = p.read_bytes()
    except OSError as err:
        raise LogError(f"{p}: cannot read the log ({err.strerror or err}); check the path and permissions") from None
    if data[:2] == GZIP_MAGIC:
        # What a cut-off .gz holds is read, to its last whole line (the last-line rule below).
        unzip = zlib.decompressobj(16 + zlib.MAX_WBITS)
        try:
            data = unzip.decompress(data)
        except zlib.error as err:
            raise LogError(f"{p}: the gzip stream is damaged ({err}); gunzip it to see how much is readable") from None
    text = data.decode("utf-8", errors="replace")  # hostnames may be in any encoding
    lines = text.split("\n")
    last = max((i for i, line in enumerate(lines) if line.strip()), default=-1)
    scans: List[LaserScan] = []
    odometry: List[Tuple[float, float, float, float]] = []
    skipped: Dict[str, int] = {}
    warnings: List[str] = []
    used = set()
    for i, line in enumerate(lines):
        tokens = line.split()
        if not tokens:
            continue
        kind = tokens[0]
        if kind.startswith("#"):
            skipped["comment"] = skipped.get("comment", 0) + 1
            continue
        if kind not in _SCANS and kind != "ODOM":
            skipped[kind] = skipped.get(kind, 0) + 1
            continue
        try:
            if kind == "ODOM":
                odometry.append(_odom(_Fields(tokens)))
            else:
                scan = _SCANS[kind](_Fields(tokens), flaser_max_range)
                if not (math.isfinite(scan.stamp_s) and all(map(math.isfinite, (scan.sensor.x, scan.sensor.y,
                                                                                scan.sensor.yaw)))):
                    raise _Malformed("its laser pose or time stamp is not finite")
                scans.append(scan)
            used.add(kind)
        except _Malformed as err:
            where = f"{p}:{i + 1}"
            if i == last:
                warnings.append(f"{where}: the last line is cut off ({kind} {err}); skipped it "
                                "(a log cut off mid-write)")
                skipped["cut-off last line"] = 1
                continue
            raise LogError(f"{where}: malformed {kind} line: {err}; fix or delete the line") from None
    if not scans:
        seen = ", ".join(f"{k} ({v})" for k, v in sorted(skipped.items())) or "nothing"
        raise LogError(f"{p}: no laser scans (FLASER or ROBOTLASER1 lines) in the log; it holds {seen}. "
                       "Is it a CARMEN log?")
    return LaserLog(path=str(p), format="carmen", scans=scans,
                    odometry=np.array(odometry, dtype=np.float64).reshape(-1, 4), skipped=skipped,
                    warnings=warnings, source=" + ".join(sorted(used)))

