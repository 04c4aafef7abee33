"""The indoor Wi-Fi radio (radio.model = "wifi"): its link budget from Python, episodes on it, and its errors."""
import subprocess
import sys

import numpy as np
import pytest

import dexplore
from dexplore import _core


def corridor(walls):
    """100 m x 5 m at 0.5 m, free, with one-cell walls (full height) at the given x (m)."""
    cells = np.ones((10, 200), dtype=np.uint8)
    for x in walls:
        cells[:, int(x / 0.5)] = 2
    return _core.OccupancyGrid(cells, 0.5)


def test_wifi_link_loses_more_through_more_walls_and_with_distance():
    params = _core.RadioParams()
    links = [_core.wifi_link(corridor([10 + 5 * i for i in range(k)]), (2.25, 2.25), (42.25, 2.25), params)
             for k in range(5)]
    assert [link.walls for link in links] == [0, 1, 2, 3, 4]
    assert all(b.path_loss_db - a.path_loss_db == pytest.approx(params.wifi_wall_loss_db)
               for a, b in zip(links, links[1:]))
    assert all(b.loss > a.loss for a, b in zip(links, links[1:]))
    clear = corridor([])
    far = [_core.wifi_link(clear, (0.25, 2.25), (0.25 + d, 2.25), params) for d in (1.0, 10.0, 40.0, 90.0)]
    assert all(b.snr_db < a.snr_db for a, b in zip(far, far[1:]))
    assert far[0].loss < 1e-12 and far[-1].routed  # 90 m in the clear: routed, though radio.range_m is 15 m
    assert _core.walls_crossed(corridor([10, 10.5, 20]), (2.25, 2.25), (42.25, 2.25)) == 2  # adjacent cells: one wall


def wifi_config(**radio):
    cfg = dexplore.EpisodeConfig(env="urban", robots=4, method="dmce", seed=2, duration_s=40.0)
    cfg.set("radio.model", "wifi")
    for key, value in radio.items():
        cfg.set(f"radio.{key}", value)
    return cfg


def test_wifi_episode_is_the_same_on_any_thread_count_and_differs_from_the_disk():
    cfg = wifi_config(wifi_burst_start=0.05, wifi_wall_loss_db=15.0)
    runs = []
    try:
        for threads in (1, 2):
            _core.set_episode_threads(threads)
            episode, _ = dexplore.build_episode(cfg)
            episode.run_until(cfg.duration_s)
            counters = episode.radio_counters()
            runs.append((counters, list(episode.coverage_series), [tuple(episode.position(i)) for i in range(4)]))
    finally:
        _core.set_episode_threads(0)
    assert runs[0] == runs[1]
    counters = runs[0][0]
    assert counters["lost"] > 0 and counters["delivered"] > counters["lost"]
    disk = dexplore.EpisodeConfig(env="urban", robots=4, method="dmce", seed=2, duration_s=40.0)
    episode, _ = dexplore.build_episode(disk)
    episode.run_until(disk.duration_s)
    assert episode.radio_counters()["lost"] == 0 and episode.radio_counters() != counters


def test_an_unknown_radio_model_is_a_one_line_error(tmp_path):
    p = subprocess.run([sys.executable, "-m", "dexplore.cli", "run", "--out", str(tmp_path / "x"), "--duration", "5",
                        "--set", "radio.model=mesh"], capture_output=True, text=True, timeout=120)
    lines = [line for line in p.stderr.splitlines() if line.strip()]
    assert p.returncode == 2 and "Traceback" not in p.stderr
    assert len(lines) == 1 and "radio.model must be one of disk or wifi, got 'mesh'" in lines[0], p.stderr
