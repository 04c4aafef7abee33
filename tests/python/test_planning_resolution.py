"""Planning resolution apart from the ground truth, DMCE scenario import, --start parsing, new metrics."""
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import dexplore
from dexplore.dmce_scenario import is_dmce_scenario, load_dmce_scenario
from dexplore.errors import DexploreError
from dexplore.maps import MapError


def write_room_png(path: Path, size_px: int, black_free: bool) -> Path:
    """A square room with a border wall and one pillar; `black_free` picks DMCE's convention."""
    free, wall = (0, 255) if black_free else (255, 0)
    a = np.full((size_px, size_px), free, dtype=np.uint8)
    a[:2, :] = a[-2:, :] = a[:, :2] = a[:, -2:] = wall
    a[size_px // 4:size_px // 4 + size_px // 10, size_px // 4:size_px // 4 + size_px // 10] = wall
    Image.fromarray(a).save(path)
    return path


def test_a_fine_map_plans_at_half_a_metre(tmp_path):
    png = write_room_png(tmp_path / "room.png", 200, black_free=False)  # 20 m at 0.1 m
    cfg = dexplore.EpisodeConfig(env=str(png), resolution_m=0.1, robots=2, method="dmce", duration_s=20)
    episode, world = dexplore.build_episode(cfg)
    assert world.truth.resolution == pytest.approx(0.1)
    assert episode.belief_geometry.resolution == pytest.approx(0.5)
    assert episode.belief(0).cells().shape == (40, 40)
    result = dexplore.run_episode(cfg, world=world)
    assert result.belief_resolution_m == pytest.approx(0.5)
    assert result.team_map.shape == (40, 40)
    assert result.explorable.shape == (200, 200)  # coverage stays on the 0.1 m truth
    assert 0.0 < result.metrics["coverage_final"] <= 1.0
    assert 0.0 < result.metrics["knowledge_mean"] <= 1.0


def test_planning_resolution_is_a_parameter(tmp_path):
    png = write_room_png(tmp_path / "room.png", 100, black_free=False)
    cfg = dexplore.EpisodeConfig(env=str(png), resolution_m=0.1, robots=1, method="frontier", duration_s=5)
    cfg.set("episode.planning_resolution_m", 0.25)
    episode, _ = dexplore.build_episode(cfg)
    assert episode.belief_geometry.resolution == pytest.approx(0.25)
    cfg.set("episode.planning_resolution_m", 0.05)  # finer than the map
    with pytest.raises(DexploreError, match="planning_resolution_m"):
        dexplore.build_episode(cfg)


def dmce_checkout(tmp_path: Path, scenario: str) -> Path:
    """A minimal DMCE checkout layout: dmce_sim/{package.xml, config/sim.yaml, config/scenarios/, maps/}."""
    pkg = tmp_path / "dmce" / "dmce_sim"
    (pkg / "config" / "scenarios").mkdir(parents=True)
    (pkg / "maps").mkdir()
    (pkg / "package.xml").write_text("<package><name>dmce_sim</name></package>\n")
    write_room_png(pkg / "maps" / "room.png", 250, black_free=True)  # 40 m at 0.16 m
    (pkg / "config" / "sim.yaml").write_text(
        "robot:\n  diameter: 1\n  speed: 2\n  sensorRange: 10\n  lidarRayCount: 360\n"
        "  restrictComms: $(arg restrictComms)\n"
        "  startingArea: {width: 5, height: 5, position_x: 0, position_y: 0}\n"
        "  map: {length_x: 80, length_y: 80, resolution: 0.5}\n"
        "mcts:\n  rolloutDepth: $(arg rolloutDepth)\n  minPlanValue: 0.001\n"
        "  randomDisplacement: {maxTurnAngle: 90, spreadAngle: 15, length: 6}\n"
    )
    path = pkg / "config" / "scenarios" / "room.yaml"
    path.write_text(scenario)
    return path


ROOM = ("globalMap:\n  scenarioName: room\n  resolution: 0.16\n"
        "  groundTruthImage: $(find dmce_sim)/maps/room.png\n"
        "robot:\n  speed: 1\n  diameter: 0.5\n  startingArea: {position_x: -5, position_y: 2.5}\n"
        "  map: {resolution: 0.25}\nmcts:\n  randomDisplacement: {length: 3}\n")


def test_dmce_scenario_reads_dmce_settings_over_sim_yaml(tmp_path):
    path = dmce_checkout(tmp_path, ROOM)
    assert is_dmce_scenario(path)
    s = load_dmce_scenario(path)
    assert s.name == "room"
    grid = s.grid
    assert grid.resolution == pytest.approx(0.16)
    assert (grid.width, grid.height) == (250, 250)
    assert np.allclose(grid.geometry.origin, [-20.0, -20.0])  # centred on (0, 0)
    cells = grid.cells()
    assert cells[125, 125] == 1 and cells[0, 0] == 2  # black is free, the white border is occupied
    assert s.start == (-5.0, 2.5)
    assert s.defaults["robot"] == {"speed_mps": 1.0, "diameter_m": 0.5}
    assert s.defaults["lidar"] == {"range_m": 10.0, "beams": 360}  # from sim.yaml
    assert s.defaults["episode"] == {"planning_resolution_m": 0.25, "start_area_m": 5.0}
    assert s.defaults["mcts"]["action_length_m"] == 3.0
    assert s.defaults["mcts"]["max_turn_deg"] == 90.0
    assert "rollout_depth" not in s.defaults["mcts"]  # a launch substitution stays at dexplore's default


def test_run_on_a_dmce_scenario_uses_its_settings(tmp_path):
    path = dmce_checkout(tmp_path, ROOM)
    cfg = dexplore.EpisodeConfig(env=str(path), robots=2, method="dmce", duration_s=10)
    episode, world = dexplore.build_episode(cfg)
    params = episode.params
    assert params.robot.speed_mps == 1.0 and params.robot.diameter_m == 0.5
    assert episode.belief_geometry.resolution == pytest.approx(0.25)
    assert world.default_start == (-5.0, 2.5)
    assert all(abs(episode.start(i)[0] + 5.0) <= 2.5 and abs(episode.start(i)[1] - 2.5) <= 2.5 for i in range(2))
    cfg.set("robot.speed_mps", 0.7)  # the user's values still win
    episode, _ = dexplore.build_episode(cfg)
    assert episode.params.robot.speed_mps == pytest.approx(0.7)


@pytest.mark.parametrize("text, needle", [
    ("globalMap:\n  resolution: 0.16\n  groundTruthImage: $(find dmce_sim)/maps/missing.png\n", "not found"),
    ("globalMap:\n  resolution: -1\n  groundTruthImage: $(find dmce_sim)/maps/room.png\n", "resolution"),
    ("globalMap:\n  resolution: 0.16\n  groundTruthImage: $(find dmce_sim)/maps/room.png\nrobot:\n  speed: fast\n",
     "robot.speed"),
])
def test_bad_dmce_scenarios_name_the_problem(tmp_path, text, needle):
    path = dmce_checkout(tmp_path, text)
    with pytest.raises(MapError, match=needle):
        load_dmce_scenario(path)


def test_find_dmce_sim_outside_a_checkout_is_a_clear_error(tmp_path):
    path = tmp_path / "lonely.yaml"
    path.write_text("globalMap:\n  resolution: 0.1\n  groundTruthImage: $(find dmce_sim)/maps/x.png\n")
    with pytest.raises(DexploreError, match="dmce_sim package"):
        dexplore.make_world(str(path))


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "dexplore.cli", *args], capture_output=True, text=True, timeout=300)


