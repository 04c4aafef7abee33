"""Hostile input against a live dexplored on real LCM: random, truncated,
wrong-fingerprint, oversized and invalid messages on every subscribed channel."""
import json
import sys

import pytest

from dexplore.swarm import run_in_private_net
from dexplore.swarm.fuzz import INPUTS
from live_lcm import require_private_net_and_dexplored

pytestmark = pytest.mark.multicast


def test_daemon_rejects_and_counts_every_hostile_message_and_keeps_planning(tmp_path):
    require_private_net_and_dexplored()
    proc = run_in_private_net([sys.executable, "-m", "dexplore.swarm.fuzz", str(tmp_path), "--duration", "40",
                               "--per-step", "30"], capture_output=True, text=True, timeout=240)
    assert proc.returncode == 0, proc.stderr[-3000:]
    r = json.loads(proc.stdout.strip().splitlines()[-1])
    # Many messages of every kind reached every subscribed input ...
    assert r["sent_total"] >= 10_000
    assert set(r["sent"]) == set(INPUTS)
    kinds = {case.split("/")[1] for case in r["by_case"]}
    assert {"random", "truncated", "wrong_fingerprint", "oversized", "future", "nan", "out_of_map"} <= kinds
    # ... and every one is accounted for: rejected and counted in the daemon's status, or dropped by the
    # kernel before the daemon could read it (its socket's drop counter, in status_t.kernel_drops).
    assert r["kernel_drops"] >= 0  # known on Linux
    # No hostile message makes the daemon throw: each is a reject (errors would count the contained ones).
    assert r["errors"] == 0
    assert r["rejected_total"] + r["kernel_drops"] == r["sent_total"] == r["accounted_total"]
    if r["kernel_drops"] == 0:
        assert r["rejected_by_input"] == r["sent"]
    names = ["malformed", "bad_count", "non_finite", "out_of_map", "bad_hop_count", "bad_id", "from_future",
             "stale", "oversized", "bad_geometry"]
    counts = dict(zip(names, r["rejects"]))
    assert all(counts[n] > 0 for n in names), counts
    # The daemon stayed up, kept planning and stopped cleanly.
    assert r["exit_codes"] == [0, 0]
    assert r["state_final"] == 2
    assert r["decisions_final"] > r["decisions_at_start"]
    assert r["plans_accepted"] > 0
