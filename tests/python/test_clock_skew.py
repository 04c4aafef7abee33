"""Robots whose clocks disagree (docs/robots.md, "Time"): `dexplore swarm --clock-skew S` stamps
robot i's scans and poses with its own clock, offsets spread over 2 S, and runs its dexplored
under libfaketime at that offset. An authenticated team explores as if the clocks agreed: plans
are accepted and relayed, nothing is rejected as from the future, replayed or implausible, and
coverage, plans accepted and payload stay within the unskewed run's seed-to-seed spread."""
import json

import pytest

from test_swarm import swarm

pytestmark = pytest.mark.multicast

# Paced at 5x (20 ms of wall time per tick): unpaced, a daemon starved by the other test worker missed
# ticks and one skewed run here covered 0.43 against the unskewed 0.60, outside the spread below.
ARGS = ("--robots", "3", "--env", "forest", "--method", "dmce+ppi+mh", "--duration", "60", "--pace", "5",
        "--no-log", "--no-picture")

#: max - min over seeds 1-4 of the unskewed authenticated run of ARGS (free-running, so not exact
#: even for one seed), measured once with `python tests/python/test_clock_skew.py` on the
#: 2-core CI machine; the skewed run of seed 1 must stay this close to the unskewed run of seed 1.
#: Measured 2026-12-23: coverage_final 0.499-0.642, plans_accepted 111-212, payload_kBps 0.91-1.39.
SPREAD = {"coverage_final": 0.143, "plans_accepted": 101, "payload_kBps": 0.485}


def rejects(metrics, name):
    from dexplore.msgs import status_t

    index = getattr(status_t, f"REJECT_{name}")
    return sum(r["rejects"][index] for r in metrics["swarm"]["robots"] if r is not None)


@pytest.fixture(scope="module")
def key(tmp_path_factory):
    from dexplore.auth import write_key_file

    path = tmp_path_factory.mktemp("key") / "team.key"
    write_key_file(path)
    return str(path)


@pytest.fixture(scope="module")
def unskewed(tmp_path_factory, key):
    proc, m = swarm(tmp_path_factory.mktemp("unskewed"), *ARGS, "--seed", "1", "--key", key)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return m


@pytest.mark.parametrize("skew_s", [2.0, 30.0])
def test_robots_with_skewed_clocks_explore_as_if_they_agreed(tmp_path, key, unskewed, skew_s):
    proc, m = swarm(tmp_path, *ARGS, "--seed", "1", "--key", key, "--clock-skew", str(skew_s))
    assert proc.returncode == 0, proc.stderr[-3000:]
    daemons = json.loads((tmp_path / "metrics.json").read_text())["swarm"]["robots"]
    assert all(r is not None and r["ticks"] == 600 for r in daemons)
    # Plans are still accepted, and nothing is wrongly rejected.
    assert m["plans_accepted"] > 20
    for reason in ("FROM_FUTURE", "REPLAYED", "IMPLAUSIBLE", "UNAUTHENTICATED", "WRONG_KEY"):
        assert rejects(m, reason) == 0, reason
    assert rejects(m, "STALE") <= rejects(unskewed, "STALE") + 5
    for metric, spread in SPREAD.items():
        assert abs(m[metric] - unskewed[metric]) <= spread, (metric, m[metric], unskewed[metric])


if __name__ == "__main__":  # measures SPREAD (inside a private network namespace, as the tests run)
    import sys
    import tempfile
    from pathlib import Path

    from dexplore.auth import write_key_file
    from dexplore.swarm.netns import run_in_private_net

    work = Path(tempfile.mkdtemp())
    write_key_file(work / "team.key")
    runs = []
    for seed in (1, 2, 3, 4):
        out = work / f"s{seed}"
        run_in_private_net([sys.executable, "-m", "dexplore.cli", "swarm", "--out", str(out), "--quiet", *ARGS,
                            "--seed", str(seed), "--key", str(work / "team.key")], check=True)
        runs.append(json.loads((out / "metrics.json").read_text()))
    for metric in SPREAD:
        values = [r[metric] for r in runs]
        print(f"{metric}: {values} -> spread {max(values) - min(values):.4g}")


