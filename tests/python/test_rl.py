"""The learned baseline: the RL environment, the policy file, inference parity and training."""
import inspect
import json
import subprocess
import sys

import numpy as np
import pytest
import torch
from pettingzoo import AECEnv
from pettingzoo.test import api_test, parallel_api_test

import dexplore.rl
from dexplore import _core
from dexplore.config import EpisodeConfig
from dexplore.errors import DexploreError
from dexplore.rl import FEATURE_NAMES, load_policy, parallel_env, shipped_policy_path
from dexplore.rl.gym_env import MarvelGymEnv
from dexplore.rl.marvel_env import MarvelParallelEnv, RewardParams
from dexplore.rl.model import MarvelNet, export_npz
from dexplore.rl.train import TrainConfig, Trainer

SMALL = dict(env="open", robots=2, duration_s=40.0)


def utility_actions(obs):
    """Each waiting agent takes its highest-utility node (a fixed policy for tests)."""
    return {a: int(np.argmax(np.where(o["action_mask"] > 0, o["features"][:, -1], -1.0))) for a, o in obs.items()}


def run(env, seed, choose, steps=10_000):
    obs, _ = env.reset(seed=seed)
    trace = []
    for _ in range(steps):
        if not env.agents:
            break
        actions = choose(obs)
        obs, rewards, term, trunc, _ = env.step(actions)
        trace.append((sorted(rewards.items()), {a: o["features"].tobytes() for a, o in obs.items()}))
    return trace


def test_parallel_api():
    parallel_api_test(MarvelParallelEnv(**SMALL), num_cycles=200)


def test_module_level_parallel_env_by_the_pettingzoo_convention():
    made = parallel_env(**SMALL, reward=RewardParams(overlap_weight=0.5))
    assert isinstance(made, MarvelParallelEnv) and made.reward_params.overlap_weight == 0.5
    parallel_api_test(parallel_env(**SMALL), num_cycles=200)


def test_module_level_env_is_the_aec_view_and_passes_the_api_test():
    assert inspect.isfunction(dexplore.rl.env)  # no submodule of that name replaces it once imported
    aec = dexplore.rl.env(**SMALL)
    assert isinstance(aec, AECEnv) and isinstance(aec.unwrapped, MarvelParallelEnv)
    api_test(dexplore.rl.env(**SMALL), num_cycles=200)


def test_observations_match_the_spaces_and_masks_are_prefixes():
    env = MarvelParallelEnv(**SMALL)
    obs, infos = env.reset(seed=4)
    assert env.waiting_agents() == env.possible_agents  # everyone decides at the first tick
    for agent, o in obs.items():
        assert env.observation_space(agent).contains(o)
        n = int(o["action_mask"].sum())
        assert n > 0 and o["action_mask"][:n].all() and not o["action_mask"][n:].any()
        assert o["features"].shape == (env.max_nodes, len(FEATURE_NAMES))
        assert infos[agent]["needs_action"]


def test_same_seed_same_episode_and_another_seed_differs():
    a = run(MarvelParallelEnv(**SMALL), 7, utility_actions)
    b = run(MarvelParallelEnv(**SMALL), 7, utility_actions)
    c = run(MarvelParallelEnv(**SMALL), 8, utility_actions)
    assert len(a) > 10
    assert a == b
    assert a != c


def test_out_of_range_actions_wrap_onto_real_nodes():
    env = MarvelParallelEnv(**SMALL)
    obs, _ = env.reset(seed=2)
    big = {a: env.max_nodes - 1 for a in env.agents}
    obs, *_ = env.step(big)  # never raises, whatever the node count
    assert env.decisions == 2


def test_rewards_add_up_to_the_team_information_gain():
    # Without time cost and overlap penalty, the team's rewards sum to the area it observed first (in sensor disks).
    env = MarvelParallelEnv(**SMALL, reward=RewardParams(time_cost_per_s=0.0, overlap_weight=0.0))
    obs, _ = env.reset(seed=3)
    tracker = env.episode.coverage_tracker
    start = tracker.covered_count
    total = 0.0
    while env.agents:
        obs, rewards, *_ = env.step(utility_actions(obs))
        total += sum(rewards.values())
    disk_cells = np.pi * env.episode.params.robot.lidar.range_m ** 2 / env.world.truth.geometry.resolution ** 2
    assert total == pytest.approx((tracker.covered_count - start) / disk_cells, rel=1e-9)
    assert total > 1.0


