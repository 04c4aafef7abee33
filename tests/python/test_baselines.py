"""The baselines rrt and mmpf end to end: every world, no stuck robot, the forest coverage target."""
import json

import numpy as np
import pytest

import dexplore
from dexplore import _core
from dexplore.errors import DexploreError
from dexplore.plots import plot_episode

BASELINES = ("rrt", "mmpf")


def reachable_frontier(episode, robot):
    """True iff the robot's own belief has a frontier cell reachable through known-free space."""
    belief = episode.belief(robot)
    cells = np.asarray(_core.find_frontier_cells(belief), dtype=np.int64)
    if cells.size == 0:
        return False
    robot_params = episode.params.robot
    inflated = belief.inflate(robot_params.inflation_factor * robot_params.diameter_m)
    dist = _core.PathPlanner().distance_field(belief, inflated, episode.position(robot),
                                              _core.PathOptions(unknown_passable=False))
    return bool(np.isfinite(dist.ravel()[cells]).any())


@pytest.mark.parametrize("env", ["open", "forest", "urban", "tunnel"])
@pytest.mark.parametrize("method", BASELINES)
def test_runs_to_the_limit_and_no_robot_stays_stuck(method, env):
    # Stuck: while its own map has a reachable frontier, a robot does not move
    # for 3 windows, or its map stops growing for 5 windows (e.g. circling).
    window_s, duration_s = 10.0, 200.0
    for seed in (1, 2):
        config = dexplore.EpisodeConfig(env=env, robots=3, method=method, seed=seed, duration_s=duration_s)
        episode, _ = dexplore.build_episode(config)
        n = episode.num_robots
        last = [np.asarray(episode.position(i)) for i in range(n)]
        known = [episode.belief(i).known_count for i in range(n)]
        still, barren = [0] * n, [0] * n
        while not episode.done:
            episode.run_until(episode.time_s + window_s)
            for i in range(n):
                now = np.asarray(episode.position(i))
                moved = np.linalg.norm(now - last[i]) >= 0.25
                grew = episode.belief(i).known_count > known[i]
                last[i], known[i] = now, episode.belief(i).known_count
                frontier = reachable_frontier(episode, i)
                still[i] = 0 if moved or not frontier else still[i] + 1
                barren[i] = 0 if grew or not frontier else barren[i] + 1
                where = f"{method} {env} seed {seed} robot {i} at t = {episode.time_s:g} s"
                assert still[i] < 3, f"{where}: has not moved for {3 * window_s:g} s while a frontier is reachable"
                assert barren[i] < 5, f"{where}: map has not grown for {5 * window_s:g} s while a frontier is reachable"
        metrics = episode.metrics()
        reached_limit = episode.time_s >= duration_s - 1e-6
        saturated = metrics["coverage_final"] >= episode.params.stop_coverage
        assert reached_limit or saturated, f"{method} {env} seed {seed} ended early at {episode.time_s} s"
        assert metrics["coverage_final"] > 0.05


@pytest.mark.parametrize("method", BASELINES)
def test_same_seed_same_episode(method):
    config = dexplore.EpisodeConfig(env="forest", robots=3, method=method, seed=4, duration_s=40.0)
    a, b = dexplore.run_episode(config), dexplore.run_episode(config)
    assert np.array_equal(a.coverage, b.coverage)
    for ta, tb in zip(a.trajectories, b.trajectories):
        assert np.array_equal(ta, tb)


@pytest.mark.parametrize("method", BASELINES)
def test_same_outputs_as_every_method(method, tmp_path):
    result = dexplore.run_episode(dexplore.EpisodeConfig(env="forest", robots=2, method=method, seed=1,
                                                         duration_s=20.0))
    result.save(tmp_path)
    plot_episode(result, tmp_path / "episode.png")
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    assert metrics["method"] == method
    assert (tmp_path / "timeseries.csv").read_text().startswith("time_s,coverage,")
    assert (tmp_path / "episode.png").stat().st_size > 0
    assert metrics["payload_kBps"] == 0.0  # the baselines share maps only


def test_parameters_are_configurable_and_validated():
    params = _core.MethodParams()
    assert params.rrt.info_multiplier == 3.0 and params.rrt.hysteresis_gain == 2.0
    assert params.mmpf.interference_radius_m == 2.5 and params.mmpf.replan_period_s == 1.0
    params.mmpf.descent_length_m = 2.0
    assert params.mmpf.descent_length_m == 2.0
    base = dict(env="forest", robots=2, seed=1, duration_s=30.0)
    default = dexplore.run_episode(dexplore.EpisodeConfig(method="mmpf", **base))
    changed = dexplore.EpisodeConfig(method="mmpf", **base)
    changed.set("mmpf.descent_length_m", 1.0)
    other = dexplore.run_episode(changed)
    assert not all(np.array_equal(a, b) for a, b in zip(default.trajectories, other.trajectories))
    bad = dexplore.EpisodeConfig(method="rrt", **base)
    bad.set("rrt.local_eta_m", 0.0)
    with pytest.raises((DexploreError, ValueError), match="local_eta_m"):
        dexplore.run_episode(bad)


@pytest.mark.slow
@pytest.mark.parametrize("method", BASELINES)
def test_forest_five_robots_reach_ninety_percent_within_450_s(method):
    for seed in (1, 2, 3):
        result = dexplore.run_episode(dexplore.EpisodeConfig(env="forest", robots=5, method=method, seed=seed,
                                                             duration_s=450.0))
        t90 = result.metrics["t90_s"]
        assert result.metrics["coverage_final"] >= 0.9, f"{method} seed {seed}: {result.metrics['coverage_final']}"
        assert t90 is not None and t90 <= 450.0


def test_distance_field_options_keep_paths_and_max_cost():
    """PathOptions.keep_paths=False gives the same distances; max_cost_m bounds them (Python bindings)."""
    config = dexplore.EpisodeConfig(env="forest", robots=1, method="frontier", seed=3)
    _, world = dexplore.build_episode(config)
    truth = world.truth
    inflated = truth.inflate(0.3)
    start = np.array(world.default_start, dtype=float)
    planner = _core.PathPlanner()
    with_paths = planner.distance_field(truth, inflated, start, _core.PathOptions(unknown_passable=False))
    options = _core.PathOptions(unknown_passable=False)
    options.keep_paths = False
    without = planner.distance_field(truth, inflated, start, options)
    assert np.array_equal(with_paths, without)
    assert np.isfinite(without).sum() > 1000
    options.max_cost_m = 10.0
    bounded = planner.distance_field(truth, inflated, start, options)
    inside = with_paths <= 10.0
    assert inside.sum() > 10
    assert np.array_equal(bounded[inside], with_paths[inside])
    assert np.isinf(bounded[~inside]).all()
