"""dexplore replay: CARMEN logs and ROS 2 bags written here from a simulated robot's scans, mapped back
through the robots' scan insertion, against the belief built directly from the same scans."""
import json
import math
import subprocess
import sys

import numpy as np
import pytest

import dexplore
from dexplore import _core
from dexplore.errors import DexploreError
from dexplore.logs import LogError, Pose2D, read_log
from dexplore.replay import build_map, grid_box
from live_lcm import require_private_net_and_dexplored

RANGE_M = 8.0
EPOCH_S = 1_700_000_000  # stamps of a real recording
LASER_OFFSET_M = 0.25  # the laser sits this far ahead of the base


def _cli(*args, timeout=300):
    return subprocess.run([sys.executable, "-m", "dexplore.cli", "replay", *map(str, args)], capture_output=True,
                          text=True, timeout=timeout)


def _one_line_error(proc, *words):
    assert proc.returncode == 2, proc.stdout + proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("dexplore replay: error: "), proc.stderr
    for w in words:
        assert w in lines[0], lines[0]
    return lines[0]


@pytest.fixture(scope="module")
def sim():
    """A frontier robot's scans in the seed-1 forest: every 0.5 s for 60 s, from its cell's centre (where the
    lidar casts from), heading a whole number of degrees (so a 180-beam front half is a subset of the 360)."""
    cfg = dexplore.EpisodeConfig(env="forest", robots=1, method="frontier", seed=1, duration_s=60)
    episode, world = dexplore.build_episode(cfg)
    truth = world.truth
    lidar = _core.Lidar(_core.LidarParams(), truth.geometry)
    assert lidar.params.beams == 360 and lidar.params.range_m == RANGE_M
    res, origin = truth.geometry.resolution, np.asarray(truth.geometry.origin)
    rng = np.random.default_rng(11)
    scans = []
    for k in range(121):
        t = 0.5 * k
        episode.run_until(t)
        p = np.asarray(episode.position(0))
        centre = origin + (np.floor((p - origin) / res) + 0.5) * res
        heading_deg = int(rng.integers(-180, 180))
        scans.append((t, centre, heading_deg, lidar.ranges(truth, centre)))
    assert sum(np.linalg.norm(a[1] - b[1]) for a, b in zip(scans, scans[1:])) > 20.0  # the robot drove
    assert any((s[3] >= RANGE_M).any() for s in scans) and any((s[3] < RANGE_M).any() for s in scans)
    return scans


def _reference(box, inserts):
    """The belief built directly: each (origin, yaw, angle_min, increment, range_min, range_max, ranges)
    inserted by the robots' insertion into an unknown grid of the replayed map's extent."""
    belief = _core.OccupancyGrid(np.zeros((box.height, box.width), np.uint8), box.resolution, np.array(box.origin))
    for origin, yaw, amin, inc, rmin, rmax, ranges in inserts:
        _core.insert_scan(belief, np.asarray(ranges, np.float32), np.asarray(origin, float), yaw, amin, inc, rmin, rmax)
    return belief.cells()


# ------------------------------------------------------------------ CARMEN


def _front_half(ranges, heading_deg):
    """FLASER's 180 beams, -90 .. +89 degrees of the heading, from the 360-beam lidar (beam i at i degrees)."""
    return np.array([ranges[(heading_deg - 90 + j) % 360] for j in range(180)])


def _printed(values, digits):
    """What a reader gets back of `values` printed with `digits` decimals."""
    return np.array([float(f"{v:.{digits}f}") for v in np.atleast_1d(values)])


