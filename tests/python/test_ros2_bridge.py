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
    BridgeConfig, BridgeCore, Pose2D, compose, goal_to_nav2_pose, laserscan_to_scan_t, occupancy_grid_to_patches,
    quaternion_from_yaw, stamp_to_utime, yaw_from_quaternion,
)


def test_importing_the_bridge_does_not_import_rclpy():
    code = "import sys, dexplore.ros2_bridge, dexplore.ros2_bridge.node; print('rclpy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_node_without_ros_fails_with_a_clear_message():
    from dexplore.ros2_bridge import node

    if "rclpy" in sys.modules or _has_rclpy():
        pytest.skip("ROS 2 is installed here")
    assert node.main(["--robot-id", "0"]) == 2


def _has_rclpy():
    import importlib.util

    return importlib.util.find_spec("rclpy") is not None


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
    """The ROS layer of the bridge: TF from a dict, Nav2 goals recorded."""

    def __init__(self, tf=None):
        self.tf = dict(tf or {})
        self.sent, self.cancelled, self.lines = [], [], []
        self.time = (100, 0)

    def now(self):
        return self.time

    def lookup_pose(self, target, source):
        return self.tf.get((target, source))

    def send_goal(self, pose):
        self.sent.append(pose)
        return len(self.sent)

    def cancel_goal(self, handle):
        self.cancelled.append(handle)

    def log(self, text):
        self.lines.append(text)


def odom(t, x, y, yaw):
    qx, qy, qz, qw = quaternion_from_yaw(yaw)
    return NS(header=NS(stamp=NS(sec=int(t), nanosec=int(round((t % 1) * 1e9)))),
              pose=NS(pose=NS(position=NS(x=x, y=y, z=0.0), orientation=NS(x=qx, y=qy, z=qz, w=qw))))


def laser(t, ranges):
    return NS(header=NS(stamp=NS(sec=int(t), nanosec=int(round((t % 1) * 1e9)))), angle_min=0.0,
              angle_increment=2 * math.pi / len(ranges), range_min=0.12, range_max=3.5, ranges=ranges)


def goal(robot, seq, state, x=1.0, y=2.0, yaw=0.5):
    g = msgs.goal_t()
    g.utime, g.robot_id, g.sequence, g.state, g.x, g.y, g.yaw = 0, robot, seq, state, x, y, yaw
    g.num_path, g.path_x, g.path_y = 1, [x], [y]
    return g.encode()


def test_bridge_turns_odom_and_scan_into_daemon_inputs_in_the_map_frame():
    ros = FakeRos(tf={("map", "odom"): Pose2D(10.0, 5.0, math.pi), ("base_footprint", "base_scan"): Pose2D(-0.05, 0, 0)})
    out = []
    core = BridgeCore(BridgeConfig(robot_id=1), ros, lambda ch, data: out.append((ch, data)))
    core.on_scan(laser(1.0, [1.0] * 360))
    assert out == [] and core.counts["scans_without_pose"] == 1  # no pose yet: nothing to anchor it
    core.on_odom(odom(1.0, 1.0, 0.0, 0.0))
    core.on_odom(odom(1.02, 1.0, 0.0, 0.0))  # above 10 Hz: not forwarded
    core.on_scan(laser(1.05, [1.0] * 360))
    assert [ch for ch, _ in out] == ["DX1_POSE", "DX1_SCAN"]
    pose = msgs.pose_t.decode(out[0][1])
    assert (pose.robot_id, pose.utime) == (1, 1_000_000)
    assert (pose.x, pose.y) == pytest.approx((9.0, 5.0)) and abs(pose.yaw) == pytest.approx(math.pi)
    scan = msgs.scan_t.decode(out[1][1])
    assert scan.utime == 1_050_000 and scan.num_ranges == 360
    assert (scan.x, scan.y) == pytest.approx((9.05, 5.0))  # the laser sits 5 cm behind the base, facing -x
    assert scan.range_max == pytest.approx(1.5)


def test_bridge_without_tf_uses_the_configured_start_pose():
    ros = FakeRos()
    out = []
    cfg = BridgeConfig(robot_id=0, use_tf=False, odom_origin=Pose2D(3.0, 4.0, 0.0))
    core = BridgeCore(cfg, ros, lambda ch, data: out.append((ch, data)))
    core.on_odom(odom(2.0, 0.5, 0.0, 0.0))
    p = msgs.pose_t.decode(out[0][1])
    assert (p.x, p.y) == pytest.approx((3.5, 4.0))
    core2 = BridgeCore(BridgeConfig(robot_id=0), FakeRos(), lambda ch, data: out.append((ch, data)))
    core2.on_odom(odom(2.0, 0.5, 0.0, 0.0))  # TF wanted but not there yet: wait for localisation
    assert len(out) == 1