def test_the_overlap_penalty_is_the_area_seen_after_another_robot():
    env = MarvelParallelEnv(**SMALL, reward=RewardParams(gain_weight=0.0, time_cost_per_s=0.0, overlap_weight=1.0))
    obs, _ = env.reset(seed=3)
    tracker = env.episode.coverage_tracker
    start = sum(tracker.late_count(i) for i in range(2))
    total = 0.0
    while env.agents:
        obs, rewards, *_ = env.step(utility_actions(obs))
        total += sum(rewards.values())
    disk_cells = np.pi * env.episode.params.robot.lidar.range_m ** 2 / env.world.truth.geometry.resolution ** 2
    late = sum(tracker.late_count(i) for i in range(2)) - start
    assert late > 0, "two robots in one open world see some cells twice"
    assert total == pytest.approx(-late / disk_cells, rel=1e-9)


def test_bad_reward_constants_are_rejected():
    with pytest.raises(DexploreError, match="own_share"):
        RewardParams(own_share=1.5)
    with pytest.raises(DexploreError, match="time_cost_per_s"):
        RewardParams(time_cost_per_s=-1)


def test_gym_wrapper_is_one_robot():
    from gymnasium.utils.env_checker import check_env

    env = MarvelGymEnv(env="open", duration_s=20.0)
    check_env(env, skip_render_check=True)
    obs, info = env.reset(seed=1)
    obs, reward, terminated, truncated, info = env.step(0)
    assert isinstance(reward, float) and obs["needs_action"] in (0, 1)
    with pytest.raises(DexploreError, match="one robot"):
        MarvelGymEnv(robots=3)


def test_eigen_inference_matches_torch(tmp_path):
    torch.manual_seed(0)
    model = MarvelNet(hidden=24)
    torch.nn.init.normal_(model.head2.weight, std=0.5)  # the trained head is not zero
    path = export_npz(model, tmp_path / "p.npz")
    policy = load_policy(path)
    env = MarvelParallelEnv(**SMALL)
    obs, _ = env.reset(seed=5)
    checked = 0
    for _ in range(30):
        for o in obs.values():
            if not o["needs_action"]:
                continue
            mask = o["action_mask"].astype(bool)
            with torch.no_grad():
                expected, _ = model(torch.as_tensor(o["features"])[None], torch.as_tensor(mask)[None])
            got = policy.logits(o["features"], o["action_mask"].astype(np.uint8))
            np.testing.assert_allclose(got[mask], expected[0].numpy()[mask], atol=1e-5, rtol=0)
            assert np.isneginf(got[~mask]).all()
            checked += 1
        if not env.agents:
            break
        obs, *_ = env.step(utility_actions(obs))
    assert checked >= 20


def test_policy_files_are_readable_by_numpy(tmp_path):
    path = export_npz(MarvelNet(), tmp_path / "p.npz")
    arrays = np.load(path)
    assert int(arrays["features"][0]) == len(FEATURE_NAMES)
    assert arrays["enc1_w"].shape == (len(FEATURE_NAMES), 32)


def test_shipped_policy_is_small_and_loads():
    path = shipped_policy_path()
    assert path.is_file(), "the package ships marvel_policy.npz"
    assert path.stat().st_size < 5 * 1024 * 1024
    assert load_policy().hidden > 0


def _cli(*args):
    return subprocess.run([sys.executable, "-m", "dexplore.cli", *args], capture_output=True, text=True, timeout=600)


@pytest.mark.parametrize("content,needle", [
    (None, "does not exist"),
    (b"not a zip file", "not a .npz archive"),
    ("features", "node features"),
])
def test_bad_weight_files_give_one_line_errors(tmp_path, content, needle):
    path = tmp_path / "w.npz"
    if content == "features":
        export_npz(MarvelNet(features=len(FEATURE_NAMES) - 1), path)
    elif content is not None:
        path.write_bytes(content)
    p = _cli("run", "--env", "open", "--robots", "1", "--method", "marvel", "--duration", "5", "--set",
             f"marvel.weights={path}", "--out", str(tmp_path / "o"), "--quiet", "--no-picture")
    assert p.returncode == 2
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and needle in lines[0], p.stderr
    assert "Traceback" not in p.stderr


def test_marvel_runs_with_the_shipped_policy(tmp_path):
    p = _cli("run", "--env", "forest", "--robots", "3", "--method", "marvel", "--duration", "60", "--out",
             str(tmp_path / "o"), "--quiet", "--no-picture")
    assert p.returncode == 0, p.stderr
    metrics = json.loads((tmp_path / "o" / "metrics.json").read_text())
    assert metrics["method"] == "marvel" and metrics["coverage_final"] > 0.2
    assert metrics["decisions"] > 50


def _tiny(**overrides):
    cfg = dict(steps=1200, steps_per_iteration=300, duration_s=30.0, worlds=["open"], robots=[2, 2], epochs=2,
               minibatch=128, seed=3)
    cfg.update(overrides)
    return TrainConfig(**cfg)


