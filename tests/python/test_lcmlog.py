"""dexplore log on logs written offline with lcm.EventLog (no network), and the
Java classes of the types for lcm-spy."""
import json
import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import lcm
import pytest

from dexplore import cli, msgs
from dexplore.lcmlog import summarize


def _plan(source, sender, hops, t):
    m = msgs.plan_t()
    m.utime, m.source_id, m.sender_id, m.hop_count, m.sequence = int(t * 1e6), source, sender, hops, 1
    m.num_waypoints, m.x, m.y = 2, [0.0, 1.0], [0.0, 1.0]
    return m.encode()


def _status(robot, decisions):
    s = msgs.status_t()
    s.utime, s.robot_id, s.state, s.method, s.decisions = 5_000_000, robot, msgs.status_t.STATE_EXPLORING, "dmce", decisions
    s.plan_wall_us_mean, s.plan_wall_us_max, s.rss_kb, s.known_fraction = 2000, 9000, 8192, 0.25
    s.num_robots, s.plan_age_s, s.plan_hops = 2, [-1.0, 0.5], [-1, 1]
    s.num_rejects, s.rejects = msgs.status_t.REJECT_COUNT, [0] * msgs.status_t.REJECT_COUNT
    s.rejects[msgs.status_t.REJECT_OVERSIZED] = 3
    s.num_inputs, s.rejects_by_input = msgs.status_t.INPUT_COUNT, [0] * msgs.status_t.INPUT_COUNT
    return s.encode()


@pytest.fixture
def logfile(tmp_path):
    path = tmp_path / "run.lcmlog"
    log = lcm.EventLog(str(path), "w", overwrite=True)
    events = [
        ("DX0_TX_PLAN", _plan(0, 0, 0, 1.0)),
        ("DX0_TX_PLAN", _plan(0, 0, 0, 1.5)),
        ("DX1_TX_PLAN", _plan(0, 1, 1, 1.0)),       # robot 1 relays robot 0's plan
        ("DX1_RX0_PLAN", _plan(0, 0, 0, 1.0)),
        ("DX2_RX1_PLAN", _plan(0, 1, 1, 1.0)),      # delivered through a relay
        ("DX3_RX2_PLAN", _plan(0, 2, 2, 1.0)),
        ("DX0_STATUS", _status(0, 3)),
        ("DX0_STATUS", _status(0, 7)),              # the last one counts
        ("DX1_STATUS", _status(1, 4)),
        ("DX0_POSE", msgs.pose_t().encode()),
        ("SOMETHING_ELSE", b"not an lcm message"),
    ]
    for k, (channel, data) in enumerate(events):
        log.write_event(1_000_000 + 250_000 * k, channel, data)
    log.close()
    return path, events


def test_summary_counts_channels_plans_and_hops(logfile):
    path, events = logfile
    s = summarize(path)
    assert s.events == len(events)
    assert s.bytes == sum(len(d) for _, d in events)
    assert s.duration_s == pytest.approx(0.25 * (len(events) - 1))
    assert s.channels["DX0_TX_PLAN"].messages == 2 and s.channels["DX0_TX_PLAN"].type == "plan_t"
    assert s.channels["DX0_TX_PLAN"].bytes == 2 * len(events[0][1])
    assert s.channels["DX0_POSE"].type == "pose_t"
    assert s.channels["SOMETHING_ELSE"].type == "?"
    assert s.undecodable == 1
    assert s.plans_published == 2 and s.plans_relayed == 1
    assert s.plan_copies_delivered == 3 and s.relayed_copies_delivered == 2
    assert s.rx_hop_counts == {0: 1, 1: 1, 2: 1} and s.tx_hop_counts == {0: 2, 1: 1}
    assert s.max_hop_count == 2
    assert s.last_status[0]["decisions"] == 7 and s.last_status[1]["decisions"] == 4
    assert s.last_status[0]["rejects"][msgs.status_t.REJECT_OVERSIZED] == 3


def test_log_command_prints_a_table_and_json(logfile, capsys):
    path, _ = logfile
    assert cli.main(["log", str(path)]) == 0
    text = capsys.readouterr().out
    assert "DX2_RX1_PLAN" in text and "plan_t" in text
    assert "2 published, 1 relayed" in text and "max hop count 2" in text
    assert "robot 0: dmce, 7 decisions" in text and "rejected 3" in text
    assert cli.main(["log", "--json", str(path)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["channels"]["DX1_RX0_PLAN"]["messages"] == 1
    assert data["rx_hop_counts"] == {"0": 1, "1": 1, "2": 1}


def test_log_command_errors_are_one_line(tmp_path, capsys):
    assert cli.main(["log", str(tmp_path / "missing.lcmlog")]) == 2
    assert "log file not found" in capsys.readouterr().err
    bad = tmp_path / "bad.lcmlog"
    bad.write_bytes(b"\x00" * 100)
    assert cli.main(["log", str(bad)]) == 2
    assert "cannot read" in capsys.readouterr().err


def test_java_classes_of_the_types_build_into_a_jar_for_lcm_spy(tmp_path):
    if shutil.which("javac") is None:
        pytest.skip("no JDK (javac) here; the jar is built only when one is present")
    script = Path(__file__).resolve().parents[2] / "scripts" / "lcm-java.sh"
    env = {**os.environ, "PYTHON": sys.executable}
    proc = subprocess.run([str(script), str(tmp_path)], capture_output=True, text=True, env=env, timeout=300)
    assert proc.returncode == 0, proc.stderr
    jar = Path(proc.stdout.strip().splitlines()[-1])
    names = set(zipfile.ZipFile(jar).namelist())
    assert {f"dexplore_msgs/{t}.class" for t in msgs.TYPE_NAMES} <= names
