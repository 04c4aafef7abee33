"""The robot studied in simulation is the robot that runs onboard: `dexplore
swarm --lockstep` (one dexplored process per robot, real LCM in a private
network namespace) writes the same metrics.json as `dexplore run`."""
import json
import subprocess
import sys

import pytest

from test_swarm import swarm

pytestmark = pytest.mark.multicast

#: Fields that measure the machine, not the episode.
WALL_CLOCK = {"wall_s", "python_share", "swarm"}


def run(out, *args):
    proc = subprocess.run([sys.executable, "-m", "dexplore.cli", "run", "--out", str(out), "--no-picture", *args],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    return json.loads((out / "metrics.json").read_text())


@pytest.mark.parametrize("method,extra", [
    ("dmce+ppi+mh", []), ("dmce+gi+mh", []), ("dmce+gi+mh", ["--set", "gi.region=disc"]), ("frontier", []),
    ("marvel", []),
], ids=["dmce+ppi+mh", "dmce+gi+mh", "dmce+gi+mh-disc-claims", "frontier", "marvel"])
def test_lockstep_swarm_equals_run(tmp_path, method, extra):
    args = ["--env", "forest", "--robots", "3", "--method", method, "--seed", "1", "--duration", "120", *extra]
    expected = run(tmp_path / "run", *args)
    proc, got = swarm(tmp_path / "swarm", "--lockstep", "--no-picture", "--no-log", *args, timeout=600)
    assert proc.returncode == 0, proc.stderr
    assert got["swarm"]["lockstep"] is True
    differ = {k: (expected.get(k), got.get(k)) for k in set(expected) | set(got)
              if k not in WALL_CLOCK and expected.get(k) != got.get(k)}
    assert not differ, f"lockstep swarm and run differ: {differ}"
    # The daemons' decision logs, merged, are the run's decisions.csv to the byte (frontier keeps none).
    if method == "frontier":
        assert not (tmp_path / "run" / "decisions.csv").exists()
        assert not (tmp_path / "swarm" / "decisions.csv").exists()
    else:
        run_decisions = (tmp_path / "run" / "decisions.csv").read_text()
        assert (tmp_path / "swarm" / "decisions.csv").read_text() == run_decisions
        assert len(run_decisions.splitlines()) > 10
    # Not a trivially equal pair: the robots explored and (for DMCE) exchanged plans.
    assert got["coverage_final"] > 0.4 and got["decisions"] > 10
    if method.startswith("dmce"):
        assert got["plan_messages"] > 0 and got["plans_relayed"] > 0


def test_lockstep_swarm_equals_run_with_the_realistic_robot(tmp_path):
    # TurtleBot3s with a 5 Hz lidar (ticks without a new scan), noise, dropouts, motion distortion and
    # drifting odometry with corrections: the daemons map on the same estimated poses as run's agents.
    args = ["--env", "indoor", "--robots", "2", "--method", "dmce+ppi+mh", "--seed", "1", "--duration", "40",
            "--profile", "turtlebot3", "--set", "episode.planning_resolution_m=0.1",
            "--set", "lidar.noise_sigma_m=0.03", "--set", "lidar.dropout=0.02", "--set", "lidar.motion_distortion=true",
            "--set", "localization.odom_distance_noise=0.03", "--set", "localization.odom_heading_drift=0.03",
            "--set", "localization.correction_period_s=15", "--set", "localization.correction_residual_m=0.05"]
    expected = run(tmp_path / "run", *args)
    proc, got = swarm(tmp_path / "swarm", "--lockstep", "--no-picture", "--no-log", *args, timeout=600)
    assert proc.returncode == 0, proc.stderr
    differ = {k: (expected.get(k), got.get(k)) for k in set(expected) | set(got)
              if k not in WALL_CLOCK and expected.get(k) != got.get(k)}
    assert not differ, f"lockstep swarm and run differ: {differ}"
    assert expected["map_error"] > 0 and expected["decisions"] > 3


def test_lockstep_swarm_with_a_lossy_slow_radio_equals_run(tmp_path):
    # --loss and --delay are the Episode's own seeded radio: every copy held 0.5 s of sim time, one in
    # five lost, the same ones as in `dexplore run` (the exact hold per copy: radio_model_test.cc).
    args = ["--env", "forest", "--robots", "3", "--method", "dmce+ppi+mh", "--seed", "1", "--duration", "60"]
    expected = run(tmp_path / "run", *args, "--set", "radio.loss=0.2", "--set", "radio.delay_s=0.5")
    proc, got = swarm(tmp_path / "swarm", "--lockstep", "--no-picture", "--no-log", *args,
                      "--loss", "0.2", "--delay", "0.5", timeout=600)
    assert proc.returncode == 0, proc.stderr
    assert got["config"]["radio"]["loss"] == 0.2 and got["config"]["radio"]["delay_s"] == 0.5
    differ = {k: (expected.get(k), got.get(k)) for k in set(expected) | set(got)
              if k not in WALL_CLOCK and expected.get(k) != got.get(k)}
    assert not differ, f"lockstep swarm and run differ: {differ}"
    assert (tmp_path / "swarm" / "decisions.csv").read_text() == (tmp_path / "run" / "decisions.csv").read_text()
    # Not the ideal radio's episode: the faults changed what the robots heard and did.
    ideal = run(tmp_path / "ideal", *args)
    assert got["plans_accepted"] > 0 and got["plans_accepted"] != ideal["plans_accepted"]


def test_lockstep_refuses_the_options_it_cannot_replay(tmp_path):
    proc, got = swarm(tmp_path / "s", "--lockstep", "--kill", "1@2", "--robots", "2", "--duration", "5")
    assert proc.returncode != 0 and got is None
    assert "--lockstep" in proc.stderr and "--kill" in proc.stderr
