"""The learned baseline's policy file: where the shipped one lives and how to load one.

Needs no deep-learning library: inference is the C++ core's (Eigen), the
same code dexplored runs. It sits below config and episode, which name the
policy, not in dexplore.rl, which runs episodes. See docs/design.md, "The
learned baseline"."""
from __future__ import annotations

from pathlib import Path
from typing import Tuple

from . import _core
from .errors import DexploreError

#: Node features of the candidate-viewpoint graph, in observation order.
FEATURE_NAMES: Tuple[str, ...] = tuple(_core.viewpoint_feature_names)
#: Layout version of a policy file (cpp/planners/marvel_policy.cc reads this version).
FORMAT = 1
SHIPPED_NAME = "marvel_policy.npz"


def shipped_policy_path() -> Path:
    """The policy that ships inside the package (marvel.weights = "" selects it)."""
    return Path(__file__).resolve().parent / "rl" / SHIPPED_NAME


def effective_policy_path(config) -> Path:
    """The policy file an EpisodeConfig's marvel robots load (its marvel.weights, else the shipped one)."""
    weights = (config.params.get("marvel") or {}).get("weights") or ""
    return Path(weights) if weights else shipped_policy_path()


def policy_digest(path: "str | Path") -> str:
    """16 hex digits of the SHA-256 of a policy file ("missing" if it does not exist): results name their policy."""
    import hashlib

    try:
        return hashlib.sha256(Path(path).read_bytes()).hexdigest()[:16]
    except OSError:
        return "missing"


def load_policy(path: "str | Path | None" = None) -> "_core.MarvelPolicy":
    """The policy at ``path`` (default: the shipped one) for Eigen inference.

    Raises DexploreError with one line naming the problem and the fix."""
    target = Path(path) if path else shipped_policy_path()
    if not target.is_file():
        if path:
            raise DexploreError(f"policy file '{target}' does not exist; pass a .npz from `dexplore train marvel`")
        raise DexploreError(f"the package ships no marvel policy ({target} is missing); reinstall dexplore, "
                            "or train one with `dexplore train marvel --out DIR` and set marvel.weights")
    try:
        return _core.MarvelPolicy.load(str(target))
    except ValueError as err:
        raise DexploreError(str(err)) from None
