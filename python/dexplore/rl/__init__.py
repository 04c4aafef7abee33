"""dexplore.rl: the learned baseline (marvel) and the RL environment it is trained in.

- ``env``: MarvelParallelEnv, a PettingZoo ParallelEnv over the C++ episode (``rl`` extra).
- ``gym_env``: MarvelGymEnv, a Gymnasium single-robot wrapper (``rl`` extra).
- ``model``, ``train``: the PyTorch network and PPO training (``learn`` extra; ``dexplore train marvel``).

The policy file (FEATURE_NAMES, shipped_policy_path, load_policy; no extra needed) is
``dexplore.policy_file``, re-exported here. Submodules are imported on use, so
``import dexplore.rl`` needs none of the extras."""
from ..policy_file import FEATURE_NAMES, load_policy, shipped_policy_path

__all__ = ["FEATURE_NAMES", "load_policy", "shipped_policy_path", "MarvelParallelEnv", "MarvelGymEnv",
           "RewardParams"]


def __getattr__(name):
    if name in ("MarvelParallelEnv", "RewardParams"):
        from . import env

        return getattr(env, name)
    if name == "MarvelGymEnv":
        from .gym_env import MarvelGymEnv

        return MarvelGymEnv
    raise AttributeError(name)
