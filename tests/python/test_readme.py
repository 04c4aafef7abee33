"""The README's code cannot drift: every Python snippet runs, and every command line of its shell
blocks either runs (shortened: durations, robots) or is listed here as exempt, with the reason.

A new snippet runs as it is once shortened; a new command line fails test_every_command_is_known
until it is added to COMMANDS below.
"""
import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
README = (REPO / "README.md").read_text(encoding="utf-8")

#: Shortening of the snippets: the same code on a smaller, faster episode.
SHORTER = ((r"duration_s=450(\.0)?", "duration_s=20.0"), (r"robots=5\b", "robots=2"))

#: Extra arguments that shorten a `dexplore run`.
SHORT_RUN = ["--duration", "15", "--robots", "2", "--quiet", "--no-picture"]

#: README command line -> what the test does with it: None (exempt, with the reason as the value's
#: second element) or the argv to run (in a scratch directory, in README order).
COMMANDS = {
    "scripts/run-default.sh": ("exempt", "sets up a venv and runs the default episode: CI's README check"),
    "scripts/test-all.sh": ("exempt", "is this test suite (.ci/run)"),
    "scripts/setup.sh viz": ("exempt", "installs packages; scripts/test-all.sh runs the setup"),
    ".venv/bin/dexplore run --record runs/latest/episode.mcap --record-ppi 0":
        ("run", ["run", "--record", "runs/latest/episode.mcap", "--record-ppi", "0", *SHORT_RUN]),
    ".venv/bin/dexplore run --live --pace 5": ("exempt", "serves a WebSocket until a viewer is done; test_viz "
                                               "connects a real client to --live"),
    ".venv/bin/dexplore run --animate runs/latest/episode.mp4":
        ("run", ["run", "--animate", "runs/latest/episode.mp4", *SHORT_RUN]),
    ".venv/bin/dexplore log --mcap runs/swarm/swarm.mcap runs/swarm/swarm.lcmlog":
        ("exempt", "needs a swarm's LCM log; test_swarm converts one"),
    ".venv/bin/dexplore log runs/latest/episode.mcap": ("run", ["log", "runs/latest/episode.mcap"]),
    ".venv/bin/dexplore sweep configs/main.toml --out runs/main":
        ("run", ["sweep", str(REPO / "configs" / "main.toml"), "--out", "runs/main", "--dry-run"]),
    ".venv/bin/dexplore sweep configs/main.toml --out runs/main --scheduler tcp://HOST:8786":
        ("exempt", "needs a Dask cluster; test_sweep runs one on loopback"),
    ".venv/bin/dexplore report runs/main": ("exempt", "needs a finished study; test_report reports a small sweep"),
    "cmake -S . -B build/cpp -DDEXPLORE_BUILD_TESTS=ON -DCMAKE_PREFIX_PATH=$(.venv/bin/python -c 'import site; "
    "print(site.getsitepackages()[0])')": ("exempt", "scripts/test-all.sh runs this build"),
    "cmake --build build/cpp -j && ctest --test-dir build/cpp": ("exempt", "scripts/test-all.sh runs ctest"),
    "sudo .venv/bin/dexplore swarm --robots 3 --env forest --method dmce+ppi+mh --duration 120 --private-net "
    "--loss 0.2 --out runs/swarm": ("exempt", "real LCM in a private network namespace: test_swarm runs it"),
    "sudo .venv/bin/dexplore swarm --lockstep --robots 3 --env forest --method dmce+ppi+mh --duration 120 "
    "--private-net --out runs/lockstep": ("exempt", "test_lockstep runs it and compares it with dexplore run"),
    ".venv/bin/dexplore log runs/swarm/swarm.lcmlog": ("exempt", "needs a swarm's LCM log; test_swarm reads one"),
    "lcm-logplayer runs/swarm/swarm.lcmlog": ("exempt", "test_swarm replays a swarm log with lcm-logplayer"),
    "python scripts/replay_example.py": ("exempt", "draws docs/images/replay_example.png; test_replay writes and "
                                         "replays its own logs and bags"),
    ".venv/bin/dexplore replay intel.log --max-range 50 --out runs/intel":
        ("exempt", "needs a dataset's log; test_replay replays CARMEN logs written from a simulated robot"),
    "sudo .venv/bin/dexplore replay my_bag --daemon --private-net --rate 5 --out runs/bag":
        ("exempt", "needs a bag and real LCM; test_replay plays a bag into dexplored in a private namespace"),
    "python -m dexplore.ros2_bridge.node --robot-id 1 --namespace tb3_1 --lidar lds-02 "
    "--map-grid 200,200,0.1,-10,-10 [--no-tf --odom-origin -1.5,2,0] [--ros-args -r /tf:=tf ...]":
        ("exempt", "a TurtleBot3 with Nav2; test_ros2_e2e runs the bridge against a simulated Nav2"),
}


def snippets(lang: str):
    return [body for tag, body in re.findall(r"```(\w*)\n(.*?)```", README, re.S) if tag == lang]


def command_lines():
    """Every command of the README's bash blocks, continuation lines joined, comments dropped."""
    out = []
    for body in snippets("bash"):
        for line in re.sub(r"\s*\\\n\s*", " ", body).splitlines():
            line = re.sub(r"\s+#.*$", "", line.strip())
            if line and not line.startswith("#"):
                out.append(re.sub(r"\s+", " ", line))
    return out


PYTHON = snippets("python")


@pytest.mark.parametrize("index", range(len(PYTHON)))
def test_every_python_snippet_runs(index, tmp_path, monkeypatch):
    code = PYTHON[index]
    for pattern, repl in SHORTER:
        code = re.sub(pattern, repl, code)
    monkeypatch.chdir(tmp_path)  # snippets write to relative paths (runs/demo)
    exec(compile(code, f"README.md python snippet {index}", "exec"), {"__name__": "__readme__"})


def test_every_command_is_known():
    lines = command_lines()
    unknown = [line for line in lines if line not in COMMANDS]
    stale = [line for line in COMMANDS if line not in lines]
    assert not unknown, "README commands the test does not know (add them to COMMANDS):\n" + "\n".join(unknown)
    assert not stale, "COMMANDS that the README no longer has:\n" + "\n".join(stale)
    for what, detail in COMMANDS.values():
        assert what in ("run", "exempt") and detail, (what, detail)


def test_the_runnable_commands_run_in_readme_order(tmp_path):
    env = dict(os.environ, MPLBACKEND="Agg")
    for line in command_lines():
        what, argv = COMMANDS[line]
        if what != "run":
            continue
        p = subprocess.run([sys.executable, "-m", "dexplore.cli", *argv], cwd=tmp_path, capture_output=True,
                           text=True, timeout=600, env=env)
        assert p.returncode == 0, f"{line}\n-> {shlex.join(argv)}\n{p.stderr[-2000:]}"


def test_the_config_example_is_a_valid_config(tmp_path):
    """The README's annotated TOML config loads, with every key it shows known to the parameter table."""
    from dexplore.config import EpisodeConfig

    (example,) = snippets("toml")
    path = tmp_path / "example.toml"
    path.write_text(example)
    cfg = EpisodeConfig.load(path)
    cfg.lower(world_kind=cfg.env)
