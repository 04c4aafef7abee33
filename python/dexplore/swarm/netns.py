"""Running LCM multicast without touching the host network: a private network
namespace (``unshare -n``) with loopback up and a multicast route, so
``udpm://239.255.76.67:7667?ttl=0`` works across processes and nothing leaves it."""
from __future__ import annotations

import functools
import os
import shutil
import subprocess
from typing import List, Optional, Sequence

#: Set inside the namespace, so a command does not re-enter it.
INSIDE_ENV = "DEXPLORE_PRIVATE_NET"

_SETUP = "ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo && exec \"$@\""


def inside_private_net() -> bool:
    return os.environ.get(INSIDE_ENV) == "1"


def private_net_command(argv: Sequence[str]) -> List[str]:
    """``argv`` wrapped to run in a fresh network namespace with a loopback multicast
    route. Root uses ``unshare -n``; other users ``unshare -rn`` (a user namespace)."""
    unshare = shutil.which("unshare")
    ip = shutil.which("ip")
    if unshare is None or ip is None:
        raise RuntimeError("a private network needs unshare (util-linux) and ip (iproute2) on PATH")
    flags = "-n" if os.geteuid() == 0 else "-rn"
    return [unshare, flags, "--", "/bin/sh", "-c", _SETUP, "sh", *argv]


@functools.lru_cache(maxsize=1)
def private_net_unavailable() -> Optional[str]:
    """None if private namespaces work here, else why not (one line)."""
    try:
        cmd = private_net_command(["true"])
    except RuntimeError as err:
        return str(err)
    try:
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=20)
    except (OSError, subprocess.TimeoutExpired) as err:
        return f"unshare failed: {err}"
    if proc.returncode != 0:
        return f"unshare -n failed ({proc.returncode}): {proc.stderr.strip().splitlines()[-1:] or ''}"
    return None


def _inside_env(env: Optional[dict]) -> dict:
    full_env = dict(os.environ if env is None else env)
    full_env[INSIDE_ENV] = "1"
    return full_env


def run_in_private_net(argv: Sequence[str], env: Optional[dict] = None, **kwargs) -> subprocess.CompletedProcess:
    """subprocess.run(argv) inside a private network namespace."""
    return subprocess.run(private_net_command(argv), env=_inside_env(env), **kwargs)


def start_in_private_net(argv: Sequence[str], env: Optional[dict] = None, **kwargs) -> subprocess.Popen:
    """subprocess.Popen(argv) inside a private network namespace of its own (several run at once, apart)."""
    return subprocess.Popen(private_net_command(argv), env=_inside_env(env), **kwargs)
