"""The ROS 2 bridge end to end over real rclpy and DDS (Fast DDS), with a real dexplored.

Each scenario (tests/python/ros2_scenario.py) runs in its own private network
namespace with its own ROS_DOMAIN_ID: a fake TurtleBot3 and a fake Nav2
NavigateToPose server in one process, the bridge's main() in another, the
daemon in a third. The four scenarios run at the same time. The tests skip
without ROS 2 unless DEXPLORE_REQUIRE_ROS2=1 (scripts/test-all.sh sets it),
when a missing ROS 2 is a failure.
"""
import importlib.util
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from dexplore.msgs import goal_result_t

pytestmark = [pytest.mark.multicast, pytest.mark.slow]
SCENARIO = Path(__file__).with_name("ros2_scenario.py")


def _ros2_missing():
    for module in ("rclpy", "nav2_msgs", "tf2_msgs"):
        if importlib.util.find_spec(module) is None:
            return f"{module} is not installed (pip install 'dexplore[ros2]' && python -m dexplore.ros2_bridge.build_interfaces)"
    return None


# The scenarios: (ROS_DOMAIN_ID, settings). Each runs for its duration_s of real time, mostly waiting,
# so all four start together at the first test that needs one (see _reports) and run side by side.
SCENARIOS = {
    # Layout B (Nav2's): TF on /tb3_1/tf, localisation publishing map -> tb3_1/odom there at 10 Hz; the bridge
    # remapped with --ros-args; the second goal Nav2 gets is aborted.
    "namespaced": (41, {
        "namespace": "tb3_1", "tf_topic": "tf", "tf_static_topic": "tf_static", "localisation": True,
        "abort_goals": [1], "duration_s": 32,
        "bridge_args": ["--lidar", "lds-01", "--ros-args", "-r", "/tf:=tf", "-r", "/tf_static:=tf_static"]}),
    # Layout A (one TF tree): TF on the global /tf with prefixed frames, localisation's map -> tb3_0/odom rotated
    # and at negative coordinates (the map frame is shifted), sim time from /clock; the first goal is aborted.
    "shared": (42, {
        "namespace": "tb3_0", "tf_topic": "/tf", "tf_static_topic": "/tf_static", "localisation": True,
        "map_offset": [10.0, 5.0], "odom_yaw": 0.4, "sim_start_s": 5000.0, "abort_goals": [0], "duration_s": 14,
        "bridge_args": ["--lidar", "lds-01", "--ros-args", "-p", "use_sim_time:=true"]}),
    # No localisation: the start pose given with --no-tf --odom-origin (negative x), TF on the global /tf.
    "no_tf": (43, {
        "namespace": "tb3_2", "tf_topic": "/tf", "tf_static_topic": "/tf_static", "localisation": False,
        "map_offset": [10.0, 5.0], "odom_yaw": -0.3, "duration_s": 12,
        "bridge_args": ["--no-tf", "--odom-origin", "{odom_origin}", "--lidar", "lds-01"]}),
    # The daemon's planner throws at its first decision (the test hook); later the daemon is killed (SIGKILL)
    # while Nav2 drives to its goal.
    "daemon_dies": (44, {
        "namespace": "tb3_3", "tf_topic": "/tf", "tf_static_topic": "/tf_static", "localisation": False,
        "duration_s": 20, "kill_daemon_at_s": 12,
        "daemon_args": ["--set", "test.throw_at_decision=1"],
        "bridge_args": ["--no-tf", "--odom-origin", "{odom_origin}", "--lidar", "lds-01"]}),
}


def _require_ros2():
    missing = _ros2_missing()
    required = os.environ.get("DEXPLORE_REQUIRE_ROS2") == "1"
    if missing is not None:
        if required:
            pytest.fail(f"DEXPLORE_REQUIRE_ROS2=1 but {missing}")
        pytest.skip(missing)
    from dexplore.swarm import find_dexplored, private_net_unavailable

    why = private_net_unavailable()
    if why is not None:
        if required:
            pytest.fail(f"DEXPLORE_REQUIRE_ROS2=1 but there is no private network namespace: {why}")
        pytest.skip(f"no private network namespace: {why}")
    find_dexplored()  # a clear error if the daemon is not built


