"""The dexplore CLI: every command's smoke test and one-line errors without tracebacks."""
import json
import subprocess
import sys

import pytest


def run_cli(*args, timeout=600):
    return subprocess.run([sys.executable, "-m", "dexplore.cli", *args], capture_output=True, text=True,
                          timeout=timeout)


def test_run_writes_outputs(tmp_path):
    out = tmp_path / "r"
    p = run_cli("run", "--env", "open", "--robots", "2", "--method", "frontier", "--seed", "3", "--duration", "30",
                "--out", str(out), "--quiet")
    assert p.returncode == 0, p.stderr
    summary = json.loads(p.stdout)
    assert summary["robots"] == 2
    assert set(p.name for p in out.iterdir()) >= {"metrics.json", "timeseries.csv", "episode.png"}


def test_run_with_config_and_overrides(tmp_path):
    cfg = tmp_path / "c.toml"
    cfg.write_text('env = "forest"\nrobots = 2\nmethod = "frontier"\nduration_s = 15\n[robot]\nspeed_mps = 0.5\n')
    p = run_cli("run", "--config", str(cfg), "--set", "radio.range_m=10", "--out", str(tmp_path / "o"), "--quiet",
                "--no-picture")
    assert p.returncode == 0, p.stderr
    metrics = json.loads((tmp_path / "o" / "metrics.json").read_text())
    assert metrics["config"]["robot"]["speed_mps"] == 0.5
    assert metrics["config"]["radio"]["range_m"] == 10
    assert metrics["sim_s"] == pytest.approx(15.0)