def _carmen_text(sim, cut_last=False):
    """A CARMEN log written by hand from the specification: comments, a PARAM and a SYNC line (types the
    reader skips), ODOM lines, and FLASER and ROBOTLASER1 scans in turn; max-range readings as 8.0 or as
    SICK's 81.91 no-return code. Returns the text, the exact inserts and the inserts as printed."""
    lines = ["# CARMEN Logfile", "# file format is one message per line", "",
             "PARAM robot_front_laser_max 8.0 nohost 0.0", "SYNC start nohost 0.0"]
    exact, printed = [], []
    for k, (t, c, hd, ranges) in enumerate(sim):
        h = math.radians(hd)
        stamp = EPOCH_S + t
        lines.append(f"ODOM {c[0]:.6f} {c[1]:.6f} {h:.6f} 0.5 0.0 0.0 {stamp:.6f} nohost {t:.6f}")
        out = np.where(ranges >= RANGE_M, 81.91 if k % 4 == 0 else RANGE_M, ranges)
        at, yaw = _printed(c, 6), float(_printed(h, 6)[0])
        if k % 2 == 0:
            front = _front_half(out, hd)
            r = " ".join(f"{v:.3f}" for v in front)
            lines.append(f"FLASER 180 {r} {c[0]:.6f} {c[1]:.6f} {h:.6f} {c[0]:.6f} {c[1]:.6f} {h:.6f} "
                         f"{stamp:.6f} nohost {t:.6f}")
            exact.append((c, h, -math.pi / 2, math.pi / 180, 0.01, RANGE_M, front))
            printed.append((at, yaw, -math.pi / 2, math.pi / 180, 0.01, RANGE_M, _printed(front, 3)))
        else:
            base = c - LASER_OFFSET_M * np.array([math.cos(h), math.sin(h)])
            rotated = np.roll(out, -(hd - 180))  # beam 0 at heading - 180 degrees
            r = " ".join(f"{v:.3f}" for v in rotated)
            lines.append(f"ROBOTLASER1 0 {-math.pi:.9f} {2 * math.pi:.9f} {math.pi / 180:.9f} {RANGE_M} 0.01 0 360 {r} "
                         f"0 {c[0]:.6f} {c[1]:.6f} {h:.6f} {base[0]:.6f} {base[1]:.6f} {h:.6f} 0.5 0 1.5 0.5 0 "
                         f"{stamp:.6f} nohost {t:.6f}")
            exact.append((c, h, -math.pi, math.pi / 180, 0.01, RANGE_M, rotated))
            printed.append((at, yaw, float(_printed(-math.pi, 9)[0]), float(_printed(math.pi / 180, 9)[0]), 0.01,
                            RANGE_M, _printed(rotated, 3)))
    text = "\n".join(lines) + "\n"
    if cut_last:
        text += lines[-1][: len(lines[-1]) // 2]  # a log cut off mid-write
    return text, exact, printed


def test_a_carmen_log_maps_as_the_robots_insertion_does(sim, tmp_path):
    text, exact, printed = _carmen_text(sim)
    path = tmp_path / "robot.log"
    path.write_text(text)
    log = read_log(path, max_range=RANGE_M)
    assert log.format == "carmen" and len(log.scans) == len(sim) and len(log.odometry) == len(sim)
    assert log.skipped == {"comment": 2, "PARAM": 1, "SYNC": 1}
    assert log.source == "FLASER + ODOM + ROBOTLASER1"
    odd = log.scans[1]  # ROBOTLASER1: the laser pose is the sensor, the robot pose its base
    assert math.hypot(odd.sensor.x - odd.base.x, odd.sensor.y - odd.base.y) == pytest.approx(LASER_OFFSET_M, abs=1e-5)
    rmap = build_map(log, 0.05)
    got = rmap.belief.cells()
    # What the log prints is what is mapped: the printed values inserted directly give the same map, cell for cell.
    assert np.array_equal(got, _reference(rmap.box, printed))
    # Against the exact scans: the lidar's readings end exactly where a beam enters a wall's cell, and a
    # reading printed to 1 mm ends, half the time, just short of it, in the cell before; and a heading
    # printed to 1 urad moves a beam off an exact cell corner, which the corner rule treats apart
    # (docs/design.md, "Grid traversal"). Measured here: 1.6 % of the known cells differ, 94 % of them next
    # to a wall cell.
    want = _reference(rmap.box, exact)
    differ = got != want
    known = int((want != 0).sum())
    assert known > 100_000 and (got == 2).sum() > 1000
    assert differ.sum() <= 0.02 * known, f"{differ.sum()} of {known} cells differ"
    wall = want == 2
    near_wall = np.zeros_like(wall)
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            near_wall |= np.roll(np.roll(wall, dy, axis=0), dx, axis=1)
    assert (differ & ~near_wall).sum() <= 0.1 * differ.sum()


def test_flaser_max_range_readings_are_no_return(tmp_path):
    """A FLASER beam at or beyond --max-range frees the cells up to it and marks nothing occupied."""
    ranges = np.full(180, 5.0)  # at the limit: no return
    ranges[0] = 81.91  # beyond it (SICK's no-return code): no return
    ranges[179] = 3.0  # 89 degrees left: an obstacle
    line = ("FLASER 180 " + " ".join(f"{v:.3f}" for v in ranges) + " 0 0 0 0 0 0 1.0 host 1.0")
    path = tmp_path / "one.log"
    path.write_text(line + "\n")
    rmap = build_map(read_log(path, max_range=5.0), 0.1)
    cells, box = rmap.belief.cells(), rmap.box

    def cell(x, y):
        return cells[int(math.floor((y - box.origin[1]) / 0.1)), int(math.floor((x - box.origin[0]) / 0.1))]

    assert cell(4.95, 0.05) == 1 and cell(2.95, 0.05) == 1 and cell(0.05, -4.95) == 1  # free up to the limit
    occupied = np.argwhere(cells == 2)
    assert len(occupied) == 1  # and the one obstacle is the 3 m reading's
    y, x = box.origin[1] + (occupied[0][0] + 0.5) * 0.1, box.origin[0] + (occupied[0][1] + 0.5) * 0.1
    assert math.hypot(x, y) == pytest.approx(3.0, abs=0.1) and y > 2.9


def test_a_log_cut_off_mid_line_is_read_to_its_last_whole_line(sim, tmp_path):
    text, _, _ = _carmen_text(sim[:10], cut_last=True)
    path = tmp_path / "cut.log"
    path.write_text(text)
    log = read_log(path, max_range=RANGE_M)
    assert len(log.scans) == 10 and log.skipped["cut-off last line"] == 1
    assert len(log.warnings) == 1 and f"{path}:" in log.warnings[0] and "cut off" in log.warnings[0]
    proc = _cli(path, "--out", tmp_path / "out", "--max-range", RANGE_M, "--no-picture")
    assert proc.returncode == 0, proc.stderr
    assert "warning:" in proc.stderr and "cut off" in proc.stderr
    assert "10 scans" in proc.stdout


def test_a_gzipped_log_reads_as_the_text_and_a_cut_off_one_to_its_last_whole_line(sim, tmp_path):
    import gzip

    text, _, _ = _carmen_text(sim[:12])
    plain, packed = tmp_path / "robot.log", tmp_path / "robot.log.gz"
    plain.write_text(text)
    packed.write_bytes(gzip.compress(text.encode()))
    a, b = read_log(plain, max_range=RANGE_M), read_log(packed, max_range=RANGE_M)
    assert len(b.scans) == 12 and b.warnings == []
    assert all(x.sensor == y.sensor and np.array_equal(x.ranges, y.ranges) for x, y in zip(a.scans, b.scans))
    data = packed.read_bytes()
    cut = tmp_path / "cut.log.gz"
    cut.write_bytes(data[: int(len(data) * 0.7)])
    log = read_log(cut, max_range=RANGE_M)
    assert 0 < len(log.scans) < 12 and log.skipped.get("cut-off last line") == 1


def test_a_malformed_line_inside_the_log_names_file_and_line(sim, tmp_path):
    text, _, _ = _carmen_text(sim[:6])
    lines = text.splitlines()
    at = next(i for i, line in enumerate(lines) if line.startswith("ROBOTLASER1"))
    tokens = lines[at].split()
    tokens[20] = "3.1x4"
    lines[at] = " ".join(tokens)
    path = tmp_path / "bad.log"
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(LogError, match=rf"{path}:{at + 1}: malformed ROBOTLASER1 line: readings field 21 is '3.1x4'"):
        read_log(path)
    _one_line_error(_cli(path, "--out", tmp_path / "out"), f"{path}:{at + 1}", "ROBOTLASER1")
    lines[at] = " ".join(tokens[:30])  # a short line, not the last one
    path.write_text("\n".join(lines) + "\n")
    _one_line_error(_cli(path, "--out", tmp_path / "out"), f"{path}:{at + 1}", "has ")


def test_unknown_formats_and_empty_logs_are_one_line_errors(tmp_path):
    binary = tmp_path / "noise.bin"
    binary.write_bytes(np.random.default_rng(3).integers(0, 256, 4096, dtype=np.uint8).tobytes())
    _one_line_error(_cli(binary, "--out", tmp_path / "o"), "unknown log format")
    text = tmp_path / "notes.txt"
    text.write_text("hello\nPARAM a b\n")
    _one_line_error(_cli(text, "--out", tmp_path / "o"), "no laser scans", "Is it a CARMEN log?")
    _one_line_error(_cli(tmp_path / "missing.log", "--out", tmp_path / "o"), "log not found")
    (tmp_path / "emptydir").mkdir()
    _one_line_error(_cli(tmp_path / "emptydir", "--out", tmp_path / "o"), "metadata.yaml")


def test_the_map_files_read_back(sim, tmp_path):
    from dexplore.maps import load_map_yaml

    text, _, _ = _carmen_text(sim[:20])
    path = tmp_path / "robot.log"
    path.write_text(text)
    out = tmp_path / "out"
    proc = _cli(path, "--out", out, "--max-range", RANGE_M, "--resolution", 0.1, "--octomap")
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((out / "replay.json").read_text())
    assert summary["scans"] == 20 and summary["poses"] == 20 and summary["format"] == "carmen"
    assert f"{summary['cells_known']} cells known" in proc.stdout
    for name in ("map.yaml", "map.png", "map.bt", "replay.png"):
        assert str(out / name) in proc.stdout and (out / name).stat().st_size > 0, name
    loaded = load_map_yaml(out / "map.yaml")
    assert loaded.grid.resolution == 0.1
    rmap = build_map(read_log(path, max_range=RANGE_M), 0.1)
    rows, cols = rmap.known_bounds()
    crop = rmap.belief.cells()[rows, cols]
    assert loaded.unknown_cells == int((crop == 0).sum())  # a ground truth reads unknown as occupied
    assert np.array_equal(loaded.grid.cells() == 1, crop == 1)
    x0 = rmap.box.origin[0] + cols.start * 0.1
    assert loaded.grid.geometry.origin[0] == pytest.approx(x0)


def test_grid_extent_is_the_trajectory_plus_the_range_or_a_size(sim, tmp_path):
    text, _, _ = _carmen_text(sim)
    path = tmp_path / "robot.log"
    path.write_text(text)
    log = read_log(path, max_range=RANGE_M)
    xy = np.array([[s.sensor.x, s.sensor.y] for s in log.scans])
    box = grid_box(log, 0.05)
    assert box.origin[0] <= xy[:, 0].min() - RANGE_M < box.origin[0] + 0.05
    assert box.origin[0] + box.width * 0.05 >= xy[:, 0].max() + RANGE_M
    sized = grid_box(log, 0.05, (10.0, 4.0))
    assert (sized.width, sized.height) in ((200, 80), (201, 80), (200, 81), (201, 81))
    with pytest.raises(DexploreError, match="--resolution"):
        grid_box(log, 0.0)
    with pytest.raises(DexploreError, match="cells"):
        grid_box(log, 1e-4)


# ------------------------------------------------------------------ ROS 2 bags


def _ros():
    pytest.importorskip("rosbags")
    from rosbags.typesys import Stores, get_typestore

    return get_typestore(Stores.ROS2_JAZZY)


def _write_bag(path, sim, storage, *, pose_via="odom", offset=0.0, topics=None, noise_seed=5, upside_down=False):
    """A rosbag2 of the simulated scans written with rosbags' writer: /scan (LaserScan in frame laser, Gaussian
    range noise from a seeded Generator, no returns as range_max or +inf, a NaN and a -inf), the base's pose
    as /odom (Odometry odom -> base_link) or on /tf, and /tf_static base_link -> laser (`offset` metres ahead;
    `upside_down`: rolled by 180 degrees, so its scans run clockwise in the base's plane).
    Odometry also comes between the scans. Returns the inserts of the reference belief."""
    from rosbags.rosbag2 import StoragePlugin, Writer

    ts = _ros()
    T = ts.types
    Time, Header = T["builtin_interfaces/msg/Time"], T["std_msgs/msg/Header"]
    Vector3, Quaternion = T["geometry_msgs/msg/Vector3"], T["geometry_msgs/msg/Quaternion"]
    Point = T["geometry_msgs/msg/Point"]
    Pose, Transform = T["geometry_msgs/msg/Pose"], T["geometry_msgs/msg/Transform"]
    TransformStamped, TFMessage = T["geometry_msgs/msg/TransformStamped"], T["tf2_msgs/msg/TFMessage"]
    Odometry, LaserScan = T["nav_msgs/msg/Odometry"], T["sensor_msgs/msg/LaserScan"]
    PoseWithCovariance = T["geometry_msgs/msg/PoseWithCovariance"]
    TwistWithCovariance = T["geometry_msgs/msg/TwistWithCovariance"]
    Twist = T["geometry_msgs/msg/Twist"]

    def stamp(t):
        ns = int(round((EPOCH_S + t) * 1e9))
        return Time(sec=ns // 10**9, nanosec=ns % 10**9), ns

    def quat(yaw):
        return Quaternion(x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2))

    rng = np.random.default_rng(noise_seed)
    plugin = StoragePlugin.SQLITE3 if storage == "sqlite3" else StoragePlugin.MCAP
    topics = topics or {"scan": "/scan", "odom": "/odom"}
    inserts = []
    with Writer(path, version=9, storage_plugin=plugin) as w:
        c_scan = w.add_connection(topics["scan"], LaserScan.__msgtype__, typestore=ts)
        c_static = w.add_connection("/tf_static", TFMessage.__msgtype__, typestore=ts)
        c_pose = (w.add_connection(topics["odom"], Odometry.__msgtype__, typestore=ts) if pose_via == "odom" else
                  w.add_connection("/tf", TFMessage.__msgtype__, typestore=ts) if pose_via == "tf" else None)
        st, ns0 = stamp(0.0)
        mount = TransformStamped(header=Header(stamp=st, frame_id="base_link"), child_frame_id="laser",
                                 transform=Transform(translation=Vector3(x=offset, y=0.0, z=0.1),
                                                     rotation=(Quaternion(x=1.0, y=0.0, z=0.0, w=0.0) if upside_down
                                                               else quat(0.0))))
        w.write(c_static, ns0, ts.serialize_cdr(TFMessage(transforms=[mount]), TFMessage.__msgtype__))

        def write_pose(t, base, yaw):
            st, ns = stamp(t)
            if pose_via == "odom":
                msg = Odometry(header=Header(stamp=st, frame_id="odom"), child_frame_id="base_link",
                               pose=PoseWithCovariance(pose=Pose(position=Point(x=base[0], y=base[1], z=0.0),
                                                                 orientation=quat(yaw)), covariance=np.zeros(36)),
                               twist=TwistWithCovariance(twist=Twist(linear=Vector3(x=0.0, y=0.0, z=0.0),
                                                                     angular=Vector3(x=0.0, y=0.0, z=0.0)),
                                                         covariance=np.zeros(36)))
                w.write(c_pose, ns, ts.serialize_cdr(msg, Odometry.__msgtype__))
            elif pose_via == "tf":
                tr = TransformStamped(header=Header(stamp=st, frame_id="odom"), child_frame_id="base_link",
                                      transform=Transform(translation=Vector3(x=base[0], y=base[1], z=0.0),
                                                          rotation=quat(yaw)))
                w.write(c_pose, ns, ts.serialize_cdr(TFMessage(transforms=[tr]), TFMessage.__msgtype__))

        for k, (t, c, hd, ranges) in enumerate(sim):
            h = math.radians(hd)
            base = c - offset * np.array([math.cos(h), math.sin(h)])
            write_pose(t, base, h)
            r = np.where(ranges < RANGE_M, ranges + rng.normal(0.0, 0.02, ranges.shape), RANGE_M)
            r = np.where((ranges >= RANGE_M) & (rng.random(ranges.shape) < 0.5), np.inf, r).astype(np.float32)
            r[k % 360] = np.nan
            r[(k + 180) % 360] = -np.inf
            st, ns = stamp(t)
            amin = -h  # beam i at i degrees in the map frame
            # upside down, the laser's beam i points where the upright one's beam 359 - i does
            lmin = -(amin + 2 * math.pi * 359 / 360) if upside_down else amin
            msg = LaserScan(header=Header(stamp=st, frame_id="laser"), angle_min=lmin,
                            angle_max=lmin + 2 * math.pi * 359 / 360, angle_increment=2 * math.pi / 360,
                            time_increment=0.0, scan_time=0.1, range_min=0.05, range_max=RANGE_M,
                            ranges=r[::-1].copy() if upside_down else r, intensities=np.zeros(0, np.float32))
            w.write(c_scan, ns + 1, ts.serialize_cdr(msg, LaserScan.__msgtype__))
            # the scan as the bag carries it: LaserScan's angles and limits are float32, the heading a quaternion
            q = quat(h)
            yaw = math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))
            f32 = [float(np.float32(v)) for v in (amin, 2 * math.pi / 360, 0.05, RANGE_M)]
            inserts.append((c, yaw, *f32, r))
            if k + 1 < len(sim):  # odometry between the scans, where the robot is half way
                nxt = sim[k + 1]
                mid = (base + nxt[1] - offset * np.array([math.cos(math.radians(nxt[2])),
                                                          math.sin(math.radians(nxt[2]))])) / 2
                write_pose(t + 0.25, mid, h)
    return inserts