@pytest.fixture(scope="module")
def _reports(tmp_path_factory):
    """Starts every scenario, each in its own private network namespace with its own ROS_DOMAIN_ID, and returns
    a function that waits for one scenario's report. Output goes to files, not pipes: a scenario never blocks
    on a full pipe while another is being waited for."""
    _require_ros2()
    from dexplore.swarm import start_in_private_net

    out_dir = tmp_path_factory.mktemp("ros2_scenarios")
    running = {}
    for name, (domain_id, cfg) in SCENARIOS.items():
        env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST",
                   RCUTILS_COLORIZED_OUTPUT="0")
        cfg = {"map_offset": [0.0, 0.0], "odom_yaw": 0.0, "sim_start_s": 1000.0, "abort_goals": [],
               "freeze_last_s": 4.0, **cfg}
        stdout = open(out_dir / f"{name}.out", "w+")
        stderr = open(out_dir / f"{name}.err", "w+")
        proc = start_in_private_net([sys.executable, str(SCENARIO), json.dumps(cfg)], env=env, stdout=stdout,
                                    stderr=stderr, text=True)
        running[name] = (proc, cfg, stdout, stderr)
    reports = {}

    def report(name):
        if name not in reports:
            proc, cfg, stdout, stderr = running[name]
            try:
                proc.wait(timeout=cfg["duration_s"] + 90)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait()
            stdout.seek(0)
            stderr.seek(0)
            reports[name] = (proc.returncode, stdout.read(), stderr.read())
        returncode, out, err = reports[name]
        assert returncode == 0, f"{name}: scenario failed (exit {returncode})\n{err[-4000:]}"
        return json.loads(out.strip().splitlines()[-1])

    yield report
    for proc, _, stdout, stderr in running.values():
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        stdout.close()
        stderr.close()


@pytest.fixture(scope="module")
def namespaced(_reports):
    return _reports("namespaced")


@pytest.fixture(scope="module")
def shared(_reports):
    return _reports("shared")


@pytest.fixture(scope="module")
def no_tf(_reports):
    return _reports("no_tf")


@pytest.fixture(scope="module")
def daemon_dies(_reports):
    return _reports("daemon_dies")


def test_a_planner_exception_is_contained_and_a_killed_daemon_stops_the_robot(daemon_dies):
    r = daemon_dies
    # The planner's exception: counted, and the daemon decided again on a later tick and Nav2 got that goal.
    assert max(s["errors"] for s in r["status"]) == 1, _explain(r)
    assert max(s["decisions"] for s in r["status"]) >= 1 and r["nav_goals"], _explain(r)
    assert "test.throw_at_decision" in r["daemon_err"], r["daemon_err"]
    # Killed while Nav2 drove to its goal: within the watchdog's 2 s (+ its 0.2 s timer) Nav2's goal is
    # cancelled, so the robot stands still instead of driving on.
    assert r["daemon_rc"] == -9 and r["active_at_kill"] is not None, _explain(r)
    after = [c for c in r["cancels"] if r["kill_t"] <= c["t"] < r["shutdown_t"]]
    assert after and after[0]["t"] - r["kill_t"] < 3.5, _explain(r)
    assert r["target_at_end"] is None and r["moved_last_s"] == 0.0, _explain(r)
    assert "no status or goal from the daemon" in r["bridge_out"], r["bridge_out"]


def _explain(report):
    return (f"bridge rc {report['bridge_rc']}\nbridge:\n{report['bridge_out']}\ndaemon:\n{report['daemon_err']}\n"
            f"nav goals {report['nav_goals']}\ncancels {report['cancels']}")


def _map_grew(report, ticks):
    status = report["status"]
    assert status, _explain(report)
    first_tick = next(s for s in status if s["ticks"] > 0)
    last = status[-1]
    # The daemon ticks on every bridged scan (5 Hz), which it can only place through the TF it was given.
    assert last["ticks"] >= ticks, _explain(report)
    # The map grew as the robot drove (one 3.5 m scan at the start knows ~180 cells of 0.5 m).
    assert last["known"] > first_tick["known"] + 20, _explain(report)
    assert sum(last["rejects"]) == 0, _explain(report)


