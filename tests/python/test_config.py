"""Typed configs: load, dump, override, and clear errors naming the key."""
import pytest

import dexplore
from dexplore.config import EpisodeConfig
from dexplore.errors import DexploreError


def test_toml_round_trip(tmp_path):
    cfg = EpisodeConfig(env="tunnel", robots=3, method="frontier", seed=7, duration_s=60.0, start=(10.0, 12.5))
    cfg.set("robot.speed_mps", 1.5)
    cfg.set("radio.range_m", 12.0)
    path = tmp_path / "c.toml"
    path.write_text(cfg.dumps_toml())
    loaded = EpisodeConfig.load(path)
    assert loaded.to_dict() == cfg.to_dict()
    episode, _ = loaded.lower("tunnel")
    assert episode.robot.speed_mps == 1.5 and episode.radio.range_m == 12.0 and episode.duration_s == 60.0


def test_yaml_config(tmp_path):
    path = tmp_path / "c.yaml"
    path.write_text("env: open\nrobots: 2\nmethod: frontier\nlidar:\n  range_m: 6.0\n")
    cfg = EpisodeConfig.load(path)
    episode, _ = cfg.lower("open")
    assert episode.robot.lidar.range_m == 6.0
    assert episode.robot.speed_mps == 2.0  # open-world default


@pytest.mark.parametrize(
    "text, needle",
    [
        ("robotz = 3\n", "robotz"),
        ("[robot]\nspeed = 1\n", "robot.speed"),
        ("method = 'nope'\n", "unknown method 'nope'"),
        ("duration_s = -5\n", "duration"),
        ("robots = 0\n", "robots"),
        ("[robot]\nspeed_mps = 'fast'\n", "robot.speed_mps"),
        ("[episode]\ndt_s = 0\n", "dt_s"),
        ("env = \n", "invalid TOML"),
    ],
)
def test_bad_configs_name_the_problem(tmp_path, text, needle):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(DexploreError, match=needle):
        EpisodeConfig.load(path)


def test_unknown_world_and_missing_map():
    with pytest.raises(DexploreError, match="unknown world 'moon'"):
        dexplore.make_world("moon")
    with pytest.raises(DexploreError, match="not found"):
        dexplore.make_world("/nonexistent/map.yaml")


def test_missing_config_file(tmp_path):
    with pytest.raises(DexploreError, match="not found"):
        EpisodeConfig.load(tmp_path / "none.toml")