@pytest.mark.parametrize("storage", ["sqlite3", "mcap"])
def test_a_bag_maps_exactly_as_the_robots_insertion_does(sim, tmp_path, storage):
    bag = tmp_path / f"bag_{storage}"
    inserts = _write_bag(bag, sim, storage)
    storage_file = next(bag.glob("*.db3" if storage == "sqlite3" else "*.mcap"))
    for path in (bag, storage_file):  # the bag directory, and its storage file alone
        log = read_log(path)
        assert len(log.scans) == len(sim) and len(log.odometry) == 2 * len(sim) - 1
        assert log.source == "/scan [LaserScan] + /odom [Odometry odom -> base_link] + /tf_static base_link -> laser"
        assert log.warnings == []
        rmap = build_map(log, 0.05)
        assert np.array_equal(rmap.belief.cells(), _reference(rmap.box, inserts)), path
    assert rmap.beams_skipped == 2 * len(sim)  # the NaN and the -inf of every scan
    proc = _cli(storage_file, "--out", tmp_path / "out", "--no-picture")
    assert proc.returncode == 0, proc.stderr
    assert f"{len(sim)} scans, {2 * len(sim) - 1} poses" in proc.stdout


def test_a_bag_with_tf_and_a_mounted_laser(sim, tmp_path):
    """Poses from /tf (odom -> base_link), the laser 0.25 m ahead on /tf_static: the sensor is where the
    simulated lidar was, to rounding. The map equals the direct one but where that rounding (1e-15 m) moves
    a beam off an exact cell corner, which the corner rule treats apart (docs/design.md, "Grid traversal"):
    measured 0.1 % of the known cells."""
    bag = tmp_path / "bag_tf"
    inserts = _write_bag(bag, sim, "mcap", pose_via="tf", offset=LASER_OFFSET_M)
    log = read_log(bag)
    assert log.source == "/scan [LaserScan] + /tf [TF odom -> base_link] + /tf_static base_link -> laser"
    for scan, (t, c, hd, _) in zip(log.scans, sim):
        assert (scan.sensor.x, scan.sensor.y) == pytest.approx((c[0], c[1]), abs=1e-9)
        assert math.hypot(scan.sensor.x - scan.base.x, scan.sensor.y - scan.base.y) == pytest.approx(LASER_OFFSET_M)
    rmap = build_map(log, 0.05)
    want = _reference(rmap.box, inserts)
    assert int((rmap.belief.cells() != want).sum()) <= 2e-3 * int((want != 0).sum())


