"""A trial's identity beyond its id: the code, the full effective config and the map files' contents.

A trial's id (its directory's name) hashes the config the sweep file asks for.
What the result depends on besides is its *identity*, kept beside the result
(DIR/trials/<id>/identity.json, and the effective config as config.toml):

- ``code_id``: dexplore.code_id.code_id(), a hash of the C++ and Python sources;
- ``config_digest``: SHA-256 of the effective config, every parameter with its
  default (the text `dexplore run` writes as config.toml), so a changed default
  is a changed trial;
- ``maps``: the SHA-256 of every file the trial's map is read from (a map_server
  YAML and its image, a bare image, an OctoMap, a DMCE scenario with its image
  and ../sim.yaml), by path as the config names it.

The runner redoes a finished trial whose stored identity differs from the
current one, and says why (``stale_reasons``).
"""
from __future__ import annotations

import dataclasses
import hashlib
import json
import types
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Tuple

from ..code_id import code_id, core_digest, python_digest
from ..config import EpisodeConfig
from ..episode import effective_config_text, start_area_for
from ..errors import DexploreError
from ..sweep_results import Trial
from ..worlds import world_kinds

#: Reasons a finished trial is redone, in the order the summary lists them.
REASONS = ("code changed", "config changed", "map changed", "no identity recorded")


@dataclasses.dataclass(frozen=True)
class TrialIdentity:
    """What a trial's result depends on besides its id (see the module's docstring)."""

    code_id: str
    config_digest: str
    maps: Dict[str, str]
    """Map file (path as the config names it, or as the map's YAML names its image) -> SHA-256 of its bytes."""
    config_text: str = dataclasses.field(repr=False, default="")
    """The effective config the digest is of (written beside the result as config.toml)."""

    def to_json(self) -> str:
        doc = {"code_id": self.code_id, "code": {"core": core_digest(), "python": python_digest()},
               "config_digest": self.config_digest, "maps": dict(sorted(self.maps.items()))}
        return json.dumps(doc, indent=2, sort_keys=True) + "\n"