def test_start_accepts_a_negative_x(tmp_path):
    p = run_cli("run", "--env", "open", "--robots", "1", "--method", "frontier", "--duration", "3",
                "--start", "-5,2.5", "--out", str(tmp_path), "--quiet", "--no-picture")
    # -5 lies outside the open world (0..100 m): the error is about the start, not about argparse.
    assert p.returncode == 2
    assert "start -5,2.5 lies outside the map" in p.stderr
    p = run_cli("run", "--env", "open", "--robots", "1", "--method", "frontier", "--duration", "3",
                "--start", "50,50", "--out", str(tmp_path), "--quiet", "--no-picture")
    assert p.returncode == 0, p.stderr
    # The open world's border is a wall: a start there is refused, not quietly moved.
    p = run_cli("run", "--env", "open", "--robots", "1", "--method", "frontier", "--duration", "3",
                "--start", "0.1,50", "--out", str(tmp_path), "--quiet", "--no-picture")
    assert p.returncode == 2 and "start 0.1,50 lies in an obstacle" in p.stderr, p.stderr


def test_overlap_at_t95_and_tail_in_metrics():
    cfg = dexplore.EpisodeConfig(env="forest", robots=3, method="frontier", seed=1, duration_s=450)
    m = dexplore.run_episode(cfg).metrics
    assert m["t95_s"] is not None
    assert 0.0 <= m["overlap_t95"] <= m["overlap"] + 1e-12  # overlap only grows
    assert m["tail_s"] == pytest.approx(m["sim_s"] - m["t95_s"])
    short = dexplore.run_episode(dexplore.EpisodeConfig(env="forest", robots=1, method="frontier", duration_s=5))
    assert short.metrics["t95_s"] is None and short.metrics["overlap_t95"] is None and short.metrics["tail_s"] is None


