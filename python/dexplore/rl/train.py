"""Training the MARVEL-style policy: PPO with one shared policy for every robot.

Rollouts run in MarvelParallelEnv with the current policy exported to a .npz
and scored by the C++ (Eigen) inference, exactly what `--method marvel` runs;
PyTorch only computes values and gradients on the collected batch. Each
agent's decisions form its own semi-Markov trajectory: the reward of a
decision is what the agent earned until its next decision (summed), and the
next decision's value is discounted by gamma_per_s ** (elapsed seconds). An
episode's end, the time limit included, is terminal (value 0): the
observation has no clock, so a truncation bootstrap would guess anyway. Curriculum: open worlds with small teams
first, then forest, urban, tunnel and indoor, with team sizes up to 5, on random
world seeds >= 1000 (evaluation uses seeds 1-10, never seen in training). Each
world kind brings its own defaults, so indoor episodes have TurtleBot3s (the
indoor world's profile: 0.22 m/s, a 1.5 m lidar).

Everything lands in OUT: train_config.json, checkpoint.pt (after every
iteration, written atomically), policy.npz (the latest policy),
learning_curve.csv and learning_curve.png. --resume continues from the
checkpoint; the random streams are saved with it, so a resumed run equals an
uninterrupted one. --workers N runs the rollouts in N processes (rl/rollout.py:
each episode is fixed by the iteration's seed and its index), and the run is
the same for any N (tested with 1 and 2; the update's thread count follows N,
see Trainer)."""
from __future__ import annotations

import csv
import dataclasses
import io
import json
import math
import os
import time
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence

import numpy as np

try:
    import torch
except ImportError as err:  # pragma: no cover - exercised only without the extra
    raise ImportError("dexplore train needs PyTorch: pip install 'dexplore[learn]'") from err

from ..errors import DexploreError
from ..io import write_atomic
from ..policy_file import FEATURE_NAMES
from .rollout import Rollouts
from .model import MarvelNet, export_npz

#: World kinds and team sizes by stage; a stage starts at this fraction of the steps.
CURRICULUM = (
    (0.00, ("open",), (1, 3)),
    (0.10, ("open", "forest"), (2, 4)),
    (0.25, ("forest", "urban", "tunnel", "indoor"), (2, 5)),
    (0.55, ("open", "forest", "urban", "tunnel", "indoor"), (3, 5)),
)
CURVE_FIELDS = ("iteration", "steps", "wall_s", "stage", "episodes", "episode_return", "decision_reward",
                "coverage", "t95_reached", "policy_loss", "value_loss", "entropy", "approx_kl")


@dataclasses.dataclass
class TrainConfig:
    steps: int = 1_000_000             # agent decisions in all, at least (batches are whole episodes)
    steps_per_iteration: int = 4096    # decisions per PPO batch
    duration_s: float = 300.0          # training episode length, simulated seconds
    hidden: int = 32
    lr: float = 5e-4
    gamma_per_s: float = 0.98
    gae_lambda: float = 0.95
    clip: float = 0.2
    epochs: int = 4
    minibatch: int = 512
    entropy_coef: float = 0.005
    value_coef: float = 0.5
    max_grad_norm: float = 0.5
    seed: int = 0
    worlds: Optional[Sequence[str]] = None  # fixed world list instead of the curriculum (e.g. tests)
    robots: Optional[Sequence[int]] = None  # fixed team-size range [lo, hi] instead of the curriculum
    params: Dict[str, Dict[str, Any]] = dataclasses.field(default_factory=dict)  # episode overrides

    def validate(self) -> None:
        for name in ("steps", "steps_per_iteration", "epochs", "minibatch", "hidden"):
            if not isinstance(getattr(self, name), int) or getattr(self, name) < 1:
                raise DexploreError(f"train {name} must be a positive integer, got {getattr(self, name)!r}")
        for name in ("duration_s", "lr"):
            if not getattr(self, name) > 0:
                raise DexploreError(f"train {name} must be > 0, got {getattr(self, name)!r}")
        for name in ("gamma_per_s", "gae_lambda"):
            if not 0 < getattr(self, name) <= 1:
                raise DexploreError(f"train {name} must be in (0, 1], got {getattr(self, name)!r}")


def _jsonable(value):
    """A config value as JSON sees it (tuples and lists alike)."""
    return json.loads(json.dumps(value))