def test_bridge_forwards_each_new_goal_to_nav2_once_and_cancels_on_idle():
    ros = FakeRos()
    core = BridgeCore(BridgeConfig(robot_id=2), ros, lambda ch, data: None)
    core.on_goal(goal(2, 1, msgs.goal_t.STATE_ACTIVE, 1.0, 2.0, math.pi / 2))
    core.on_goal(goal(2, 1, msgs.goal_t.STATE_ACTIVE, 1.0, 2.0, math.pi / 2))  # republished copy
    assert len(ros.sent) == 1
    sent = ros.sent[0]
    assert sent["frame_id"] == "map" and sent["position"] == (1.0, 2.0, 0.0) and sent["sec"] == 100
    assert sent["orientation"] == pytest.approx(goal_to_nav2_pose(0, 0, math.pi / 2)["orientation"])
    core.on_goal(goal(2, 2, msgs.goal_t.STATE_ACTIVE, 4.0, 2.0))  # a new goal replaces the old one
    assert len(ros.sent) == 2 and ros.cancelled == [1]
    core.on_goal(goal(1, 9, msgs.goal_t.STATE_ACTIVE))  # robot 1's goal is not ours
    core.on_goal(b"garbage")
    assert core.counts["ignored_goals"] == 2
    core.on_goal(goal(2, 3, msgs.goal_t.STATE_IDLE))
    assert ros.cancelled == [1, 2] and len(ros.sent) == 2
    core.on_goal(goal(2, 4, msgs.goal_t.STATE_STOP))
    assert ros.cancelled == [1, 2]  # nothing active to cancel
    with pytest.raises(ValueError):
        BridgeCore(BridgeConfig(robot_id=0, input="map"), ros, lambda ch, data: None)


def test_bridge_map_input_sends_local_map_tiles():
    ros = FakeRos(tf={("map", "odom"): Pose2D()})
    out = []
    cfg = BridgeConfig(robot_id=0, input="map", map_width=40, map_height=40, map_resolution=0.1, map_origin=(0.0, 0.0))
    core = BridgeCore(cfg, ros, lambda ch, data: out.append((ch, data)))
    q = quaternion_from_yaw(0.0)
    grid = NS(header=NS(stamp=NS(sec=3, nanosec=0)),
              info=NS(resolution=0.05, width=20, height=20,
                      origin=NS(position=NS(x=0.0, y=0.0, z=0.0), orientation=NS(x=q[0], y=q[1], z=q[2], w=q[3]))),
              data=[0] * 400)
    core.on_map(grid)
    core.on_scan(laser(3.0, [1.0] * 10))  # ignored with input = "map"
    assert out and all(ch == "DX0_LOCAL_MAP" for ch, _ in out)
    cells = _grid_cells([msgs.map_patch_t.decode(d) for _, d in out], 40, 40)
    assert cells[:10, :10].min() == 1 and cells.sum() == 100


@pytest.mark.multicast
def test_bridge_drives_a_real_dexplored_to_send_nav2_goals(tmp_path):
    """Fake TurtleBot (odometry + scans from a simulated world) -> bridge -> LCM -> dexplored -> goals -> bridge -> fake Nav2."""
    from dexplore.errors import DexploreError
    from dexplore.swarm import find_dexplored, private_net_unavailable, run_in_private_net

    why = private_net_unavailable()
    if why is not None:
        pytest.skip(f"no private network namespace for LCM multicast: {why}")
    try:
        daemon = find_dexplored()
    except DexploreError as err:
        if os.environ.get("DEXPLORE_REQUIRE_DAEMON") == "1":
            raise
        pytest.skip(str(err))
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
        url = "udpm://239.255.76.67:7667?ttl=0"
        world = make_world("forest", seed=1)
        g = world.truth.geometry
        d = subprocess.Popen([{str(daemon)!r}, "--set", "map.width=%d" % g.width, "--set", "map.height=%d" % g.height,
                              "--set", "map.resolution=%g" % g.resolution, "--set", "radio=direct",
                              "--set", "robot.speed_mps=0.26", "--set", "robot.diameter_m=0.3", "--lcm-url", url,
                              "--set", "method=dmce+ppi+mh"], env=daemon_env(), stderr=subprocess.DEVNULL)
        lc = lcm.LCM(url)
        ros = FakeRos()
        start = np.array(world.default_start)
        core = BridgeCore(BridgeConfig(robot_id=0, use_tf=False, odom_origin=Pose2D(*start, 0.0), effective_range_m=3.5),
                          ros, lambda ch, data: lc.publish(ch, data))
        lc.subscribe("DX0_GOAL", lambda ch, data: core.on_goal(data))
        status = []
        lc.subscribe("DX0_STATUS", lambda ch, data: status.append(status_t.decode(data)))
        lidar = _core.Lidar(_core.LidarParams(360, 3.5), g)
        pos = np.zeros(2)  # in the odom frame
        while not status:
            lc.handle_timeout(100)
        for k in range(300):  # 30 s at 10 Hz
            t = 1.0 + 0.1 * k
            if ros.sent:  # drive towards Nav2's current goal at 0.26 m/s
                gx, gy, _ = ros.sent[-1]["position"]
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
