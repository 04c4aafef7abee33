"""A resumed sweep reuses a finished trial only if its identity is unchanged (issue 28 item 14).

The identity is the code id (C++ and Python sources), the full effective config
(defaults included) and the content of every map file; each test resumes a
finished sweep after one change and checks exactly the affected trials are redone.
"""
import concurrent.futures as cf
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

import dexplore
from dexplore import _core, code_id as code_id_module
from dexplore.config import WORLD_DEFAULTS
from dexplore.episode import effective_config_text
from dexplore.study import identity
from dexplore.study.runner import run_sweep
from dexplore.study.spec import load_sweep
from dexplore.sweep_dir import CONFIG_FILE, IDENTITY_FILE
from test_planning_resolution import ROOM, dmce_checkout, write_room_png

REPO = Path(__file__).resolve().parents[2]


def write_map(folder: Path, name: str, pillar_at: int = 25) -> Path:
    """A map_server YAML and its 100 x 100 px PNG (10 m at 0.1 m): a walled room with one pillar."""
    a = np.full((100, 100), 255, dtype=np.uint8)
    a[:2, :] = a[-2:, :] = a[:, :2] = a[:, -2:] = 0
    a[pillar_at:pillar_at + 8, pillar_at:pillar_at + 8] = 0
    Image.fromarray(a).save(folder / f"{name}.png")
    (folder / f"{name}.yaml").write_text(f"image: {name}.png\nresolution: 0.1\norigin: [-5.0, -5.0, 0.0]\n")
    return folder / f"{name}.yaml"


def sweep_file(folder: Path) -> Path:
    a, b = write_map(folder, "a"), write_map(folder, "b")
    path = folder / "s.toml"
    path.write_text('[base]\nmethod = "frontier"\nrobots = 1\nduration_s = 4\n'
                    f'[grid]\nenv = ["{a}", "{b}", "open"]\nseed = [1, 2]\n')
    return path


def resume(path: Path, out: Path):
    with cf.ThreadPoolExecutor(1) as ex:  # in this process, so a monkeypatch reaches the coordinator
        return run_sweep(path, out, executor=ex, progress=False)


def stamps(out: Path):
    return {p.name: os.stat(p / "metrics.json").st_mtime_ns for p in (out / "trials").iterdir()
            if not p.name.startswith(".")}


def by_env(outcome, ids):
    envs = {t.id: t.config["env"] for t in outcome.trials}
    return sorted(Path(envs[i]).name for i in ids)


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    """A 6-trial sweep (two map files and a generated world, two seeds), run once; tests resume copies."""
    folder = tmp_path_factory.mktemp("identity")
    path = sweep_file(folder)
    outcome = resume(path, folder / "out")
    assert not outcome.failed and len(outcome.ran) == 6 and not outcome.redone
    return folder


def test_finished_trials_keep_their_identity(finished):
    trial = next(p for p in (finished / "out" / "trials").iterdir())
    doc = json.loads((trial / IDENTITY_FILE).read_text())
    assert doc["code_id"] == code_id_module.code_id()
    assert doc["code"] == {"core": _core.SOURCE_DIGEST, "python": code_id_module.python_digest()}
    text = (trial / CONFIG_FILE).read_text()
    assert doc["config_digest"] == hashlib.sha256(text.encode()).hexdigest()
    assert "[robot]" in text and "speed_mps" in text  # defaults included
    maps = {json.loads((p / IDENTITY_FILE).read_text())["maps"].get("b.png") for p in (finished / "out" / "trials").iterdir()}
    assert hashlib.sha256((finished / "b.png").read_bytes()).hexdigest() in maps


def test_unchanged_resume_redoes_nothing(finished, tmp_path):
    folder = tmp_path / "s"
    shutil.copytree(finished, folder)
    before = stamps(folder / "out")
    outcome = resume(folder / "s.toml", folder / "out")  # same map paths: the copy's sweep file names the originals
    assert outcome.ran == [] and outcome.redone == {} and outcome.redone_text == ""
    assert len(outcome.skipped) == 6 and stamps(folder / "out") == before


def test_a_changed_default_redoes_only_its_trials(finished, tmp_path, monkeypatch):
    folder = tmp_path / "s"
    shutil.copytree(finished, folder)
    before = stamps(folder / "out")
    # A new default for the generated "open" world only; the trials' ids (what the sweep file asks) stay.
    monkeypatch.setitem(WORLD_DEFAULTS, "open", {"robot": {"speed_mps": 1.5}})
    outcome = resume(folder / "s.toml", folder / "out")
    assert by_env(outcome, outcome.redone) == ["open", "open"]
    assert all(r == ["config changed"] for r in outcome.redone.values())
    assert sorted(outcome.ran) == sorted(outcome.redone)
    assert outcome.redone_text == "sweep: 2 of 6 trials redone: config changed (2: robot.speed_mps)"
    after = stamps(folder / "out")
    assert {k for k in before if after[k] != before[k]} == set(outcome.redone)  # the others untouched
    for tid in outcome.redone:
        assert "speed_mps = 1.5" in (folder / "out" / "trials" / tid / CONFIG_FILE).read_text()
    again = resume(folder / "s.toml", folder / "out")
    assert again.ran == [] and again.redone == {}


