"""Where the executables of a swarm run live: dexplored and the LCM tools."""
from __future__ import annotations

import os
import shutil
import sys
from pathlib import Path
from typing import Dict, Optional

from ..errors import DexploreError

#: Environment variable naming a dexplored binary to use instead of the installed one.
DEXPLORED_ENV = "DEXPLORED"


def _lcm_root() -> Path:
    """site-packages of the lcm wheel (it installs bin/, lib/, share/ next to the lcm package)."""
    import lcm

    return Path(lcm.__file__).resolve().parent.parent


def find_dexplored(explicit: Optional[str] = None) -> Path:
    """The dexplored executable: ``explicit``, $DEXPLORED, the one installed with
    the package (dexplore/bin/dexplored), or dexplored on PATH."""
    candidates = []
    if explicit:
        candidates.append(Path(explicit))
    if os.environ.get(DEXPLORED_ENV):
        candidates.append(Path(os.environ[DEXPLORED_ENV]))
    candidates.append(Path(__file__).resolve().parent.parent / "bin" / "dexplored")
    on_path = shutil.which("dexplored")
    if on_path:
        candidates.append(Path(on_path))
    for path in candidates:
        if path.is_file() and os.access(path, os.X_OK):
            return path
    raise DexploreError(
        "dexplored not found; install the package (pip install .) or build it with "
        "-DDEXPLORE_BUILD_DAEMON=ON and pass --daemon PATH or set $DEXPLORED"
    )


def lcm_tool(name: str) -> Path:
    """The real binary of an LCM tool (lcm-logger, lcm-logplayer, lcm-spy...), not its console shim:
    signals must reach the tool itself (lcm-logger ignores SIGINT; stop it with SIGTERM)."""
    path = _lcm_root() / "bin" / name
    if path.is_file():
        return path
    found = shutil.which(name)
    if found:
        return Path(found)
    raise DexploreError(f"{name} not found; install the lcm wheel (pip install lcm==1.5.3)")


def lcm_jar() -> Optional[Path]:
    """lcm.jar of the lcm wheel (for lcm-spy / javac), or None."""
    path = _lcm_root() / "share" / "java" / "lcm.jar"
    return path if path.is_file() else None


def daemon_env(base: Optional[Dict[str, str]] = None) -> Dict[str, str]:
    """Environment for dexplored: liblcm of the lcm wheel on LD_LIBRARY_PATH as a
    fallback to the binary's RPATH (e.g. when the wheel lives in another site-packages)."""
    env = dict(os.environ if base is None else base)
    lib = str(_lcm_root() / "lib")
    env["LD_LIBRARY_PATH"] = lib + (os.pathsep + env["LD_LIBRARY_PATH"] if env.get("LD_LIBRARY_PATH") else "")
    return env


def main_dexplored() -> None:  # pragma: no cover - console entry point, exercised through the CLI tests
    """Console script ``dexplored``: exec the packaged binary with liblcm findable."""
    binary = find_dexplored()
    os.execve(str(binary), [str(binary), *sys.argv[1:]], daemon_env())
