"""Relay policies: Python subclasses and functions drive the C++ plan gossip; built-ins by name."""
import gc

import numpy as np
import pytest

import dexplore
from dexplore import _core, relay
from dexplore.errors import DexploreError

LINE = [[1], [0, 2], [1, 3], [2]]  # 0 - 1 - 2 - 3


def plans(n=4, waypoints=3):
    return [[(1.0 + i, 1.0 + k) for k in range(waypoints)] for i in range(n)]


def gossip(policy, n=4):
    return _core.PlanGossip(_core.GossipParams(), _core.StoreMode.LATEST_PER_SOURCE, False, n, policy)


def run(g, seconds=3.0, neighbors=LINE, n=4):
    for s in range(int(round(seconds / 0.1))):
        g.exchange(0.1 * s, neighbors, plans(n))
    return 0.1 * (int(round(seconds / 0.1)) - 1)


def sources_held(g, robot, t):
    return sorted({p.source_id for p in g.plans_for(robot, t)})


class OnlyFromZero(relay.RelayPolicy):
    """Relays robot 0's plans only, and records every context it saw."""

    def __init__(self):
        super().__init__()
        self.calls = []

    def name(self):
        return "only-from-zero"

    def select(self, ctx):
        self.calls.append((ctx.robot_id, ctx.time_s, list(ctx.neighbors), [p.source_id for p in ctx.stored]))
        return [i for i, p in enumerate(ctx.stored) if p.source_id == 0]


def test_python_subclass_decides_what_is_relayed():
    policy = OnlyFromZero()
    g = gossip(policy)
    end = run(g)
    assert sources_held(g, 3, end) == [0, 2]  # 0 arrives through relays, 1 never does
    held = {p.source_id: p for p in g.plans_for(3, end)}
    assert held[0].hop_count == 2 and held[0].sender_id == 2
    stats = g.stats()
    assert stats["relay_policy"] == "only-from-zero" and g.relay_policy_name == "only-from-zero"
    assert 0 < stats["accepted_relayed"] < stats["accepted_new"]
    # Called once per publish (every 0.5 s) for each robot with neighbours, in robot order.
    assert [c[0] for c in policy.calls[:4]] == [0, 1, 2, 3]
    assert len(policy.calls) == 4 * stats["publishes"]
    assert policy.calls[0][2] == [1]


def test_function_policy_and_relay_choice():
    def silent(ctx):
        return relay.RelayChoice(send_own=False, relay=[])

    g = gossip(relay.as_relay_policy(silent))
    run(g)
    assert g.stats()["messages_sent"] == 0
    assert g.relay_policy_name == "silent"

    g = gossip(relay.FunctionRelay(lambda ctx: None, name="own-only"))
    end = run(g)
    assert g.stats()["accepted_relayed"] == 0 and sources_held(g, 3, end) == [2]


def test_policy_lifetime_is_held_by_the_comms_layer():
    g = gossip(OnlyFromZero())  # no Python reference kept
    gc.collect()
    end = run(g)
    assert sources_held(g, 3, end) == [0, 2]


def test_policy_errors_surface():
    class Broken(relay.RelayPolicy):
        def select(self, ctx):
            raise KeyError("boom")

    with pytest.raises(KeyError, match="boom"):
        run(gossip(Broken()))
    with pytest.raises(RuntimeError, match="indices into ctx.stored"):
        run(gossip(relay.FunctionRelay(lambda ctx: [99])))
    with pytest.raises(RuntimeError, match="implement select"):
        run(gossip(_Bare()))


class _Bare(_core.RelayPolicy):
    pass


def test_builtins_by_name_and_their_behaviour():
    assert isinstance(relay.as_relay_policy("one-hop"), relay.OneHopRelay)
    assert relay.as_relay_policy("hop-limited:3").hop_limit == 3
    assert relay.as_relay_policy("hop-limited", hop_limit=1).hop_limit == 1
    assert relay.as_relay_policy("byte-budget:1500").bytes_per_s == 1500.0
    assert relay.as_relay_policy("byte-budget").bytes_per_s == _core.GossipParams().bytes_per_s
    for bad in ("gossip-all", "hop-limited:x", "one-hop:2", 42):
        with pytest.raises(DexploreError):
            relay.as_relay_policy(bad)
    with pytest.raises(DexploreError):
        relay.hop_limited(-1)

    held = {}
    for spec in ("one-hop", "hop-limited:1", "flood-latest"):
        g = gossip(relay.as_relay_policy(spec))
        end = run(g)
        held[spec] = sources_held(g, 3, end)
    assert held == {"one-hop": [2], "hop-limited:1": [1, 2], "flood-latest": [0, 1, 2]}

    cheap, rich = gossip(relay.byte_budget(150.0)), gossip(relay.flood_latest())
    run(cheap, 10.0), run(rich, 10.0)
    assert cheap.stats()["bytes_sent"] < rich.stats()["bytes_sent"]


def test_plan_bytes_are_real_lcm():
    from dexplore.msgs.dexplore_msgs import plan_t

    p = relay.PeerPlan()
    p.source_id = p.sender_id = 2
    p.sequence = 7
    p.generation_time_s = 1.5
    p.source_utime = 1_500_000
    p.waypoints = np.array([[1.0, 2.0], [3.5, 4.0]])
    data = _core.encode_plan(p, now_s=1.75)
    assert len(data) == relay.encoded_plan_size(2) == 64
    msg = plan_t.decode(data)
    assert (msg.utime, msg.age_us, msg.source_id, msg.num_waypoints, list(msg.x)) == (1500000, 250000, 2, 2, [1.0, 3.5])
    # The receiver's clock need not agree with the sender's: the age places the plan on it.
    reason, back = _core.decode_plan(data, num_robots=4, now_s=100.0)
    assert reason == "none" and np.array_equal(back.waypoints, p.waypoints)
    assert back.generation_time_s == pytest.approx(99.75) and back.source_utime == 1_500_000
    assert _core.decode_plan(data, num_robots=2, now_s=2.0) == ("bad_id", None)
    assert _core.decode_plan(_core.encode_plan(p, now_s=1.0), num_robots=4, now_s=1.0) == ("from_future", None)
    assert _core.decode_plan(data[:-1], num_robots=4, now_s=2.0) == ("malformed", None)