def file_digest(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def map_files(env: str) -> List[Tuple[str, Path]]:
    """(name, path) of every file the world of ``env`` is read from (none for a generated world).

    Mirrors what dexplore.worlds.make_world reads; a file it cannot resolve is left out (the
    trial then fails with the loader's own one-line error)."""
    if env in world_kinds():
        return []
    path = Path(env)
    out = [(env, path)]
    if path.suffix.lower() not in (".yaml", ".yml") or not path.is_file():
        return out
    from .. import dmce_scenario, maps

    try:
        if dmce_scenario.is_dmce_scenario(path):
            doc = dmce_scenario._read_yaml(path)
            sim = path.parent.parent / "sim.yaml"
            if sim.is_file():  # merged under the scenario, as load_dmce_scenario does
                out.append((str(sim), sim))
                doc = dmce_scenario._merge(dmce_scenario._read_yaml(sim), doc)
            image = doc["globalMap"]["groundTruthImage"]
            out.append((image, dmce_scenario._resolve_image(str(image).strip(), path)))
        else:
            import yaml

            doc = yaml.safe_load(path.read_text(encoding="utf-8"))
            image = doc["image"]
            out.append((image, Path(image) if Path(image).is_absolute() else path.parent / image))
    except (maps.MapError, OSError, ValueError, KeyError, TypeError, AttributeError):
        pass  # unreadable: make_world reports it when the trial runs
    return out


def map_digests(env: str) -> Dict[str, str]:
    """Map file name -> SHA-256 of its bytes ("missing" for a file that is not there)."""
    out: Dict[str, str] = {}
    for name, path in map_files(env):
        try:
            out[name] = file_digest(path)
        except OSError:
            out[name] = "missing"
    return out


class IdentityCache:
    """Computes trial identities, reading each world's defaults and each map file once."""

    def __init__(self) -> None:
        self._defaults: Dict[str, Dict[str, Dict[str, Any]]] = {}
        self._maps: Dict[str, Dict[str, str]] = {}

    def world_defaults(self, env: str) -> Dict[str, Dict[str, Any]]:
        """The parameter defaults the map comes with (a DMCE scenario's), {} for anything else."""
        if env not in self._defaults:
            defaults: Dict[str, Dict[str, Any]] = {}
            if env not in world_kinds():
                from ..dmce_scenario import is_dmce_scenario, load_dmce_scenario
                from ..maps import MapError

                if is_dmce_scenario(env):
                    try:
                        defaults = load_dmce_scenario(env).defaults
                    except MapError as err:
                        raise DexploreError(str(err)) from None
            self._defaults[env] = defaults
        return self._defaults[env]

    def config_text(self, cfg: EpisodeConfig) -> str:
        """effective_config_text(cfg) without building the world or the episode: the same lowering
        (C++ defaults, world kind and map defaults, the config's overrides) and the start-area rule
        of dexplore.episode.build_episode. A test holds the two equal."""
        kind = cfg.env if cfg.env in world_kinds() else "file"
        world = types.SimpleNamespace(kind=kind, defaults=self.world_defaults(cfg.env))
        episode_params, _ = cfg.lower(world.kind, world.defaults)
        if "start_area_m" not in cfg.params.get("episode", {}):
            episode_params.start_area_m = start_area_for(cfg.robots, episode_params.robot.diameter_m,
                                                         episode_params.start_area_m)
        return effective_config_text(cfg, world, episode_params)

    def identity(self, trial: Trial) -> TrialIdentity:
        cfg = trial.episode_config()
        text = self.config_text(cfg)
        if cfg.env not in self._maps:
            self._maps[cfg.env] = map_digests(cfg.env)
        return TrialIdentity(code_id=code_id(), config_digest=hashlib.sha256(text.encode("utf-8")).hexdigest(),
                             maps=dict(self._maps[cfg.env]), config_text=text)


def trial_identities(trials: Sequence[Trial]) -> Dict[str, Optional[TrialIdentity]]:
    """Trial id -> its identity now (None if it cannot be computed: the trial then fails when it runs)."""
    cache = IdentityCache()
    out: Dict[str, Optional[TrialIdentity]] = {}
    for t in trials:
        try:
            out[t.id] = cache.identity(t)
        except DexploreError:
            out[t.id] = None
    return out


def stale_reasons(stored: Optional[Dict[str, Any]], current: Optional[TrialIdentity]) -> List[str]:
    """Why a finished trial with identity ``stored`` (its identity.json) must be redone now (empty: reuse it)."""
    if not isinstance(stored, dict) or current is None:
        return ["no identity recorded"]
    reasons = []
    if stored.get("code_id") != current.code_id:
        reasons.append("code changed")
    if stored.get("config_digest") != current.config_digest:
        reasons.append("config changed")
    if stored.get("maps") != current.maps:
        reasons.append("map changed")
    return reasons


def changed_keys(old_text: Optional[str], new_text: str) -> List[str]:
    """Keys ("group.field" or top-level) whose lines differ between two effective configs."""
    def entries(text: str) -> Dict[str, str]:
        out: Dict[str, str] = {}
        group = ""
        for line in text.splitlines():
            line = line.strip()
            if not line or line.startswith("#"):
                continue
            if line.startswith("[") and line.endswith("]"):
                group = line[1:-1]
                continue
            key, _, value = line.partition("=")
            out[f"{group}.{key.strip()}" if group else key.strip()] = value.strip()
        return out

    old, new = entries(old_text or ""), entries(new_text)
    return sorted(k for k in set(old) | set(new) if old.get(k) != new.get(k))


def changed_maps(stored: Optional[Dict[str, Any]], current: TrialIdentity) -> List[str]:
    old = stored.get("maps") if isinstance(stored, dict) and isinstance(stored.get("maps"), dict) else {}
    return sorted(k for k in set(old) | set(current.maps) if old.get(k) != current.maps.get(k))


def redone_summary(total: int, redone: Dict[str, List[str]], details: Optional[Dict[str, List[str]]] = None) -> str:
    """ "sweep: 12 of 40 trials redone: code changed (8), config changed (4: ppi.sigma_m)".

    ``redone``: trial id -> its reasons (a trial counts once per reason); ``details``: reason ->
    what changed (config keys, map files), the first few named."""
    counts = {r: sum(1 for rs in redone.values() if r in rs) for r in REASONS}
    parts = []
    for reason in REASONS:
        if not counts[reason]:
            continue
        named = (details or {}).get(reason) or []
        more = f", +{len(named) - 3} more" if len(named) > 3 else ""
        parts.append(f"{reason} ({counts[reason]}" + (f": {', '.join(named[:3])}{more})" if named else ")"))
    return f"sweep: {len(redone)} of {total} trials redone: {', '.join(parts)}"
