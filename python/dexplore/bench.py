"""Benchmarks behind ``dexplore bench``: they measure and print, never assert."""
from __future__ import annotations

import time
from typing import Dict, Optional, Set

from . import _core


#: Every benchmark ``--only`` can name; daemon and fuzz run only when named.
BENCHMARKS = ("scan", "mcts", "auth", "episode", "realistic", "teams", "rl", "record", "daemon", "fuzz")


def run_benchmarks(seconds: float = 2.0, only: Optional[Set[str]] = None) -> Dict[str, float]:
    unknown = sorted(set(only or ()) - set(BENCHMARKS))
    if unknown:
        from .errors import DexploreError

        raise DexploreError(f"unknown benchmark {', '.join(unknown)}; choose from: {', '.join(BENCHMARKS)}")
    figures: Dict[str, float] = {}
    if only is None or "scan" in only:
        figures.update(_core.bench_scan(seconds))
    if (only is None or "mcts" in only) and hasattr(_core, "bench_mcts"):
        figures.update(_core.bench_mcts(seconds))
    if only is None or "auth" in only:
        figures.update(_core.bench_auth(seconds))
    if only is None or "episode" in only:
        figures.update(bench_episode())
    if only is None or "realistic" in only:
        figures.update(bench_realistic())
    if (only is None and _rl_installed()) or (only is not None and "rl" in only):
        figures.update(bench_rl())
    if only is None or "teams" in only:
        figures.update(bench_teams())
    if (only is None and _viz_installed()) or (only is not None and "record" in only):
        figures.update(bench_record())
    if only is not None and "daemon" in only:  # opt-in: a real 5-robot swarm in a private network namespace
        figures.update(bench_daemon())
    if only is not None and "fuzz" in only:  # opt-in: a million hostile messages against a live daemon
        figures.update(bench_fuzz())
    return figures


def bench_daemon() -> Dict[str, float]:
    """dexplored's per-decision planning time and memory: 5 robots, forest, dmce+ppi+mh, 120 s (see dexplore.swarm.bench)."""
    import json
    import subprocess
    import sys

    proc = subprocess.run([sys.executable, "-m", "dexplore.swarm.bench", "--json"], capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"daemon benchmark failed: {proc.stderr.strip().splitlines()[-1:]}")
    r = json.loads(proc.stdout)
    return {f"daemon_{k}": r[k] for k in ("plan_ms_mean", "plan_ms_p50", "plan_ms_p95", "plan_ms_max", "rss_mb_max",
                                         "decisions", "sim_s", "wall_s")}


def bench_fuzz(per_step: int = 400, duration_s: float = 265.0) -> Dict[str, float]:
    """A live dexplored under 10^6 hostile messages (dexplore.swarm.fuzz: 400 per 0.1 s step over 250 s of
    a 2-robot swarm, in a private network namespace): how many it handled per second, what it counted,
    what the kernel dropped, its memory and the decisions it made meanwhile."""
    import json
    import subprocess
    import sys
    import tempfile

    from .swarm import run_in_private_net

    with tempfile.TemporaryDirectory() as tmp:
        proc = run_in_private_net([sys.executable, "-m", "dexplore.swarm.fuzz", tmp, "--duration", str(duration_s),
                                   "--per-step", str(per_step)], capture_output=True, text=True)
    if proc.returncode != 0:
        raise RuntimeError(f"fuzz benchmark failed: {proc.stderr.strip().splitlines()[-1:]}")
    r = json.loads(proc.stdout.strip().splitlines()[-1])
    sent = r["sent_total"]
    return {
        "fuzz_sent": sent, "fuzz_rejected": r["rejected_total"], "fuzz_kernel_drops": r["kernel_drops"],
        "fuzz_errors": r["errors"],
        "fuzz_accounted_fraction": r["accounted_total"] / sent if sent else 0.0,
        "fuzz_handled_per_s": r["handled_per_s"], "fuzz_inject_wall_s": r["inject_wall_s"],
        "fuzz_rss_mb": r["rss_kb"] / 1024.0,
        "fuzz_decisions_meanwhile": r["decisions_final"] - r["decisions_at_start"],
    }


