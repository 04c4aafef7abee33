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
#: Policies shipped beside the default one, by the name marvel.weights may give instead of a path:
#: "turtlebot3" was trained with the indoor world and TurtleBot3s in its curriculum (docs/results/marvel/).
SHIPPED_POLICIES = {"turtlebot3": "marvel_policy_turtlebot3.npz"}


def shipped_policy_path(name: str = "") -> Path:
    """A policy that ships inside the package: the default one (marvel.weights = "" selects it) or
    one of SHIPPED_POLICIES by name."""
    return Path(__file__).resolve().parent / "rl" / (SHIPPED_POLICIES[name] if name else SHIPPED_NAME)


def resolve_weights(weights: str) -> str:
    """marvel.weights as a file path: "" stays "" (the default policy), a shipped name becomes its file."""
    return str(shipped_policy_path(weights)) if weights in SHIPPED_POLICIES else weights


def effective_policy_path(config) -> Path:
    """The policy file an EpisodeConfig's marvel robots load (its marvel.weights, else the shipped one)."""
    weights = resolve_weights((config.params.get("marvel") or {}).get("weights") or "")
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
            raise DexploreError(f"policy file '{target}' does not exist; pass a .npz from `dexplore train marvel` "
                                f"or a shipped policy's name ({', '.join(SHIPPED_POLICIES)})")
        raise DexploreError(f"the package ships no marvel policy ({target} is missing); reinstall dexplore, "
                            "or train one with `dexplore train marvel --out DIR` and set marvel.weights")
    try:
        return _core.MarvelPolicy.load(str(target))
    except ValueError as err:
        raise DexploreError(str(err)) from None
