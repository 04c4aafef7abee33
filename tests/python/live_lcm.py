"""What the tests on real LCM need, or skip without: a private network namespace
(unshare -n with a loopback multicast route, so no traffic leaves the machine) and
a built dexplored. DEXPLORE_REQUIRE_DAEMON=1 (the test command sets it) turns a
missing daemon into a failure instead of a skip."""
import os
from pathlib import Path

import pytest

from dexplore.errors import DexploreError
from dexplore.swarm import find_dexplored, private_net_unavailable


def require_private_net() -> None:
    why = private_net_unavailable()
    if why is not None:
        pytest.skip(f"no private network namespace for LCM multicast: {why}")


def require_dexplored() -> Path:
    try:
        return find_dexplored()
    except DexploreError as err:
        if os.environ.get("DEXPLORE_REQUIRE_DAEMON") == "1":
            raise
        pytest.skip(f"dexplored is not built here: {err}")


def require_private_net_and_dexplored() -> Path:
    require_private_net()
    return require_dexplored()
