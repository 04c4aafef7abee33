"""dexplore: decentralized multi-robot exploration (DMCE, PPI, multi-hop gossip, baselines).

A few lines run an episode::

    import dexplore
    from dexplore.plots import plot_episode
    result = dexplore.run_episode(dexplore.EpisodeConfig(env="forest", robots=5, method="frontier", seed=1))
    result.metrics["coverage_final"], result.coverage, result.knowledge
    out = result.save("runs/demo")   # metrics.json, timeseries.csv
    plot_episode(result, out / "episode.png")
"""
from . import _core
from .config import EpisodeConfig
from .episode import EpisodeResult, build_episode, run_episode
from .errors import DexploreError
from .worlds import World, make_world, world_kinds

__version__ = _core.__version__


def method_names():
    """Every method name accepted by EpisodeConfig.method."""
    return list(_core.method_names())


__all__ = [
    "DexploreError", "EpisodeConfig", "EpisodeResult", "World", "__version__", "build_episode", "make_world",
    "method_names", "run_episode", "world_kinds",
]
