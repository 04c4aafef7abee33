"""ROS 2 bags (rosbag2: a bag directory with metadata.yaml, or one sqlite3 ``.db3`` / ``.mcap`` storage
file), read with the ``rosbags`` library (the ``replay`` extra).

Topics, by message type unless named (--scan-topic, --odom-topic):

- scans: the ``sensor_msgs/msg/LaserScan`` topic (one; several need --scan-topic). Its angle_min,
  angle_increment, range_min and range_max are used as the message defines them; readings follow REP 117
  (NaN: no reading; -inf: too close, no information; +inf and readings >= range_max: no return within
  range_max).
- the robot's pose: a ``nav_msgs/msg/Odometry`` topic (its header frame -> child frame, e.g. odom ->
  base_link), else the ``tf2_msgs/msg/TFMessage`` ``/tf``: the dynamic transform onto the laser's frame or
  the frame it is mounted on (odom -> base_link, or odom -> base_footprint).
- the laser's mounting: ``/tf_static`` (base_link -> laser, chains of them too, composed in 3-D: a laser
  mounted upside down scans clockwise in the base's plane); without it the laser is taken to sit at the
  base, with a warning.

The pose of a scan is the odometry **interpolated linearly** to the scan's header stamp (yaw along the
shorter arc), exact at a stamp the odometry has. A scan more than POSE_TOLERANCE_S outside the odometry's
time span, or between two poses more than MAX_POSE_GAP_S apart, has no pose: it is skipped and counted.
Only x, y and the yaw about z of 3-D poses are used.
"""
from __future__ import annotations

import contextlib
import math
from pathlib import Path
from typing import Dict, Iterator, List, Optional, Tuple

import numpy as np

from .types import LaserLog, LaserScan, LogError, Pose2D, compose, wrap_angle

LASER_SCAN = "sensor_msgs/msg/LaserScan"
ODOMETRY = "nav_msgs/msg/Odometry"
TF_MESSAGE = "tf2_msgs/msg/TFMessage"
#: A scan this far before the first or after the last odometry pose takes that pose, seconds.
POSE_TOLERANCE_S = 0.1
#: No pose is interpolated across a gap in the odometry longer than this, seconds.
MAX_POSE_GAP_S = 1.0

_STORAGE_NAMES = {"bagdir": "rosbag2", "sqlite3": "rosbag2 (sqlite3)", "mcap": "rosbag2 (mcap)"}


def _rosbags():
    try:
        from rosbags.rosbag2 import Reader
        from rosbags.rosbag2.storage_mcap import McapReader
        from rosbags.rosbag2.storage_sqlite3 import Sqlite3Reader
        from rosbags.typesys import Stores, get_typestore
    except ImportError:
        raise LogError("reading ROS 2 bags needs the rosbags library: pip install 'dexplore[replay]' "
                       "(or pip install rosbags)") from None
    return Reader, Sqlite3Reader, McapReader, get_typestore(Stores.ROS2_JAZZY)


def _one_line(err: BaseException) -> str:
    text = " ".join(str(err).split()) or type(err).__name__
    return text if len(text) <= 200 else text[:197] + "..."


def _damaged(p: Path, err: BaseException) -> LogError:
    why = _one_line(err).replace(f"{p}: ", "").replace(str(p), "the file")
    return LogError(f"{p}: cannot read the bag ({why}); it is truncated or damaged (a recording cut off "
                    "mid-write: recover what it holds with `mcap recover` or sqlite3's .recover, or re-record it)")


@contextlib.contextmanager
def _open(p: Path, storage: str) -> Iterator[Tuple[list, object]]:
    """(connections, reader) of a bag directory or of one storage file."""
    Reader, Sqlite3Reader, McapReader, _ = _rosbags()
    if storage == "bagdir":
        reader = Reader(p)
    else:
        reader = (Sqlite3Reader if storage == "sqlite3" else McapReader)(p)
    try:
        reader.open()
    except LogError:
        raise
    except Exception as err:  # rosbags, apsw and struct raise many types for a damaged file
        raise _damaged(p, err) from None
    try:
        yield list(reader.connections), reader
    finally:
        with contextlib.suppress(Exception):
            reader.close()


def _messages(reader, connections) -> Iterator[Tuple[object, int, bytes]]:
    if hasattr(reader, "storages"):  # a bag directory
        yield from reader.messages(connections=connections)
    else:
        yield from reader.messages(connections)


def _pick(p: Path, topics: Dict[str, str], wanted: Optional[str], types: Tuple[str, ...], flag: str,
          what: str) -> Optional[str]:
    """The topic named by `flag`, checked against `types`, or the one topic of type `what` (None if none)."""
    if wanted is not None:
        if wanted not in topics:
            raise LogError(f"{p}: no topic {wanted!r} in the bag (topics: {_listing(topics)}); check {flag}")
        if topics[wanted] not in types:
            raise LogError(f"{p}: {flag} {wanted} carries {topics[wanted]}, not {' or '.join(types)}")
        return wanted
    found = sorted(t for t, ty in topics.items() if ty == what)
    if len(found) > 1:
        raise LogError(f"{p}: several {what} topics ({', '.join(found)}); pick one with {flag}")
    return found[0] if found else None