def test_a_restarted_robot_whose_clock_stepped_back_a_minute_rejoins_within_two_seconds(tmp_path, key):
    """Robot 1's dexplored is killed at 65 s and started again with its clock set back 60 s (its stamps
    and its faketime'd process): its boot epoch, kept on disk, makes it new to the team, and its plans'
    ages place them on the others' clocks, so they hold its new plans within 2 s, rejecting nothing."""
    from test_swarm import statuses

    restart_s = 65.0  # after a minute, so robot 1's clock set back 60 s still reads a positive time
    # An open world and a long radio range: the robots hear each other throughout.
    proc, m = swarm(tmp_path, "--robots", "3", "--env", "open", "--method", "dmce+ppi+mh", "--duration", "75",
                    "--seed", "1", "--set", "radio.range_m=500", "--key", key, "--restart", f"1@{restart_s:g}:-60",
                    "--no-picture")
    assert proc.returncode == 0, proc.stderr[-3000:]
    st = statuses(tmp_path / "swarm.lcmlog")
    assert {int(s.boot_epoch) for r, _, s in st if r == 1} == {1, 2}
    # Robots 0 and 2 (clocks unchanged: their stamps are the world's time) hold a plan of robot 1 made
    # after its restart (younger than the time since) within 2 s of it.
    rejoined = [t for r, t, s in st if r in (0, 2) and t > restart_s and 0 <= s.plan_age_s[1] < t - restart_s]
    assert rejoined and min(rejoined) <= restart_s + 2.0, rejoined[:5]
    for robot in (0, 2):
        for reason in ("REPLAYED", "IMPLAUSIBLE", "FROM_FUTURE", "WRONG_KEY"):
            from dexplore.msgs import status_t

            assert m["swarm"]["robots"][robot]["rejects"][getattr(status_t, f"REJECT_{reason}")] == 0, (robot, reason)
    assert m["swarm"]["robots"][1]["ticks"] == 100  # the new process ran every tick of the last 10 s


def test_the_team_keeps_exchanging_plans_while_robots_take_the_new_key_one_by_one(tmp_path, key):
    """Two-phase key rotation with real processes: every robot restarts on the staged file (the new key
    accepted), then on the activated one (sealing with it), then on the retired one, one robot at a time.
    Through all nine restarts nothing is rejected as WRONG_KEY and every robot keeps taking its peers' plans."""
    import os
    import shutil

    from dexplore.auth import write_key_file
    from dexplore.msgs import status_t
    from test_swarm import statuses

    files = {}
    for step in ("stage", "activate", "retire"):
        files[step] = tmp_path / f"{step}.key"
        shutil.copy(files.get({"stage": None, "activate": "stage", "retire": "activate"}[step], key), files[step])
        os.chmod(files[step], 0o600)
        write_key_file(files[step], step=step)
    restarts = []
    for phase, step in enumerate(("stage", "activate", "retire")):
        for robot in range(3):
            restarts += ["--restart", f"{robot}@{10 + 15 * phase + 5 * robot}:0:{files[step]}"]
    proc, m = swarm(tmp_path / "run", "--robots", "3", "--env", "open", "--method", "dmce+ppi+mh", "--duration", "60",
                    "--seed", "1", "--set", "radio.range_m=500", "--key", key, *restarts, "--no-picture")
    assert proc.returncode == 0, proc.stderr[-3000:]
    st = statuses(tmp_path / "run" / "swarm.lcmlog")
    assert {int(s.boot_epoch) for r, _, s in st} == {1, 2, 3, 4}  # every robot restarted three times
    assert max(s.rejects[status_t.REJECT_WRONG_KEY] for _, _, s in st) == 0
    assert {int(s.key_id) for r, _, s in st if r == 0} == {1, 2}  # sealed with the old key, then the new one
    # After each restart (5 s apart) every robot holds a fresh plan of each peer again.
    for start in range(10, 55, 5):
        for robot in range(3):
            later = [s for r, t, s in st if r == robot and start + 3.0 <= t < start + 5.0]
            assert later, (start, robot)
            for peer in range(3):
                if peer != robot:
                    assert 0 <= later[-1].plan_age_s[peer] < 2.0, (start, robot, peer, list(later[-1].plan_age_s))
