"""Training rollouts: episodes of the sampled policy, in this process or in worker processes.

A PPO batch is a run of whole episodes. Episode k of an iteration is fixed by
(the iteration's seed, k) alone: its world, team size, world seed and the
stream its actions are sampled from. So a batch is the same whether one
process runs its episodes in turn or N workers run them at once and
the batch takes the first episodes, in order, that reach the step target
(a worker's episode past them is dropped). No PyTorch here: workers only
run the C++ episode and its Eigen inference.
"""
from __future__ import annotations

import concurrent.futures
import dataclasses
import json
import multiprocessing
import os
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Sequence, Tuple

import numpy as np

from .. import _core
from ..config import EpisodeConfig
from ..policy_file import load_policy
from .marvel_env import MarvelParallelEnv


@dataclasses.dataclass(frozen=True)
class EpisodeSpec:
    """What decides one training episode."""

    world: str
    robots: int
    seed: int         # the world's and the episode's seed (>= 1000: evaluation uses 1-10)
    sample_seed: int  # the policy's action sampling


def episode_spec(iteration_seed: int, index: int, worlds: Sequence[str], robots: Tuple[int, int]) -> EpisodeSpec:
    """Episode `index` of the iteration seeded `iteration_seed`."""
    rng = np.random.default_rng([iteration_seed, index])
    return EpisodeSpec(world=str(rng.choice(list(worlds))), robots=int(rng.integers(robots[0], robots[1] + 1)),
                       seed=int(rng.integers(1000, 2**31 - 1)), sample_seed=int(rng.integers(2**63 - 1)))


def _softmax_sample(logits: np.ndarray, count: int, rng: np.random.Generator):
    z = logits[:count].astype(np.float64)
    z = z - z.max()
    p = np.exp(z)
    p /= p.sum()
    a = int(rng.choice(count, p=p))
    return a, float(np.log(p[a]))


def collect(env: MarvelParallelEnv, policy, rng: np.random.Generator, seed: int,
            dropped: Optional[Callable[[], bool]] = None) -> Optional[Dict[str, Any]]:
    """One episode with the sampled policy: per-decision arrays and episode stats. None if
    `dropped()` turned true on the way (the batch no longer needs the episode)."""
    obs, _ = env.reset(seed=seed)
    n = len(env.possible_agents)
    traj: List[Dict[str, list]] = [{"x": [], "m": [], "a": [], "logp": [], "t": [], "r": []} for _ in range(n)]
    episode_return = 0.0
    while env.agents:
        if dropped is not None and dropped():
            return None
        actions = {}
        for i, agent in enumerate(env.possible_agents):
            if agent not in obs or not obs[agent]["needs_action"]:
                continue
            o = obs[agent]
            count = int(o["action_mask"].sum())
            logits = policy.logits(o["features"], o["action_mask"].astype(np.uint8))
            a, logp = _softmax_sample(logits, count, rng)
            tr = traj[i]
            tr["x"].append(o["features"])
            tr["m"].append(o["action_mask"].astype(bool))
            tr["a"].append(a)
            tr["logp"].append(logp)
            tr["t"].append(env.episode.time_s)
            tr["r"].append(0.0)
            actions[agent] = a
        for agent in env.agents:
            actions.setdefault(agent, 0)
        obs, rewards, _, _, _ = env.step(actions)
        for i, agent in enumerate(env.possible_agents):
            r = rewards.get(agent, 0.0)
            episode_return += r / n
            if traj[i]["r"]:
                traj[i]["r"][-1] += r
    metrics = env.episode.metrics()
    return {"traj": traj, "end_t": env.episode.time_s, "return": episode_return,
            "coverage": metrics["coverage_final"], "t95": metrics["t95_s"]}


def steps_of(episode: Dict[str, Any]) -> int:
    """The decisions an episode adds to a batch."""
    return sum(len(tr["a"]) for tr in episode["traj"])


_POLICY_CACHE: Dict[str, Tuple[bytes, Any]] = {}


def _policy(policy_path: str, policy_bytes: bytes):
    # A worker reads the iteration's policy once: the bytes travel with each task, so a new
    # iteration's policy (same path, new content) is never a stale cache hit.
    cached = _POLICY_CACHE.get(policy_path)
    if cached is None or cached[0] != policy_bytes:
        _POLICY_CACHE[policy_path] = (policy_bytes, load_policy(policy_path))
    return _POLICY_CACHE[policy_path][1]


#: In a worker process: set by the trainer once the batch is complete, so an episode past its end
#: stops at its next step instead of holding the worker (and the next iteration) until it ends.
_BATCH_COMPLETE: Any = None


def _init_worker(batch_complete, episode_threads: int) -> None:
    global _BATCH_COMPLETE
    _BATCH_COMPLETE = batch_complete
    # The worker's share of the cores: together the workers fill the machine (the episode is the
    # same on any thread count).
    _core.set_episode_threads(episode_threads)


