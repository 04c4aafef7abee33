"""Seeing an episode: Foxglove recordings (MCAP), a live Foxglove server, and
animations. Every source (a simulated episode, an LCM log of a swarm) becomes
the same stream of :class:`~dexplore.viz.scene.SceneFrame` objects, and every
output reads only those frames, so a real run is viewed exactly like a
simulated one.

- ``scene``: the frames (what is shown) and the channel layout (where);
- ``from_episode`` / ``from_lcmlog``: the two sources;
- ``foxglove_out``: frames -> Foxglove messages on channels (MCAP file or live server);
- ``record``, ``live``, ``animate``: the three outputs ``dexplore run`` offers;
- ``layout``: the Foxglove layout shipped in docs/foxglove/.
"""
from __future__ import annotations

import importlib

from ..errors import DexploreError


def require(module: str, what: str):
    """Import an optional dependency of the viz extra, or say how to install it."""
    try:
        return importlib.import_module(module)
    except ImportError:
        raise DexploreError(f"{what} needs the Python package {module.split('.')[0]}: "
                            f"pip install 'dexplore[viz]' (or scripts/setup.sh viz)") from None
