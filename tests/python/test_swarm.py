"""dexplore swarm on real LCM: N dexplored processes and the world process in a
private network namespace (unshare -n, loopback multicast route)."""
import json
import os
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from dexplore.episode import METRIC_KEYS
from dexplore.errors import DexploreError
from dexplore.swarm import lcm_tool, run_in_private_net
from live_lcm import require_dexplored, require_private_net_and_dexplored

pytestmark = pytest.mark.multicast


def swarm(out, *args, timeout=240):
    """Run `dexplore swarm` in a private network namespace; returns (process, metrics or None)."""
    require_private_net_and_dexplored()
    proc = run_in_private_net([sys.executable, "-m", "dexplore.cli", "swarm", "--out", str(out), "--quiet", *args],
                              capture_output=True, text=True, timeout=timeout)
    metrics_path = out / "metrics.json"
    metrics = json.loads(metrics_path.read_text()) if metrics_path.exists() else None
    return proc, metrics


def statuses(log_path):
    """Every status_t in a log, as (robot, time s, message)."""
    import lcm

    from dexplore.msgs import status_t

    out = []
    log = lcm.EventLog(str(log_path), "r")
    for event in log:
        if event.channel.endswith("_STATUS"):
            s = status_t.decode(event.data)
            out.append((s.robot_id, s.utime * 1e-6, s))
    log.close()
    return out


#: The main run's team. Four, not three: with three robots in the forest a relay that alone
#: links a source to a receiver while the source plans again is rare enough that about one
#: free-running run in five had no plan accepted through a relay; with four, six of six had 26 or more.
MAIN_ROBOTS = 4


@pytest.fixture(scope="module")
def main_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("swarm_main")
    proc, metrics = swarm(out, "--robots", str(MAIN_ROBOTS), "--env", "forest", "--method", "dmce+ppi+mh", "--duration", "120")
    assert proc.returncode == 0, proc.stderr[-3000:]
    return out, proc, metrics


def test_swarm_exits_0_and_writes_the_files_of_run(main_run):
    out, proc, m = main_run
    for key in METRIC_KEYS:
        assert key in m, key
    assert m["method"] == "dmce+ppi+mh" and m["robots"] == MAIN_ROBOTS and m["env"] == "forest"
    assert m["sim_s"] == pytest.approx(120.0)
    assert m["swarm"]["exit_codes"] == [0] * MAIN_ROBOTS
    rows = (out / "timeseries.csv").read_text().splitlines()
    assert rows[0].startswith("time_s,coverage," + ",".join(f"knowledge_r{i}" for i in range(MAIN_ROBOTS)))
    assert len(rows) > 100
    assert (out / "episode.png").stat().st_size > 10000
    assert (out / "swarm.lcmlog").stat().st_size > 100000
    # decisions.csv as `dexplore run` writes it: every daemon's decisions, robot by robot.
    from dexplore.episode import load_decisions_csv

    decisions = load_decisions_csv(out / "decisions.csv")
    per_robot = [sum(1 for d in decisions if d["robot"] == i) for i in range(MAIN_ROBOTS)]
    assert per_robot == [r["decisions"] for r in m["swarm"]["robots"]]
    assert [d["robot"] for d in decisions] == sorted(d["robot"] for d in decisions)
    summary = json.loads(proc.stdout.strip().splitlines()[-1])
    assert summary["coverage_final"] == pytest.approx(m["coverage_final"])
    # Every daemon ran the whole episode on the world's clock and stopped cleanly.
    for robot in m["swarm"]["robots"]:
        assert robot["ticks"] == 1200
        assert robot["state"] == 2  # STATE_STOPPED
        assert robot["decisions"] >= 3
        assert sum(robot["rejects"]) == 0


def test_team_coverage_grows(main_run):
    out, _, m = main_run
    data = np.genfromtxt(out / "timeseries.csv", delimiter=",", names=True)
    coverage = data["coverage"]
    assert np.all(np.diff(coverage) >= 0)
    assert coverage[-1] >= coverage[0] + 0.3
    assert m["coverage_final"] == pytest.approx(coverage[-1])
    assert 0.0 < m["knowledge_mean"] <= 1.0