def test_a_laser_mounted_upside_down_scans_clockwise(sim, tmp_path):
    """/tf_static rolls the laser by 180 degrees: its scans, reversed, map as the upright laser's do (but
    where float32 angle rounding moves a beam off an exact cell corner: measured 0.1 % of the known cells)."""
    import dataclasses

    upright = _write_bag(tmp_path / "upright", sim, "sqlite3")
    _write_bag(tmp_path / "flipped", sim, "sqlite3", upside_down=True)
    log = read_log(tmp_path / "flipped")
    assert log.source.endswith("(upside down)")
    assert all(s.angle_increment < 0 for s in log.scans)
    rmap = build_map(log, 0.05)
    want = _reference(rmap.box, upright)
    known = int((want != 0).sum())
    differ = int((rmap.belief.cells() != want).sum())
    assert differ <= 2e-3 * known, f"{differ} of {known}"
    # read as if upright, the same scans make another map
    log.scans[:] = [dataclasses.replace(s, angle_min=-s.angle_min, angle_increment=-s.angle_increment)
                    for s in log.scans]
    assert int((build_map(log, 0.05).belief.cells() != want).sum()) > 0.1 * known


def test_poses_are_interpolated_to_the_scan_stamp():
    from dexplore.logs.rosbag import MAX_POSE_GAP_S, POSE_TOLERANCE_S, _Series

    series = _Series([(10.0, Pose2D(0.0, 0.0, 3.0)), (10.5, Pose2D(1.0, 2.0, -3.0)), (20.0, Pose2D(5.0, 5.0, 0.0))])
    mid = series.at(10.25)
    assert (mid.x, mid.y) == (0.5, 1.0)
    assert abs(abs(mid.yaw) - math.pi) < 1e-12  # along the shorter arc, through pi, not through 0
    assert series.at(10.5) == Pose2D(1.0, 2.0, -3.0)
    assert series.at(10.0 - POSE_TOLERANCE_S / 2) == Pose2D(0.0, 0.0, 3.0)
    assert series.at(10.0 - 2 * POSE_TOLERANCE_S) is None
    assert 20.0 - 10.5 > MAX_POSE_GAP_S and series.at(15.0) is None