def test_out_of_range_world_resolution_is_a_one_line_error(tmp_path):
    p = run_cli("run", "--env", "urban", "--resolution", "0.03", "--robots", "1", "--duration", "1",
                "--out", str(tmp_path), "--quiet", "--no-picture")
    assert p.returncode == 2
    assert "Traceback" not in p.stderr and "resolution" in p.stderr and len(p.stderr.strip().splitlines()) == 1


def test_decision_log_explains_every_mcts_decision(tmp_path):
    cfg = dexplore.EpisodeConfig(env="forest", robots=2, method="dmce", seed=2, duration_s=60)
    result = dexplore.run_episode(cfg)
    counters = result.metrics["planner_counters"]
    log = result.decisions
    assert len(log) == counters["decisions"]
    kinds = [d["kind"] for d in log]
    assert kinds.count("frontier") == counters["decisions_frontier"]
    assert kinds.count("displacement") == counters["decisions_displacement"]
    assert sum(1 for d in log if d["reason"] == "low_gain") == counters["fallback_low_gain"]
    for d in log:
        if d["kind"] in ("frontier", "displacement"):
            assert d["gain_m2"] >= 10.0  # mcts.min_gain_m2
    result.save(tmp_path)
    lines = (tmp_path / "decisions.csv").read_text().splitlines()
    assert lines[0].startswith("robot,time_s,kind,reason,gain_m2") and len(lines) == len(log) + 1
    frontier = dexplore.run_episode(dexplore.EpisodeConfig(env="forest", robots=1, method="frontier", duration_s=5))
    assert frontier.decisions == []


def test_signed_values_are_joined_only_where_they_belong():
    from dexplore.cli import join_signed_values

    assert join_signed_values(["run", "--start", "-5,2.5"]) == ["run", "--start=-5,2.5"]
    assert join_signed_values(["run", "--start", "-.5,2"]) == ["run", "--start=-.5,2"]
    assert join_signed_values(["run", "--start", "--quiet"]) == ["run", "--start", "--quiet"]
    assert join_signed_values(["run", "--", "--start", "-5,2"]) == ["run", "--", "--start", "-5,2"]


def test_belief_cells_beyond_the_map_are_walls(tmp_path):
    a = np.full((100, 207), 255, dtype=np.uint8)  # 20.7 x 10 m at 0.1 m, no border walls
    Image.fromarray(a).save(tmp_path / "open.png")
    cfg = dexplore.EpisodeConfig(env=str(tmp_path / "open.png"), resolution_m=0.1, robots=1, method="frontier",
                                 duration_s=1)
    episode, _ = dexplore.build_episode(cfg)
    cells = episode.belief(0).cells()
    assert cells.shape == (20, 42)  # 20.7 m rounded up to 21 m of 0.5 m cells
    assert (cells[:, 41] == 2).all()  # that cell's centre (20.75 m) lies beyond the map
    assert (cells[:, 40] != 2).any()