def test_plans_arrive_through_relays_when_robots_are_out_of_range(main_run):
    out, _, m = main_run
    # The world saw relayed copies (hop >= 1) reach robots that could not talk to the source.
    assert m["swarm"]["plans_relayed_out_of_range"] >= 1
    assert m["swarm"]["max_hop_count"] >= 1
    # ... and the daemons accepted plans that came through relays.
    assert sum(r["plans_accepted_relayed"] for r in m["swarm"]["robots"]) >= 1
    assert m["relay_fraction"] > 0.0
    assert m["payload_kBps"] > 0.0


def test_log_command_summarises_the_run(main_run, capsys):
    from dexplore import cli

    out, _, m = main_run
    assert cli.main(["log", "--json", str(out / "swarm.lcmlog")]) == 0
    s = json.loads(capsys.readouterr().out)
    ch = s["channels"]
    for i in range(MAIN_ROBOTS):
        # 120 s at 10 Hz from a free-running world process: a loaded machine may lag by a few scans.
        assert ch[f"DX{i}_SCAN"]["type"] == "scan_t" and ch[f"DX{i}_SCAN"]["messages"] >= 1150
        assert ch[f"DX{i}_STATUS"]["type"] == "status_t"
        assert ch[f"DX{i}_TX_PLAN"]["type"] == "plan_t"
        assert ch[f"DX{i}_TX_MAP"]["type"] == "map_patch_t"
        assert ch[f"DX{i}_GOAL"]["type"] == "goal_t"
    # Plan copies in the log match what the radio delivered (lcm-logger, a separate process on
    # a loaded machine, may miss a few datagrams; the daemons' counts show they missed none).
    delivered = sum(c["messages"] for name, c in ch.items() if "_RX" in name and name.endswith("_PLAN"))
    assert s["plan_copies_delivered"] == delivered
    radio_delivered = m["swarm"]["radio"]["copies"]["PLAN"] - m["swarm"]["radio"]["dropped"]
    assert delivered >= 0.9 * radio_delivered
    assert sum(r["plans_received"] for r in m["swarm"]["robots"]) == radio_delivered
    assert s["relayed_copies_delivered"] >= 1
    assert any(int(h) >= 1 for h in s["rx_hop_counts"])
    assert s["plans_published"] > 100
    assert sorted(int(k) for k in s["last_status"]) == list(range(MAIN_ROBOTS))
    assert all(st["state"] == 2 for st in s["last_status"].values())
    # Compact map patches: every tile message is well under 64 kB.
    assert max(c["bytes"] / c["messages"] for name, c in ch.items() if name.endswith("_MAP")) < 2000


