"""Robot profiles (--profile) and the realistic simulated robot (docs/design.md, "The simulated robot")."""
import numpy as np
import pytest

from dexplore import _core
from dexplore.config import EpisodeConfig, load_profile, profile_names
from dexplore.episode import run_episode
from dexplore.errors import DexploreError


def test_shipped_profiles_set_robot_base_and_lidar():
    assert {"turtlebot3", "turtlebot3-imperfect"} <= set(profile_names())
    episode, _ = EpisodeConfig(env="forest", profile="turtlebot3").lower("forest")
    assert episode.robot.speed_mps == pytest.approx(0.22)
    assert episode.robot.diameter_m == pytest.approx(0.21)
    assert episode.base.max_angular_speed_rps == pytest.approx(2.84)
    assert episode.robot.lidar.range_m == pytest.approx(1.5)
    assert episode.robot.lidar.rate_hz == pytest.approx(5.0)
    assert episode.localization.odom_distance_noise == 0.0  # imperfections are study factors


def test_config_values_override_the_profile():
    cfg = EpisodeConfig(env="forest", profile="turtlebot3")
    cfg.set("lidar.range_m", 3.5)
    episode, _ = cfg.lower("forest")
    assert episode.robot.lidar.range_m == pytest.approx(3.5)
    assert episode.robot.speed_mps == pytest.approx(0.22)


def test_no_profile_is_the_ideal_robot():
    episode, _ = EpisodeConfig(env="forest").lower("forest")
    assert episode.base.max_angular_speed_rps == 0.0
    assert episode.robot.lidar.rate_hz == 0.0
    assert load_profile("none") == {}


def test_bad_profiles_are_one_line_errors(tmp_path):
    with pytest.raises(DexploreError, match="unknown profile 'turtlebot9'.*turtlebot3"):
        EpisodeConfig(profile="turtlebot9").validate()
    bad = tmp_path / "bad.toml"
    bad.write_text("[wheels]\nspeed = 1\n")
    with pytest.raises(DexploreError, match="'wheels' is not one"):
        EpisodeConfig(profile=str(bad)).validate()
    typo = tmp_path / "typo.toml"
    typo.write_text("[base]\nmax_angular_speed = 1\n")
    with pytest.raises(DexploreError, match="max_angular_speed"):
        EpisodeConfig(profile=str(typo)).validate()


def test_out_of_range_imperfections_name_the_field():
    cfg = EpisodeConfig(env="forest")
    cfg.set("lidar.dropout", 1.5)
    with pytest.raises(DexploreError, match="lidar.dropout"):
        cfg.validate()
    cfg = EpisodeConfig(env="forest")
    cfg.set("lidar.motion_distortion", True)
    with pytest.raises(DexploreError, match="rate_hz"):
        cfg.validate()


def _imperfect(seed=3):
    cfg = EpisodeConfig(env="forest", robots=3, seed=seed, duration_s=60.0, resolution_m=0.1,
                        method="frontier", profile="turtlebot3-imperfect")
    return cfg


def test_the_imperfect_robot_is_deterministic_and_maps_worse():
    a = run_episode(_imperfect()).metrics
    b = run_episode(_imperfect()).metrics
    drop = ("wall_s", "python_share")
    assert {k: v for k, v in a.items() if k not in drop} == {k: v for k, v in b.items() if k not in drop}
    ideal_cfg = _imperfect()
    ideal_cfg.profile = "turtlebot3"
    ideal = run_episode(ideal_cfg).metrics
    assert ideal["map_error"] < a["map_error"]
    assert a["coverage_final"] > 0.0


def test_the_agent_maps_and_plans_on_its_estimate():
    cfg = _imperfect()
    cfg.set("localization.correction_period_s", 0.0)
    result = run_episode(cfg)
    errors = [float(np.abs(est - true).max()) for est, true in zip(result.estimated_trajectories, result.trajectories)]
    assert max(errors) > 0.01
    assert result.estimated_trajectories[0].shape == result.trajectories[0].shape
    ideal = run_episode(EpisodeConfig(env="forest", robots=2, duration_s=10.0, method="frontier"))
    assert all(len(t) == 0 for t in ideal.estimated_trajectories)


def test_the_indoor_world_has_turtlebot3s_unless_the_config_says_none():
    episode, _ = EpisodeConfig(env="indoor").lower("indoor")
    assert episode.base.max_angular_speed_rps == pytest.approx(2.84)
    assert episode.robot.lidar.rate_hz == pytest.approx(5.0)
    episode, _ = EpisodeConfig(env="indoor", profile="none").lower("indoor")
    assert episode.base.max_angular_speed_rps == 0.0
    assert episode.robot.diameter_m == pytest.approx(0.21)  # the world's own robot stays


def test_sweeps_cross_the_realistic_robot_groups(tmp_path):
    from dexplore.study.spec import load_sweep

    path = tmp_path / "s.toml"
    path.write_text('[base]\nenv = "indoor"\nprofile = "turtlebot3"\n[grid]\nseed = [1]\n'
                    '"localization.odom_distance_noise" = [0.0, 0.03]\n"base.lookahead_m" = [0.0, 0.5]\n'
                    '"radio.model" = ["disk", "wifi"]\n')
    trials = load_sweep(path).expand()
    assert len(trials) == 8 and len({t.id for t in trials}) == 8
    drifting = [t for t in trials if t.fields.get("localization.odom_distance_noise") == 0.03]
    assert len(drifting) == 4
