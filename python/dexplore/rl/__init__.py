"""dexplore.rl: the learned baseline (marvel) and the RL environment it is trained in.

- ``parallel_env(**kwargs)``, ``env(**kwargs)``: the environment by PettingZoo's convention, as a
  ParallelEnv (MarvelParallelEnv(**kwargs)) and as an AECEnv (``parallel_to_aec`` of it) (``rl`` extra).
- ``marvel_env``: MarvelParallelEnv, a PettingZoo ParallelEnv over the C++ episode, and RewardParams.
- ``gym_env``: MarvelGymEnv, a Gymnasium single-robot wrapper (``rl`` extra), registered as
  ``gymnasium.make("dexplore/Marvel-v0", ...)`` once ``dexplore.rl`` is imported.
- ``model``, ``train``: the PyTorch network and PPO training (``learn`` extra; ``dexplore train marvel``).

The policy file (FEATURE_NAMES, shipped_policy_path, load_policy; no extra needed) is
``dexplore.policy_file``, re-exported here. Submodules are imported on use, so
``import dexplore.rl`` needs none of the extras."""
from ..policy_file import FEATURE_NAMES, load_policy, shipped_policy_path

__all__ = ["FEATURE_NAMES", "GYM_ID", "load_policy", "shipped_policy_path", "parallel_env", "env", "MarvelParallelEnv",
           "MarvelGymEnv", "RewardParams"]


def parallel_env(**kwargs):
    """MarvelParallelEnv(**kwargs): ``config``, ``reward`` and any EpisodeConfig field (env, robots, ...)."""
    from .marvel_env import MarvelParallelEnv

    return MarvelParallelEnv(**kwargs)


def env(**kwargs):
    """The same environment as a PettingZoo AECEnv (parallel_to_aec): agents act in turn; the last one's step runs
    the world."""
    from pettingzoo.utils.conversions import parallel_to_aec

    return parallel_to_aec(parallel_env(**kwargs))


#: The Gymnasium id of the one-robot view (MarvelGymEnv): gymnasium.make(GYM_ID, env="forest", ...).
GYM_ID = "dexplore/Marvel-v0"

try:  # registered once gymnasium is there (the rl extra); `import dexplore.rl` needs no extra
    import gymnasium as _gymnasium
except ImportError:  # pragma: no cover - without the rl extra
    pass
else:
    if GYM_ID not in _gymnasium.registry:
        _gymnasium.register(id=GYM_ID, entry_point="dexplore.rl.gym_env:MarvelGymEnv")


def __getattr__(name):
    if name in ("MarvelParallelEnv", "RewardParams"):
        from . import marvel_env

        return getattr(marvel_env, name)
    if name == "MarvelGymEnv":
        from .gym_env import MarvelGymEnv

        return MarvelGymEnv
    raise AttributeError(name)