def test_lcm_logplayer_replays_the_log(main_run, tmp_path):
    out, _, _ = main_run
    player = lcm_tool("lcm-logplayer")
    script = textwrap.dedent(f"""
        import subprocess, sys, time, lcm
        url = "udpm://239.255.76.67:7668?ttl=0&recv_buf_size=8388608"
        lc = lcm.LCM(url)
        count = [0]
        lc.subscribe(".*", lambda ch, data: count.__setitem__(0, count[0] + 1))
        p = subprocess.Popen([{str(player)!r}, "--speed=0.5", "-l", url, {str(out / "swarm.lcmlog")!r}],
                             stdout=subprocess.DEVNULL)
        while p.poll() is None:
            lc.handle_timeout(50)
        deadline = time.monotonic() + 1.0
        while time.monotonic() < deadline:
            lc.handle_timeout(50)
        print(count[0], p.returncode)
    """)
    proc = run_in_private_net([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr[-2000:]
    received, player_code = map(int, proc.stdout.split()[-2:])
    from dexplore.lcmlog import summarize

    events = summarize(out / "swarm.lcmlog").events
    assert player_code == 0
    assert received >= 0.95 * events


def test_killing_a_daemon_leaves_the_others_exploring_and_its_plans_expire(tmp_path):
    kill_s, tc = 12.0, 5.0
    proc, m = swarm(tmp_path, "--robots", "3", "--method", "dmce+ppi+mh", "--duration", "45",
                    "--kill", f"2@{kill_s:g}")
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert m["swarm"]["exit_codes"][:2] == [0, 0]
    assert m["swarm"]["exit_codes"][2] == -9
    st = statuses(tmp_path / "swarm.lcmlog")
    survivors = [(r, t, s) for r, t, s in st if r in (0, 1)]
    assert max(t for r, t, _ in st if r == 2) <= kill_s
    # The survivors held plans from robot 2 at some point, never older than T_c ...
    ages = [s.plan_age_s[2] for _, _, s in survivors if s.plan_age_s[2] >= 0]
    assert ages and max(ages) <= tc + 0.11
    held_after = [t for _, t, s in survivors if s.plan_age_s[2] >= 0 and t > kill_s]
    assert held_after, "robot 2's last plans should still be held right after it died"
    # ... and none after T_c past its death (relays keep the generation time).
    assert all(s.plan_age_s[2] == -1 for _, t, s in survivors if t > kill_s + tc + 0.2)
    # The others keep exploring.
    for robot in (0, 1):
        before = max(s.decisions for r, t, s in survivors if r == robot and t <= kill_s)
        assert m["swarm"]["robots"][robot]["decisions"] > before
        assert m["swarm"]["robots"][robot]["ticks"] == 450
    # The killed daemon's decisions up to its death are in decisions.csv (written as they were made).
    from dexplore.episode import load_decisions_csv

    killed = [d["time_s"] for d in load_decisions_csv(tmp_path / "decisions.csv") if d["robot"] == 2]
    assert killed and max(killed) <= kill_s
    data = np.genfromtxt(tmp_path / "timeseries.csv", delimiter=",", names=True)
    at_kill = data["coverage"][np.searchsorted(data["time_s"], kill_s)]
    assert data["coverage"][-1] > at_kill + 0.05


def test_twenty_percent_message_loss_still_completes(tmp_path):
    proc, m = swarm(tmp_path, "--robots", "3", "--method", "dmce+ppi+mh", "--duration", "60", "--loss", "0.2",
                    "--no-log", "--no-picture")
    assert proc.returncode == 0, proc.stderr[-3000:]
    radio = m["swarm"]["radio"]
    copies = sum(radio["copies"].values())
    assert copies > 300
    assert 0.15 < radio["dropped"] / copies < 0.25
    assert m["sim_s"] == pytest.approx(60.0)
    assert m["swarm"]["exit_codes"] == [0, 0, 0]
    assert sum(r["plans_accepted"] for r in m["swarm"]["robots"]) > 0
    assert m["coverage_final"] > 0.3
    assert not (tmp_path / "swarm.lcmlog").exists()


def delivery_lags(log_path):
    """Per radio copy of a source's own plan (hop 0) in a log: the sim time of the tick it
    was handed over with, minus the plan's time (a tick's deliveries precede its scan)."""
    import lcm

    from dexplore import _core
    from dexplore.msgs import plan_t, scan_t

    last_scan, lags = {}, []
    log = lcm.EventLog(str(log_path), "r")
    for event in log:
        c = _core.ChannelNames.parse(event.channel)
        if c is None:
            continue
        if c["name"] == "SCAN":
            last_scan[c["robot"]] = scan_t.decode(event.data).utime * 1e-6
        elif c["name"] == "RX_PLAN" and c["robot"] in last_scan:
            plan = plan_t.decode(event.data)
            if plan.hop_count == 0:
                lags.append(last_scan[c["robot"]] + 0.1 - plan.utime * 1e-6)
    log.close()
    return np.asarray(lags)


def test_a_radio_delay_holds_every_copy_for_that_much_sim_time(tmp_path):
    # Free-running, a plan reaches the world as soon as its daemon has made it, a tick or more after its
    # stamp on a busy machine, so only the lower bound is timing-free here. That every copy is handed
    # over with the first tick it is due is exact in lockstep (test_lockstep.py, with --delay) and in
    # the Episode's radio (radio_model_test.cc).
    proc, m = swarm(tmp_path, "--robots", "3", "--method", "dmce+ppi+mh", "--duration", "20", "--delay", "0.5",
                    "--no-picture")
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert m["swarm"]["delay_s"] == 0.5 and m["config"]["radio"]["delay_s"] == 0.5
    radio = m["swarm"]["radio"]
    assert radio["delivered"] > 100 and radio["dropped"] == 0
    assert radio["delivered"] <= sum(radio["copies"].values())  # the last half second is still on the air
    lags = delivery_lags(tmp_path / "swarm.lcmlog")
    assert len(lags) > 20
    assert lags.min() >= 0.5 - 1e-3  # without delay: 0.1 s


def test_swarm_rejects_bad_options_with_one_line_errors(tmp_path, capsys):
    from dexplore import cli

    assert cli.main(["swarm", "--out", str(tmp_path), "--loss", "1.5"]) == 2
    assert "--loss must be in [0, 1)" in capsys.readouterr().err
    assert cli.main(["swarm", "--out", str(tmp_path), "--kill", "two"]) == 2
    assert "ROBOT@SECONDS" in capsys.readouterr().err
    assert cli.main(["swarm", "--out", str(tmp_path), "--robots", "2", "--kill", "5@3"]) == 2
    assert "robot must be in [0, 2)" in capsys.readouterr().err


def test_the_launchers_robot_config_is_what_dexplored_reads_and_prints(tmp_path):
    """The launcher writes each robot's file through the C++ parameter table; dexplored reads it with the
    same table and prints it back unchanged, world defaults and overrides included."""
    from dexplore.config import EpisodeConfig
    from dexplore.episode import build_episode
    from dexplore.swarm.binaries import daemon_env
    from dexplore.swarm.launcher import SwarmConfig, daemon_config_text

    daemon = require_dexplored()
    cfg = SwarmConfig(episode=EpisodeConfig(env="urban", robots=2, method="dmce+ppi+mh", duration_s=10,
                                            params={"mcts": {"min_root_visits": 20}, "episode": {"dt_s": 0.2}}),
                      out_dir=tmp_path)
    episode, world = build_episode(cfg.episode)
    _, method_params = cfg.episode.lower(world.kind)
    text = daemon_config_text(cfg, 1, world.truth, episode.params, method_params)
    lines = text.splitlines()
    assert "robot_id = 1" in lines and "min_root_visits = 20" in lines
    assert "diameter_m = 0.5" in lines  # the urban world default reaches the daemon
    assert "[episode]" not in lines and "[radio]" not in lines  # the world's, not the robot's
    conf = tmp_path / "r1.toml"
    conf.write_text(text)
    dumped = subprocess.run([str(daemon), "--config", str(conf), "--print-config"], capture_output=True,
                            text=True, env=daemon_env())
    assert dumped.returncode == 0, dumped.stderr
    assert dumped.stdout == text
    cfg.episode.params["mcts"]["no_such_key"] = 1
    with pytest.raises(DexploreError):
        cfg.episode.validate()


def test_dexplored_reads_what_run_print_config_writes(tmp_path):
    """`dexplore run --print-config` prints the table's text: `dexplore run --config` reads it back to the same
    parameters, and dexplored reads it as a robot's config (the world's groups left out)."""
    from dexplore import _core
    from dexplore.config import EpisodeConfig
    from dexplore.swarm.binaries import daemon_env

    daemon = require_dexplored()
    dump = tmp_path / "run.toml"
    proc = subprocess.run([sys.executable, "-m", "dexplore.cli", "run", "--env", "urban", "--method", "dmce+mh",
                           "--robots", "3", "--set", "mcts.gamma=0.7", "--print-config"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    dump.write_text(proc.stdout)
    cfg = EpisodeConfig.load(dump)
    episode, method = cfg.lower("urban")
    again = _core.RunParams()
    again.episode, again.method = episode, method
    assert again.get("mcts.gamma") == 0.7 and again.get("robot.diameter_m") == 0.5
    read = subprocess.run([str(daemon), "--config", str(dump), "--set", "robot_id=2", "--set", "map.width=10",
                           "--set", "map.height=10", "--print-config"], capture_output=True, text=True,
                          env=daemon_env())
    assert read.returncode == 0, read.stderr
    lines = read.stdout.splitlines()
    assert "num_robots = 3" in lines and 'method = "dmce+mh"' in lines and "gamma = 0.7" in lines
    assert "diameter_m = 0.5" in lines


def test_a_swarm_log_converts_to_the_recording_layout(main_run, tmp_path):
    """dexplore log --mcap on the real swarm log: the simulator's channels, the daemons' maps and decisions."""
    pytest.importorskip("foxglove")
    from dexplore.viz import foxglove_out as fo
    from dexplore.viz.inspect_mcap import decoded, summarize

    out, _, m = main_run
    proc = subprocess.run([sys.executable, "-m", "dexplore.cli", "log", "--mcap", str(tmp_path / "swarm.mcap"),
                           str(out / "swarm.lcmlog")], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    rec = summarize(tmp_path / "swarm.mcap")
    assert rec.complete
    topics = set(rec.channels)
    same_as_sim = {fo.TOPIC_TEAM_MAP, fo.TOPIC_TF, fo.TOPIC_ROBOTS, fo.TOPIC_TRAJECTORIES, fo.TOPIC_PLANS,
                   fo.TOPIC_RADIO, fo.TOPIC_EVENTS, fo.TOPIC_DECISIONS, fo.TOPIC_DECISION_RECORDS, fo.TOPIC_METRICS,
                   *[fo.belief_topic(i) for i in range(MAIN_ROBOTS)],
                   *[fo.held_plans_topic(i) for i in range(MAIN_ROBOTS)]}
    assert same_as_sim <= topics and fo.TOPIC_TRUTH not in topics  # a log has no ground truth
    assert rec.channels[fo.TOPIC_TF].messages == pytest.approx(120 / 0.5, abs=3)
    for topic, c in rec.channels.items():
        assert c.monotonic, topic
    # Each daemon's last status matches what the recording shows last.
    finals = {}
    for robot, _, s in statuses(out / "swarm.lcmlog"):
        finals[robot] = s
    *_, (_, metrics) = decoded(tmp_path / "swarm.mcap", fo.TOPIC_METRICS)
    for robot, s in finals.items():
        assert metrics[f"knowledge_r{robot}"] == pytest.approx(s.known_fraction)
    # Decisions: one per decision the daemons counted after their first status.
    decisions = [d for _, d in decoded(tmp_path / "swarm.mcap", fo.TOPIC_DECISION_RECORDS)]
    total = sum(s.decisions for s in finals.values())
    assert total - MAIN_ROBOTS * 2 <= len(decisions) <= total
    assert {d["kind"] for d in decisions} & {"frontier", "displacement", "fallback"}
    # The maps are the tiles the daemons broadcast: a whole grid of the daemons' geometry that grew.
    grids = [g for _, g in decoded(tmp_path / "swarm.mcap", fo.TOPIC_TEAM_MAP)]
    first, final = (np.frombuffer(g.data, dtype=np.uint8) for g in (grids[0], grids[-1]))
    assert grids[-1].column_count * grids[-1].column_count == final.size  # the forest map is square
    assert np.count_nonzero(final != 50) > np.count_nonzero(first != 50)
    # The team map is the union of the beliefs: it knows at least what the best-informed daemon knows.
    assert np.count_nonzero(final != 50) / final.size >= max(s.known_fraction for s in finals.values()) - 0.01


def _team_key(tmp_path):
    from dexplore.auth import write_key_file

    path = tmp_path / "team.key"
    write_key_file(path)
    write_key_file(path, step="stage")
    write_key_file(path, step="activate")  # a current and a previous key, as after a rotation
    return path


def test_rogue_nodes_cannot_steer_an_authenticated_team(tmp_path):
    """--rogue 2 in lockstep: every forged, replayed or old-key message is rejected and counted by reason,
    and the episode equals the same run without rogues. The rogues also forge each robot's own scans, poses,
    local maps, goals (sequence 2^63-1, off the map, or STOP) and goal results on the radio: every one is
    rejected as wrong_side, so no forged wall reaches a belief and no robot drives anywhere else (the
    coverage, the beliefs the world measures and every path equal the clean run's)."""
    from dexplore.sweep_results import comparable_metrics

    key = _team_key(tmp_path)
    common = ("--lockstep", "--robots", "3", "--env", "forest", "--method", "dmce+ppi+mh", "--duration", "60",
              "--key", str(key))
    proc, clean = swarm(tmp_path / "clean", *common)
    assert proc.returncode == 0, proc.stderr[-3000:]
    proc, attacked = swarm(tmp_path / "attacked", *common, "--rogue", "2")
    assert proc.returncode == 0, proc.stderr[-3000:]
    rogues = attacked["swarm"]["rogues"]
    assert rogues["processes"] == 2
    for kind in ("unauthenticated", "wrong_key", "replayed", "wrong_side"):
        assert rogues["sent"][kind] > 20, rogues
        assert rogues["rejected"][kind] == rogues["sent"][kind], rogues  # 0 accepted, none unaccounted
    assert attacked["auth_unauthenticated"] == rogues["sent"]["unauthenticated"]
    assert attacked["auth_wrong_side"] == rogues["sent"]["wrong_side"]
    a, b = comparable_metrics(clean), comparable_metrics(attacked)
    for k in ("auth_unauthenticated", "auth_wrong_key", "auth_replayed", "auth_wrong_side", "swarm"):  # the attack's
        a.pop(k, None), b.pop(k, None)
    assert a == b
    assert a["decisions"] > 10 and a["coverage_final"] > 0.3
    assert clean["auth_unauthenticated"] == clean["auth_wrong_key"] == clean["auth_replayed"] == 0


def test_the_episode_waits_until_every_rogue_listens(tmp_path, monkeypatch):
    """A free-running episode can be over in the seconds a loaded machine takes to start a Python process:
    the launcher returns from starting the rogues only once each one listens, and says which one did not."""
    import time

    from dexplore.config import EpisodeConfig
    from dexplore.swarm import launcher

    key = _team_key(tmp_path)
    (tmp_path / "daemons").mkdir()
    cfg = launcher.SwarmConfig(episode=EpisodeConfig(env="forest", robots=3, method="dmce+ppi+mh"), out_dir=tmp_path,
                               lcm_url="memq://", key_file=str(key), rogues=1)
    real_start = launcher.start_child

    def started_late(prefix):  # the rogue's command behind a shell that first does `prefix`
        return lambda argv, **kw: real_start(["sh", "-c", prefix + '; exec "$@"', "sh", *argv], **kw)

    monkeypatch.setattr(launcher, "start_child", started_late("sleep 2"))
    procs = launcher._Processes()
    try:
        t0 = time.monotonic()
        procs.start_rogues(cfg, tmp_path)
        assert time.monotonic() - t0 >= 2.0 and (tmp_path / "daemons" / "rogue0.ready").exists()
        assert procs.stop_rogues() == {"unauthenticated": 0, "wrong_key": 0, "replayed": 0, "wrong_side": 0}
    finally:
        procs.close()
    for prefix, message, timeout_s in (("exit 3", r"rogue node 0 exited with 3 before it listened; see .*rogue0\.log", 30),
                                       ("sleep 30", r"rogue node 0 did not start listening within 0.5 s", 0.5)):
        monkeypatch.setattr(launcher, "start_child", started_late(prefix))
        procs = launcher._Processes()
        try:
            with pytest.raises(DexploreError, match=message):
                procs.start_rogues(cfg, tmp_path, timeout_s=timeout_s)
        finally:
            procs.close()  # kills the rogue still sleeping


def test_an_authenticated_swarm_seals_what_it_sends(tmp_path):
    """The daemons' seals verify with the team key in Python (the same HMAC), and a rogue in a free-running
    swarm is rejected message for message too."""
    import lcm

    from dexplore.auth import load_keys, verify

    key = _team_key(tmp_path)
    proc, m = swarm(tmp_path / "run", "--robots", "3", "--env", "forest", "--duration", "30", "--key", str(key),
                    "--rogue", "1")
    assert proc.returncode == 0, proc.stderr[-3000:]
    rogues = m["swarm"]["rogues"]
    assert rogues["rejected"] == rogues["sent"] and sum(rogues["sent"].values()) > 50
    keys = load_keys(key)
    tx = 0
    log = lcm.EventLog(str(tmp_path / "run" / "swarm.lcmlog"), "r")
    for event in log:
        if "_TX_" in event.channel:
            assert verify(keys, bytes(event.data)), event.channel
            tx += 1
    log.close()
    assert tx > 100
    summary = subprocess.run([sys.executable, "-m", "dexplore.cli", "log", str(tmp_path / "run" / "swarm.lcmlog")],
                             capture_output=True, text=True, timeout=60)
    assert "signed plan_t" in summary.stdout and "signed map_patch_t" in summary.stdout


def _daemons_of(out):
    """PIDs of the dexplored processes whose config lies under `out`."""
    found = subprocess.run(["pgrep", "-f", f"dexplored --config {out}"], capture_output=True, text=True)
    return [int(p) for p in found.stdout.split()]


@pytest.mark.parametrize("how", ["SIGTERM", "SIGKILL"])
def test_a_swarm_ended_by_a_signal_leaves_no_daemon_behind(tmp_path, how):
    import signal
    import time

    from dexplore.swarm.netns import INSIDE_ENV, private_net_command

    require_private_net_and_dexplored()
    out = tmp_path / "swarm"
    # unshare and sh exec into the launcher, so the process here is the launcher itself.
    proc = subprocess.Popen(private_net_command([sys.executable, "-m", "dexplore.cli", "swarm", "--out", str(out),
                                                 "--quiet", "--robots", "3", "--duration", "300", "--no-log"]),
                            env={**os.environ, INSIDE_ENV: "1"}, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    try:
        deadline = time.time() + 60
        while len(_daemons_of(out)) < 3:
            assert time.time() < deadline and proc.poll() is None, "the daemons did not start"
            time.sleep(0.2)
        time.sleep(1.0)  # running, not starting
        proc.send_signal(getattr(signal, how))
        proc.wait(timeout=60)
        deadline = time.time() + 15
        while _daemons_of(out) and time.time() < deadline:
            time.sleep(0.2)
        assert _daemons_of(out) == [], f"daemons left running after {how} of the launcher"
    finally:
        if proc.poll() is None:
            proc.kill()
        for pid in _daemons_of(out):
            os.kill(pid, signal.SIGKILL)


def test_the_leak_check_sees_a_running_daemon():
    """conftest's check, which fails any test that leaves a dexplored running, can see one."""
    import time

    from conftest import running_daemons
    from dexplore.swarm.binaries import daemon_env, find_dexplored

    require_dexplored()
    proc = subprocess.Popen([str(find_dexplored()), "--lcm-url", "memq://", "--robot-lcm-url", "memq://robot", "--set",
                             "map.width=10", "--set",
                             "map.height=10"], env=daemon_env(), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 10
        while proc.pid not in running_daemons():
            assert proc.poll() is None and time.monotonic() < deadline, "dexplored did not start"
            time.sleep(0.05)
    finally:
        proc.kill()
        proc.wait()
    assert proc.pid not in running_daemons()
