"""Robots whose clocks disagree (docs/robots.md, "Time"): `dexplore swarm --clock-skew S` stamps
robot i's scans and poses with its own clock, offsets spread over 2 S, and runs its dexplored
under libfaketime at that offset. An authenticated team explores as if the clocks agreed: in
lockstep the skewed episode is the unskewed one (metrics and decisions); free-running, plans are
accepted and nothing is rejected as from the future, replayed or implausible."""

import pytest

from test_lockstep import WALL_CLOCK
from test_swarm import swarm

pytestmark = pytest.mark.multicast

ARGS = ("--robots", "3", "--env", "forest", "--method", "dmce+ppi+mh", "--duration", "60", "--seed", "1",
        "--no-log", "--no-picture")
#: The restart and rotation checks bound plans' ages in sim time (held within 2 s). Unpaced, a tick
#: takes a few ms of wall time, so a daemon slowed by the other test worker makes its plans many ticks
#: late; at --pace 5 a tick takes at least 20 ms, and 2 s of sim time at least 400 ms of wall time.
PACE = ("--pace", "5")
#: What no clock offset may cause (the reasons a skew could be mistaken for).
WRONG_REJECTS = ("FROM_FUTURE", "REPLAYED", "IMPLAUSIBLE", "UNAUTHENTICATED", "WRONG_KEY")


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
    out = tmp_path_factory.mktemp("unskewed")
    proc, m = swarm(out, "--lockstep", *ARGS, "--key", key)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return out, m


@pytest.mark.parametrize("skew_s", [2.0, 30.0])
def test_robots_with_skewed_clocks_explore_in_lockstep_exactly_as_if_they_agreed(tmp_path, key, unskewed, skew_s):
    # Lockstep, so the episode does not depend on this machine's scheduling: any difference is the skew's.
    unskewed_out, expected = unskewed
    proc, got = swarm(tmp_path, "--lockstep", *ARGS, "--key", key, "--clock-skew", str(skew_s))
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert got["swarm"]["clock_offsets_s"] == [0.0, skew_s, 2 * skew_s]
    # Each robot's inputs were stamped on its own clock, and its daemon's statuses with it.
    last = [r["utime"] * 1e-6 for r in got["swarm"]["robots"]]
    assert last == pytest.approx([59.9 + offset for offset in got["swarm"]["clock_offsets_s"]], abs=1e-6)
    differ = {k: (expected.get(k), got.get(k)) for k in set(expected) | set(got)
              if k not in WALL_CLOCK and expected.get(k) != got.get(k)}
    assert not differ, f"skewed and unskewed lockstep runs differ: {differ}"
    # Decisions on the world's clock (each daemon stamps its own): the same, to the byte.
    assert (tmp_path / "decisions.csv").read_text() == (unskewed_out / "decisions.csv").read_text()
    assert [r["rejects"] for r in got["swarm"]["robots"]] == [r["rejects"] for r in expected["swarm"]["robots"]]
    for reason in WRONG_REJECTS:
        assert rejects(got, reason) == 0, reason
    # Not a trivially equal pair: plans went round, also through relays.
    assert got["plans_accepted"] > 20 and got["plans_relayed"] > 0


def test_robots_with_skewed_clocks_free_running_accept_plans_and_reject_nothing_for_it(tmp_path, key):
    # Free-running, the episode depends on scheduling, so only what no timing can excuse is checked.
    proc, m = swarm(tmp_path, *ARGS, "--key", key, "--clock-skew", "30")
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert all(r is not None and r["ticks"] == 600 for r in m["swarm"]["robots"])
    assert m["plans_accepted"] > 20
    for reason in WRONG_REJECTS:
        assert rejects(m, reason) == 0, reason


def test_a_restarted_robot_whose_clock_stepped_back_a_minute_rejoins_within_two_seconds(tmp_path, key):
    """Robot 1's dexplored is killed at 65 s and started again with its clock set back 60 s (its stamps
    and its faketime'd process): its boot epoch, kept on disk, makes it new to the team, and its plans'
    ages place them on the others' clocks, so they hold its new plans within 2 s, rejecting nothing."""
    from test_swarm import statuses

    restart_s = 65.0  # after a minute, so robot 1's clock set back 60 s still reads a positive time
    # An open world and a long radio range: the robots hear each other throughout.
    proc, m = swarm(tmp_path, "--robots", "3", "--env", "open", "--method", "dmce+ppi+mh", "--duration", "75",
                    "--seed", "1", "--set", "radio.range_m=500", "--key", key, "--restart", f"1@{restart_s:g}:-60",
                    *PACE, "--no-picture")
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
                    "--seed", "1", "--set", "radio.range_m=500", "--key", key, *restarts, *PACE,
                    "--no-picture")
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
