"""dexplore.rl.marvel_env: a PettingZoo ParallelEnv over the C++ episode (the learned baseline's world).

Every robot runs the ``marvel`` planner under external control: when its
decision is due (no goal, goal reached, ``marvel.replan_period_s`` elapsed,
stuck) it builds its candidate-viewpoint graph and waits. ``step`` hands the
waiting robots their chosen nodes, then runs the simulator until some robot
waits again or the episode ends. What the policy sees and does here is
exactly what ``--method marvel`` and dexplored do onboard, where the Eigen
network chooses instead.

Observation (per agent, a dict):
    features      (K, F) float32  node features (FEATURE_NAMES), zero on padding
    action_mask   (K,) int8       1 for a real node (real nodes come first)
    needs_action  int             1 if this agent's action is used at this step
Action: a node index in [0, K). An index at or past the agent's node count
wraps onto its real nodes (index mod count), so any sample of the action
space is valid; agents with needs_action 0 are ignored.
Reward: see RewardParams. Terminations: the world is explored (coverage >=
episode.stop_coverage); truncations: the time limit.
"""
from __future__ import annotations

import dataclasses
import functools
from typing import Any, Dict, List, Optional

import numpy as np

try:
    from gymnasium import spaces
    from pettingzoo import ParallelEnv
except ImportError as err:  # pragma: no cover - exercised only without the extra
    raise ImportError("dexplore.rl needs PettingZoo and Gymnasium: pip install 'dexplore[rl]'") from err

from .. import _core
from ..config import EpisodeConfig
from ..episode import build_episode, collect
from ..errors import DexploreError
from ..policy_file import FEATURE_NAMES
from ..worlds import make_world


@dataclasses.dataclass(frozen=True)
class RewardParams:
    """Reward of agent i over one step (all areas in sensor disks, pi r^2 of the lidar):

        r_i = gain_weight * (own_share * first_i + (1 - own_share) * team_new / N)
              - time_cost_per_s * dt - overlap_weight * late_i

    first_i: explorable area robot i observed first this step (its share of
    the team's information gain); team_new: area the team observed first this
    step (sum of first_i); late_i: area robot i observed after another robot
    had (its share of lifetime overlap); dt: simulated seconds of the step;
    N: team size."""

    gain_weight: float = 1.0
    own_share: float = 0.5
    time_cost_per_s: float = 0.01
    overlap_weight: float = 0.25

    def __post_init__(self):
        for name in ("gain_weight", "time_cost_per_s", "overlap_weight"):
            value = getattr(self, name)
            if not (isinstance(value, (int, float)) and np.isfinite(value) and value >= 0):
                raise DexploreError(f"reward {name} must be a finite number >= 0, got {value!r}")
        if not (0.0 <= self.own_share <= 1.0):
            raise DexploreError(f"reward own_share must be in [0, 1], got {self.own_share!r}")


