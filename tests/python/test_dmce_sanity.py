"""Behaviour of the DMCE family that follows from its construction, over a few seeds.

- without MH the relay fraction is 0; with MH it is > 0 once robots disperse,
  and MH sends more plan bytes than one-hop DMCE;
- dmce-global sees at least as many fresh peer plans as dmce;
- mcts sends no plans;
- the PPI variants report exposure, the others none.
"""
import pytest

import dexplore

SEEDS = (1, 2, 3)
METHODS = ("mcts", "dmce", "dmce-global", "dmce+ppi", "dmce+mh", "dmce+ppi+mh")


@pytest.fixture(scope="module")
def results():
    out = {}
    for seed in SEEDS:
        for method in METHODS:
            cfg = dexplore.EpisodeConfig(env="forest", robots=5, method=method, seed=seed, duration_s=90.0)
            out[method, seed] = dexplore.run_episode(cfg).metrics
    return out


@pytest.mark.parametrize("seed", SEEDS)
def test_relay_fraction_is_zero_without_multi_hop(results, seed):
    for method in ("dmce", "dmce-global", "dmce+ppi"):
        m = results[method, seed]
        assert m["relay_fraction"] == 0.0, method
        assert m["plans_relayed"] == 0, method
        assert m["plans_accepted"] > 0, method


@pytest.mark.parametrize("seed", SEEDS)
def test_multi_hop_relays_once_robots_disperse_and_costs_more_bytes(results, seed):
    for mh, one_hop in (("dmce+mh", "dmce"), ("dmce+ppi+mh", "dmce+ppi")):
        m = results[mh, seed]
        assert 0.0 < m["relay_fraction"] < 1.0, mh
        assert m["plans_relayed"] > 0, mh
        assert m["payload_kBps"] > results[one_hop, seed]["payload_kBps"], (mh, one_hop)


@pytest.mark.parametrize("seed", SEEDS)
def test_global_plans_reach_at_least_as_many_peers(results, seed):
    g, d = results["dmce-global", seed], results["dmce", seed]
    assert g["fresh_peer_plans_mean"] >= d["fresh_peer_plans_mean"]
    assert g["fresh_peer_plans_mean"] == pytest.approx(4.0, abs=0.1)  # every teammate, all the time
    assert g["payload_kBps"] > 0


@pytest.mark.parametrize("seed", SEEDS)
def test_mcts_sends_no_plans_and_sees_none(results, seed):
    m = results["mcts", seed]
    assert m["payload_kBps"] == 0.0
    assert m["plan_messages"] == 0 and m["plans_accepted"] == 0
    assert m["fresh_peer_plans_mean"] == 0.0
    assert m["mcts_iterations"] > 0


@pytest.mark.parametrize("seed", SEEDS)
def test_planner_diagnostics(results, seed):
    for method in METHODS:
        m = results[method, seed]
        # The budget: iterations_per_s (100) per simulated second and robot, plus decision top-ups.
        assert m["mcts_iterations"] >= 0.95 * 100 * 5 * m["sim_s"], method
        assert m["mcts_iterations_per_decision"] >= 48, method
        if "ppi" in method:
            assert m["ppi_nonzero_fraction"] > 0.0 and m["ppi_exposure_mean"] > 0.0, method
        else:
            assert m["ppi_nonzero_fraction"] == 0.0 and m["ppi_exposure_mean"] == 0.0, method
        assert m["plans_rejected"] == 0, method  # nothing hostile inside the simulator