def run_episode_spec(spec: EpisodeSpec, policy_path: str, policy_bytes: bytes, duration_s: float,
                     params: Dict[str, Dict[str, Any]]) -> Optional[Dict[str, Any]]:
    """One training episode (a worker's task); None if the batch was complete before it ended."""
    dropped = _BATCH_COMPLETE.is_set if _BATCH_COMPLETE is not None else None
    if dropped is not None and dropped():
        return None  # queued before the batch was complete, started after (the pool rarely cancels)
    env = MarvelParallelEnv(EpisodeConfig(env=spec.world, robots=spec.robots, duration_s=duration_s,
                                          params=json.loads(json.dumps(params))))
    return collect(env, _policy(policy_path, policy_bytes), np.random.default_rng(spec.sample_seed), spec.seed,
                   dropped)


def gather_in_order(submit: Callable[[int], concurrent.futures.Future], steps: Callable[[Any], int],
                    target_steps: int, workers: int) -> Tuple[List[Any], List[concurrent.futures.Future]]:
    """Episodes 0, 1, ... in index order until their steps reach target_steps, with `workers`
    running at once: submit(index) starts episode `index`. Returns them and the futures of the
    episodes started past them (to drop).

    A worker that finishes an episode ahead of an earlier, longer one starts the next at once
    (it waited for the earlier one before). None is started once the finished episodes before it
    already reach the target: it could not be in the batch. The batch is the same either way.
    """
    futures: Dict[int, concurrent.futures.Future] = {}
    done: List[Any] = []
    collected = 0
    next_index = 0

    def known_steps(future: concurrent.futures.Future) -> int:
        # A failed episode counts as reaching the target: nothing past it is started, and its
        # result() raises once it is the next in order.
        if not future.done():
            return 0
        return target_steps if future.exception() is not None else steps(future.result())

    while collected < target_steps:
        finished_before = collected + sum(known_steps(futures[i]) for i in range(len(done), next_index))
        while sum(not f.done() for f in futures.values()) < workers and finished_before < target_steps:
            futures[next_index] = submit(next_index)
            finished_before += known_steps(futures[next_index])
            next_index += 1
        head = futures[len(done)]
        if not head.done():
            concurrent.futures.wait([f for f in futures.values() if not f.done()],
                                    return_when=concurrent.futures.FIRST_COMPLETED)
            continue
        episode = futures.pop(len(done)).result()
        done.append(episode)
        collected += steps(episode)
    return done, list(futures.values())


def _finished(fn: Callable[..., Any], *args: Any) -> concurrent.futures.Future:
    """fn(*args) run now, as a finished future (its exception kept for result())."""
    future: concurrent.futures.Future = concurrent.futures.Future()
    try:
        future.set_result(fn(*args))
    except Exception as err:  # noqa: BLE001 - re-raised by result(), as a pool's future would
        future.set_exception(err)
    return future


class Rollouts:
    """Runs a batch's episodes on `workers` processes (1: in this one)."""

    def __init__(self, workers: int = 1):
        if not isinstance(workers, int) or workers < 1:
            raise ValueError(f"workers must be a positive integer, got {workers!r}")
        self.workers = workers
        self._pool: Optional[concurrent.futures.ProcessPoolExecutor] = None
        if workers > 1:
            # spawn: the trainer holds PyTorch threads, which a fork would copy mid-state.
            context = multiprocessing.get_context("spawn")
            self._batch_complete = context.Event()
            threads = max(1, len(os.sched_getaffinity(0)) // workers)
            self._pool = concurrent.futures.ProcessPoolExecutor(workers, mp_context=context, initializer=_init_worker,
                                                                initargs=(self._batch_complete, threads))

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(cancel_futures=True)
            self._pool = None

    def batch(self, iteration_seed: int, worlds: Sequence[str], robots: Tuple[int, int], target_steps: int,
              policy_path: Path, duration_s: float, params: Dict[str, Dict[str, Any]]) -> List[Dict[str, Any]]:
        """Episodes 0, 1, ... of the iteration until their decisions reach target_steps, in order."""
        policy_bytes = Path(policy_path).read_bytes()
        task = (str(policy_path), policy_bytes, duration_s, params)
        if self._pool is None:  # each episode runs as it is submitted: exactly the batch's
            done, _ = gather_in_order(lambda index: _finished(
                run_episode_spec, episode_spec(iteration_seed, index, worlds, robots), *task), steps_of,
                target_steps, 1)
            return done
        done, running = gather_in_order(lambda index: self._pool.submit(
            run_episode_spec, episode_spec(iteration_seed, index, worlds, robots), *task), steps_of, target_steps,
            self.workers)
        # Episodes past the batch's end are dropped: each stops at its next step (or before it starts:
        # the pool queues tasks ahead, so cancel() seldom applies). Every one has ended before the flag
        # is cleared for the next batch, also when the wait is interrupted.
        self._batch_complete.set()
        try:
            for future in running:
                future.cancel()
            concurrent.futures.wait(running)
        finally:
            self._batch_complete.clear()
        return done