def test_bad_bags_are_one_line_errors(sim, tmp_path):
    _ros()
    bag = tmp_path / "bag"
    _write_bag(bag, sim[:30], "sqlite3")
    _one_line_error(_cli(bag, "--out", tmp_path / "o", "--scan-topic", "/nope"), "no topic '/nope'", "--scan-topic")
    _one_line_error(_cli(bag, "--out", tmp_path / "o", "--odom-topic", "/scan"), "--odom-topic /scan carries")
    nodom = tmp_path / "nodom"
    _write_bag(nodom, sim[:5], "mcap", pose_via="none")
    _one_line_error(_cli(nodom, "--out", tmp_path / "o"), "no odometry", "--odom-topic")
    noscan = tmp_path / "two"
    _write_bag(noscan, sim[:5], "mcap", topics={"scan": "/front/scan", "odom": "/odom"})
    _one_line_error(_cli(noscan, "--out", tmp_path / "o", "--scan-topic", "/scan"), "no topic '/scan'",
                    "/front/scan [sensor_msgs/msg/LaserScan]")
    _one_line_error(_cli(bag / "bag.db3", "--out", tmp_path / "o", "--max-range", "3"), "--max-range is for CARMEN")
    carmen = tmp_path / "c.log"
    carmen.write_text("FLASER 1 1.0 0 0 0 0 0 0 1.0 h 1.0\n")
    _one_line_error(_cli(carmen, "--out", tmp_path / "o", "--scan-topic", "/scan"), "for ROS 2 bags")
    for storage in ("sqlite3", "mcap"):
        whole = tmp_path / f"whole_{storage}"
        _write_bag(whole, sim[:30], storage)
        src = next(whole.glob("*.db3" if storage == "sqlite3" else "*.mcap"))
        cut = tmp_path / f"cut.{src.suffix[1:]}"
        data = src.read_bytes()
        cut.write_bytes(data[: len(data) // 2])
        _one_line_error(_cli(cut, "--out", tmp_path / "o"), str(cut), "truncated or damaged")


# ------------------------------------------------------------------ --daemon


@pytest.mark.multicast
def test_daemon_mode_plays_a_bag_into_dexplored_and_records_its_goals(sim, tmp_path):
    _ros()
    require_private_net_and_dexplored()
    bag = tmp_path / "bag"
    _write_bag(bag, sim[:41], "sqlite3")  # 20 s of log
    out = tmp_path / "out"
    proc = _cli(bag, "--out", out, "--daemon", "--private-net", "--rate", "10", "--method", "frontier",
                "--no-picture", timeout=180)
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((out / "replay.json").read_text())
    d = summary["daemon"]
    assert d["scans_sent"] == 41 and d["exit_code"] == 0
    assert d["status"]["ticks"] == 41 and d["status"]["rejects"] == 0 and d["status"]["errors"] == 0
    assert 1.5 < d["wall_s"] < 30  # 20 s of log at 10x, plus the linger
    import csv

    with open(out / "goals.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    active = [r for r in rows if r["state"] == "1"]
    assert active, rows
    box = summary["grid"]
    x0, y0 = box["origin_m"]
    for r in active:
        assert x0 <= float(r["x"]) <= x0 + box["width"] * box["resolution_m"]
        assert y0 <= float(r["y"]) <= y0 + box["height"] * box["resolution_m"]
        assert 0.0 <= float(r["time_s"]) <= 20.0
    assert rows[-1]["state"] == "2"  # the daemon's STOP on shutdown
    assert len({r["sequence"] for r in rows}) == len(rows)
    assert (out / "decisions.csv").stat().st_size > 0
    assert f"{len(rows)} goals" in proc.stdout
