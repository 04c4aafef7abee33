"""Benchmarks behind ``dexplore bench``: they measure and print, never assert."""
from __future__ import annotations

import time
from typing import Dict, Optional, Set

from . import _core


def run_benchmarks(seconds: float = 2.0, only: Optional[Set[str]] = None) -> Dict[str, float]:
    figures: Dict[str, float] = {}
    if only is None or "scan" in only:
        figures.update(_core.bench_scan(seconds))
    if (only is None or "mcts" in only) and hasattr(_core, "bench_mcts"):
        figures.update(_core.bench_mcts(seconds))
    if only is None or "episode" in only:
        figures.update(bench_episode())
    if only is not None and "daemon" in only:  # opt-in: a real 5-robot swarm in a private network namespace
        figures.update(bench_daemon())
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


def bench_episode(method: Optional[str] = None) -> Dict[str, float]:
    """Simulated seconds per wall second of the 5-robot forest episode, seed 1, default budget."""
    from .config import EpisodeConfig
    from .episode import run_episode

    cfg = EpisodeConfig(env="forest", robots=5, seed=1)
    if method:
        cfg.method = method
    t0 = time.perf_counter()
    result = run_episode(cfg)
    wall = time.perf_counter() - t0
    return {
        "episode_method": cfg.method,  # type: ignore[dict-item]
        "episode_sim_s": result.metrics["sim_s"],
        "episode_wall_s": wall,
        "episode_realtime_factor": result.metrics["sim_s"] / wall,
        "episode_python_share": result.metrics["python_share"],
    }
