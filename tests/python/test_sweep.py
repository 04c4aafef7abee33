"""Sweeps: config validation, trial ids, resumable runs (kill and resume), Dask == process pool."""
import concurrent.futures as cf
import csv
import io
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import dexplore
from dexplore.config import known_groups
from dexplore.study.runner import run_sweep
from dexplore.study.spec import SweepSpec, load_sweep, trial_id
from dexplore.sweep_dir import SweepLock
from dexplore.sweep_results import comparable_metrics

REPO = Path(__file__).resolve().parents[2]
CONFIGS = REPO / "configs"
SMOKE = CONFIGS / "smoke.toml"

#: Trials each shipped config expands to (ppi_sensitivity: the (1, 1) point is shared by both variants).
EXPECTED_TRIALS = {"smoke": 12, "main": 550, "team_size": 360, "communication": 80, "ppi_sensitivity": 120,
                   "ablation": 160, "seed_claims": 720, "seed_fidelity": 560,
                   "diagnostics": 20, "scale": 720, "gossip": 180, "robustness": 840,
                   "intent_selection": 500, "intent": 1400}


def run_cli(*args, timeout=300):
    return subprocess.run([sys.executable, "-m", "dexplore.cli", *args], capture_output=True, text=True,
                          timeout=timeout)


def finished_ids(out: Path):
    trials = out / "trials"
    return sorted(p.name for p in trials.iterdir() if p.is_dir() and not p.name.startswith(".")) \
        if trials.is_dir() else []


def results_rows(out: Path):
    with open(out / "results.csv", newline="") as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def pool_sweep(tmp_path_factory):
    """The smoke sweep, run once on the local process pool (the reference for the other tests)."""
    out = tmp_path_factory.mktemp("pool") / "smoke"
    outcome = run_sweep(SMOKE, out, workers=2, progress=False)
    assert not outcome.failed, outcome.failed
    return out, outcome


# -- shipped configs --------------------------------------------------------
@pytest.mark.parametrize("path", sorted(CONFIGS.glob("*.toml")), ids=lambda p: p.stem)
def test_shipped_config_expands(path):
    spec = load_sweep(path)
    missing = [m for m in spec.methods if m not in dexplore.method_names()]
    if missing:
        pytest.skip(f"{path.name}: methods not built yet: {', '.join(missing)}")
    unbound = [g for g in spec.param_groups if g not in known_groups()]
    if unbound:
        pytest.skip(f"{path.name}: parameter groups not bound yet: {', '.join(unbound)}")
    trials = spec.expand()
    assert len(trials) == EXPECTED_TRIALS[path.stem]
    assert len({t.id for t in trials}) == len(trials)
    for t in trials:  # every trial is a valid episode config
        t.episode_config()


def test_every_shipped_config_is_tested():
    assert {p.stem for p in CONFIGS.glob("*.toml")} == set(EXPECTED_TRIALS)


def test_main_config_is_the_standard_study():
    spec = load_sweep(CONFIGS / "main.toml")
    assert spec.methods == ["mcts", "frontier", "rrt", "mmpf", "marvel", "dmce", "dmce-global", "dmce-global-plans", "dmce+ppi",
                            "dmce+mh", "dmce+ppi+mh"]
    assert spec.grid["env"] == ["open", "forest", "urban", "tunnel", "indoor"]
    assert spec.grid["seed"] == list(range(1, 11))
    # Each world's own duration: 450 s, and the indoor world's from its size (950 s at 30 x 20 m).
    assert spec.base["robots"] == 5 and "duration_s" not in spec.base
    durations = {(t.fields["env"], t.fields["duration_s"]) for t in spec.expand()}
    assert durations == {("open", 450.0), ("forest", 450.0), ("urban", 450.0), ("tunnel", 450.0), ("indoor", 950.0)}