def _rl_installed() -> bool:
    import importlib.util

    return importlib.util.find_spec("pettingzoo") is not None and importlib.util.find_spec("gymnasium") is not None


def bench_rl(env: str = "forest", robots: int = 5, seed: int = 1) -> Dict[str, float]:
    """Agent decisions per second of the RL environment (dexplore.rl), one process pinned to one core.

    One episode to its end (450 s, or stop_coverage first); every waiting agent takes the
    highest-utility node (a fixed, cheap choice, so the figure is the environment's own cost). Runs
    in a subprocess so the pinning and BLAS's thread count do not leak."""
    import json
    import subprocess
    import sys

    code = (
        "import os, json, sys; os.sched_setaffinity(0, {min(os.sched_getaffinity(0))});"
        "from dexplore.bench import _rl_throughput; print(json.dumps(_rl_throughput(*sys.argv[1:])))"
    )
    env_vars = dict(__import__("os").environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1")
    proc = subprocess.run([sys.executable, "-c", code, env, str(robots), str(seed)], capture_output=True, text=True,
                          env=env_vars)
    if proc.returncode != 0:
        raise RuntimeError(f"rl benchmark failed: {proc.stderr.strip().splitlines()[-1:]}")
    return json.loads(proc.stdout)


def _rl_throughput(env: str, robots: str, seed: str) -> Dict[str, float]:
    import numpy as np

    from .rl.marvel_env import MarvelParallelEnv

    par = MarvelParallelEnv(env=env, robots=int(robots), duration_s=450.0)
    t0 = time.perf_counter()
    obs, _ = par.reset(seed=int(seed))
    steps = 0
    while par.agents:
        actions = {}
        for agent in par.agents:  # only a waiting agent's action is used
            o = obs[agent]
            actions[agent] = int(np.argmax(np.where(o["action_mask"] > 0, o["features"][:, -1], -1.0))) \
                if o["needs_action"] else 0
        obs, *_ = par.step(actions)
        steps += 1
    wall = time.perf_counter() - t0
    return {"rl_env": env, "rl_robots": int(robots), "rl_decisions": par.decisions, "rl_env_steps": steps,  # type: ignore[dict-item]
            "rl_sim_s": par.episode.time_s, "rl_wall_s": wall, "rl_decisions_per_s": par.decisions / wall}


def bench_episode(method: Optional[str] = None) -> Dict[str, float]:
    """Simulated seconds per wall second of the 5-robot forest episode, seed 1, default budget (the fastest
    of three runs)."""
    from .config import EpisodeConfig
    from .episode import run_episode

    cfg = EpisodeConfig(env="forest", robots=5, seed=1)
    if method:
        cfg.method = method
    t0 = time.perf_counter()
    result = run_episode(cfg)
    wall = time.perf_counter() - t0
    # Three runs of the episode, and the same episode with authenticated gossip (every message
    # sealed and opened) in turn: the fastest of three each way, since this machine's noise only
    # ever adds time (the first run after the import also shares the cores with numpy's BLAS
    # threads, which spin for a while after they start).
    sealed = EpisodeConfig(env="forest", robots=5, seed=1, method=cfg.method)
    sealed.set("gossip.authenticate", True)
    plain_walls, sealed_walls = [wall], []
    for _ in range(3):
        t0 = time.perf_counter()
        auth = run_episode(sealed)
        sealed_walls.append(time.perf_counter() - t0)
        if len(plain_walls) < 3:
            t0 = time.perf_counter()
            run_episode(cfg)
            plain_walls.append(time.perf_counter() - t0)
    figures = {
        "episode_method": cfg.method,  # type: ignore[dict-item]
        "episode_sim_s": result.metrics["sim_s"],
        "episode_wall_s": min(plain_walls),
        "episode_realtime_factor": result.metrics["sim_s"] / min(plain_walls),
        "episode_python_share": result.metrics["python_share"],
    }
    figures["episode_auth_realtime_factor"] = auth.metrics["sim_s"] / min(sealed_walls)
    figures["episode_auth_rt_ratio"] = figures["episode_auth_realtime_factor"] / figures["episode_realtime_factor"]
    figures["episode_auth_payload_ratio"] = auth.metrics["payload_kBps"] / result.metrics["payload_kBps"]
    return figures


def bench_realistic(repeats: int = 2) -> Dict[str, float]:
    """The realistic robot's cost: the 5-robot indoor episode (dmce+ppi+mh, seed 1, its 950 s run to the end)
    with TurtleBot3s, every imperfection on (profile turtlebot3-imperfect: lidar noise, dropouts, motion
    distortion, drifting odometry with corrections) and with none (profile turtlebot3), interleaved; the
    fastest of each (this machine's noise only ever adds time)."""
    from .config import EpisodeConfig
    from .episode import run_episode

    walls: Dict[str, list] = {"turtlebot3": [], "turtlebot3-imperfect": []}
    sim: Dict[str, float] = {}
    for _ in range(repeats):
        for profile in walls:
            cfg = EpisodeConfig(env="indoor", robots=5, seed=1, method="dmce+ppi+mh", profile=profile)
            cfg.set("episode.stop_coverage", 1.0)
            t0 = time.perf_counter()
            result = run_episode(cfg)
            walls[profile].append(time.perf_counter() - t0)
            sim[profile] = result.metrics["sim_s"]
    realistic = sim["turtlebot3-imperfect"] / min(walls["turtlebot3-imperfect"])
    ideal = sim["turtlebot3"] / min(walls["turtlebot3"])
    return {"episode_realistic_sim_s": sim["turtlebot3-imperfect"],
            "episode_realistic_realtime_factor": realistic,
            "episode_turtlebot3_realtime_factor": ideal,
            "episode_realistic_rt_ratio": realistic / ideal}


def bench_teams(sizes=(50, 100)) -> Dict[str, float]:
    """Large teams: simulated seconds per wall second of the open-world dmce+ppi+mh episode (seed 1, default
    budget and start area) with 50 and 100 robots, on the episode threads (dexplore._core.episode_threads),
    and this process's peak resident memory after each."""
    import resource

    from .config import EpisodeConfig
    from .episode import run_episode

    figures: Dict[str, float] = {"teams_threads": _core.episode_threads()}
    for n in sizes:
        cfg = EpisodeConfig(env="open", robots=n, method="dmce+ppi+mh", seed=1)
        t0 = time.perf_counter()
        result = run_episode(cfg)
        wall = time.perf_counter() - t0
        figures[f"episode{n}_sim_s"] = result.metrics["sim_s"]
        figures[f"episode{n}_realtime_factor"] = result.metrics["sim_s"] / wall
        figures[f"episode{n}_payload_kBps_per_robot"] = result.metrics["payload_kBps_per_robot"]
        figures[f"episode{n}_peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    return figures


def _viz_installed() -> bool:
    import importlib.util

    return importlib.util.find_spec("foxglove") is not None


def bench_record(repeats: int = 5) -> Dict[str, float]:
    """What ``--record`` costs: the 5-robot forest episode (dmce+ppi+mh, seed 1) run to its 450 s limit
    (stop_coverage = 1), with and without an MCAP recording, interleaved ``repeats`` times; the
    fastest of each (this machine's noise only ever adds time). Also the file's size."""
    import os
    import tempfile

    from .config import EpisodeConfig
    from .episode import run_episode
    from .viz.record import EpisodeRecorder

    cfg = EpisodeConfig(env="forest", robots=5, seed=1)
    cfg.set("episode.stop_coverage", 1.0)
    plain, recorded = [], []
    size = 0
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "bench.mcap")
        for _ in range(repeats):
            t0 = time.perf_counter()
            result = run_episode(cfg)
            plain.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            run_episode(cfg, observers=[EpisodeRecorder(path)])
            recorded.append(time.perf_counter() - t0)
            size = os.path.getsize(path)
    sim = result.metrics["sim_s"]
    return {
        "record_sim_s": sim,
        "record_plain_wall_s": min(plain),
        "record_wall_s": min(recorded),
        "record_overhead": min(recorded) / min(plain) - 1.0,
        "record_mcap_mb": size / 1e6,
    }
