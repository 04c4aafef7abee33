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


@pytest.mark.parametrize("seed", SEEDS)
def test_the_seeds_relay_share_counts_the_plans_in_use(results, seed):
    # relay_fraction_used: of the fresh peer plans each MCTS iteration uses, those that came by relay.
    for method in ("mcts", "dmce", "dmce-global", "dmce+ppi"):
        assert results[method, seed]["relay_fraction_used"] == 0.0, method
    for method in ("dmce+mh", "dmce+ppi+mh"):
        assert 0.0 < results[method, seed]["relay_fraction_used"] < 1.0, method


@pytest.mark.parametrize("seed", SEEDS)
def test_the_seeds_overlap_counts_what_each_robot_mapped_itself(results, seed):
    for method in METHODS:
        m = results[method, seed]
        assert 0.0 <= m["overlap_mapped"] <= 1.0, method
        assert m["overlap_mapped_t95"] is None or 0.0 <= m["overlap_mapped_t95"] <= 1.0, method
    # Maps merged everywhere, all the time: seeing a teammate's cells again maps nothing.
    assert results["dmce-global", seed]["overlap_mapped"] < results["dmce-global", seed]["overlap"]


def test_one_robot_maps_alone_and_dmce_ppi_without_penalty_is_dmce():
    alone = dexplore.run_episode(dexplore.EpisodeConfig(env="open", robots=1, method="mcts", seed=1,
                                                        duration_s=30.0)).metrics
    assert alone["overlap_mapped"] == 0.0 and alone["overlap"] == 0.0
    # The seed: with PPI, peer plans keep their DMCE role; so without the penalty, DMCE exactly.
    runs = {}
    for method, extra in (("dmce", {}), ("dmce+ppi", {"ppi": {"lambda_ppi": 0.0}})):
        cfg = dexplore.EpisodeConfig(env="forest", robots=5, method=method, seed=2, duration_s=60.0, params=extra)
        runs[method] = dexplore.run_episode(cfg)
    a, b = runs["dmce"], runs["dmce+ppi"]
    for key in ("t90_s", "coverage_final", "overlap", "overlap_mapped", "payload_kBps", "decisions"):
        assert a.metrics[key] == b.metrics[key], key
    assert [d["goal"] for d in a.decisions] == [d["goal"] for d in b.decisions]