def test_ppi_sensitivity_variants_share_the_reference_point():
    spec = load_sweep(CONFIGS / "ppi_sensitivity.toml")
    by_name = dict(spec.variants)
    assert by_name["lambda"]["ppi.lambda_ppi"] == [0.01, 0.03, 0.1, 0.3, 0.5, 1.0, 2.0] and by_name["lambda"]["ppi.sigma_m"] == [1.0]
    assert by_name["sigma"]["ppi.sigma_m"] == [0.5, 0.8, 1.0, 1.5, 2.0, 3.0]
    assert by_name["sigma"]["ppi.lambda_ppi"] == [1.0]


# -- expansion and trial ids --------------------------------------------------
def spec_from(text: str, tmp_path: Path) -> SweepSpec:
    path = tmp_path / "s.toml"
    path.write_text(text)
    return load_sweep(path)


def test_smoke_expansion_dedups_shared_trials():
    trials = load_sweep(SMOKE).expand()
    assert len(trials) == 12  # 2 worlds x 3 seeds + 3 periods x 3 seeds - the 3 default-period forest trials
    shared = [t for t in trials if len(t.variants) == 2]
    assert len(shared) == 3
    assert all(t.fields["env"] == "forest" and t.fields["frontier.replan_period_s"] == 2.0 for t in shared)
    urban = [t for t in trials if t.fields["env"] == "urban"]
    assert len(urban) == 3 and all(t.fields["frontier.replan_period_s"] == 2.0 for t in urban)  # effective default


def test_trial_id_is_canonical():
    base = dexplore.EpisodeConfig(env="forest", robots=3, method="frontier", seed=2, duration_s=60)
    explicit = dexplore.EpisodeConfig(env="forest", robots=3, method="frontier", seed=2, duration_s=60.0)
    default = dexplore._core.FrontierParams().replan_period_s
    explicit.set("frontier.replan_period_s", int(default) if default == int(default) else default)
    assert trial_id(base) == trial_id(explicit)  # default values and int/float spelling do not matter
    other = dexplore.EpisodeConfig(env="forest", robots=3, method="frontier", seed=2, duration_s=60)
    other.set("frontier.replan_period_s", default + 1.5)
    assert trial_id(other) != trial_id(base)
    assert trial_id(dexplore.EpisodeConfig(env="forest", robots=3, method="frontier", seed=3,
                                                 duration_s=60)) != trial_id(base)
    assert len(trial_id(base)) == 16


def test_trial_ids_do_not_depend_on_key_order(tmp_path):
    a = spec_from('[base]\nduration_s = 5\n[grid]\nmethod = "frontier"\nseed = [1, 2]\nrobots = [1, 2]\n', tmp_path)
    b = spec_from('[grid]\nrobots = [2, 1]\nseed = [2, 1]\nmethod = ["frontier"]\n[base]\nduration_s = 5.0\n',
                  tmp_path)
    assert sorted(t.id for t in a.expand()) == sorted(t.id for t in b.expand())


