"""The identity of the code that runs an episode: a hash of its sources, not of its binaries.

``code_id()`` combines the C++ core's source digest (``_core.SOURCE_DIGEST``,
hashed at build time by cmake/DexploreSourceDigest.cmake, since an installed
wheel has no C++ sources) with a digest of this package's Python files. Both
hash relative paths and bytes, so every machine and every Dask worker that
installed the same sources gets the same id, whatever compiler built them.
A sweep keeps it beside each finished trial and redoes the trial when it changes.
"""
from __future__ import annotations

import functools
import hashlib
from pathlib import Path

from . import _core

#: Python files generated at build time from lcm_types/*.lcm (already in the core's digest); left out so
#: an editable install (no generated files in the source tree) and a wheel of the same sources agree.
_GENERATED = ("msgs",)


def core_digest() -> str:
    """SHA-256 (hex) of the C++ core's sources: cpp/**/*.h, *.cc, lcm_types/*.lcm and the CMake files."""
    return str(_core.SOURCE_DIGEST)


@functools.lru_cache(maxsize=None)
def python_digest() -> str:
    """SHA-256 (hex) over "<relative path>  <SHA-256 of its bytes>" of every .py file of the installed package,
    sorted by path (the C++ digest's form). Computed once per process."""
    root = Path(__file__).resolve().parent
    lines = []
    for path in sorted(root.rglob("*.py"), key=lambda p: p.relative_to(root).as_posix()):
        rel = path.relative_to(root)
        if rel.parts[0] in _GENERATED:
            continue
        lines.append(f"{rel.as_posix()}  {hashlib.sha256(path.read_bytes()).hexdigest()}\n")
    return hashlib.sha256("".join(lines).encode("utf-8")).hexdigest()


def code_id() -> str:
    """16 hex digits naming the code (C++ core and Python package sources) that runs an episode."""
    text = f"core {core_digest()}\npython {python_digest()}\n"
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]