class MarvelParallelEnv(ParallelEnv):
    """Decentralized exploration as a PettingZoo ParallelEnv (see the module doc).

    ``config`` fixes the world, team size, duration, comms and every
    parameter (its method is replaced by ``marvel``); ``reset(seed=s)`` runs
    the episode of seed s (world, starts and radio), ``reset()`` the next seed."""

    metadata = {"name": "dexplore_marvel_v0", "render_modes": ["rgb_array"], "render_fps": 4,
                "is_parallelizable": True}

    def __init__(self, config: Optional[EpisodeConfig] = None, reward: RewardParams = RewardParams(),
                 render_mode: Optional[str] = None, **overrides):
        if render_mode not in (None, "rgb_array"):
            raise DexploreError(f"render_mode={render_mode!r}: the environment renders 'rgb_array' (or None)")
        self.render_mode = render_mode  # PettingZoo's wrappers (parallel_to_aec) read it
        cfg = dataclasses.replace(config) if config is not None else EpisodeConfig()
        for key, value in overrides.items():
            if not hasattr(cfg, key):
                raise DexploreError(f"unknown environment setting '{key}'; use an EpisodeConfig field")
            if key == "method" and value != "marvel":
                raise DexploreError(f"method={value!r}: the RL environment steers marvel robots only; drop method "
                                    "(the environment sets method='marvel')")
            setattr(cfg, key, value)
        cfg.method = "marvel"
        cfg.validate()
        self.config = cfg
        self.reward_params = reward
        _, method_params = cfg.lower(None)
        self.max_nodes = int(method_params.marvel.max_nodes)
        self.possible_agents = [f"robot_{i}" for i in range(cfg.robots)]
        self.agents: List[str] = []
        self._next_seed = int(cfg.seed)
        self._episode = None
        self.decisions = 0  # agent decisions taken (actions used) since construction

    # -- spaces -------------------------------------------------------------------------------
    @functools.lru_cache(maxsize=None)
    def observation_space(self, agent: str) -> spaces.Dict:
        k, f = self.max_nodes, len(FEATURE_NAMES)
        return spaces.Dict({
            "features": spaces.Box(low=-1.0, high=3.0, shape=(k, f), dtype=np.float32),
            "action_mask": spaces.Box(low=0, high=1, shape=(k,), dtype=np.int8),
            "needs_action": spaces.Discrete(2),
        })

    @functools.lru_cache(maxsize=None)
    def action_space(self, agent: str) -> spaces.Discrete:
        return spaces.Discrete(self.max_nodes)

    @property
    def state_space(self) -> spaces.Box:
        """The global state (a centralised critic's input): every agent's node features, stacked."""
        k, f = self.max_nodes, len(FEATURE_NAMES)
        return spaces.Box(low=-1.0, high=3.0, shape=(len(self.possible_agents), k, f), dtype=np.float32)

    def state(self) -> np.ndarray:
        """Every agent's latest node features, (robots, K, F), in possible_agents order (zero before reset)."""
        out = np.zeros(self.state_space.shape, np.float32)
        if self._episode is not None:
            for i, agent in enumerate(self.possible_agents):
                out[i] = self._obs[agent]["features"]
        return out

    # -- the loop -----------------------------------------------------------------------------
    def reset(self, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None):
        if seed is not None:
            self._next_seed = int(seed)
        cfg = dataclasses.replace(self.config, seed=self._next_seed)
        self._next_seed += 1
        world = make_world(cfg.env, seed=cfg.seed, resolution_m=cfg.resolution_m,
                           height_band_m=cfg.height_band_m, size_m=cfg.world_size_m)
        self._episode, self.world = build_episode(cfg, world, policy=False)
        ep = self._episode
        self.seed_used = cfg.seed
        self._planners = [_core.marvel_planner(ep, i) for i in range(cfg.robots)]
        for p in self._planners:
            p.external = True
        tracker = ep.coverage_tracker
        cell_m2 = float(world.truth.geometry.resolution) ** 2
        lidar_range = ep.params.robot.lidar.range_m
        self._disk_cells = np.pi * lidar_range * lidar_range / cell_m2
        empty = {"features": np.zeros((self.max_nodes, len(FEATURE_NAMES)), np.float32),
                 "action_mask": np.zeros(self.max_nodes, np.int8), "needs_action": 0}
        self._obs = {a: dict(empty) for a in self.possible_agents}
        self.agents = list(self.possible_agents)
        self._waiting = self._advance()
        # Rewards count from here: what the first ticks observed belongs to no action.
        self._first, self._late = tracker.first_late_counts(cfg.robots).astype(float)
        self._time = ep.time_s
        observations = self._observations()
        return observations, self._infos()

    def step(self, actions: Dict[str, Any]):
        if self._episode is None:
            raise DexploreError("step() before reset(); call reset() first")
        if not self.agents:
            raise DexploreError("step() after the episode ended; call reset()")
        for i in self._waiting:
            agent = self.possible_agents[i]
            if agent not in actions:
                raise DexploreError(f"no action for {agent}, which needs one (needs_action = 1)")
            count = int(self._obs[agent]["action_mask"].sum())
            self._planners[i].set_action(int(actions[agent]) % count)
            self.decisions += 1
        ep = self._episode
        self._waiting = self._advance()
        rewards = self._rewards()
        done = ep.done
        explored = done and ep.coverage_tracker.coverage >= ep.params.stop_coverage
        terminations = {a: bool(explored) for a in self.agents}
        truncations = {a: bool(done and not explored) for a in self.agents}
        observations = self._observations()
        infos = self._infos()
        if done:
            self.agents = []
        return observations, rewards, terminations, truncations, infos

    def _advance(self) -> List[int]:
        """Steps the simulator until a robot waits for its action or the episode ends."""
        return list(_core.marvel_step_until_waiting(self._episode))

    def _observations(self) -> Dict[str, Dict[str, Any]]:
        waiting = set(self._waiting)
        for i, agent in enumerate(self.possible_agents):
            obs = self._obs[agent]
            if i in waiting:
                graph = self._planners[i].graph()
                obs = {"features": graph["features"], "action_mask": graph["mask"].astype(np.int8), "needs_action": 1}
                self._obs[agent] = obs
            elif obs["needs_action"]:
                obs = dict(obs, needs_action=0)
                self._obs[agent] = obs
        return {a: self._obs[a] for a in self.agents}

    def _rewards(self) -> Dict[str, float]:
        ep, p = self._episode, self.reward_params
        tracker = ep.coverage_tracker
        n = len(self.possible_agents)
        first, late = tracker.first_late_counts(n).astype(float)
        d_first, d_late = (first - self._first) / self._disk_cells, (late - self._late) / self._disk_cells
        team_new = d_first.sum()
        dt = ep.time_s - self._time
        self._first, self._late, self._time = first, late, ep.time_s
        r = (p.gain_weight * (p.own_share * d_first + (1.0 - p.own_share) * team_new / n)
             - p.time_cost_per_s * dt - p.overlap_weight * d_late)
        return {a: float(r[i]) for i, a in enumerate(self.possible_agents) if a in self.agents}

    def _infos(self) -> Dict[str, Dict[str, Any]]:
        t = self._episode.time_s
        waiting = set(self._waiting)
        return {a: {"needs_action": i in waiting, "time_s": t} for i, a in enumerate(self.possible_agents)
                if a in self.agents}

    # -- extras -------------------------------------------------------------------------------
    @property
    def episode(self):
        """The C++ Episode of the current run (metrics(), team_map(), ...)."""
        return self._episode

    def metrics(self) -> Dict[str, Any]:
        """The current run's metrics, as ``dexplore.run_episode`` reports them (``None`` where a
        threshold was not reached; wall-clock fields measure nothing here and are 0)."""
        if self._episode is None:
            raise DexploreError("metrics(): no episode yet; call reset() first")
        cfg = dataclasses.replace(self.config, seed=self.seed_used)
        return collect(cfg, self.world, self._episode, wall_s=0.0, core_s=0.0).metrics

    def waiting_agents(self) -> List[str]:
        """The agents whose action the next step uses."""
        return [self.possible_agents[i] for i in self._waiting]

    def render(self) -> Optional[np.ndarray]:
        """render_mode "rgb_array": the team map with the robots' trajectories, (H, W, 3) uint8 (as the
        middle panel of episode.png); None without a render mode."""
        if self.render_mode is None:
            return None
        if self._episode is None:
            raise DexploreError("render(): no episode yet; call reset() first")
        from ..plots import draw_team_map_rgb

        return draw_team_map_rgb(self._episode, self.world)

    def close(self):
        self._episode = None