BAD = [
    ('grids = 1\n[grid]\nseed = [1]\n', "'grids'"),
    ('[base]\ncolour = "red"\n[grid]\nseed = [1]\n', "colour"),
    ('[base]\nseed = [1, 2]\n[grid]\nmethod = ["frontier"]\n', "'seed'"),
    ('[grid]\nspeed = [1.0]\n', "'speed'"),
    ('[grid]\n"robot.wheels" = [3]\n', "robot.wheels"),
    ('[grid]\n"warp.factor" = [9]\n', "warp"),
    ('[grid]\nmethod = ["frontier", "teleport"]\n', "method: unknown method 'teleport'"),
    ('[base]\nmethod = "teleport"\n[grid]\nseed = [1]\n', "method: unknown method 'teleport'"),
    ('[grid]\nrobots = ["many"]\n', "'robots'"),
    ('[grid]\nseed = []\n', "'seed' is an empty list"),
    ('[grid]\n', "[grid] is empty"),
    ('[grid]\n[grid.frontier]\n', "sub-table 'frontier' is empty"),
    ('name = "x"\n', "no [grid]"),
    ('[grid]\nseed = [1]\n[[variants]]\nname = "a"\n', "variant 'a' sweeps nothing"),
    ('[grid]\nseed = [1, 1]\n', "'seed' lists 1 twice"),
    ('[base]\nrobots = 3\n[grid]\nrobots = [2, 4]\n', "'robots' is set in [base]"),
    ('[base.frontier]\nreplan_period_s = 2.0\n[grid]\n"frontier.replan_period_s" = [1.0, 2.0]\n',
     "'frontier.replan_period_s' is set in [base]"),
    ('[grid]\n"frontier.replan_period_s" = [1.0]\n[grid.frontier]\nreplan_period_s = [2.0]\n',
     "'frontier.replan_period_s' is given twice"),
    ('[grid]\nenv = ["forest"]\nworld = ["urban"]\n', "'env' is given twice"),
    ('[grid]\nseed = [1, 2]\n[[variants]]\nname = "a"\nseed = [3]\n', "'seed' is swept in [grid]"),
    ('[grid]\nseed = [1]\n[[variants]]\nname = "a"\nrobots = 2\n[[variants]]\nname = "a"\nrobots = 3\n',
     "variant name 'a' is used twice"),
    ('[grid]\nseed = [1]\n[[variants]]\nrobots = 2\n', "needs a name"),
    ('[grid]\nseed = [1]\n[report]\ntables = ["speed"]\n', "report.tables: unknown 'speed'"),
    ('[grid]\nseed = [1]\n[report]\nlayout = "wide"\n', "'report.layout'"),
    ('[grid]\n"frontier.replan_period_s" = ["often"]\n', "frontier.replan_period_s"),
]


@pytest.mark.parametrize("text, needle", BAD, ids=[n for _, n in BAD])
def test_bad_config_names_the_key(tmp_path, text, needle):
    with pytest.raises(dexplore.DexploreError) as err:
        spec_from(text, tmp_path).expand()
    assert needle in str(err.value)
    assert "\n" not in str(err.value)


