"""The indoor world: its size, its TurtleBot3 defaults and its duration, through the API, configs,
sweeps and the CLI (the geometry itself: tests/cpp/world/world_generators_test.cc)."""
import json
import subprocess
import sys

import pytest

import dexplore
from dexplore import _core
from dexplore.config import EpisodeConfig
from dexplore.errors import DexploreError
from dexplore.study.spec import SweepSpec


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "dexplore.cli", *args], capture_output=True, text=True, timeout=300)


def test_make_world_indoor_default_and_sized():
    assert "indoor" in dexplore.world_kinds()
    world = dexplore.make_world("indoor", seed=1)
    assert world.kind == "indoor" and world.truth.resolution == 0.05
    assert world.truth.cells().shape == (400, 600)  # 30 x 20 m
    assert world.suggested_duration_s == 950.0
    for key in ("free_area_m2", "rooms", "doors", "door_width_min_m", "door_width_max_m", "loops",
                "corridor_length_m", "dead_ends"):
        assert key in world.stats, key
    assert 0.8 <= world.stats["door_width_min_m"] <= world.stats["door_width_max_m"] <= 1.2
    ix, iy = world.truth.geometry.world_to_cell(world.default_start)
    assert world.truth.cells()[iy, ix] == 1
    small = dexplore.make_world("indoor", seed=1, size_m=(15, 10))
    assert small.truth.cells().shape == (200, 300)
    assert small.source == "generated:indoor:1:15x10"
    assert dexplore.make_world("indoor", seed=1).source == "generated:indoor:1"


@pytest.mark.parametrize("env, size, needle", [
    ("forest", (30, 20), "only indoor worlds take a size"),
    ("indoor", (5, 20), "out of range"),
    ("indoor", (30, 500), "out of range"),
])
def test_make_world_rejects_bad_sizes(env, size, needle):
    with pytest.raises(DexploreError, match=needle):
        dexplore.make_world(env, size_m=size)


def test_indoor_config_defaults_and_duration_rule():
    cfg = EpisodeConfig(env="indoor", method="frontier")
    cfg.validate()
    assert cfg.duration_s == 950.0
    episode, _ = cfg.lower("indoor")
    assert (episode.robot.speed_mps, episode.robot.diameter_m, episode.robot.lidar.range_m) == (0.22, 0.21, 1.5)
    assert episode.start_area_m == 3.0 and episode.duration_s == 950.0
    cfg.world_size_m = "60x40"
    cfg.validate()
    assert cfg.duration_s == 3650.0 == _core.suggested_duration_s("indoor", (60, 40))
    cfg.env = "forest"  # the world's duration follows the world
    cfg.world_size_m = None
    cfg.validate()
    assert cfg.duration_s == 450.0
    # A duration the config gives wins, even 450 s.
    for given in (450.0, 30):
        explicit = EpisodeConfig(env="indoor", method="frontier", duration_s=given)
        explicit.validate()
        assert explicit.duration_s == given and explicit.lower("indoor")[0].duration_s == given


def test_existing_worlds_configs_unchanged():
    cfg = EpisodeConfig(env="tunnel", method="frontier")
    cfg.validate()
    assert cfg.to_dict() == {"env": "tunnel", "robots": 5, "method": "frontier", "seed": 1, "duration_s": 450.0}
    assert cfg.dumps_toml().splitlines()[4] == "duration_s = 450.0"


def test_world_size_in_config_files(tmp_path):
    path = tmp_path / "c.toml"
    path.write_text('env = "indoor"\nworld_size_m = [15, 10]\nmethod = "frontier"\n')
    cfg = EpisodeConfig.load(path)
    assert cfg.world_size_m == (15.0, 10.0) and cfg.duration_s == 450.0
    (tmp_path / "again.toml").write_text(cfg.dumps_toml())
    assert EpisodeConfig.load(tmp_path / "again.toml").to_dict() == cfg.to_dict()
    for text, needle in (('env = "indoor"\nworld_size_m = [15]\n', "WIDTHxHEIGHT"),
                         ('env = "urban"\nworld_size_m = [15, 10]\n', "only indoor"),
                         ('env = "map.yaml"\nworld_size_m = [15, 10]\n', "map file")):
        path.write_text(text)
        with pytest.raises(DexploreError, match=needle):
            EpisodeConfig.load(path)


def test_sweep_grid_of_world_sizes():
    spec = SweepSpec.from_dict({"base": {"env": "indoor", "method": "frontier"},
                                "grid": {"world_size_m": [[15, 10], [60, 40]], "seed": [1, 2]}})
    trials = spec.expand()
    assert len(trials) == 4
    sizes = {(tuple(t.config["world_size_m"]), t.config["duration_s"]) for t in trials}
    assert sizes == {((15.0, 10.0), 450.0), ((60.0, 40.0), 3650.0)}
    single = SweepSpec.from_dict({"base": {"env": "indoor", "method": "frontier", "world_size_m": [15, 10]},
                                  "grid": {"seed": [1, 2]}}).expand()
    assert [t.config["world_size_m"] for t in single] == [[15.0, 10.0]] * 2


def test_cli_run_indoor(tmp_path):
    out = tmp_path / "r"
    p = run_cli("run", "--env", "indoor", "--world-size", "15x10", "--robots", "3", "--method", "frontier",
                "--duration", "30", "--out", str(out), "--quiet", "--no-picture")
    assert p.returncode == 0, p.stderr
    summary = json.loads(p.stdout.splitlines()[-1])
    assert summary["env"] == "indoor" and summary["coverage_final"] > 0.02
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["duration_s"] == 30.0 and metrics["world_source"] == "generated:indoor:1:15x10"
    text = (out / "config.toml").read_text()
    assert "world_size_m = [15.0, 10.0]" in text and "speed_mps = 0.22" in text
    # The written config runs the same world again.
    assert EpisodeConfig.load(out / "config.toml").world_size_m == (15.0, 10.0)


def test_cli_world_size_errors_and_default_duration():
    p = run_cli("run", "--env", "forest", "--world-size", "30x20", "--print-config")
    assert p.returncode == 2 and "only indoor worlds take a size" in p.stderr and len(p.stderr.strip().splitlines()) == 1
    p = run_cli("run", "--env", "indoor", "--world-size", "30by20", "--print-config")
    assert p.returncode == 2 and "WIDTHxHEIGHT" in p.stderr
    p = run_cli("run", "--env", "indoor", "--method", "frontier", "--print-config")
    assert p.returncode == 0, p.stderr
    assert "duration_s = 950.0" in p.stdout.splitlines()
