"""A Gymnasium single-agent view of the RL environment, for one-robot studies."""
from __future__ import annotations

from typing import Any, Dict, Optional

import gymnasium

from ..config import EpisodeConfig
from ..errors import DexploreError
from .marvel_env import MarvelParallelEnv, RewardParams


class MarvelGymEnv(gymnasium.Env):
    """One robot exploring alone: the ParallelEnv with ``robots = 1``.

    Same observation dict, action (a node index) and reward as
    MarvelParallelEnv; every step is a decision of the robot."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(self, config: Optional[EpisodeConfig] = None, reward: RewardParams = RewardParams(),
                 render_mode: Optional[str] = None, **overrides):
        robots = overrides.pop("robots", None)
        if robots not in (None, 1) or (config is not None and config.robots != 1 and robots is None):
            raise DexploreError("MarvelGymEnv is one robot; use MarvelParallelEnv for teams")
        self._env = MarvelParallelEnv(config, reward, render_mode=render_mode, robots=1, **overrides)
        self.render_mode = render_mode
        self._agent = self._env.possible_agents[0]
        self.observation_space = self._env.observation_space(self._agent)
        self.action_space = self._env.action_space(self._agent)

    def reset(self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None):
        super().reset(seed=seed)
        obs, infos = self._env.reset(seed=seed, options=options)
        return obs[self._agent], infos[self._agent]

    def step(self, action):
        obs, rewards, terminations, truncations, infos = self._env.step({self._agent: action})
        return (obs[self._agent], rewards[self._agent], terminations[self._agent], truncations[self._agent],
                infos[self._agent])

    def render(self):
        return self._env.render()

    @property
    def episode(self):
        return self._env.episode