def _listing(topics: Dict[str, str]) -> str:
    return ", ".join(f"{t} [{ty}]" for t, ty in sorted(topics.items())) or "none"


def _frame(name: str) -> str:
    return name.lstrip("/")


def _pose_of(translation, rotation) -> Pose2D:
    x, y, z, w = rotation.x, rotation.y, rotation.z, rotation.w
    return Pose2D(float(translation.x), float(translation.y),
                  math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z)))


def _matrix(translation, rotation) -> np.ndarray:
    """The 4x4 homogeneous transform of a translation and a unit quaternion."""
    x, y, z, w = rotation.x, rotation.y, rotation.z, rotation.w
    n = math.sqrt(x * x + y * y + z * z + w * w) or 1.0
    x, y, z, w = x / n, y / n, z / n, w / n
    m = np.eye(4)
    m[:3, :3] = [[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                 [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                 [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]]
    m[:3, 3] = [translation.x, translation.y, translation.z]
    return m


def _stamp_s(stamp) -> float:
    return int(stamp.sec) + int(stamp.nanosec) * 1e-9


class _Series:
    """Poses of one frame over time, interpolated."""

    def __init__(self, samples: List[Tuple[float, Pose2D]]):
        samples = sorted(samples, key=lambda s: s[0])
        self.t = np.array([s[0] for s in samples], dtype=np.float64)
        self.poses = [s[1] for s in samples]

    def at(self, t: float) -> Optional[Pose2D]:
        ts = self.t
        if not len(ts) or t < ts[0] - POSE_TOLERANCE_S or t > ts[-1] + POSE_TOLERANCE_S:
            return None
        i = int(np.searchsorted(ts, t, side="left"))
        if i < len(ts) and ts[i] == t:
            return self.poses[i]
        if i == 0:
            return self.poses[0]
        if i == len(ts):
            return self.poses[-1]
        t0, t1 = ts[i - 1], ts[i]
        if t1 - t0 > MAX_POSE_GAP_S:
            return None
        a, b = self.poses[i - 1], self.poses[i]
        f = (t - t0) / (t1 - t0)
        return Pose2D(a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), wrap_angle(a.yaw + f * wrap_angle(b.yaw - a.yaw)))

    def array(self) -> np.ndarray:
        return np.array([[t, q.x, q.y, q.yaw] for t, q in zip(self.t, self.poses)], dtype=np.float64).reshape(-1, 4)


def read_bag(path: "str | Path", storage: str, scan_topic: Optional[str] = None,
             odom_topic: Optional[str] = None) -> LaserLog:
    """The scans of a bag with their poses (see the module's docstring)."""
    p = Path(path)
    _, _, _, typestore = _rosbags()
    warnings: List[str] = []
    skipped: Dict[str, int] = {}
    with _open(p, storage) as (connections, reader):
        topics = {c.topic: c.msgtype for c in connections}
        scan_t = _pick(p, topics, scan_topic, (LASER_SCAN,), "--scan-topic", LASER_SCAN)
        if scan_t is None:
            raise LogError(f"{p}: no {LASER_SCAN} topic in the bag (topics: {_listing(topics)})")
        odom_t = _pick(p, topics, odom_topic, (ODOMETRY, TF_MESSAGE), "--odom-topic", ODOMETRY)
        if odom_t is None:
            tf = sorted(t for t, ty in topics.items() if ty == TF_MESSAGE and "static" not in t)
            if not tf:
                raise LogError(f"{p}: no odometry in the bag: neither a {ODOMETRY} topic nor /tf "
                               f"(topics: {_listing(topics)}); give --odom-topic")
            odom_t = "/tf" if "/tf" in tf else tf[0]
        static_t = [t for t, ty in topics.items() if ty == TF_MESSAGE and "static" in t and t != odom_t]
        wanted = {scan_t, odom_t, *static_t}
        use = [c for c in connections if c.topic in wanted]
        raw_scans = []
        odometry: List[Tuple[float, Pose2D]] = []
        odom_frames: Dict[Tuple[str, str], int] = {}
        dynamic: Dict[Tuple[str, str], List[Tuple[float, Pose2D]]] = {}
        static: Dict[str, Tuple[str, np.ndarray]] = {}
        index = {t: 0 for t in wanted}
        try:
            for conn, _, data in _messages(reader, use):
                index[conn.topic] += 1
                try:
                    msg = typestore.deserialize_cdr(data, conn.msgtype)
                except Exception as err:
                    raise LogError(f"{p}: message {index[conn.topic]} on {conn.topic} does not decode as "
                                   f"{conn.msgtype} ({_one_line(err)}); the bag is damaged") from None
                if conn.topic == scan_t:
                    raw_scans.append((_stamp_s(msg.header.stamp), _frame(msg.header.frame_id), msg))
                elif conn.msgtype == ODOMETRY:
                    pose = msg.pose.pose
                    odometry.append((_stamp_s(msg.header.stamp), _pose_of(pose.position, pose.orientation)))
                    key = (_frame(msg.header.frame_id), _frame(msg.child_frame_id) or "base_link")
                    odom_frames[key] = odom_frames.get(key, 0) + 1
                else:
                    for tr in msg.transforms:
                        parent, child = _frame(tr.header.frame_id), _frame(tr.child_frame_id)
                        if conn.topic == odom_t:
                            pose = _pose_of(tr.transform.translation, tr.transform.rotation)
                            dynamic.setdefault((parent, child), []).append((_stamp_s(tr.header.stamp), pose))
                        else:
                            static[child] = (parent, _matrix(tr.transform.translation, tr.transform.rotation))
        except LogError:
            raise
        except Exception as err:
            raise _damaged(p, err) from None
    if not raw_scans:
        raise LogError(f"{p}: the scan topic {scan_t} has no messages")
    laser_frame = max(set(f for _, f, _ in raw_scans), key=[f for _, f, _ in raw_scans].count)
    chain = [laser_frame]  # the laser's frame and the frames it is mounted on, upwards through /tf_static
    while chain[-1] in static and static[chain[-1]][0] not in chain:
        chain.append(static[chain[-1]][0])
    if odom_t is not None and topics[odom_t] == ODOMETRY:
        if not odometry:
            raise LogError(f"{p}: the odometry topic {odom_t} has no messages")
        (odom_frame, base), _ = max(odom_frames.items(), key=lambda kv: kv[1])
        series = _Series(odometry)
        source = f"{scan_t} [LaserScan] + {odom_t} [Odometry {odom_frame} -> {base}]"
    else:
        base = next((f for f in chain if any(child == f for _, child in dynamic)), None)
        if base is None:
            pairs = ", ".join(f"{a} -> {b}" for a, b in sorted(dynamic)) or "none"
            raise LogError(f"{p}: {odom_t} has no transform onto the laser frame {laser_frame!r} or a frame it is "
                           f"mounted on ({' -> '.join(chain)}); its transforms: {pairs}. Give --odom-topic an "
                           f"{ODOMETRY} topic")
        pair = max((k for k in dynamic if k[1] == base), key=lambda k: len(dynamic[k]))
        odom_frame = pair[0]
        series = _Series(dynamic[pair])
        source = f"{scan_t} [LaserScan] + {odom_t} [TF {odom_frame} -> {base}]"
    mount = np.eye(4)  # base_T_laser, in 3-D: a laser may be mounted upside down
    if base in chain:
        for frame in reversed(chain[:chain.index(base)]):
            mount = mount @ static[frame][1]
        if chain.index(base) > 0:
            source += f" + /tf_static {base} -> {laser_frame}"
    else:
        warnings.append(f"{p}: no /tf_static transform from {base} to the laser frame {laser_frame!r}; "
                        "taking the laser to sit at the base")
    base_T_laser = Pose2D(float(mount[0, 3]), float(mount[1, 3]), math.atan2(mount[1, 0], mount[0, 0]))
    # Upside down (its z axis points down), the laser's counter-clockwise is the base's clockwise.
    mirrored = mount[2, 2] < 0.0
    if mirrored:
        source += " (upside down)"
    scans: List[LaserScan] = []
    other_frames = 0
    for stamp, frame, msg in raw_scans:
        if frame != laser_frame:
            other_frames += 1
            continue
        pose = series.at(stamp)
        if pose is None:
            skipped["scans without pose"] = skipped.get("scans without pose", 0) + 1
            continue
        sign = -1.0 if mirrored else 1.0
        scans.append(LaserScan(stamp_s=stamp, sensor=compose(pose, base_T_laser) if base_T_laser != Pose2D() else pose,
                               base=pose, angle_min=sign * float(msg.angle_min),
                               angle_increment=sign * float(msg.angle_increment),
                               range_min=float(msg.range_min), range_max=float(msg.range_max),
                               ranges=np.asarray(msg.ranges, dtype=np.float32)))
    if other_frames:
        skipped[f"scans in other frames than {laser_frame}"] = other_frames
    if skipped.get("scans without pose"):
        warnings.append(f"{p}: {skipped['scans without pose']} of {len(raw_scans)} scans have no odometry pose "
                        f"within {POSE_TOLERANCE_S} s (or across a gap over {MAX_POSE_GAP_S} s); skipped them")
    if not scans:
        raise LogError(f"{p}: no scan on {scan_t} has an odometry pose: the scans ({_span(raw_scans)}) and "
                       f"{odom_t} ({_span([(t, 0, 0) for t in series.t])}) do not overlap in time")
    return LaserLog(path=str(p), format=_STORAGE_NAMES[storage], scans=scans, odometry=series.array(),
                    skipped=skipped, warnings=warnings, source=source)


def _span(items) -> str:
    if not len(items):
        return "no stamps"
    ts = [t for t, _, _ in items]
    return f"{min(ts):.3f} .. {max(ts):.3f} s"