def test_a_changed_map_file_redoes_only_its_trials(finished, tmp_path):
    folder = tmp_path / "s"
    shutil.copytree(finished, folder)
    text = (folder / "s.toml").read_text().replace(str(finished), str(folder))
    (folder / "s.toml").write_text(text)
    first = resume(folder / "s.toml", folder / "out")  # the copy's own map paths: new ids for the map trials
    assert by_env(first, first.ran) == ["a.yaml", "a.yaml", "b.yaml", "b.yaml"] and not first.redone
    before = stamps(folder / "out")
    write_map(folder, "b", pillar_at=60)  # same path, other bytes (the YAML is unchanged)
    p = subprocess.run([sys.executable, "-m", "dexplore.cli", "sweep", str(folder / "s.toml"), "--out",
                        str(folder / "out"), "--workers", "1"], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert "sweep: 2 of 6 trials redone: map changed (2: b.png)" in p.stderr
    after = stamps(folder / "out")
    changed = {k for k in before if after[k] != before[k]}
    envs = {t["id"]: Path(t["config"]["env"]).name
            for t in json.loads((folder / "out" / "sweep.json").read_text())["trials"]}
    assert sorted(envs[k] for k in changed) == ["b.yaml", "b.yaml"]


def test_a_changed_build_redoes_everything(finished, tmp_path, monkeypatch):
    folder = tmp_path / "s"
    shutil.copytree(finished, folder)
    monkeypatch.setattr(identity, "code_id", lambda: "0123456789abcdef")
    outcome = resume(folder / "s.toml", folder / "out")
    assert len(outcome.redone) == 6 and sorted(outcome.ran) == sorted(outcome.redone)
    assert outcome.redone_text == "sweep: 6 of 6 trials redone: code changed (6)"
    tid = outcome.ran[0]
    assert json.loads((folder / "out" / "trials" / tid / IDENTITY_FILE).read_text())["code_id"] == "0123456789abcdef"
    assert not [p for p in (folder / "out" / "trials").iterdir() if p.name.startswith(".")]  # nothing left aside


def test_a_result_without_identity_is_redone(finished, tmp_path):
    folder = tmp_path / "s"
    shutil.copytree(finished, folder)
    victim = sorted(stamps(folder / "out"))[0]
    (folder / "out" / "trials" / victim / IDENTITY_FILE).unlink()  # as results from before identities were kept
    outcome = resume(folder / "s.toml", folder / "out")
    assert outcome.redone == {victim: ["no identity recorded"]} and outcome.ran == [victim]
    assert (folder / "out" / "trials" / victim / IDENTITY_FILE).is_file()


# -- the parts of an identity ---------------------------------------------------------------------------
def test_map_files_are_every_file_the_world_reads(tmp_path):
    yaml_map = write_map(tmp_path, "m")
    assert [n for n, _ in identity.map_files(str(yaml_map))] == [str(yaml_map), "m.png"]
    png = tmp_path / "m.png"
    assert identity.map_files(str(png)) == [(str(png), png)]
    assert identity.map_files("forest") == []
    scenario = dmce_checkout(tmp_path, ROOM)
    files = identity.map_files(str(scenario))
    sim = scenario.parent.parent / "sim.yaml"
    assert [p.resolve() for _, p in files] == [scenario.resolve(), sim.resolve(),
                                                (scenario.parents[2] / "maps" / "room.png").resolve()]
    digests = identity.map_digests(str(scenario))
    sim.write_text(sim.read_text() + "# a comment\n")  # ../sim.yaml is merged in: its bytes count
    assert identity.map_digests(str(scenario)) != digests


def test_cheap_effective_config_equals_the_built_episodes(tmp_path):
    """IdentityCache.config_text lowers without building; it must give effective_config_text's text."""
    png = write_room_png(tmp_path / "room.png", 100, black_free=False)
    configs = [t.episode_config() for t in load_sweep(REPO / "configs" / "smoke.toml").expand()[:4]]
    configs.append(dexplore.EpisodeConfig(env=str(dmce_checkout(tmp_path, ROOM)), robots=2, method="dmce",
                                          duration_s=10))
    configs.append(dexplore.EpisodeConfig(env=str(png), resolution_m=0.1, robots=9, method="frontier",
                                          duration_s=5))
    configs.append(dexplore.EpisodeConfig(env="urban", robots=12, method="dmce+ppi", seed=4, duration_s=7,
                                          relay_policy="flood-latest"))
    configs[-1].set("episode.start_area_m", 9.0)
    cache = identity.IdentityCache()
    for cfg in configs:
        assert cache.config_text(cfg) == effective_config_text(cfg), cfg.env


def test_code_id_hashes_sources():
    assert re.fullmatch(r"[0-9a-f]{64}", _core.SOURCE_DIGEST)
    assert re.fullmatch(r"[0-9a-f]{16}", code_id_module.code_id())
    assert code_id_module.python_digest.__wrapped__() == code_id_module.python_digest()  # deterministic


def source_digest(root: Path) -> str:
    """cmake/DexploreSourceDigest.cmake's digest, in Python, over the files cpp/bindings/CMakeLists.txt globs."""
    files = [p for pattern in ("cpp/**/*.h", "cpp/**/*.cc", "cpp/**/CMakeLists.txt", "lcm_types/*.lcm",
                               "lcm_types/CMakeLists.txt", "cmake/*.cmake") for p in root.glob(pattern)]
    rels = sorted({p.relative_to(root).as_posix() for p in files} | {"CMakeLists.txt"})
    text = "".join(f"{r}  {hashlib.sha256((root / r).read_bytes()).hexdigest()}\n" for r in rels)
    return hashlib.sha256(text.encode()).hexdigest()


def test_source_digest_is_of_this_checkouts_sources():
    if not (REPO / "cpp").is_dir():
        pytest.skip("no C++ sources next to the tests")
    assert _core.SOURCE_DIGEST == source_digest(REPO), \
        "dexplore._core was built from other C++ sources than this checkout's; rebuild (pip install .)"
