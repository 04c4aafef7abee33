"""Authenticated gossip from Python: key files (dexplore keygen), the simulator
with gossip.authenticate, and the seal format shared with the C++ agent."""
import json
import os
import stat
import subprocess
import sys

import pytest

from dexplore.auth import KEY_BYTES, TeamKey, load_keys, seal, unseal, verify, write_key_file
from dexplore.config import EpisodeConfig
from dexplore.episode import run_episode
from dexplore.errors import DexploreError


def cli(*args, timeout=300):
    return subprocess.run([sys.executable, "-m", "dexplore.cli", *args], capture_output=True, text=True,
                          timeout=timeout)


def test_keygen_writes_a_private_file_and_rotates_in_two_phases(tmp_path):
    path = tmp_path / "team.key"
    proc = cli("keygen", str(path))
    assert proc.returncode == 0, proc.stderr
    assert stat.S_IMODE(path.stat().st_mode) == 0o600
    (first,) = load_keys(path)
    assert first.id == 1 and len(first.secret) == KEY_BYTES
    again = cli("keygen", str(path))
    assert again.returncode == 2 and "--stage" in again.stderr  # never overwrites a key
    assert cli("keygen", "--activate", str(path)).returncode == 2  # nothing staged yet
    # Phase 1: the new key is accepted, the old one still seals.
    assert cli("keygen", "--stage", str(path)).returncode == 0
    current, staged = load_keys(path)
    assert (current, staged.id) == (first, 2) and staged.secret != first.secret
    assert "accept 2 " in path.read_text()
    assert cli("keygen", "--stage", str(path)).returncode == 2  # one staged key at a time
    # Phase 2: the new key seals, the old one is still accepted.
    assert cli("keygen", "--activate", str(path)).returncode == 0
    assert load_keys(path) == [staged, first]
    assert cli("keygen", "--retire", str(path)).returncode == 0
    assert load_keys(path) == [staged]
    # The one-step rotation that split the team is gone, with a message saying why.
    gone = cli("keygen", "--rotate", str(path))
    assert gone.returncode == 2 and "two phases" in gone.stderr


@pytest.mark.parametrize("text, mode, message", [
    ("key 1 " + "ab" * 32 + "\n", 0o644, "chmod 600"),
    ("key 1 " + "ab" * 31 + "\n", 0o600, "64 hex digits"),
    ("key one " + "ab" * 32 + "\n", 0o600, "key id"),
    ("# empty\n", 0o600, "no `key` line"),
    ("accept 2 " + "ab" * 32 + "\n", 0o600, "no `key` line"),
    ("key 0 " + "ab" * 32 + "\n", 0o600, "0 is the public simulation key"),
    ("secret\n", 0o600, "expected `key ID HEX`"),
])
def test_bad_key_files_say_what_is_wrong(tmp_path, text, mode, message):
    path = tmp_path / "team.key"
    path.write_text(text)
    os.chmod(path, mode)
    with pytest.raises(DexploreError, match=message):
        load_keys(path)
    proc = cli("run", "--robots", "2", "--duration", "5", "--key", str(path), "--out", str(tmp_path / "o"))
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1 and message in proc.stderr


def test_seal_and_verify_round_trip():
    key = TeamKey(4, bytes(range(32)))
    data = seal(key, 2, "PLAN", 17, 1_500_000, b"payload bytes")
    fields, payload = unseal(data)
    assert (fields["sender_id"], fields["kind"], fields["key_id"], fields["sequence"], fields["boot_epoch"]) == \
        (2, 0, 4, 17, 1_500_000)
    assert payload == b"payload bytes"
    assert verify([key], data)
    assert not verify([TeamKey(4, bytes(32))], data)
    flipped = bytearray(data)
    flipped[40] ^= 1
    assert not verify([key], bytes(flipped))
    assert unseal(b"not sealed") is None


def test_authentication_changes_the_payload_not_the_episode(tmp_path):
    cfg = EpisodeConfig(env="forest", robots=3, duration_s=40, seed=2, method="dmce+ppi+mh")
    plain = run_episode(cfg)
    key = tmp_path / "team.key"
    write_key_file(key)
    sealed_cfg = EpisodeConfig(env="forest", robots=3, duration_s=40, seed=2, method="dmce+ppi+mh")
    sealed_cfg.set("gossip.authenticate", True)
    sealed_cfg.set("gossip.key_file", str(key))
    sealed = run_episode(sealed_cfg)
    a, b = plain.metrics, sealed.metrics
    for k in ("coverage_final", "overlap", "knowledge_mean", "decisions", "plans_accepted", "plans_relayed",
              "plan_messages"):
        assert a[k] == b[k], k
    # Every plan carries its 69-byte seal, and the payload shows it.
    assert b["plan_bytes"] == a["plan_bytes"] + 69 * a["plan_messages"]
    assert b["payload_kBps"] > a["payload_kBps"]
    assert b["auth_unauthenticated"] == b["auth_wrong_key"] == b["auth_replayed"] == 0
    assert sealed.config.to_dict() != plain.config.to_dict()  # a different trial: its own sweep id


def test_the_simulation_key_works_without_a_file():
    cfg = EpisodeConfig(env="open", robots=2, duration_s=10, seed=1, method="dmce+mh")
    cfg.set("gossip.authenticate", True)
    m = run_episode(cfg).metrics
    assert m["plans_accepted"] > 0 and m["auth_wrong_key"] == 0


@pytest.mark.parametrize("make, message", [
    (lambda p: p.mkdir(), "not a regular file"),
    (lambda p: (p.write_bytes(b"key 1 \xff\xfe\n"), os.chmod(p, 0o600)), "cannot read it as a key file"),
    (lambda p: (p.write_text("key 1_0 " + "ab" * 32 + "\n"), os.chmod(p, 0o600)), "key id"),
])
def test_odd_key_files_are_one_line_errors(tmp_path, make, message):
    path = tmp_path / "team.key"
    make(path)
    with pytest.raises(DexploreError, match=message):
        load_keys(path)


def test_keygen_edge_cases(tmp_path):
    with pytest.raises(DexploreError, match="does not exist"):
        write_key_file(tmp_path / "missing" / "team.key")
    path = tmp_path / "team.key"
    path.write_text(f"key 2147483647 {'ab' * 32}\n")
    os.chmod(path, 0o600)
    with pytest.raises(DexploreError, match="largest"):
        write_key_file(path, step="stage")


def test_an_authenticated_swarm_takes_any_radio_delay(tmp_path):
    """No clock is compared when a message is opened (its boot epoch and sequence say whether it is
    new), so a slow radio is not mistaken for a replay."""
    from dexplore.swarm import SwarmConfig

    key = tmp_path / "team.key"
    write_key_file(key)
    SwarmConfig(episode=EpisodeConfig(robots=2), out_dir=tmp_path, key_file=str(key), delay_s=2.5).validate()


def test_pictures_show_the_plans_of_an_authenticated_team():
    cfg = EpisodeConfig(env="open", robots=2, duration_s=10, seed=1, method="dmce+ppi+mh")
    cfg.set("gossip.authenticate", True)
    assert all(len(p) > 0 for p in run_episode(cfg).plans)


def test_coverage_tracker_refuses_robots_outside_the_team():
    import numpy as np

    from dexplore import _core

    t = _core.CoverageTracker(np.ones((2, 2), dtype=np.uint8), 4)
    with pytest.raises(IndexError, match="outside the team"):
        t.mark(np.array([3], dtype=np.int32), 100)