def stage_of(progress: float, cfg: TrainConfig):
    """(stage index, world kinds, (min, max) robots) at a fraction of training."""
    index = max(i for i, (start, _, _) in enumerate(CURRICULUM) if progress >= start)
    _, worlds, robots = CURRICULUM[index]
    if cfg.worlds:
        worlds = tuple(cfg.worlds)
    if cfg.robots:
        robots = (int(cfg.robots[0]), int(cfg.robots[-1]))
    return index, worlds, robots


def advantages(values: np.ndarray, rewards: np.ndarray, times: np.ndarray, end_t: float, cfg: TrainConfig):
    """GAE over one agent's decisions; the last one ends the trajectory (bootstrap 0)."""
    k = len(rewards)
    adv = np.zeros(k)
    last = 0.0
    for j in reversed(range(k)):
        dt = (times[j + 1] if j + 1 < k else end_t) - times[j]
        g = cfg.gamma_per_s ** max(dt, 0.0)
        next_v = values[j + 1] if j + 1 < k else 0.0
        delta = rewards[j] + g * next_v - values[j]
        last = delta + g * cfg.gae_lambda * last
        adv[j] = last
    return adv


class Trainer:
    def __init__(self, out: "str | Path", cfg: TrainConfig, resume: bool = False, progress: bool = True,
                 workers: int = 1, update_threads: Optional[int] = None):
        """`update_threads`: PyTorch's threads for the PPO update (default: min(workers, cores this
        process may run on); the workers wait during the update, and one worker keeps one thread,
        since a second would only spin against whatever else the machine runs). On this machine
        the weights were the same to the bit on 1 and 2 threads (test_rl compares them), but
        nothing promises that for every shape and library, so a resumed run keeps the thread
        count of its checkpoint unless one is given."""
        cfg.validate()
        if not isinstance(workers, int) or isinstance(workers, bool) or workers < 1:
            raise DexploreError(f"train --workers must be a positive integer, got {workers!r}")
        if update_threads is not None and (not isinstance(update_threads, int) or isinstance(update_threads, bool)
                                           or update_threads < 1):
            raise DexploreError(f"update_threads must be a positive integer, got {update_threads!r}")
        self.workers = workers  # rollout processes; the run is the same for any count (rl/rollout.py)
        self.out = Path(out)
        self.cfg = cfg
        self.progress = progress
        self.checkpoint = self.out / "checkpoint.pt"
        if self.checkpoint.exists() and not resume:
            raise DexploreError(f"{self.out} already holds a training run (checkpoint.pt); pass --resume to continue "
                                "it or choose another --out")
        if resume and not self.checkpoint.exists():
            raise DexploreError(f"nothing to resume: {self.checkpoint} does not exist; drop --resume to start")
        self.out.mkdir(parents=True, exist_ok=True)
        self.update_threads = update_threads if update_threads is not None else \
            min(workers, len(os.sched_getaffinity(0)))
        torch.set_num_threads(self.update_threads)
        torch.manual_seed(cfg.seed)  # before the model: its initial weights come from this stream
        self.model = MarvelNet(len(FEATURE_NAMES), cfg.hidden)
        self.optim = torch.optim.Adam(self.model.parameters(), lr=cfg.lr)
        self.rng = np.random.default_rng(cfg.seed)
        self.iteration, self.steps, self.wall_s = 0, 0, 0.0
        self.curve: List[Dict[str, Any]] = []
        if resume:
            self._load(threads_given=update_threads is not None)
        else:
            write_atomic(self.out / "train_config.json", json.dumps(dataclasses.asdict(cfg), indent=2) + "\n")

    # -- persistence --------------------------------------------------------------------------
    def _save(self) -> None:
        # Only what torch.load(weights_only=True) reads back: tensors, dicts, lists, numbers and strings.
        state = {"model": self.model.state_dict(), "optim": self.optim.state_dict(), "iteration": self.iteration,
                 "steps": self.steps, "wall_s": self.wall_s, "rng": self.rng.bit_generator.state,
                 "torch_rng": torch.get_rng_state(), "config": dataclasses.asdict(self.cfg),
                 "update_threads": self.update_threads}
        buffer = io.BytesIO()
        torch.save(state, buffer)
        export_npz(self.model, self.out / "policy.npz")
        self._write_curve()
        write_atomic(self.checkpoint, buffer.getvalue())  # last: the checkpoint never runs ahead of the curve

    def _load(self, threads_given: bool) -> None:
        try:
            # weights_only: tensors and plain containers only (what _save writes), so a checkpoint cannot run
            # code when it is read; a pickled object in it is refused as unreadable.
            state = torch.load(self.checkpoint, weights_only=True)
        except Exception as err:  # noqa: BLE001 - any unreadable checkpoint gets the same advice
            raise DexploreError(f"{self.checkpoint} is unreadable ({err}); remove it to start over") from None
        saved = dict(state.get("config", {}))
        mine = dataclasses.asdict(self.cfg)
        differ = sorted(k for k in mine if k != "steps" and _jsonable(saved.get(k)) != _jsonable(mine[k]))
        if differ:
            raise DexploreError(f"{self.checkpoint} was trained with other settings ({', '.join(differ)}); resume "
                                "with its train_config.json (only --steps may change) or start a new --out")
        try:
            self.model.load_state_dict(state["model"])
            self.optim.load_state_dict(state["optim"])
        except (RuntimeError, KeyError, ValueError) as err:
            raise DexploreError(f"{self.checkpoint} does not fit this network ({err}); remove it to start over") \
                from None
        self.iteration, self.steps, self.wall_s = state["iteration"], state["steps"], state["wall_s"]
        self.rng.bit_generator.state = state["rng"]
        torch.set_rng_state(state["torch_rng"])
        saved_threads = state.get("update_threads")  # absent in checkpoints from before it was kept (1 thread)
        if not threads_given:  # an explicit count wins over the checkpoint's
            self.update_threads = int(saved_threads) if saved_threads else 1
            torch.set_num_threads(self.update_threads)
        curve_path = self.out / "learning_curve.csv"
        if curve_path.exists():
            with open(curve_path, newline="") as f:
                rows = list(csv.DictReader(f))
            # Rows past the checkpoint (a kill between the two writes) are redone, not duplicated.
            self.curve = [r for r in rows if int(r["iteration"]) <= self.iteration]

    def _write_curve(self) -> None:
        text = io.StringIO()
        writer = csv.DictWriter(text, fieldnames=CURVE_FIELDS)
        writer.writeheader()
        for row in self.curve:
            writer.writerow({k: row[k] for k in CURVE_FIELDS})
        write_atomic(self.out / "learning_curve.csv", text.getvalue())

    # -- the loop -----------------------------------------------------------------------------
    def run(self) -> Path:
        cfg = self.cfg
        bar = None
        self.rollouts = Rollouts(self.workers)
        if self.progress:
            from tqdm import tqdm

            bar = tqdm(total=cfg.steps, initial=self.steps, unit="step", desc="train marvel", dynamic_ncols=True)
        try:
            while self.steps < cfg.steps:
                t0 = time.perf_counter()
                row = self._iteration()
                self.wall_s += time.perf_counter() - t0
                row["wall_s"] = round(self.wall_s, 2)
                self.curve.append(row)
                self._save()
                if bar is not None:
                    # Batches are whole episodes, so the last one overshoots --steps: the bar's
                    # total follows, instead of tqdm dropping it.
                    bar.total = max(bar.total, row["steps"])
                    bar.update(row["steps"] - bar.n)
                    bar.set_postfix(stage=row["stage"], ret=f"{row['episode_return']:.2f}",
                                    cov=f"{row['coverage']:.2f}")
        finally:
            self.rollouts.close()
            if bar is not None:
                bar.close()
        plot_curve(self.out / "learning_curve.csv", self.out / "learning_curve.png")
        return self.out / "policy.npz"

    def _iteration(self) -> Dict[str, Any]:
        cfg = self.cfg
        stage, worlds, robots = stage_of(self.steps / cfg.steps, cfg)
        policy_path = export_npz(self.model, self.out / ".rollout_policy.npz")
        iteration_seed = int(self.rng.integers(2**63 - 1))  # decides every episode of the batch
        batch = self.rollouts.batch(iteration_seed, worlds, robots, cfg.steps_per_iteration, policy_path,
                                    cfg.duration_s, cfg.params)
        xs, ms, acts, logps, advs, rets = [], [], [], [], [], []
        episodes, returns, coverages, reached, decision_rewards = 0, [], [], [], []
        collected = 0
        for ep in batch:
            episodes += 1
            returns.append(ep["return"])
            coverages.append(ep["coverage"])
            reached.append(1.0 if ep["t95"] >= 0 else 0.0)
            for tr in ep["traj"]:
                k = len(tr["a"])
                if k == 0:
                    continue
                x = torch.as_tensor(np.stack(tr["x"]))
                m = torch.as_tensor(np.stack(tr["m"]))
                with torch.no_grad():
                    _, v = self.model(x, m)
                r = np.asarray(tr["r"])
                a = advantages(v.numpy().astype(np.float64), r, np.asarray(tr["t"]), ep["end_t"], cfg)
                xs.append(x)
                ms.append(m)
                acts.append(torch.as_tensor(tr["a"]))
                logps.append(torch.as_tensor(tr["logp"], dtype=torch.float32))
                advs.append(torch.as_tensor(a, dtype=torch.float32))
                rets.append(torch.as_tensor(a + v.numpy(), dtype=torch.float32))
                decision_rewards.extend(tr["r"])
                collected += k
        stats = self._update(torch.cat(xs), torch.cat(ms), torch.cat(acts), torch.cat(logps), torch.cat(advs),
                             torch.cat(rets))
        self.iteration += 1
        self.steps += collected
        return {"iteration": self.iteration, "steps": self.steps, "stage": stage, "episodes": episodes,
                "episode_return": float(np.mean(returns)), "decision_reward": float(np.mean(decision_rewards)),
                "coverage": float(np.mean(coverages)), "t95_reached": float(np.mean(reached)), **stats}

    def _update(self, x, m, a, old_logp, adv, ret) -> Dict[str, float]:
        cfg = self.cfg
        adv = (adv - adv.mean()) / (adv.std(unbiased=False) + 1e-8)  # finite for a one-sample batch
        n = len(a)
        totals = {"policy_loss": 0.0, "value_loss": 0.0, "entropy": 0.0, "approx_kl": 0.0}
        batches = 0
        for _ in range(cfg.epochs):
            order = torch.as_tensor(self.rng.permutation(n))
            for start in range(0, n, cfg.minibatch):
                idx = order[start:start + cfg.minibatch]
                logits, value = self.model(x[idx], m[idx])
                logits = logits.masked_fill(~m[idx], -1e9)  # finite for the distribution's entropy
                dist = torch.distributions.Categorical(logits=logits)
                logp = dist.log_prob(a[idx])
                ratio = torch.exp(logp - old_logp[idx])
                surrogate = torch.min(ratio * adv[idx], torch.clamp(ratio, 1 - cfg.clip, 1 + cfg.clip) * adv[idx])
                policy_loss = -surrogate.mean()
                value_loss = ((value - ret[idx]) ** 2).mean()
                entropy = dist.entropy().mean()
                loss = policy_loss + cfg.value_coef * value_loss - cfg.entropy_coef * entropy
                self.optim.zero_grad()
                loss.backward()
                torch.nn.utils.clip_grad_norm_(self.model.parameters(), cfg.max_grad_norm)
                self.optim.step()
                totals["policy_loss"] += float(policy_loss.detach())
                totals["value_loss"] += float(value_loss.detach())
                totals["entropy"] += float(entropy.detach())
                totals["approx_kl"] += float((old_logp[idx] - logp).detach().mean())
                batches += 1
        return {k: v / max(batches, 1) for k, v in totals.items()}


def plot_curve(csv_path: Path, png_path: Path) -> Path:
    """The learning curve: episode return and coverage against steps."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    with open(csv_path, newline="") as f:
        rows = list(csv.DictReader(f))
    steps = [int(r["steps"]) for r in rows]
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 3.6))
    ax1.plot(steps, [float(r["episode_return"]) for r in rows], lw=1.2)
    ax1.set_xlabel("agent decisions")
    ax1.set_ylabel("episode return (per robot)")
    ax2.plot(steps, [float(r["coverage"]) for r in rows], lw=1.2, label="final coverage")
    ax2.plot(steps, [float(r["t95_reached"]) for r in rows], lw=1.0, label="T95 reached")
    ax2.set_xlabel("agent decisions")
    ax2.set_ylim(0, 1.02)
    ax2.legend(loc="lower right")
    for prev, row in zip(rows, rows[1:]):  # curriculum stage changes
        if row["stage"] != prev["stage"]:
            for ax in (ax1, ax2):
                ax.axvline(int(row["steps"]), color="0.7", lw=0.8, ls="--")
    fig.suptitle("marvel: PPO learning curve")
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=120)
    plt.close(fig)
    return write_atomic(png_path, buffer.getvalue())
