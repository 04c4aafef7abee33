"""Same seed, same episode, for every method of the DMCE family (planner, comms, PPI, relays)."""
import numpy as np
import pytest

import dexplore
from dexplore import relay

DMCE_METHODS = ("mcts", "dmce", "dmce-global", "dmce+ppi", "dmce+mh", "dmce+ppi+mh")


def run(method, seed=4, **kw):
    cfg = dexplore.EpisodeConfig(env="forest", robots=4, method=method, seed=seed, duration_s=40.0, **kw)
    return dexplore.run_episode(cfg)


def comparable(metrics):
    return {k: v for k, v in metrics.items() if k not in ("wall_s", "python_share")}


@pytest.mark.parametrize("method", DMCE_METHODS)
def test_same_seed_same_episode(method):
    a, b = run(method), run(method)
    assert comparable(a.metrics) == comparable(b.metrics)
    assert np.array_equal(a.coverage, b.coverage)
    assert np.array_equal(a.knowledge, b.knowledge)
    for ta, tb in zip(a.trajectories, b.trajectories):
        assert np.array_equal(ta, tb)
    for pa, pb in zip(a.plans, b.plans):
        assert np.array_equal(pa, pb)
    assert a.metrics["mcts_iterations"] > 0


def test_a_stateful_python_relay_policy_is_deterministic_too():
    class EveryOther(relay.RelayPolicy):
        def __init__(self):
            super().__init__()
            self.calls = 0

        def select(self, ctx):
            self.calls += 1
            return list(range(len(ctx.stored)))[self.calls % 2::2]

    a = run("dmce+mh", relay_policy=EveryOther())
    b = run("dmce+mh", relay_policy=EveryOther())
    assert comparable(a.metrics) == comparable(b.metrics)
    assert a.metrics["plans_accepted"] > 0


def test_another_seed_another_episode():
    a, b = run("dmce+ppi+mh", seed=4), run("dmce+ppi+mh", seed=5)
    assert not np.array_equal(a.coverage, b.coverage)
