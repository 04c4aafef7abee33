"""The Python episode API: results, determinism, seed matching, metric invariants."""
import json

import numpy as np
import pytest

import dexplore
from dexplore.episode import METRIC_KEYS
from dexplore.errors import DexploreError
from dexplore.plots import plot_episode


def small(method="frontier", **kw):
    base = dict(env="forest", robots=3, method=method, seed=2, duration_s=60.0)
    base.update(kw)
    return dexplore.EpisodeConfig(**base)


def strip_wall(metrics):
    return {k: v for k, v in metrics.items() if k not in ("wall_s", "python_share")}


def test_result_has_every_metric_and_series():
    r = dexplore.run_episode(small())
    for key in METRIC_KEYS:
        assert key in r.metrics, key
    for key in ("coverage_final", "overlap", "knowledge_mean", "knowledge_worst", "knowledge_gap",
                "relay_fraction"):
        assert 0.0 <= r.metrics[key] <= 1.0, key
    assert r.knowledge.shape == (len(r.times), 3)
    assert np.all(np.diff(r.coverage) >= 0), "coverage must be monotone"
    assert r.coverage[-1] == pytest.approx(r.metrics["coverage_final"])
    assert r.metrics["t90_s"] is None or r.metrics["t90_s"] <= r.metrics["sim_s"]
    assert r.metrics["payload_kBps"] == 0.0  # frontier exchanges no plans


def test_same_seed_same_episode():
    a = dexplore.run_episode(small())
    b = dexplore.run_episode(small())
    assert strip_wall(a.metrics) == strip_wall(b.metrics)
    assert np.array_equal(a.coverage, b.coverage)
    for ta, tb in zip(a.trajectories, b.trajectories):
        assert np.array_equal(ta, tb)


def test_seed_matching_same_world_and_starts_for_every_method():
    results = [dexplore.build_episode(small(method=m))[0] for m in dexplore.method_names()]
    starts = [np.array([e.start(i) for i in range(e.num_robots)]) for e in results]
    truths = [e.truth.cells() for e in results]
    for s, t in zip(starts[1:], truths[1:]):
        assert np.array_equal(s, starts[0])
        assert np.array_equal(t, truths[0])
    other = dexplore.build_episode(small(seed=3))[0]
    assert not np.array_equal(np.array([other.start(i) for i in range(3)]), starts[0])


def test_robots_stay_on_free_cells():
    episode, world = dexplore.build_episode(small(env="urban", robots=4, duration_s=40.0))
    truth = world.truth.cells()
    g = world.truth.geometry
    while not episode.done:
        episode.run_until(episode.time_s + 1.0)
        for i in range(episode.num_robots):
            ix, iy = g.world_to_cell(episode.position(i))
            assert truth[iy, ix] == 1


def test_too_many_robots_is_a_clear_error():
    cfg = small(robots=60, duration_s=1.0)
    cfg.set("episode.start_area_m", 5.0)  # the default area grows with the team; an explicit one does not
    with pytest.raises(DexploreError, match="holds only"):
        dexplore.run_episode(cfg)


def test_start_outside_map_is_a_clear_error():
    with pytest.raises(DexploreError, match="outside the map"):
        dexplore.run_episode(small(start=(-500.0, 3.0)))


def test_save_writes_the_result_files_and_plot_episode_the_picture(tmp_path):
    r = dexplore.run_episode(small(duration_s=20.0))
    r.save(tmp_path)
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    assert metrics["robots"] == 3
    header = (tmp_path / "timeseries.csv").read_text().splitlines()[0]
    assert header == "time_s,coverage,knowledge_r0,knowledge_r1,knowledge_r2"
    assert not (tmp_path / "episode.png").exists()
    plot_episode(r, tmp_path / "episode.png")
    assert (tmp_path / "episode.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_fifty_robots_are_deterministic_on_any_thread_count():
    """Large teams: the default start area holds them, and the robots' ticks on one or two threads give the
    same episode (the agents of a step are independent, whatever order their ticks run in: with several
    threads each thread's block runs the ticks expected to cost most first)."""
    from dexplore import _core
    from dexplore.sweep_results import comparable_metrics

    cfg = dexplore.EpisodeConfig(env="open", robots=50, method="dmce+ppi+mh", seed=1, duration_s=6.0)
    results = []
    try:
        for threads in (1, 2, 2, 3):
            _core.set_episode_threads(threads)
            results.append(comparable_metrics(dexplore.run_episode(cfg).metrics))
    finally:
        _core.set_episode_threads(0)
    assert results[0] == results[1] == results[2] == results[3]
    m = results[0]
    assert m["robots"] == 50 and m["decisions"] >= 50 and m["payload_kBps_per_robot"] > 0
    assert m["payload_kBps_per_robot"] == pytest.approx(m["payload_kBps"] / 50)


def test_the_default_thread_count_follows_the_cores_the_process_may_run_on():
    """A process pinned to one core ticks its robots on one thread (two threads on one core
    only take turns); unpinned, it uses every core it may run on (at most 8)."""
    import os
    import subprocess
    import sys

    code = ("import os, sys; cores = sorted(os.sched_getaffinity(0));"
            "os.sched_setaffinity(0, set(cores[:int(sys.argv[1])]));"
            "from dexplore import _core; print(_core.episode_threads())")
    env = {k: v for k, v in os.environ.items() if k != "DEXPLORE_THREADS"}
    available = len(os.sched_getaffinity(0))
    for pinned in sorted({1, available}):
        out = subprocess.run([sys.executable, "-c", code, str(pinned)], capture_output=True, text=True, env=env,
                             check=True)
        assert int(out.stdout) == min(pinned, 8), out.stderr


def test_team_size_limits_and_the_start_area():
    from dexplore.episode import start_area_for

    assert start_area_for(5, 1.0, 5.0) == 5.0  # small teams keep the world's default
    assert start_area_for(100, 1.0, 5.0) == pytest.approx(20.0)
    ok = dexplore.EpisodeConfig(env="open", robots=128, duration_s=0.2, method="frontier")
    assert dexplore.run_episode(ok).metrics["robots"] == 128
    with pytest.raises(DexploreError, match="at most 128"):
        dexplore.EpisodeConfig(env="open", robots=129).validate()
    cramped = dexplore.EpisodeConfig(env="open", robots=50, duration_s=1.0)
    cramped.set("episode.start_area_m", 5.0)  # an explicit area is used as it is
    with pytest.raises(DexploreError, match="holds only"):
        dexplore.run_episode(cramped)


def test_a_robot_outside_the_team_is_a_clear_index_error():
    episode, _ = dexplore.build_episode(dexplore.EpisodeConfig(env="open", robots=3, method="frontier", seed=1,
                                                               duration_s=5.0))
    for call in (episode.position, episode.heading, episode.belief, episode.trajectory, episode.decision_log):
        with pytest.raises(IndexError, match=r"no robot 7: the team is robots 0-2"):
            call(7)
    with pytest.raises(IndexError, match="no robot -1"):
        episode.position(-1)