def _placed_exactly(report):
    """The bridge's poses and scans equal the true poses at their stamps (odometry interpolated, TF composed)."""
    matched, position, heading = report["pose_errors"]
    assert matched >= 20 and position < 0.005 and heading < 0.005, report["pose_errors"]
    matched, position, heading = report["scan_errors"]
    assert matched >= 20 and position < 0.005 and heading < 0.005, report["scan_errors"]


def test_the_map_grows_from_the_bridged_scans_with_tf_remapped_into_the_namespace(namespaced):
    _map_grew(namespaced, ticks=60)
    _placed_exactly(namespaced)


def test_goals_reach_nav2_and_a_new_goal_preempts_without_a_cancel(namespaced):
    goals = namespaced["nav_goals"]
    assert len(goals) >= 3, _explain(namespaced)
    assert all(g["frame"] == "map" for g in goals)
    assert any(g["while_active"] for g in goals), _explain(namespaced)  # sent while Nav2 was busy: preemption
    # A cancel before shutdown only follows an idle goal from the daemon, never a new goal.
    idle_times = [g["t"] for g in namespaced["daemon_goals"] if g["state"] != 1]
    for c in namespaced["cancels_before_shutdown"]:
        assert any(c["t"] - 2.0 <= t <= c["t"] for t in idle_times), (c, _explain(namespaced))
    # Each goal Nav2 got is one the daemon asked for.
    asked = {(round(g["x"], 3), round(g["y"], 3)) for g in namespaced["daemon_goals"] if g["state"] == 1}
    assert all((round(g["x"], 3), round(g["y"], 3)) in asked for g in goals)


def test_an_aborted_goal_is_reported_to_the_daemon_as_unreachable(namespaced):
    goals = namespaced["nav_goals"]
    assert goals[1]["outcome"] == "aborted", _explain(namespaced)
    unreachable = [r for r in namespaced["results"] if r["outcome"] == goal_result_t.OUTCOME_UNREACHABLE]
    assert len(unreachable) == 1 and unreachable[0]["code"] == 9000, namespaced["results"]
    assert "no valid path" in unreachable[0]["reason"]
    # The daemon counted it, dropped the goal and chose another one.
    assert namespaced["status"][-1]["unreachable"] == 1, _explain(namespaced)
    after = goals[2:]
    assert after and all(abs(g["x"] - goals[1]["x"]) + abs(g["y"] - goals[1]["y"]) > 0.05 for g in after)


def test_shutdown_cancels_the_active_goal_and_main_exits_cleanly(namespaced):
    assert namespaced["bridge_rc"] == 0, _explain(namespaced)
    assert namespaced["active_at_shutdown"] is not None, _explain(namespaced)  # the fake lets no goal end at the end
    after = [c for c in namespaced["cancels"] if c["t"] >= namespaced["shutdown_t"]]
    assert after and all(c["goal"] == c["active"] for c in after), _explain(namespaced)
    assert namespaced["active_at_shutdown"] in [c["goal"] for c in after]
    assert "stopping:" in namespaced["bridge_out"]


def test_one_tf_tree_rotated_odometry_and_negative_coordinates(shared):
    _map_grew(shared, ticks=25)
    _placed_exactly(shared)
    assert shared["odom_origin"][0] < 0
    assert len(shared["nav_goals"]) >= 2 and shared["bridge_rc"] == 0, _explain(shared)


def test_use_sim_time_stamps_goals_and_results_with_the_simulated_clock(shared):
    stamps = [g["stamp_s"] for g in shared["nav_goals"]]
    results = [r["utime"] * 1e-6 for r in shared["results"]]
    assert stamps and results, _explain(shared)
    lo, hi = shared["sim_start_s"], shared["sim_end_s"] + 1
    assert all(lo <= t <= hi for t in stamps + results), (stamps, results, lo, hi)


def test_without_tf_the_bridge_publishes_map_to_odom_from_a_negative_start_pose(no_tf):
    odom = [s for s in no_tf["statics_seen"] if s[1] == "tb3_2/odom"]
    assert odom and odom[-1][0] == "map", _explain(no_tf)
    x, y, yaw = no_tf["odom_origin"]
    assert x < 0 and odom[-1][2:] == pytest.approx([x, y, yaw], abs=1e-6)
    _map_grew(no_tf, ticks=20)
    _placed_exactly(no_tf)
    assert len(no_tf["nav_goals"]) >= 1, _explain(no_tf)