@pytest.mark.parametrize(
    "args, needle",
    [
        (["--method", "teleport"], "unknown method 'teleport'"),
        (["--env", "mars"], "unknown world 'mars'"),
        (["--env", "/no/such/map.yaml"], "map file not found"),
        (["--duration", "0"], "duration"),
        (["--robots", "129"], "at most 128"),
        (["--robots", "40", "--set", "episode.start_area_m=2"], "holds only"),
        (["--set", "mcts"], "expected GROUP.KEY=VALUE"),
        (["--set", "robot.wheels=3"], "unknown parameter 'robot.wheels'"),
        (["--start", "1;2"], "start must be X,Y"),
        (["--config", "/no/such.toml"], "config file not found"),
    ],
)
def test_bad_input_is_one_line_error(tmp_path, args, needle):
    p = run_cli("run", "--out", str(tmp_path / "x"), "--duration", "5", *args)
    assert p.returncode == 2, p.stderr
    assert "Traceback" not in p.stderr
    lines = [line for line in p.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and needle in lines[0], p.stderr


def test_bench_prints_scan_figures():
    p = run_cli("bench", "--only", "scan", "--seconds", "0.2")
    assert p.returncode == 0, p.stderr
    figures = json.loads(p.stdout)
    assert figures["scan_per_s"] > 0 and figures["octomap_scan_per_s"] > 0


def test_bench_rejects_an_unknown_name_and_lists_every_one():
    from dexplore.bench import BENCHMARKS

    p = run_cli("bench", "--only", "scna", "--seconds", "0.2")
    assert p.returncode != 0 and p.stdout == ""
    lines = [line for line in p.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and "unknown benchmark scna" in lines[0], p.stderr
    assert all(name in lines[0] for name in BENCHMARKS)
    help_text = " ".join(run_cli("bench", "--help").stdout.split())
    assert all(name in help_text for name in BENCHMARKS)


def test_layout_writer_has_a_real_command_line(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    p = subprocess.run([sys.executable, "-m", "dexplore.viz.layout", "--help"], capture_output=True, text=True,
                       timeout=120)
    assert p.returncode == 0 and "OUT.json" in p.stdout
    assert list(tmp_path.iterdir()) == []  # --help writes no file named "--help"


def test_help_lists_commands():
    p = run_cli("--help")
    assert p.returncode == 0 and "run" in p.stdout and "bench" in p.stdout


def test_ppi_snapshot_picture(tmp_path):
    p = run_cli("run", "--env", "forest", "--robots", "3", "--method", "dmce+ppi+mh", "--seed", "1", "--duration", "20",
                "--ppi-snapshot", "10:1", "--out", str(tmp_path), "--quiet", "--no-picture")
    assert p.returncode == 0, p.stderr
    assert (tmp_path / "ppi_t10_r1.png").read_bytes()[:4] == b"\x89PNG"


def test_ppi_snapshot_needs_a_ppi_method(tmp_path):
    p = run_cli("run", "--method", "dmce", "--ppi-snapshot", "10", "--duration", "20", "--out", str(tmp_path))
    assert p.returncode == 2 and "has no PPI field" in p.stderr and "Traceback" not in p.stderr


def test_corrupt_map_file_is_one_line_error(tmp_path):
    bad = tmp_path / "broken.png"
    bad.write_bytes(b"\x89PNG\r\n\x1a\n" + bytes(range(200)))
    p = run_cli("run", "--env", str(bad), "--resolution", "0.1", "--duration", "5", "--out", str(tmp_path / "o"))
    assert p.returncode == 2 and "Traceback" not in p.stderr
    assert str(bad) in p.stderr or "broken.png" in p.stderr


def test_bare_image_without_resolution_names_the_flag_and_the_config_key(tmp_path):
    from PIL import Image

    Image.new("L", (8, 8), 255).save(tmp_path / "bare.png")
    p = run_cli("run", "--env", str(tmp_path / "bare.png"), "--duration", "5", "--out", str(tmp_path / "o"))
    assert p.returncode == 2 and "Traceback" not in p.stderr
    assert "needs a resolution; pass --resolution" in p.stderr and "resolution_m" in p.stderr, p.stderr


def test_octomap_export_round_trips_through_run(tmp_path, capfd):
    p = run_cli("run", "--env", "open", "--robots", "1", "--method", "frontier", "--duration", "5", "--octomap",
                "--no-picture", "--quiet", "--out", str(tmp_path))
    assert p.returncode == 0, p.stderr
    # The exported team map loads back as a world (unknown -> occupied) whose free cells were seen.
    import dexplore

    capfd.readouterr()
    world = dexplore.make_world(str(tmp_path / "team_map.bt"))
    assert (world.truth.cells() == 1).sum() > 100
    assert capfd.readouterr() == ("", "")  # OctoMap's own debug prints are kept quiet


def test_the_octomap_height_band_comes_from_the_cli_and_the_config(tmp_path, capfd):
    """--height-band (height_band_m in a config) chooses the slice of a .bt map; a band with no
    voxel, a malformed band and a band for a map that is not an OctoMap are one-line errors."""
    import dexplore
    from dexplore import _core

    bt = tmp_path / "forest.bt"
    _core.export_octomap(dexplore.make_world("forest").truth, str(bt), 0.0, 0.5)  # voxels from 0 to 0.5 m
    assert capfd.readouterr() == ("", "")  # OctoMap's progress prints are kept quiet on writing too
    base = ["run", "--env", str(bt), "--robots", "1", "--duration", "5", "--no-picture", "--quiet"]
    p = run_cli(*base, "--height-band", "0.1,0.4", "--out", str(tmp_path / "ok"))
    assert p.returncode == 0, p.stderr
    assert "height_band_m = [0.1, 0.4]" in (tmp_path / "ok" / "config.toml").read_text()
    p = run_cli(*base, "--height-band", "0.6,1.0", "--out", str(tmp_path / "above"))
    assert p.returncode != 0 and "no voxel in the z band [0.6" in p.stderr and "Traceback" not in p.stderr
    p = run_cli("run", "--config", str(tmp_path / "ok" / "config.toml"), "--set", "height_band_m=[0.6, 1.0]",
                "--print-config")
    assert p.returncode != 0 and "no voxel in the z band [0.6" in p.stderr
    for bad in ("0.4,0.1", "0.1", "a,b"):
        p = run_cli(*base, "--height-band", bad, "--print-config")
        assert p.returncode != 0 and "height_band_m must be Z_MIN,Z_MAX" in p.stderr, (bad, p.stderr)
    p = run_cli("run", "--env", "forest", "--height-band", "0.1,0.4", "--print-config")
    assert p.returncode != 0 and "slices an OctoMap map" in p.stderr


def test_a_runs_config_toml_replays_the_same_episode(tmp_path):
    """Every run writes its effective config (every parameter, world defaults applied) to DIR/config.toml;
    `--config` on that file replays the episode, and `--print-config` prints the same text."""
    first, second = tmp_path / "a", tmp_path / "b"
    args = ["--env", "urban", "--robots", "2", "--method", "dmce+ppi", "--duration", "20", "--seed", "3",
            "--set", "mcts.gamma=0.8", "--no-picture", "--quiet"]
    p = run_cli("run", *args, "--out", str(first))
    assert p.returncode == 0, p.stderr
    text = (first / "config.toml").read_text()
    assert "[mcts]\n" in text and "gamma = 0.8\n" in text and "diameter_m = 0.5\n" in text
    printed = run_cli("run", *args, "--print-config")
    assert printed.returncode == 0 and printed.stdout == text
    p = run_cli("run", "--config", str(first / "config.toml"), "--no-picture", "--quiet", "--out", str(second))
    assert p.returncode == 0, p.stderr
    a, b = (json.loads((d / "metrics.json").read_text()) for d in (first, second))
    for m in (a, b):
        for key in ("wall_s", "python_share", "config"):
            m.pop(key)
    assert a == b
