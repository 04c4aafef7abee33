"""One process per robot on real LCM: ``dexplore swarm`` starts N ``dexplored``
daemons and a world process that simulates motion and lidar and acts as the
radio (see :mod:`dexplore.swarm.world`); with ``--lockstep`` the world is the
C++ Episode of ``dexplore run`` itself (see :mod:`dexplore.swarm.lockstep`)."""
from .binaries import find_dexplored, lcm_tool
from .launcher import DEFAULT_LCM_URL, SwarmConfig, SwarmResult, parse_kill, run_swarm
from .lockstep import run_lockstep
from .netns import inside_private_net, private_net_command, private_net_unavailable, run_in_private_net

__all__ = [
    "DEFAULT_LCM_URL", "SwarmConfig", "SwarmResult", "find_dexplored", "inside_private_net", "lcm_tool",
    "parse_kill", "private_net_command", "private_net_unavailable", "run_in_private_net", "run_lockstep", "run_swarm",
]