def test_bad_config_fails_before_any_trial_runs(tmp_path):
    cfg = tmp_path / "bad.toml"
    cfg.write_text('[base]\nduration_s = 5\n[grid]\nmethod = ["frontier"]\nseed = [1, 2]\n"robot.wheels" = [3]\n')
    p = run_cli("sweep", str(cfg), "--out", str(tmp_path / "out"))
    assert p.returncode == 2
    lines = [line for line in p.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and "robot.wheels" in lines[0] and "Traceback" not in p.stderr
    assert not (tmp_path / "out").exists()


def test_yaml_sweep(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text("base: {duration_s: 5, env: open}\ngrid:\n  method: frontier\n  robots: [1, 2]\n"
                    "  frontier: {replan_period_s: [1.0, 3.0]}\n")
    trials = load_sweep(path).expand()
    assert len(trials) == 4
    assert {t.fields["frontier.replan_period_s"] for t in trials} == {1.0, 3.0}


# -- running ------------------------------------------------------------------
def test_pool_sweep_writes_one_result_per_trial(pool_sweep):
    out, outcome = pool_sweep
    trials = outcome.trials
    assert sorted(outcome.ran) == sorted(t.id for t in trials) and not outcome.skipped
    assert finished_ids(out) == sorted(t.id for t in trials)
    rows = results_rows(out)
    assert sorted(r["trial_id"] for r in rows) == sorted(t.id for t in trials)
    for r in rows:
        metrics = json.loads((out / "trials" / r["trial_id"] / "metrics.json").read_text())
        assert metrics["trial_id"] == r["trial_id"]
        assert r["method"] == metrics["method"] == "frontier"
        assert float(r["coverage_final"]) == metrics["coverage_final"]
        assert (r["t90_s"] == "") == (metrics["t90_s"] is None)
        assert r["variants"] in ("worlds", "replan", "worlds;replan")
    assert {r["frontier.replan_period_s"] for r in rows} == {"1.0", "2.0", "4.0"}
    w = outcome.wall_summary()
    assert 0 < w["min"] <= w["median"] <= w["p90"] <= w["max"]


def test_seeds_are_matched_across_settings(pool_sweep):
    """Same seed and world: same world and starts whatever the swept parameter (coverage at t = 0 agrees)."""
    out, _ = pool_sweep
    first = {}
    for r in results_rows(out):
        if r["env"] != "forest":
            continue
        with open(out / "trials" / r["trial_id"] / "timeseries.csv") as f:
            row0 = next(csv.DictReader(f))
        first.setdefault(r["seed"], set()).add(row0["coverage"])
    assert all(len(v) == 1 for v in first.values())  # one start per seed across the three replan periods
    assert len({next(iter(v)) for v in first.values()}) == len(first)  # and different seeds start differently


def test_rerun_skips_finished_trials(pool_sweep):
    out, outcome = pool_sweep
    before = {tid: os.stat(out / "trials" / tid / "metrics.json").st_mtime_ns for tid in finished_ids(out)}
    stream = io.StringIO()
    again = run_sweep(SMOKE, out, workers=2, stream=stream)
    assert again.ran == [] and sorted(again.skipped) == sorted(before)
    assert {tid: os.stat(out / "trials" / tid / "metrics.json").st_mtime_ns for tid in finished_ids(out)} == before
    text = stream.getvalue()
    assert "12 already done" in text and "ETA" in text
    assert all(word in text for word in ("min", "median", "p90", "max"))


def test_failed_trial_is_recorded_and_retried(tmp_path):
    cfg = tmp_path / "f.toml"
    cfg.write_text('[base]\nenv = "open"\nmethod = "frontier"\nduration_s = 3\n[base.episode]\nstart_area_m = 2.0\n'
                   '[grid]\nrobots = [1, 40]\n')
    with cf.ThreadPoolExecutor(1) as ex:
        outcome = run_sweep(cfg, tmp_path / "out", executor=ex, progress=False)
    assert len(outcome.failed) == 1 and len(outcome.ran) == 1
    (bad,) = outcome.failed
    assert "holds only" in outcome.failed[bad]
    assert (tmp_path / "out" / "errors" / f"{bad}.txt").is_file()
    assert [r["robots"] for r in results_rows(tmp_path / "out")] == ["1"]
    with cf.ThreadPoolExecutor(1) as ex:
        again = run_sweep(cfg, tmp_path / "out", executor=ex, progress=False)
    assert list(again.failed) == [bad] and again.ran == [] and len(again.skipped) == 1  # retried, not skipped
    p = run_cli("sweep", str(cfg), "--out", str(tmp_path / "out"), "--workers", "1")
    assert p.returncode == 1 and "failed" in p.stderr


def test_kill_midway_then_resume(tmp_path, pool_sweep):
    out = tmp_path / "killed"
    proc = subprocess.Popen([sys.executable, "-m", "dexplore.cli", "sweep", str(SMOKE), "--out", str(out),
                             "--workers", "1"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        while len(finished_ids(out)) < 3 and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.02)
        assert proc.poll() is None, "the sweep ended before it could be killed: " + proc.stderr.read().decode()
    finally:
        os.killpg(proc.pid, signal.SIGKILL)  # the sweep and its pool worker, mid-trial
        proc.wait()
        proc.stderr.close()
    before = finished_ids(out)
    expected = sorted(t.id for t in pool_sweep[1].trials)
    assert 3 <= len(before) < len(expected)
    stamps = {tid: os.stat(out / "trials" / tid / "metrics.json").st_mtime_ns for tid in before}

    p = run_cli("sweep", str(SMOKE), "--out", str(out), "--workers", "2")
    assert p.returncode == 0, p.stderr
    assert f"{len(before)} already done" in p.stderr
    assert finished_ids(out) == expected  # every trial exactly once
    assert not [x for x in (out / "trials").iterdir() if x.name.startswith(".")]  # no temporary leftovers
    assert {tid: os.stat(out / "trials" / tid / "metrics.json").st_mtime_ns for tid in before} == stamps
    rows = results_rows(out)
    assert sorted(r["trial_id"] for r in rows) == expected
    ref = pool_sweep[0]
    for tid in expected:  # nothing torn: the same results as an uninterrupted sweep
        a = json.loads((out / "trials" / tid / "metrics.json").read_text())
        b = json.loads((ref / "trials" / tid / "metrics.json").read_text())
        assert comparable_metrics(a) == comparable_metrics(b)
        assert (out / "trials" / tid / "timeseries.csv").read_bytes() == \
            (ref / "trials" / tid / "timeseries.csv").read_bytes()


def test_concurrent_sweeps_on_one_dir_are_refused(tmp_path):
    out = tmp_path / "locked"
    out.mkdir()
    with SweepLock(out):
        with pytest.raises(dexplore.DexploreError, match="another sweep is running"):
            run_sweep(SMOKE, out, workers=1, progress=False)


def test_dask_cluster_gives_identical_metrics(tmp_path, pool_sweep):
    distributed = pytest.importorskip("distributed")
    out = tmp_path / "dask"
    with distributed.LocalCluster(n_workers=2, processes=True, host="127.0.0.1", threads_per_worker=1,
                                  dashboard_address=None) as cluster:
        p = run_cli("sweep", str(SMOKE), "--out", str(out), "--scheduler", cluster.scheduler_address)
    assert p.returncode == 0, p.stderr
    assert "Dask scheduler" in p.stderr
    ref = pool_sweep[0]
    assert finished_ids(out) == finished_ids(ref)
    for tid in finished_ids(ref):
        a = json.loads((out / "trials" / tid / "metrics.json").read_text())
        b = json.loads((ref / "trials" / tid / "metrics.json").read_text())
        assert a["wall_s"] > 0
        assert json.dumps(comparable_metrics(a), sort_keys=True) == \
            json.dumps(comparable_metrics(b), sort_keys=True)
        assert (out / "trials" / tid / "timeseries.csv").read_bytes() == \
            (ref / "trials" / tid / "timeseries.csv").read_bytes()


def test_unreachable_scheduler_is_one_line_error(tmp_path):
    pytest.importorskip("distributed")
    p = run_cli("sweep", str(SMOKE), "--out", str(tmp_path / "o"), "--scheduler", "tcp://127.0.0.1:9",
                "--connect-timeout", "2", timeout=120)
    assert p.returncode == 2, p.stderr
    assert "cannot reach the Dask scheduler" in p.stderr and "Traceback" not in p.stderr


def test_dry_run_lists_trials(tmp_path):
    p = run_cli("sweep", str(SMOKE), "--dry-run", "--out", str(tmp_path / "o"))
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    assert len(lines) == 12 and all("method=frontier" in line for line in lines)
    assert not (tmp_path / "o").exists()


def test_sweep_record_leaves_a_recording_per_trial_and_the_same_metrics(tmp_path):
    pytest.importorskip("foxglove")
    from dexplore.viz.inspect_mcap import summarize

    cfg = tmp_path / "rec.toml"
    cfg.write_text('[base]\nenv = "open"\nrobots = 2\nduration_s = 10\n[grid]\nmethod = ["frontier", "dmce"]\n')
    plain = run_cli("sweep", str(cfg), "--out", str(tmp_path / "plain"), "--workers", "2", "--quiet")
    recorded = run_cli("sweep", str(cfg), "--out", str(tmp_path / "rec"), "--workers", "2", "--quiet", "--record")
    assert plain.returncode == 0 and recorded.returncode == 0, recorded.stderr
    ids = finished_ids(tmp_path / "rec")
    assert ids == finished_ids(tmp_path / "plain") and len(ids) == 2
    for tid in ids:
        rec = summarize(tmp_path / "rec" / "trials" / tid / "episode.mcap")
        assert rec.complete and rec.channels["/tf"].messages >= 19
        assert not (tmp_path / "plain" / "trials" / tid / "episode.mcap").exists()
        a = json.loads((tmp_path / "plain" / "trials" / tid / "metrics.json").read_text())
        b = json.loads((tmp_path / "rec" / "trials" / tid / "metrics.json").read_text())
        assert comparable_metrics(a) == comparable_metrics(b)