def _curve(path):
    import csv

    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_a_killed_training_resumes_to_the_same_run(tmp_path):
    import signal
    import time

    cfg = _tiny(steps=1800)
    config = tmp_path / "cfg.json"
    config.write_text(json.dumps(vars(cfg) if not hasattr(cfg, "__dataclass_fields__") else
                                 {k: getattr(cfg, k) for k in cfg.__dataclass_fields__}))
    Trainer(tmp_path / "a", cfg, progress=False).run()
    cmd = [sys.executable, "-m", "dexplore.cli", "train", "marvel", "--out", str(tmp_path / "b"), "--config",
           str(config), "--quiet"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    curve = tmp_path / "b" / "learning_curve.csv"
    deadline = time.monotonic() + 300
    while time.monotonic() < deadline and proc.poll() is None:
        if curve.exists() and len(_curve(curve)) >= 2:
            break
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    proc.stderr.close()
    done = len(_curve(curve))
    assert 2 <= done < 6, "killed mid-run"
    p = _cli("train", "marvel", "--out", str(tmp_path / "b"), "--resume", "--quiet")
    assert p.returncode == 0, p.stderr
    a, b = _curve(tmp_path / "a" / "learning_curve.csv"), _curve(curve)
    assert len(a) == len(b) == 6
    for row in a + b:
        row.pop("wall_s")
    assert a == b, "a resumed run equals an uninterrupted one"
    assert (tmp_path / "a" / "policy.npz").read_bytes() == (tmp_path / "b" / "policy.npz").read_bytes()
    assert (tmp_path / "b" / "learning_curve.png").stat().st_size > 1000


def test_a_tiny_training_run_improves_reward(tmp_path):
    cfg = _tiny(steps=9000, steps_per_iteration=600, duration_s=40.0, robots=[1, 1], epochs=4, minibatch=150,
                lr=2e-3, seed=1)
    Trainer(tmp_path / "t", cfg, progress=False).run()
    rows = _curve(tmp_path / "t" / "learning_curve.csv")
    first = np.mean([float(r["episode_return"]) for r in rows[:3]])
    last = np.mean([float(r["episode_return"]) for r in rows[-3:]])
    assert last - first > 0.25 * abs(first) + 0.1, (first, last)


def test_two_rollout_workers_train_the_same_policy_as_one(tmp_path):
    # ... and an update on one thread the same as on two (the command's default with two workers).
    cfg = _tiny(steps=900, robots=[1, 3])
    Trainer(tmp_path / "one", cfg, progress=False, update_threads=1).run()
    p = _cli("train", "marvel", "--out", str(tmp_path / "two"), "--config", str(_config_file(tmp_path, cfg)),
             "--workers", "2", "--quiet")
    assert p.returncode == 0, p.stderr
    one, two = _curve(tmp_path / "one" / "learning_curve.csv"), _curve(tmp_path / "two" / "learning_curve.csv")
    assert len(one) == len(two) >= 3
    for row in one + two:
        row.pop("wall_s")
    assert one == two
    assert (tmp_path / "one" / "policy.npz").read_bytes() == (tmp_path / "two" / "policy.npz").read_bytes()
    bad = _cli("train", "marvel", "--out", str(tmp_path / "bad"), "--workers", "0", "--quiet")
    assert bad.returncode == 2 and "--workers" in bad.stderr and "Traceback" not in bad.stderr


def _config_file(tmp_path, cfg):
    path = tmp_path / "cfg.json"
    path.write_text(json.dumps({k: getattr(cfg, k) for k in cfg.__dataclass_fields__}))
    return path


def test_resume_refuses_other_settings_and_keeps_the_update_threads(tmp_path):
    import torch

    try:
        Trainer(tmp_path, _tiny(steps=300), progress=False, update_threads=2).run()
        with pytest.raises(DexploreError, match="hidden"):
            Trainer(tmp_path, _tiny(steps=600, hidden=16), resume=True, progress=False)
        resumed = Trainer(tmp_path, _tiny(steps=600), resume=True, progress=False)  # only the step count changed
        assert resumed.update_threads == 2 and torch.get_num_threads() == 2  # the checkpoint's, not 1 worker's
        resumed.run()
        assert len(_curve(tmp_path / "learning_curve.csv")) == 2
        with pytest.raises(DexploreError, match="update_threads"):
            Trainer(tmp_path / "bad", _tiny(steps=300), progress=False, update_threads=0)
        assert not (tmp_path / "bad").exists()  # refused before anything is written
    finally:
        torch.set_num_threads(1)


class _Planted:
    """A pickled object that would create a file when unpickled."""

    def __init__(self, path):
        self.path = path

    def __reduce__(self):
        import pathlib

        return (pathlib.Path.touch, (pathlib.Path(self.path),))


def test_resume_reads_the_checkpoint_without_unpickling_objects(tmp_path):
    Trainer(tmp_path, _tiny(steps=300), progress=False).run()
    # What resume reads is all weights_only accepts: the run continues from it.
    state = torch.load(tmp_path / "checkpoint.pt", weights_only=True)
    assert state["iteration"] == 1 and isinstance(state["rng"], dict)
    Trainer(tmp_path, _tiny(steps=600), resume=True, progress=False).run()
    assert len(_curve(tmp_path / "learning_curve.csv")) == 2
    # A checkpoint carrying a pickled object is refused, and the object is never built.
    marker = tmp_path / "planted"
    state["config"] = _Planted(str(marker))
    torch.save(state, tmp_path / "checkpoint.pt")
    with pytest.raises(DexploreError, match="unreadable"):
        Trainer(tmp_path, _tiny(steps=900), resume=True, progress=False)
    assert not marker.exists()


def test_results_name_their_policy(tmp_path):
    from dexplore.study.spec import trial_id

    other = export_npz(MarvelNet(hidden=8), tmp_path / "other.npz")
    a = EpisodeConfig(method="marvel")
    b = EpisodeConfig(method="marvel", params={"marvel": {"weights": str(other)}})
    assert trial_id(a) != trial_id(b), "another policy file is another trial"
    assert trial_id(EpisodeConfig(method="frontier")) == trial_id(EpisodeConfig(method="frontier"))


def test_the_turtlebot3_policy_ships_beside_the_default_and_is_chosen_by_name():
    from dexplore.policy_file import SHIPPED_POLICIES, effective_policy_path, policy_digest

    assert set(SHIPPED_POLICIES) == {"turtlebot3"}
    tb3 = shipped_policy_path("turtlebot3")
    assert tb3.is_file() and tb3 != shipped_policy_path()
    assert load_policy(tb3).hidden == load_policy().hidden  # the same network, other weights
    named = EpisodeConfig(env="indoor", method="marvel", robots=2, duration_s=20.0,
                          params={"marvel": {"weights": "turtlebot3"}})
    assert effective_policy_path(named) == tb3
    assert effective_policy_path(EpisodeConfig(env="indoor", method="marvel")) == shipped_policy_path()
    # The robots load the file the name stands for, and the results say which one it was.
    assert dexplore.run_episode(named).metrics["marvel_policy"] == policy_digest(tb3) != policy_digest(
        shipped_policy_path())
    with pytest.raises(DexploreError, match="turtlebot3"):
        dexplore.run_episode(EpisodeConfig(method="marvel", params={"marvel": {"weights": "turtlebot4"}}))


def test_train_cli_needs_an_empty_out_or_resume(tmp_path):
    (tmp_path / "checkpoint.pt").write_bytes(b"x")
    p = _cli("train", "marvel", "--out", str(tmp_path), "--steps", "10", "--quiet")
    assert p.returncode == 2 and "--resume" in p.stderr
    p = _cli("train", "marvel", "--out", str(tmp_path), "--steps", "10", "--quiet", "--resume")
    assert p.returncode == 2 and "unreadable" in p.stderr and "Traceback" not in p.stderr


def test_misuse_gets_one_line_errors_and_metrics_follow_run_episode():
    with pytest.raises(DexploreError, match="steers marvel robots only"):
        dexplore.rl.MarvelParallelEnv(env="open", robots=2, method="dmce")
    env = dexplore.rl.MarvelParallelEnv(env="open", robots=2, duration_s=10.0)
    with pytest.raises(DexploreError, match=r"step\(\) before reset\(\)"):
        env.step({})
    with pytest.raises(DexploreError, match="call reset"):
        env.metrics()
    obs, _ = env.reset(seed=1)
    while env.agents:
        obs, *_ = env.step({a: int(o["action_mask"].argmax()) for a, o in obs.items()})
    m = env.metrics()
    assert m["method"] == "marvel" and m["robots"] == 2
    assert m["t95_s"] is None or m["t95_s"] > 0  # None, not -1, when T95 is not reached


def test_gymnasium_id_state_and_rgb_render():
    import gymnasium

    env = gymnasium.make(dexplore.rl.GYM_ID, env="open", duration_s=20.0, render_mode="rgb_array")
    obs, _ = env.reset(seed=1)
    obs, reward, terminated, truncated, _ = env.step(int(obs["action_mask"].argmax()))
    image = env.render()
    assert image.dtype == np.uint8 and image.ndim == 3 and image.shape[2] == 3 and image.std() > 0
    par = dexplore.rl.MarvelParallelEnv(**SMALL)
    assert par.state().shape == par.state_space.shape and not par.state().any()  # zeros before reset
    obs, _ = par.reset(seed=1)
    state = par.state()
    assert par.state_space.contains(state)
    assert np.array_equal(state[0], obs["robot_0"]["features"])
    with pytest.raises(DexploreError, match="renders 'rgb_array'"):
        dexplore.rl.MarvelParallelEnv(render_mode="human", **SMALL)
