"""One process per robot on real LCM: ``dexplore swarm`` starts N ``dexplored``
daemons and a world process, the C++ Episode of ``dexplore run`` (motion,
lidar, the radio, the metrics) stepping over LCM ports: free-running by
default (see :mod:`dexplore.swarm.world`), tick by tick with ``--lockstep``
(see :mod:`dexplore.swarm.lockstep`)."""
from .binaries import find_dexplored, lcm_tool
from .launcher import (DEFAULT_LCM_URL, DEFAULT_ROBOT_LCM_URL, SwarmConfig, SwarmResult, parse_kill, parse_restart,
                       run_swarm)
from .lockstep import run_lockstep
from .netns import (inside_private_net, private_net_command, private_net_unavailable, run_in_private_net,
                    start_in_private_net)

__all__ = [
    "DEFAULT_LCM_URL", "DEFAULT_ROBOT_LCM_URL", "SwarmConfig", "SwarmResult", "find_dexplored", "inside_private_net", "lcm_tool",
    "parse_kill", "parse_restart", "private_net_command", "private_net_unavailable", "run_in_private_net", "run_lockstep", "run_swarm",
    "start_in_private_net",
]
