"""The ROS 2 bridge: pure conversions, and the bridge logic against a fake ROS layer."""
import math
import os
import subprocess
import sys
import textwrap
from types import SimpleNamespace as NS

import numpy as np
import pytest

from dexplore import msgs
from dexplore.ros2_bridge import (
    LIDAR_MODELS, BridgeConfig, BridgeCore, Pose2D, TfBuffer, compose, goal_to_nav2_pose, laserscan_to_scan_t,
    occupancy_grid_to_patches, quaternion_from_yaw, stamp_to_utime, yaw_from_quaternion,
)
from dexplore.ros2_bridge.bridge import STATUS_ABORTED


def test_importing_the_bridge_does_not_import_rclpy():
    code = "import sys, dexplore.ros2_bridge, dexplore.ros2_bridge.node; print('rclpy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_node_without_ros_fails_with_a_clear_message():
    # rclpy made unimportable in a fresh interpreter: main() says what to install instead of a traceback.
    code = ("import sys; sys.modules['rclpy'] = None\n"
            "from dexplore.ros2_bridge import node\n"
            "sys.exit(node.main(['--robot-id', '0']))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.returncode == 2
    assert "ROS 2 is not available" in out.stderr and "dexplore[ros2]" in out.stderr
    assert "Traceback" not in out.stderr


@pytest.mark.parametrize("yaw", [0.0, 0.3, -2.0, math.pi - 1e-9, 3.0])
def test_quaternion_round_trip(yaw):
    assert yaw_from_quaternion(*quaternion_from_yaw(yaw)) == pytest.approx(math.atan2(math.sin(yaw), math.cos(yaw)))


def test_compose_chains_planar_transforms():
    map_T_odom = Pose2D(2.0, 1.0, math.pi / 2)
    odom_T_base = Pose2D(1.0, 0.0, 0.0)
    base = compose(map_T_odom, odom_T_base)
    assert (base.x, base.y, base.yaw) == pytest.approx((2.0, 2.0, math.pi / 2))
    laser = compose(base, Pose2D(-0.032, 0.0, 0.0))
    assert (laser.x, laser.y) == pytest.approx((2.0, 2.0 - 0.032))
    assert stamp_to_utime(12, 345_678_999) == 12_345_678


def test_laserscan_conversion_keeps_ros_semantics_and_the_effective_range():
    ranges = [0.5, float("nan"), 0.05, 0.0, 1.2, 1.6, 3.4, float("inf")]
    m = laserscan_to_scan_t(2, 7, Pose2D(1.0, 2.0, 0.5), 0.0, math.radians(1), 0.12, 3.5, ranges)
    d = msgs.scan_t.decode(m.encode())
    assert (d.robot_id, d.utime, d.x, d.y, d.yaw) == (2, 7, 1.0, 2.0, 0.5)
    assert d.range_max == pytest.approx(1.5) and d.range_min == pytest.approx(0.12)
    assert d.angle_increment == pytest.approx(math.radians(1), abs=1e-15)  # double on the wire
    r = d.ranges
    assert r[0] == pytest.approx(0.5) and r[4] == pytest.approx(1.2)
    assert all(math.isnan(v) for v in r[1:4])      # NaN, below range_min, 0: no information
    assert all(math.isinf(v) for v in r[5:])       # beyond 1.5 m: frees up to 1.5 m only
    full = laserscan_to_scan_t(0, 0, Pose2D(), 0.0, 0.1, 0.1, 3.5, ranges, effective_range_m=None)
    assert full.range_max == pytest.approx(3.5) and full.ranges[6] == pytest.approx(3.4)


def _grid_cells(patches, width, height):
    out = np.zeros((height, width), dtype=np.uint8)
    for m in patches:
        m = msgs.map_patch_t.decode(m.encode())
        raw = np.frombuffer(m.data, dtype=np.uint8)
        cells = np.stack([(raw >> (2 * k)) & 3 for k in range(4)], axis=1).ravel()[: m.width * m.height]
        out[m.iy0:m.iy0 + m.height, m.ix0:m.ix0 + m.width] = cells.reshape(m.height, m.width)
    return out


def test_occupancy_grid_is_resampled_into_the_daemon_grid_as_tiles():
    # A 0.05 m ROS map (Nav2 style) whose origin is 1 m right of the daemon's grid origin.
    w, h = 80, 60
    data = np.full((h, w), -1, dtype=np.int16)
    data[10:50, 5:70] = 0
    data[20:22, 30:60] = 100
    data[40, 10] = 50  # in between the thresholds: unknown
    patches = occupancy_grid_to_patches(3, 99, data.ravel().tolist(), w, h, 0.05, Pose2D(1.0, 0.0, 0.0),
                                        map_width=100, map_height=40, map_resolution=0.1, map_origin=(0.0, 0.0),
                                        tile_cells=16)
    assert patches and all(len(p.encode()) < 64_000 for p in patches)
    assert all(p.robot_id == 3 and p.utime == 99 for p in patches)
    assert [p.sequence for p in patches] == list(range(len(patches)))
    cells = _grid_cells(patches, 100, 40)
    # Daemon cell (ix, iy) has its centre at ((ix + .5) 0.1, (iy + .5) 0.1); ROS cell = floor((c - o) / 0.05).
    for iy in range(40):
        for ix in range(100):
            u = math.floor(((ix + 0.5) * 0.1 - 1.0) / 0.05)
            v = math.floor(((iy + 0.5) * 0.1) / 0.05)
            expected = 0
            if 0 <= u < w and 0 <= v < h:
                value = data[v, u]
                expected = 1 if 0 <= value <= 25 else 2 if value >= 65 else 0
            assert cells[iy, ix] == expected, (ix, iy)
    # Tiles with nothing known are not sent (the grid's right part is unknown).
    assert len(patches) < (100 // 16 + 1) * (40 // 16 + 1)


def test_rotated_occupancy_grid_origin():
    data = [0, 100]  # a 2 x 1 map: free then occupied along its x axis
    patches = occupancy_grid_to_patches(0, 0, data, 2, 1, 1.0, Pose2D(5.0, 5.0, math.pi / 2),
                                        map_width=10, map_height=10, map_resolution=1.0, map_origin=(0.0, 0.0))
    cells = _grid_cells(patches, 10, 10)
    # Rotated by 90 degrees, the map's x axis points along +y of the shared frame.
    assert cells[5, 4] == 1 and cells[6, 4] == 2 and cells.sum() == 3


class FakeRos:
    """The ROS layer of the bridge: Nav2 goals recorded, answered by the test."""

    def __init__(self, ready=True):
        self.ready = ready
        self.sent, self.cancelled, self.lines = [], [], []  # sent: (token, pose)
        self.time = (100, 0)

    def now(self):
        return self.time

    def server_ready(self):
        return self.ready

    def send_goal(self, token, pose):
        self.sent.append((token, pose))

    def cancel_goal(self, token):
        self.cancelled.append(token)

    def log(self, text):
        self.lines.append(text)


def tf_msg(*transforms, t=0.0):
    """A TFMessage-shaped object: (parent, child, Pose2D) triples at time t."""
    out = []
    for parent, child, p in transforms:
        q = quaternion_from_yaw(p.yaw)
        out.append(NS(header=NS(frame_id=parent, stamp=NS(sec=int(t), nanosec=int(round((t % 1) * 1e9)))),
                      child_frame_id=child,
                      transform=NS(translation=NS(x=p.x, y=p.y, z=0.0), rotation=NS(x=q[0], y=q[1], z=q[2], w=q[3]))))
    return NS(transforms=out)


def odom(t, x, y, yaw, frame="odom"):
    qx, qy, qz, qw = quaternion_from_yaw(yaw)
    return NS(header=NS(frame_id=frame, stamp=NS(sec=int(t), nanosec=int(round((t % 1) * 1e9)))),
              pose=NS(pose=NS(position=NS(x=x, y=y, z=0.0), orientation=NS(x=qx, y=qy, z=qz, w=qw))))


def laser(t, ranges, range_min=0.12, range_max=3.5):
    return NS(header=NS(frame_id="base_scan", stamp=NS(sec=int(t), nanosec=int(round((t % 1) * 1e9)))),
              angle_min=0.0, angle_increment=2 * math.pi / len(ranges), range_min=range_min, range_max=range_max,
              ranges=ranges)


def goal(robot, seq, state, x=1.0, y=2.0, yaw=0.5, instance=77):
    g = msgs.goal_t()
    g.utime, g.robot_id, g.sequence, g.state, g.x, g.y, g.yaw = 0, robot, seq, state, x, y, yaw
    g.instance_id = instance
    g.num_path, g.path_x, g.path_y = 1, [x], [y]
    return g.encode()


def test_tf_buffer_composes_chains_through_the_common_ancestor_and_interpolates():
    tf = TfBuffer()
    assert tf.set_transform("map", "odom", 0, Pose2D(10.0, 5.0, math.pi), static=True)
    assert tf.set_transform("odom", "base", 1_000_000, Pose2D(0.0, 0.0, 0.0))
    assert tf.set_transform("odom", "base", 2_000_000, Pose2D(1.0, 0.0, 1.0))
    assert tf.set_transform("/base", "laser", 0, Pose2D(-0.05, 0.0, 0.0), static=True)  # leading slash as tf2
    mid = tf.lookup("map", "base", 1_500_000)
    assert (mid.x, mid.y, mid.yaw) == pytest.approx((9.5, 5.0, math.pi + 0.5 - 2 * math.pi))
    latest = tf.lookup("map", "laser")
    expected = compose(compose(Pose2D(10.0, 5.0, math.pi), Pose2D(1.0, 0.0, 1.0)), Pose2D(-0.05, 0.0, 0.0))
    assert (latest.x, latest.y, latest.yaw) == pytest.approx((expected.x, expected.y, expected.yaw))
    back = tf.lookup("laser", "map")  # the inverse direction
    round_trip = compose(back, latest)
    assert (round_trip.x, round_trip.y, round_trip.yaw) == pytest.approx((0.0, 0.0, 0.0), abs=1e-12)
    # Beyond the history: only within the tolerance.
    assert tf.lookup("odom", "base", 2_100_000) is None
    assert tf.lookup("odom", "base", 2_100_000, tolerance_us=200_000).x == pytest.approx(1.0)
    assert tf.lookup("map", "nowhere") is None
    # Yaw interpolates along the shorter arc (+179 deg -> -179 deg passes 180, not 0).
    tf.set_transform("odom", "spin", 0, Pose2D(0.0, 0.0, math.radians(179)))
    tf.set_transform("odom", "spin", 1_000, Pose2D(0.0, 0.0, math.radians(-179)))
    assert abs(tf.lookup("odom", "spin", 500).yaw) == pytest.approx(math.pi)


def test_tf_buffer_refuses_cycles_self_loops_and_non_finite_transforms():
    tf = TfBuffer()
    assert tf.set_transform("a", "b", 0, Pose2D())
    assert tf.set_transform("b", "c", 0, Pose2D())
    assert not tf.set_transform("c", "a", 0, Pose2D())  # would make a its own ancestor
    assert not tf.set_transform("a", "a", 0, Pose2D())
    assert not tf.set_transform("", "x", 0, Pose2D())
    assert not tf.set_transform("a", "d", 0, Pose2D(float("nan"), 0.0, 0.0))
    assert tf.frames() == ["a", "b", "c"]
    with pytest.raises(ValueError):
        TfBuffer(history_s=0)


def test_lds01_shaped_scans_treat_zero_as_no_return():
    # hls_lfcd_lds_driver: 360 beams, range_min 0.12, range_max 3.5, 0.0 where nothing came back.
    ranges = [0.0, 0.5, 0.0, 2.0, 0.08, float("inf")]
    lds01 = LIDAR_MODELS["lds-01"]
    m = laserscan_to_scan_t(0, 0, Pose2D(), 0.0, 0.1, 0.12, 3.5, ranges, 1.5, lds01)
    r = m.ranges
    assert math.isinf(r[0]) and math.isinf(r[2])        # no return: frees the beam up to 1.5 m
    assert r[1] == pytest.approx(0.5)
    assert math.isinf(r[3]) and math.isinf(r[5])        # beyond the effective range
    assert math.isnan(r[4])                             # below range_min: no information
    generic = laserscan_to_scan_t(0, 0, Pose2D(), 0.0, 0.1, 0.12, 3.5, ranges, 1.5)
    assert math.isnan(generic.ranges[0])                # ROS semantics: 0 is invalid


def test_lds02_shaped_scans_get_a_range_floor_and_a_clamped_range_max():
    # ld08_driver: range_min 0.0, range_max 100.0; near readings below 0.16 m are noise.
    ranges = [0.03, 0.2, 7.5, 9.0, float("nan")]
    lds02 = LIDAR_MODELS["lds-02"]
    m = laserscan_to_scan_t(0, 0, Pose2D(), 0.0, 0.1, 0.0, 100.0, ranges, None, lds02)
    assert m.range_min == pytest.approx(0.16) and m.range_max == pytest.approx(8.0)
    r = m.ranges
    assert math.isnan(r[0]) and r[1] == pytest.approx(0.2) and r[2] == pytest.approx(7.5)
    assert math.isinf(r[3]) and math.isnan(r[4])
    unclamped = laserscan_to_scan_t(0, 0, Pose2D(), 0.0, 0.1, 0.0, 100.0, ranges, None)
    assert unclamped.range_max == pytest.approx(100.0) and math.isnan(unclamped.ranges[0]) is False
    with pytest.raises(ValueError, match="range limits"):
        laserscan_to_scan_t(0, 0, Pose2D(), 0.0, 0.1, 2.0, 1.0, ranges, None)


def _core(cfg=None, ros=None):
    out = []
    core = BridgeCore(cfg or BridgeConfig(robot_id=1), ros or FakeRos(), lambda ch, data: out.append((ch, data)))
    return core, out


def test_bridge_turns_odom_and_scan_into_daemon_inputs_in_the_map_frame():
    core, out = _core()
    core.on_tf(tf_msg(("map", "odom", Pose2D(10.0, 5.0, math.pi))), static=False)
    core.on_tf(tf_msg(("base_footprint", "base_scan", Pose2D(-0.05, 0.0, 0.0))), static=True)
    core.on_scan(laser(1.0, [1.0] * 360))
    assert out == []  # no odometry yet: the scan waits
    core.on_odom(odom(1.0, 1.0, 0.0, 0.0))
    assert [ch for ch, _ in out] == ["DX1_SCAN", "DX1_POSE"]  # the waiting scan went out first
    core.on_odom(odom(1.02, 1.0, 0.0, 0.0))  # above 10 Hz: not forwarded
    core.on_scan(laser(1.02, [1.0] * 360))
    assert [ch for ch, _ in out] == ["DX1_SCAN", "DX1_POSE", "DX1_SCAN"]
    pose = msgs.pose_t.decode(out[1][1])
    assert (pose.robot_id, pose.utime) == (1, 1_000_000)
    assert (pose.x, pose.y) == pytest.approx((9.0, 5.0)) and abs(pose.yaw) == pytest.approx(math.pi)
    scan = msgs.scan_t.decode(out[2][1])
    assert scan.utime == 1_020_000 and scan.num_ranges == 360
    assert (scan.x, scan.y) == pytest.approx((9.05, 5.0))  # the laser sits 5 cm behind the base, facing -x
    assert scan.range_max == pytest.approx(1.5)
    core.on_odom(odom(1.2, 1.0, 0.0, 0.0, frame="tb3_1/odom"))  # a prefix mismatch is reported once
    core.on_odom(odom(1.3, 1.0, 0.0, 0.0, frame="tb3_1/odom"))
    assert core.counts["odom_wrong_frame"] == 2 and sum("frame" in line for line in core.ros.lines) == 1


def test_a_scan_is_placed_at_the_pose_of_its_stamp_not_the_latest():
    # Turning at 1 rad/s with odometry at 30 Hz; the scan was taken between two odometry samples and arrives
    # after a later one. The laser sits 0.2 m ahead of the base, so heading errors move it.
    cfg = BridgeConfig(robot_id=0, use_tf=False, laser_offset=Pose2D(0.2, 0.0, 0.0))
    core, out = _core(cfg)
    for k in range(10):
        t = k / 30
        core.on_odom(odom(t, 0.0, 0.0, 1.0 * t))
    t_scan = 5.5 / 30  # between odometry samples 5 and 6
    core.on_scan(laser(t_scan, [1.0] * 8))
    scan = msgs.scan_t.decode([d for ch, d in out if ch == "DX0_SCAN"][-1])
    assert scan.yaw == pytest.approx(t_scan, abs=1e-9)
    assert (scan.x, scan.y) == pytest.approx((0.2 * math.cos(t_scan), 0.2 * math.sin(t_scan)), abs=1e-9)
    # With the latest pose instead (9/30 s), a wall 1.5 m away would have moved by 1.5 * 0.117 rad = 17.5 cm.


def test_a_scan_newer_than_odometry_waits_for_it_then_is_dropped():
    cfg = BridgeConfig(robot_id=0, use_tf=False, scan_wait_s=0.25)
    core, out = _core(cfg)
    core.on_odom(odom(1.0, 0.0, 0.0, 0.0))
    core.on_scan(laser(1.1, [1.0] * 4))  # odometry has not reached 1.1 s yet
    assert not any(ch == "DX0_SCAN" for ch, _ in out)
    core.on_odom(odom(1.12, 0.3, 0.0, 0.0))  # now it has: sent, interpolated
    scans = [msgs.scan_t.decode(d) for ch, d in out if ch == "DX0_SCAN"]
    assert len(scans) == 1 and scans[0].x == pytest.approx(0.25 - 0.032)
    core.on_scan(laser(1.2, [1.0] * 4))
    core.on_scan(laser(1.3, [1.0] * 4))
    core.on_scan(laser(1.5, [1.0] * 4))  # odometry stopped: 1.2 has waited 0.3 s of scans by now
    assert core.counts["scans_dropped"] == 1 and len(core._pending_scans) == 2


def test_without_tf_the_start_pose_is_map_to_odom_and_is_published_static():
    cfg = BridgeConfig(robot_id=0, use_tf=False, odom_origin=Pose2D(-1.5, 2.0, 0.0), odom_frame="tb3_0/odom")
    core, out = _core(cfg)
    assert core.static_transforms() == [("map", "tb3_0/odom", Pose2D(-1.5, 2.0, 0.0))]
    core.on_odom(odom(2.0, 0.5, 0.0, 0.0, frame="tb3_0/odom"))
    p = msgs.pose_t.decode(out[0][1])
    assert (p.x, p.y) == pytest.approx((-1.0, 2.0))
    core.on_tf(tf_msg(("map", "tb3_0/odom", Pose2D(50.0, 0.0, 0.0))))  # TF is ignored without TF
    core.on_odom(odom(2.5, 0.5, 0.0, 0.0, frame="tb3_0/odom"))
    assert msgs.pose_t.decode(out[-1][1]).x == pytest.approx(-1.0)
    with_tf, out2 = _core(BridgeConfig(robot_id=0))
    assert with_tf.static_transforms() == []
    with_tf.on_odom(odom(2.0, 0.5, 0.0, 0.0))  # TF wanted but not there yet: wait for localisation
    assert out2 == [] and any("no TF map -> odom" in line for line in with_tf.ros.lines)


def test_a_new_goal_preempts_without_a_cancel_and_idle_cancels():
    ros = FakeRos()
    core, _ = _core(BridgeConfig(robot_id=2), ros)
    core.on_goal(goal(2, 1, msgs.goal_t.STATE_ACTIVE, 1.0, 2.0, math.pi / 2))
    core.on_goal(goal(2, 1, msgs.goal_t.STATE_ACTIVE, 1.0, 2.0, math.pi / 2))  # republished copy
    assert len(ros.sent) == 1
    token, sent = ros.sent[0]
    assert sent["frame_id"] == "map" and sent["position"] == (1.0, 2.0, 0.0) and sent["sec"] == 100
    assert sent["orientation"] == pytest.approx(goal_to_nav2_pose(0, 0, math.pi / 2)["orientation"])
    core.on_goal_response(token, True)
    core.on_goal(goal(2, 2, msgs.goal_t.STATE_ACTIVE, 1.02, 2.0, 0.0))  # same point, new path: not re-sent
    assert len(ros.sent) == 1 and core.goal.sequence == 2
    core.on_goal(goal(2, 3, msgs.goal_t.STATE_ACTIVE, 4.0, 2.0))  # a new point: sent, nothing cancelled
    assert len(ros.sent) == 2 and ros.cancelled == []
    core.on_goal_result(token, 6)  # Nav2 aborts the preempted goal: not ours any more, not reported
    assert core.counts["goals_unreachable_reported"] == 0 and core.goal.token == ros.sent[1][0]
    core.on_goal(goal(1, 9, msgs.goal_t.STATE_ACTIVE))  # robot 1's goal is not ours
    core.on_goal(b"garbage")
    assert core.counts["ignored_goals"] == 2
    core.on_goal(goal(2, 4, msgs.goal_t.STATE_IDLE))
    assert ros.cancelled == [ros.sent[1][0]] and len(ros.sent) == 2
    core.on_goal(goal(2, 5, msgs.goal_t.STATE_STOP))
    assert len(ros.cancelled) == 1  # nothing active to cancel
    with pytest.raises(ValueError):
        BridgeConfig(robot_id=0, input="map")


def test_a_goal_waits_for_the_server_and_goes_out_when_it_appears():
    ros = FakeRos(ready=False)
    core, _ = _core(BridgeConfig(robot_id=0), ros)
    core.on_goal(goal(0, 1, msgs.goal_t.STATE_ACTIVE, 3.0, 1.0))
    core.on_timer()
    assert ros.sent == [] and any("not available" in line for line in ros.lines)
    core.on_goal(goal(0, 2, msgs.goal_t.STATE_ACTIVE, 5.0, 1.0))  # replaced while waiting: only the newest goes
    ros.ready = True
    core.on_timer()
    core.on_timer()
    assert [p["position"][0] for _, p in ros.sent] == [5.0]


def _results(out):
    return [msgs.goal_result_t.decode(d) for ch, d in out if ch.endswith("_GOAL_RESULT")]


def test_a_rejected_goal_is_re_sent_with_back_off_and_never_reported_unreachable():
    # Nav2 rejects every goal until it is active: that says nothing about the goal.
    ros = FakeRos()
    # Seconds pass without the daemon's statuses (not modelled here): the watchdog is off.
    core, out = _core(BridgeConfig(robot_id=0, retry_s=1.0, daemon_timeout_s=0.0), ros)
    core.on_goal(goal(0, 7, msgs.goal_t.STATE_ACTIVE, 3.0, 1.0))
    waits = []
    for attempt in range(5):
        core.on_goal_response(ros.sent[-1][0], False)
        sent, waited = len(ros.sent), 0
        while len(ros.sent) == sent:
            ros.time = (ros.time[0] + 1, 0)
            waited += 1
            core.on_timer()
        waits.append(waited)
    assert waits == [1, 2, 4, 8, 8]  # doubling, capped at 8 s
    assert core.counts["goals_resent"] == 5 and _results(out) == []
    assert sum("rejected" in line for line in ros.lines) == 1
    core.on_goal_response(ros.sent[-1][0], True)
    assert core.goal.state == "accepted"


def test_an_aborted_goal_is_reported_unreachable_and_a_success_as_reached():
    ros = FakeRos()
    core, out = _core(BridgeConfig(robot_id=3), ros)
    core.on_goal(goal(3, 4, msgs.goal_t.STATE_ACTIVE, 2.0, 2.0))
    core.on_goal_response(ros.sent[-1][0], True)
    core.on_goal_result(ros.sent[-1][0], 6, 9000, "no valid path")
    core.on_goal(goal(3, 5, msgs.goal_t.STATE_ACTIVE, 6.0, 2.0))
    core.on_goal_response(ros.sent[-1][0], True)
    core.on_goal_result(ros.sent[-1][0], 4)
    unreachable, reached = _results(out)
    assert (unreachable.sequence, unreachable.outcome, unreachable.error_code, unreachable.reason) == \
        (4, msgs.goal_result_t.OUTCOME_UNREACHABLE, 9000, "no valid path")
    assert (reached.sequence, reached.outcome) == (5, msgs.goal_result_t.OUTCOME_REACHED)
    assert core.counts["goals_aborted"] == 1 and core.counts["goals_succeeded"] == 1
    assert any("aborted goal 4" in line for line in ros.lines)


def test_shutdown_cancels_the_goal_nav2_has_even_before_its_response():
    ros = FakeRos()
    core, _ = _core(BridgeConfig(robot_id=0), ros)
    core.on_goal(goal(0, 1, msgs.goal_t.STATE_ACTIVE, 3.0, 1.0))
    core.shutdown()
    assert ros.cancelled == [ros.sent[0][0]]
    core.shutdown()
    assert len(ros.cancelled) == 1


def test_bridge_map_input_sends_local_map_tiles_of_the_team_frame_only():
    cfg = BridgeConfig(robot_id=0, input="map", map_width=40, map_height=40, map_resolution=0.1, map_origin=(0.0, 0.0))
    core, out = _core(cfg)
    q = quaternion_from_yaw(0.0)

    def grid(frame):
        return NS(header=NS(frame_id=frame, stamp=NS(sec=3, nanosec=0)),
                  info=NS(resolution=0.05, width=20, height=20,
                          origin=NS(position=NS(x=0.0, y=0.0, z=0.0), orientation=NS(x=q[0], y=q[1], z=q[2], w=q[3]))),
                  data=[0] * 400)

    core.on_map(grid("tb3_0/map"))  # slam_toolbox's own frame, not the team's: ignored, said once
    core.on_map(grid("tb3_0/map"))
    assert out == [] and core.counts["maps_wrong_frame"] == 2 and len(core.ros.lines) == 1
    core.on_map(grid("/map"))
    core.on_scan(laser(3.0, [1.0] * 10))  # ignored with input = "map"
    assert out and all(ch == "DX0_LOCAL_MAP" for ch, _ in out)
    cells = _grid_cells([msgs.map_patch_t.decode(d) for _, d in out], 40, 40)
    assert cells[:10, :10].min() == 1 and cells.sum() == 100


def test_node_arguments_ros_args_negative_numbers_and_lidar_models():
    from dexplore.ros2_bridge import node

    args, ros = node.parse_args(["--robot-id", "1", "--namespace", "tb3_1", "--no-tf", "--odom-origin", "-1.5,2,0",
                                 "--ros-args", "-r", "/tf:=tf", "-p", "use_sim_time:=true", "--", "--lidar", "lds-02"])
    assert ros == ["--ros-args", "-r", "/tf:=tf", "-p", "use_sim_time:=true", "--"]
    assert args.odom_origin == Pose2D(-1.5, 2.0, 0.0) and args.no_tf and args.lidar == "lds-02"
    cfg = node.config_from_args(args)
    assert (cfg.odom_frame, cfg.base_frame, cfg.laser_frame, cfg.map_frame) == \
        ("tb3_1/odom", "tb3_1/base_footprint", "tb3_1/base_scan", "map")
    assert cfg.lidar == LIDAR_MODELS["lds-02"] and not cfg.use_tf
    args, _ = node.parse_args(["--robot-id", "0", "--frame-prefix", "", "--namespace", "tb3_0", "--zero-means",
                               "no-return", "--laser-offset", "-0.05,0,0"])
    cfg = node.config_from_args(args)
    assert cfg.odom_frame == "odom" and cfg.lidar.zero_is_no_return and cfg.laser_offset.x == -0.05
    assert node.lidar_model(args, environ={"LDS_MODEL": "LDS-01"}).zero_is_no_return
    args.zero_means = None
    assert node.lidar_model(args, environ={"LDS_MODEL": "LDS-01"}) == LIDAR_MODELS["lds-01"]
    assert node.lidar_model(args, environ={}) == LIDAR_MODELS["generic"]
    for bad in (["--odom-origin", "1,2"], ["--effective-range", "-1"], ["--input", "map"], ["--map-grid", "1,2"],
                ["--range-floor", "-0.1"], ["--odom-origin", "nan,0,0"], ["--lidar", "lds-9"]):
        with pytest.raises(SystemExit):
            node.parse_args(["--robot-id", "0", *bad])


def test_node_talks_on_the_robot_side_only(capsys):
    from dexplore import _core as core
    from dexplore.ros2_bridge import node

    args, _ = node.parse_args(["--robot-id", "0", "--max-goal-distance", "25", "--map-grid", "10,20,0.5,-1,-2"])
    assert args.robot_lcm_url == core.DEFAULT_ROBOT_LCM_URL == "udpm://239.255.76.68:7668?ttl=0"
    cfg = node.config_from_args(args)
    assert cfg.max_goal_distance_m == 25.0 and (cfg.map_width, cfg.map_height, cfg.map_origin) == (10, 20, (-1.0, -2.0))
    with pytest.raises(SystemExit):  # the radio's flag: a clear error, not a bridge on the radio
        node.parse_args(["--robot-id", "0", "--lcm-url", "udpm://239.255.76.67:7667?ttl=1"])
    assert "--robot-lcm-url" in capsys.readouterr().err
    assert node.ttl_is_zero(core.DEFAULT_ROBOT_LCM_URL) and node.ttl_is_zero("udpm://239.255.76.68:7668")
    assert not node.ttl_is_zero("udpm://239.255.76.68:7668?recv_buf_size=100&ttl=1")

@pytest.mark.multicast
def test_bridge_drives_a_real_dexplored_to_send_nav2_goals(tmp_path):
    """Fake TurtleBot (odometry + scans from a simulated world) -> bridge -> LCM -> dexplored -> goals -> bridge -> fake Nav2."""
    from dexplore.swarm import run_in_private_net
    from live_lcm import require_private_net_and_dexplored

    daemon = require_private_net_and_dexplored()
    script = textwrap.dedent(f"""
        import math, subprocess, sys, time
        from types import SimpleNamespace as NS
        import lcm, numpy as np
        sys.path.insert(0, {os.path.dirname(__file__)!r})
        from test_ros2_bridge import FakeRos, odom, laser
        from dexplore import _core, make_world
        from dexplore.msgs import status_t
        from dexplore.ros2_bridge import BridgeConfig, BridgeCore, Pose2D
        from dexplore.swarm.binaries import daemon_env
        url = _core.DEFAULT_ROBOT_LCM_URL  # the daemon's robot side; its radio stays on LCM's default
        world = make_world("forest", seed=1)
        g = world.truth.geometry
        d = subprocess.Popen([{str(daemon)!r}, "--set", "map.width=%d" % g.width, "--set", "map.height=%d" % g.height,
                              "--set", "map.resolution=%g" % g.resolution, "--set", "radio=direct", "--set", "clock=sim",
                              "--set", "robot.speed_mps=0.26", "--set", "robot.diameter_m=0.3", "--robot-lcm-url", url,
                              "--set", "method=dmce+ppi+mh"], env=daemon_env(), stderr=subprocess.DEVNULL)
        lc = lcm.LCM(url)
        ros = FakeRos()
        start = np.array(world.default_start)
        core = BridgeCore(BridgeConfig(robot_id=0, use_tf=False, odom_origin=Pose2D(*start, 0.0), effective_range_m=3.5),
                          ros, lambda ch, data: lc.publish(ch, data))
        def on_goal(ch, data):
            core.on_goal(data)
            if core.goal is not None and core.goal.state == "sent":
                core.on_goal_response(core.goal.token, True)
        lc.subscribe("DX0_GOAL", on_goal)
        status = []
        lc.subscribe("DX0_STATUS", lambda ch, data: status.append(status_t.decode(data)))
        lidar = _core.Lidar(_core.LidarParams(360, 3.5), g)
        pos = np.zeros(2)  # in the odom frame
        while not status:
            lc.handle_timeout(100)
        for k in range(300):  # 30 s at 10 Hz
            t = 1.0 + 0.1 * k
            if ros.sent:  # drive towards Nav2's current goal at 0.26 m/s
                gx, gy, _ = ros.sent[-1][1]["position"]
                delta = np.array([gx, gy]) - start - pos
                n = np.linalg.norm(delta)
                if n > 1e-6:
                    step = delta * min(1.0, 0.026 / n)
                    p_new = start + pos + step
                    c = g.world_to_cell(p_new)
                    if world.truth.cells()[c[1], c[0]] == 1:
                        pos = pos + step
            core.on_odom(odom(t, pos[0], pos[1], 0.0))
            here = start + pos
            core.on_scan(laser(t, lidar.ranges(world.truth, here).tolist()))
            deadline = time.monotonic() + 2.0
            while time.monotonic() < deadline and (not status or status[-1].utime < int(round(t * 1e6))):
                lc.handle_timeout(50)
        d.terminate(); d.wait(timeout=10)
        s = status[-1]
        print(len(ros.sent), s.ticks, s.known_cells, sum(s.rejects), float(np.linalg.norm(pos)))
    """)
    proc = run_in_private_net([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr[-3000:]
    goals, ticks, known, rejected, moved = proc.stdout.split()[-5:]
    assert int(goals) >= 2          # the daemon's decisions reached "Nav2"
    assert int(ticks) == 300        # every bridged scan became a tick
    assert int(known) > 200         # the bridged scans built the daemon's map (3.5 m range, 0.5 m cells)
    assert int(rejected) == 0       # and nothing the bridge sent was rejected
    assert float(moved) > 1.0


def test_a_goal_after_a_cancel_waits_for_the_cancelled_goals_result():
    # Nav2 ends every goal it holds when a cancel completes (terminate_all): a goal sent in between would die.
    ros = FakeRos()
    # Seconds pass without the daemon's statuses (not modelled here): the watchdog is off.
    core, _ = _core(BridgeConfig(robot_id=0, cancel_wait_s=2.0, daemon_timeout_s=0.0), ros)
    core.on_goal(goal(0, 1, msgs.goal_t.STATE_ACTIVE, 3.0, 1.0))
    first = ros.sent[0][0]
    core.on_goal_response(first, True)
    core.on_goal(goal(0, 2, msgs.goal_t.STATE_IDLE))
    core.on_goal(goal(0, 3, msgs.goal_t.STATE_ACTIVE, 6.0, 1.0))
    core.on_timer()
    assert ros.cancelled == [first] and len(ros.sent) == 1  # held back
    core.on_goal_result(first, 5)  # CANCELED: now it goes
    assert len(ros.sent) == 2 and ros.sent[1][1]["position"][0] == 6.0
    # Without an answer it goes after cancel_wait_s.
    core.on_goal_response(ros.sent[1][0], True)
    core.on_goal(goal(0, 4, msgs.goal_t.STATE_IDLE))
    core.on_goal(goal(0, 5, msgs.goal_t.STATE_ACTIVE, 9.0, 1.0))
    assert len(ros.sent) == 2
    ros.time = (ros.time[0] + 3, 0)
    core.on_timer()
    assert len(ros.sent) == 3


def test_hostile_goal_bytes_are_counted_never_raised():
    core, _ = _core(BridgeConfig(robot_id=0), FakeRos())
    good = goal(0, 1, msgs.goal_t.STATE_ACTIVE)
    fingerprint = good[:8]
    for bad in (b"", b"\x00" * 3, good[:-3], fingerprint + b"\xff" * 40, good[:8] + b"\x00" * 8,
                fingerprint + good[8:60] + b"\x7f\xff\xff\xff"):
        core.on_goal(bad)
    assert core.counts["ignored_goals"] == 6 and core.goal is None


def test_a_restarted_daemon_is_followed_by_its_instance_id_and_old_copies_are_not():
    ros = FakeRos()
    core, out = _core(BridgeConfig(robot_id=0), ros)

    def at(seq, utime, x, instance=77):
        g = msgs.goal_t.decode(goal(0, seq, msgs.goal_t.STATE_ACTIVE, x, 1.0, instance=instance))
        g.utime = utime
        return g.encode()

    core.on_goal(at(40, 100, 1.0))
    core.on_goal(at(39, 90, 5.0))    # an older copy arriving late: ignored
    core.on_goal(at(39, 500, 5.0))   # a lower sequence at a later time, same instance: still old
    assert len(ros.sent) == 1
    core.on_goal(at(2, 50, 7.0, instance=78))  # another instance: a restart, whatever its clock says
    assert len(ros.sent) == 2 and ros.sent[1][1]["position"][0] == 7.0
    assert any("restarted" in line for line in ros.lines) and core.counts["daemon_restarts"] == 1
    # Results name the instance that sent the goal, so the new daemon can tell them from the old one's.
    core.on_goal_response(ros.sent[1][0], True)
    core.on_goal_result(ros.sent[1][0], STATUS_ABORTED)
    assert [(r.sequence, r.instance_id) for r in _results(out)] == [(2, 78)]


def test_an_implausible_sequence_jump_is_refused_and_does_not_silence_the_daemon():
    ros = FakeRos()
    core, _ = _core(BridgeConfig(robot_id=0), ros)
    core.on_goal(goal(0, 5, msgs.goal_t.STATE_ACTIVE, 1.0, 1.0))
    core.on_goal(goal(0, 2**63 - 1, msgs.goal_t.STATE_ACTIVE, 30.0, 30.0))  # forged: drive elsewhere
    core.on_goal(goal(0, 2**63 - 1, msgs.goal_t.STATE_STOP))                 # forged: stop the robot
    assert core.counts["goals_sequence_jump"] == 2 and len(ros.sent) == 1 and not ros.cancelled
    core.on_goal(goal(0, 6, msgs.goal_t.STATE_ACTIVE, 3.0, 1.0))  # the daemon's next goal still goes
    assert len(ros.sent) == 2 and ros.sent[1][1]["position"][0] == 3.0
    # A forged new instance is followed (a restart looks the same) but locks nothing out: the daemon's
    # next goal is another instance again.
    core.on_goal(goal(0, 2**63 - 1, msgs.goal_t.STATE_ACTIVE, 4.0, 1.0, instance=5))
    core.on_goal(goal(0, 7, msgs.goal_t.STATE_ACTIVE, 8.0, 1.0))
    assert ros.sent[-1][1]["position"][0] == 8.0


def test_goals_outside_the_map_or_too_far_are_refused_and_counted():
    ros = FakeRos()
    cfg = BridgeConfig(robot_id=0, map_width=100, map_height=50, map_resolution=0.5, map_origin=(-10.0, -5.0),
                       max_goal_distance_m=30.0, use_tf=False)
    core, _ = _core(cfg, ros)
    core.on_goal(goal(0, 1, msgs.goal_t.STATE_ACTIVE, 45.0, 1.0))   # the grid ends at x = 40
    core.on_goal(goal(0, 2, msgs.goal_t.STATE_ACTIVE, 1.0, -6.0))   # ... and starts at y = -5
    assert core.counts["goals_out_of_bounds"] == 2 and ros.sent == []
    assert sum("not driving there" in line for line in ros.lines) == 1  # logged once
    core.on_odom(odom(1.0, 0.0, 0.0, 0.0))
    core.on_goal(goal(0, 3, msgs.goal_t.STATE_ACTIVE, 35.0, 1.0))   # in the map, 35 m from the robot
    assert core.counts["goals_out_of_bounds"] == 3 and ros.sent == []
    core.on_goal(goal(0, 4, msgs.goal_t.STATE_ACTIVE, 20.0, 1.0))
    assert len(ros.sent) == 1 and ros.sent[0][1]["position"][0] == 20.0


def test_idle_cancels_every_goal_nav2_may_still_hold():
    ros = FakeRos()
    core, _ = _core(BridgeConfig(robot_id=0), ros)
    core.on_goal(goal(0, 1, msgs.goal_t.STATE_ACTIVE, 3.0, 1.0))
    a = ros.sent[0][0]
    core.on_goal_response(a, True)
    core.on_goal(goal(0, 2, msgs.goal_t.STATE_ACTIVE, 6.0, 1.0))  # preempts; no answer yet
    b = ros.sent[1][0]
    core.on_goal(goal(0, 3, msgs.goal_t.STATE_IDLE))
    assert sorted(ros.cancelled) == [a, b]  # A may still be running if B is never accepted


def test_lost_results_missing_responses_and_a_vanished_server_re_send_the_goal():
    ros = FakeRos()
    # Seconds pass without the daemon's statuses (not modelled here): the watchdog is off.
    core, out = _core(BridgeConfig(robot_id=0, retry_s=1.0, response_timeout_s=5.0, daemon_timeout_s=0.0), ros)
    core.on_goal(goal(0, 1, msgs.goal_t.STATE_ACTIVE, 3.0, 1.0))
    core.on_goal_response(ros.sent[-1][0], True)
    core.on_goal_result(ros.sent[-1][0], 0)  # the result request failed: unknown, so sent again
    ros.time = (ros.time[0] + 2, 0)
    core.on_timer()
    assert len(ros.sent) == 2 and _results(out) == []
    ros.time = (ros.time[0] + 6, 0)  # no response within 5 s
    core.on_timer()
    assert len(ros.sent) == 3
    core.on_goal_response(ros.sent[-1][0], True)
    ros.ready = False  # Nav2 went away: the goal went with it
    core.on_timer()
    assert len(ros.sent) == 3 and core.goal.state == "unsent"
    ros.ready = True
    core.on_timer()
    assert len(ros.sent) == 4 and core.counts["goals_lost"] == 3


def test_nothing_is_sent_after_shutdown():
    ros = FakeRos()
    core, _ = _core(BridgeConfig(robot_id=0), ros)
    core.on_goal(goal(0, 1, msgs.goal_t.STATE_ACTIVE, 3.0, 1.0))
    core.on_goal_response(ros.sent[0][0], True)
    core.shutdown()
    core.on_goal(goal(0, 2, msgs.goal_t.STATE_ACTIVE, 6.0, 1.0))  # still in the LCM queue at exit
    core.on_goal_result(ros.sent[0][0], 5)  # the cancel completing must not release it
    core.on_timer()
    assert len(ros.sent) == 1 and ros.cancelled == [ros.sent[0][0]]


def test_time_going_back_clears_the_pose_history_instead_of_silencing_the_bridge():
    core, out = _core(BridgeConfig(robot_id=0, use_tf=False))
    for k in range(20):
        core.on_odom(odom(100 + 0.1 * k, 0.1 * k, 0.0, 0.0))
    core.on_odom(odom(5.0, 0.0, 0.0, 0.0))  # a simulator reset
    core.on_scan(laser(5.0, [1.0] * 4))
    core.on_odom(odom(5.2, 0.1, 0.0, 0.0))
    poses = [msgs.pose_t.decode(d) for ch, d in out if ch == "DX0_POSE"]
    scans = [msgs.scan_t.decode(d) for ch, d in out if ch == "DX0_SCAN"]
    assert poses[-1].utime == 5_200_000 and scans and scans[-1].utime == 5_000_000
    assert core.counts["time_jumps"] == 1


def test_malformed_maps_and_scans_are_dropped_and_said_once():
    cfg = BridgeConfig(robot_id=0, input="map", map_width=40, map_height=40, map_resolution=0.1, map_origin=(0.0, 0.0))
    core, out = _core(cfg)
    q = quaternion_from_yaw(0.0)

    def grid(w, h, n, res=0.05):
        return NS(header=NS(frame_id="map", stamp=NS(sec=3, nanosec=0)),
                  info=NS(resolution=res, width=w, height=h,
                          origin=NS(position=NS(x=0.0, y=0.0, z=0.0), orientation=NS(x=q[0], y=q[1], z=q[2], w=q[3]))),
                  data=[0] * n)

    for bad in (grid(20, 20, 399), grid(0, 20, 0), grid(20, 20, 400, res=0.0), grid(20, 20, 400, res=float("nan"))):
        core.on_map(bad)
    assert out == [] and core.counts["maps_malformed"] == 4 and len(core.ros.lines) == 1
    scans, out2 = _core(BridgeConfig(robot_id=0, use_tf=False, effective_range_m=0.1))
    scans.on_odom(odom(1.0, 0.0, 0.0, 0.0))
    scans.on_scan(laser(1.0, [1.0] * 4))  # effective range 0.1 m below range_min 0.12 m: unusable
    wrong = laser(1.0, [1.0] * 4)
    wrong.header.frame_id = "tb3_1/base_scan"
    scans.on_scan(wrong)
    assert not any(ch == "DX0_SCAN" for ch, _ in out2) and scans.counts["scans_dropped"] == 2
    assert scans.counts["scans_wrong_frame"] == 1


def status(robot, ticks=1):
    s = msgs.status_t()
    s.robot_id, s.ticks, s.state, s.method = robot, ticks, msgs.status_t.STATE_EXPLORING, "frontier"
    return s.encode()


def test_a_silent_daemon_stops_the_robot_once_and_its_return_resumes_its_goals():
    ros = FakeRos()
    core, _ = _core(BridgeConfig(robot_id=1, daemon_timeout_s=2.0), ros)
    core.on_status(status(1))                     # t = 100: the daemon is heard
    core.on_goal(goal(1, 4, msgs.goal_t.STATE_ACTIVE, 3.0, 1.0))
    (token, _), = ros.sent
    core.on_goal_response(token, True)
    ros.time = (101, 500_000_000)
    core.on_goal(goal(1, 4, msgs.goal_t.STATE_ACTIVE, 3.0, 1.0))  # its repeat: alive
    ros.time = (103, 400_000_000)                 # 1.9 s after the repeat: still within the timeout
    core.on_timer()
    assert ros.cancelled == [] and not core.daemon_silent
    # Statuses of another robot or undecodable bytes are no sign of this daemon's life.
    core.on_status(status(2))
    core.on_status(b"\x00garbage")
    assert core.counts["ignored_statuses"] == 2
    ros.time = (103, 600_000_000)                 # 2.1 s of silence: Nav2's goal is cancelled, the robot stops
    core.on_timer()
    assert ros.cancelled == [token] and core.daemon_silent and core.goal is None
    assert core.counts["daemon_timeouts"] == 1
    assert sum("no status or goal from the daemon" in line for line in ros.lines) == 1
    ros.time = (110, 0)                           # silence goes on: logged and cancelled once
    core.on_timer()
    assert ros.cancelled == [token] and core.counts["daemon_timeouts"] == 1
    assert sum("no status or goal from the daemon" in line for line in ros.lines) == 1
    core.on_goal_result(token, 5)                 # the cancel completes (CANCELED): nothing to report
    # The daemon is back: its heartbeat first, then its goal repeat (same sequence) is followed again.
    core.on_status(status(1))
    assert not core.daemon_silent and any("daemon is back" in line for line in ros.lines)
    core.on_goal(goal(1, 4, msgs.goal_t.STATE_ACTIVE, 3.0, 1.0))
    assert len(ros.sent) == 2 and ros.sent[1][0] != token
    assert ros.sent[1][1]["position"][0] == pytest.approx(3.0)
    # A second silence fires again.
    ros.time = (113, 0)
    core.on_timer()
    assert core.counts["daemon_timeouts"] == 2 and ros.cancelled == [token, ros.sent[1][0]]


def test_the_watchdog_waits_for_the_daemon_and_can_be_turned_off():
    ros = FakeRos()
    core, _ = _core(BridgeConfig(robot_id=1), ros)
    assert core.cfg.daemon_timeout_s == 2.0       # the documented default
    ros.time = (1000, 0)                          # never heard: nothing to stop yet
    core.on_timer()
    assert core.counts["daemon_timeouts"] == 0
    off = FakeRos()
    core, _ = _core(BridgeConfig(robot_id=1, daemon_timeout_s=0.0), off)
    core.on_goal(goal(1, 1, msgs.goal_t.STATE_ACTIVE))
    off.time = (1000, 0)
    core.on_timer()
    assert off.cancelled == [] and core.counts["daemon_timeouts"] == 0
    with pytest.raises(ValueError, match="daemon_timeout_s"):
        BridgeConfig(robot_id=1, daemon_timeout_s=-1.0)


def test_the_watchdog_counts_from_now_when_the_clock_goes_back():
    ros = FakeRos()
    core, _ = _core(BridgeConfig(robot_id=1, daemon_timeout_s=2.0), ros)
    ros.time = (500, 0)
    core.on_status(status(1))
    core.on_goal(goal(1, 1, msgs.goal_t.STATE_ACTIVE))
    ros.time = (10, 0)                            # a simulator reset: not 490 s of silence
    core.on_timer()
    assert core.counts["daemon_timeouts"] == 0
    ros.time = (12, 500_000_000)                  # 2.5 s after the reset with nothing heard
    core.on_timer()
    assert core.counts["daemon_timeouts"] == 1