def test_installed_into_an_episode_through_the_config():
    policy = OnlyFromZero()
    cfg = dexplore.EpisodeConfig(env="forest", robots=3, method="dmce+mh", seed=1, duration_s=15.0,
                                 relay_policy=policy)
    result = dexplore.run_episode(cfg)
    assert policy.calls, "the episode never asked the Python policy"
    assert {c[0] for c in policy.calls} <= {0, 1, 2}
    assert result.metrics["payload_kBps"] > 0
    assert result.metrics["config"]["relay_policy"] == "<python:OnlyFromZero>"

    episode, _ = dexplore.build_episode(dexplore.EpisodeConfig(env="forest", robots=3, method="dmce+mh",
                                                               seed=1, duration_s=5.0, relay_policy="hop-limited:1"))
    episode.run_until(2.0)
    assert relay.comms_stats(episode)["relay_policy"] == "hop-limited"
    with pytest.raises(DexploreError, match="exchanges no plans"):
        dexplore.build_episode(dexplore.EpisodeConfig(env="forest", robots=3, method="mcts", seed=1,
                                                      duration_s=5.0, relay_policy="flood-latest"))


def test_adaptive_gossip_by_name_and_as_the_mh_default():
    assert "adaptive-gossip" in relay.BUILTIN_NAMES
    assert relay.as_relay_policy("adaptive-gossip:8").relayers == 8.0
    assert relay.as_relay_policy("adaptive-gossip").relayers == _core.GossipParams().relayers == 12.0
    assert relay.as_relay_policy("adaptive-gossip", relayers=3).relayers == 3.0
    assert relay.adaptive_gossip(5).relayers == 5.0
    for bad in ("adaptive-gossip:x", "adaptive-gossip:0", "adaptive-gossip:-2"):
        with pytest.raises(DexploreError):
            relay.as_relay_policy(bad)
    for method in ("dmce+mh", "dmce+ppi+mh"):
        assert _core.method_traits(method).default_relay == "adaptive-gossip"
    draws = [relay.AdaptiveGossipRelay.draw(r, s, q) for r in range(5) for s in range(5) for q in range(1, 9)]
    assert all(0.0 <= u < 1.0 for u in draws) and len(set(draws)) == len(draws)


def _episode_metrics(robots, spec, seed=1, duration_s=30.0):
    cfg = dexplore.EpisodeConfig(env="open", robots=robots, method="dmce+ppi+mh", seed=seed, duration_s=duration_s,
                                 relay_policy=spec)
    m = dexplore.run_episode(cfg).metrics
    return {k: m[k] for k in ("t95_s", "coverage_final", "overlap", "plan_messages", "plan_bytes", "plans_relayed",
                              "knowledge_mean")}


def test_adaptive_gossip_is_flood_latest_while_no_robot_hears_more_than_relayers():
    # 6 robots: at most 5 neighbours each, fewer than 12 relayers: the same episode bit for bit.
    assert _episode_metrics(6, None) == _episode_metrics(6, "flood-latest")
    assert _episode_metrics(6, "adaptive-gossip:5") == _episode_metrics(6, "flood-latest")
    # With fewer relayers than neighbours, a clustered team sends fewer relays and still relays.
    sparse, flood = _episode_metrics(6, "adaptive-gossip:2"), _episode_metrics(6, "flood-latest")
    assert 0 < sparse["plans_relayed"] and sparse["plan_bytes"] < flood["plan_bytes"]


def test_a_relay_spec_is_accepted_wherever_a_relay_policy_is(tmp_path):
    """hop-limited:3 as EpisodeConfig(relay_policy=...), --set gossip.relay_policy=... and a [gossip] table:
    the same episode."""
    import subprocess
    import sys

    base = dict(env="open", robots=3, method="dmce+mh", duration_s=30.0, seed=2)
    by_object = dexplore.run_episode(dexplore.EpisodeConfig(**base, relay_policy="hop-limited:1")).metrics
    in_gossip = {"gossip": {"relay_policy": "hop-limited:1"}}
    by_table = dexplore.run_episode(dexplore.EpisodeConfig(**base, params=in_gossip))
    one_hop = dexplore.run_episode(dexplore.EpisodeConfig(**base, relay_policy="one-hop")).metrics
    for key in ("coverage_final", "plans_relayed", "payload_kBps"):
        assert by_table.metrics[key] == by_object[key], key
    assert by_object["plans_relayed"] > 0 == one_hop["plans_relayed"]  # the spec took effect
    with pytest.raises(DexploreError, match="gossip.relay_policy must be"):
        dexplore.EpisodeConfig(**base, params={"gossip": {"relay_policy": "hop-limited:x"}}).validate()
    out = tmp_path / "cli"
    p = subprocess.run([sys.executable, "-m", "dexplore.cli", "run", "--env", "open", "--robots", "3", "--method",
                        "dmce+mh", "--duration", "30", "--seed", "2", "--relay-policy", "hop-limited:1",
                        "--no-picture", "--quiet", "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    import json

    assert json.loads((out / "metrics.json").read_text())["plans_relayed"] == by_object["plans_relayed"]
