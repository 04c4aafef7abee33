"""Sweep files and their expansion into trials, each with an id hashed from its config.

A sweep file (TOML or YAML) is a base episode config plus grids::

    name = "ppi_sensitivity"            # optional, default: the file's stem
    description = "..."                 # optional

    [base]                              # an episode config, exactly as for `dexplore run --config`
    env = "forest"
    robots = 5
    duration_s = 450

    [grid]                              # crossed with every variant; a list, or a scalar for one value
    method = ["dmce+ppi"]
    seed = [1, 2, 3]

    [[variants]]                        # optional: each variant's grid is crossed with [grid];
    name = "lambda"                     # the sweep is the union of the variants
    "ppi.lambda_ppi" = [0.1, 0.3, 1.0]
    "ppi.sigma_m" = 1.0

    [report]                            # optional: what `dexplore report` shows by default
    tables = ["performance", "communication"]

Grid keys are the episode's top-level fields (``method``, ``env`` — alias ``world`` —,
``robots``, ``seed``, ``duration_s``, ...) and any parameter as ``"group.field"`` (or
as a sub-table ``[grid.ppi]``). Every trial is one episode config; its id is a
hash of the canonical config (overrides equal to the defaults are dropped), so the
same episode appearing in two variants runs once. The id names what the sweep
file asks for; whether a finished result still holds (same code, same effective
config with its defaults, same map file contents) is the trial's identity,
dexplore.study.identity. Seeds are matched across
methods: the world and the starts depend on the seed only.
"""
from __future__ import annotations

import copy
import dataclasses
import functools
import hashlib
import itertools
import json
from pathlib import Path
from typing import Any, Dict, List, Tuple

from .. import _core
from ..config import TOP_LEVEL, EpisodeConfig, episode_groups, known_groups, load_table, parse_start
from ..errors import DexploreError
from ..report import FIGURES, TABLES
from ..sweep_results import CORE_FIELDS, Trial
from ..worlds import world_kinds

#: Keys of a sweep file.
SWEEP_KEYS = ("name", "description", "base", "grid", "variants", "report")

#: Keys of a [report] table (see dexplore.report).
REPORT_KEYS = ("tables", "figures")

#: Grid keys that are aliases of episode fields.
ALIASES = {"world": "env"}

#: Keys whose one value is a pair of numbers: in a grid, a list of pairs sweeps them.
PAIR_KEYS = ("start", "world_size_m")


@dataclasses.dataclass
class SweepSpec:
    """A parsed, structurally checked sweep file. ``expand()`` validates against this build."""

    name: str
    source: str
    base: Dict[str, Any]
    grid: Dict[str, List[Any]]
    variants: List[Tuple[str, Dict[str, List[Any]]]]
    description: str = ""
    report: Dict[str, Any] = dataclasses.field(default_factory=dict)

    # -- loading ------------------------------------------------------------
    @classmethod
    def load(cls, path: "str | Path") -> "SweepSpec":
        return cls.from_dict(load_table(path), source=str(path), default_name=Path(path).stem)

    @classmethod
    def from_dict(cls, data: Dict[str, Any], source: str = "sweep", default_name: str = "sweep") -> "SweepSpec":
        if not isinstance(data, dict):
            raise DexploreError(f"{source}: expected a table at the top level")
        for key in data:
            if key not in SWEEP_KEYS:
                hint = " (put episode settings under [base] and swept values under [grid])" \
                    if key in TOP_LEVEL or key in episode_groups() else ""
                raise DexploreError(f"{source}: unknown key '{key}'; known: {', '.join(SWEEP_KEYS)}{hint}")
        name = data.get("name", default_name)
        if not isinstance(name, str) or not name:
            raise DexploreError(f"{source}: name must be a non-empty string")
        description = data.get("description", "")
        if not isinstance(description, str):
            raise DexploreError(f"{source}: description must be a string")
        base = data.get("base", {})
        if not isinstance(base, dict):
            raise DexploreError(f"{source}: [base] must be a table (an episode config)")
        base = _normalize_base(base, source)
        if "grid" not in data and "variants" not in data:
            raise DexploreError(f"{source}: no [grid] and no [[variants]]; a sweep needs at least one swept key")
        grid = _parse_grid(data.get("grid", {}), f"{source}: [grid]")
        variants: List[Tuple[str, Dict[str, List[Any]]]] = []
        raw_variants = data.get("variants", [])
        if not isinstance(raw_variants, list) or not all(isinstance(v, dict) for v in raw_variants):
            raise DexploreError(f"{source}: variants must be an array of tables ([[variants]])")
        if "variants" in data and not raw_variants:
            raise DexploreError(f"{source}: variants is empty; remove it or add [[variants]] tables")
        seen = set()
        for i, raw in enumerate(raw_variants):
            raw = dict(raw)
            vname = raw.pop("name", None)
            where = f"{source}: [[variants]] #{i + 1}"
            if not isinstance(vname, str) or not vname:
                raise DexploreError(f"{where}: every variant needs a name = \"...\"")
            if vname in seen:
                raise DexploreError(f"{where}: variant name '{vname}' is used twice; names must be unique")
            seen.add(vname)
            vgrid = _parse_grid(raw, f"{source}: [[variants]] '{vname}'")
            if not vgrid:
                raise DexploreError(f"{where}: variant '{vname}' sweeps nothing; give at least one key")
            for key, values in vgrid.items():
                if key in grid and grid[key] != values:
                    raise DexploreError(
                        f"{source}: '{key}' is swept in [grid] {_show(grid[key])} and in variant '{vname}' "
                        f"{_show(values)}; set it in one place"
                    )
            variants.append((vname, vgrid))
        grids = [grid] + [g for _, g in variants]
        for key, value in _flatten(base).items():
            for g in grids:
                if key in g and g[key] != [value]:
                    raise DexploreError(
                        f"{source}: '{key}' is set in [base] (= {_show(value)}) and swept as {_show(g[key])}; "
                        f"remove it from [base] or from the grid"
                    )
        if not grid and not variants:
            raise DexploreError(f"{source}: [grid] is empty; add at least one swept key")
        report = data.get("report", {})
        if not isinstance(report, dict):
            raise DexploreError(f"{source}: [report] must be a table")
        for key in report:
            if key not in REPORT_KEYS:
                raise DexploreError(f"{source}: unknown key 'report.{key}'; known: {', '.join(REPORT_KEYS)}")
        for key, known in (("tables", TABLES), ("figures", FIGURES)):
            if key in report:
                items = report[key]
                if not isinstance(items, list) or not all(isinstance(x, str) for x in items):
                    raise DexploreError(f"{source}: report.{key} must be a list of names")
                for item in items:
                    if item not in known:
                        raise DexploreError(f"{source}: report.{key}: unknown '{item}'; known: {', '.join(known)}")
        return cls(name=name, source=source, base=base, grid=grid, variants=variants, description=description,
                   report=dict(report))

    # -- what it uses ---------------------------------------------------------
    @property
    def methods(self) -> List[str]:
        """Every method the sweep runs (to check against dexplore.method_names())."""
        found: List[str] = []
        for g in self._grids():
            for m in g.get("method", [self.base.get("method")]):
                if m is not None and m not in found:
                    found.append(m)
        return found

    @property
    def param_groups(self) -> List[str]:
        """Every parameter group the sweep sets (base or grid)."""
        groups: List[str] = []
        keys = list(_flatten(self.base)) + [k for g in self._grids() for k in g]
        for key in keys:
            if "." in key and key.split(".", 1)[0] not in groups:
                groups.append(key.split(".", 1)[0])
        return groups

    @property
    def swept_keys(self) -> List[str]:
        """Every key some grid sweeps, in order of first appearance."""
        out: List[str] = []
        for g in self._grids():
            for k in g:
                if k not in out:
                    out.append(k)
        return out

    def _grids(self) -> List[Dict[str, List[Any]]]:
        if not self.variants:
            return [self.grid]
        return [{**self.grid, **g} for _, g in self.variants]

    # -- expansion ------------------------------------------------------------
    def expand(self) -> List[Trial]:
        """Every trial, validated against this build (methods, parameter names and types).

        Raises DexploreError naming the offending key before anything runs.
        """
        src = self.source
        try:
            base_cfg = EpisodeConfig.from_dict(_drop_method(copy.deepcopy(self.base)), source=f"{src}: [base]")
        except DexploreError as err:
            raise DexploreError(_prefixed(str(err), f"{src}: [base]")) from None
        methods = list(_core.method_names())
        if "method" in self.base and self.base["method"] not in methods:
            raise DexploreError(f"{src}: [base] method: unknown method '{self.base['method']}'; "
                                f"this build has: {', '.join(methods)}")
        for where, g in [("[grid]", self.grid)] + [(f"variant '{n}'", v) for n, v in self.variants]:
            for key, values in g.items():
                for value in values:
                    if key == "method":
                        if value not in methods:
                            raise DexploreError(f"{src}: {where} method: unknown method '{value}'; "
                                                f"this build has: {', '.join(methods)}")
                        continue
                    probe = copy.deepcopy(base_cfg)
                    try:
                        _apply(probe, key, value)
                        probe.validate()
                    except DexploreError as err:
                        raise DexploreError(f"{src}: {where} '{key}' = {_show(value)}: {err}") from None
        swept = [k for k in self.swept_keys if k not in CORE_FIELDS]
        named = self.variants or [("", self.grid)]
        trials: Dict[str, Trial] = {}
        for vname, vgrid in named:
            g = {**self.grid, **vgrid} if self.variants else self.grid
            keys = list(g)
            for combo in itertools.product(*(g[k] for k in keys)):
                cfg = copy.deepcopy(base_cfg)
                if "method" in self.base:
                    cfg.method = self.base["method"]
                for key, value in zip(keys, combo):
                    _apply(cfg, key, value)
                desc = ", ".join(f"{k}={_show(v)}" for k, v in zip(keys, combo))
                try:
                    cfg.validate()
                except DexploreError as err:
                    raise DexploreError(f"{src}: trial ({desc}): {err}") from None
                config = _normalized_dict(cfg)
                tid = trial_id(cfg)
                if tid not in trials:
                    fields = {k: config.get(k) for k in CORE_FIELDS}
                    for key in swept:
                        fields[key] = effective_value(cfg, key)
                    trials[tid] = Trial(id=tid, config=config, fields=fields)
                if vname and vname not in trials[tid].variants:
                    trials[tid].variants.append(vname)
        return list(trials.values())

    def to_dict(self) -> Dict[str, Any]:
        out: Dict[str, Any] = {"name": self.name, "description": self.description, "source": self.source,
                               "base": self.base, "grid": self.grid}
        if self.variants:
            out["variants"] = [{"name": n, **g} for n, g in self.variants]
        if self.report:
            out["report"] = self.report
        return out


def load_sweep(path: "str | Path") -> SweepSpec:
    """Read and structurally check a sweep file (``SweepSpec.expand()`` checks it against this build)."""
    return SweepSpec.load(path)


def _show(v: Any) -> str:
    return json.dumps(v)


def _prefixed(message: str, prefix: str) -> str:
    return message if message.startswith(prefix) else f"{prefix}: {message}"


def _normalize_base(base: Dict[str, Any], source: str) -> Dict[str, Any]:
    out: Dict[str, Any] = {}
    for key, value in base.items():
        key = ALIASES.get(key, key)
        if key in out:
            raise DexploreError(f"{source}: [base] sets '{key}' twice (as '{key}' and as an alias); keep one")
        if isinstance(value, list) and key not in PAIR_KEYS:
            raise DexploreError(f"{source}: [base] '{key}' is a list; put swept values under [grid]")
        if isinstance(value, dict):
            for name, v in value.items():
                if isinstance(v, (list, dict)):
                    raise DexploreError(f"{source}: [base] '{key}.{name}' is not a single value; "
                                        f"put swept values under [grid]")
        out[key] = value
    return out


def _flatten(table: Dict[str, Any]) -> Dict[str, Any]:
    """{"ppi": {"sigma_m": 1}, "robots": 5} -> {"ppi.sigma_m": 1, "robots": 5}."""
    out: Dict[str, Any] = {}
    for key, value in table.items():
        if isinstance(value, dict):
            for name, v in value.items():
                out[f"{key}.{name}"] = v
        else:
            out[key] = value
    return out


def _parse_grid(raw: Any, where: str) -> Dict[str, List[Any]]:
    if not isinstance(raw, dict):
        raise DexploreError(f"{where} must be a table of swept keys")
    out: Dict[str, List[Any]] = {}

    def add(key: str, value: Any) -> None:
        key = ALIASES.get(key, key)
        if "." not in key and key not in TOP_LEVEL:
            raise DexploreError(
                f"{where}: unknown key '{key}'; swept keys are {', '.join(TOP_LEVEL)} or a parameter "
                f"as \"group.field\" (e.g. \"mcts.gamma\")"
            )
        if "." in key:
            group, name = key.split(".", 1)
            if not group or not name or "." in name:
                raise DexploreError(f"{where}: bad parameter key '{key}'; use \"group.field\", e.g. \"mcts.gamma\"")
        if key in out:
            raise DexploreError(f"{where}: '{key}' is given twice (e.g. as \"group.field\" and as a sub-table, "
                                f"or as an alias); keep one")
        values = value if isinstance(value, list) and key not in PAIR_KEYS else [value]
        if key in PAIR_KEYS and isinstance(value, list) and value and isinstance(value[0], list):
            values = value
        if not values:
            raise DexploreError(f"{where}: '{key}' is an empty list; give at least one value")
        seen: List[Any] = []
        for v in values:
            if isinstance(v, dict):
                raise DexploreError(f"{where}: '{key}' has a table value; give scalars")
            if any(_same(v, s) for s in seen):
                raise DexploreError(f"{where}: '{key}' lists {_show(v)} twice; values must be distinct")
            seen.append(v)
        out[key] = list(values)

    for key, value in raw.items():
        if isinstance(value, dict):
            if not value:
                raise DexploreError(f"{where}: sub-table '{key}' is empty; give at least one swept parameter")
            for name, v in value.items():
                add(f"{key}.{name}", v)
        else:
            add(key, value)
    return out


def _same(a: Any, b: Any) -> bool:
    if isinstance(a, bool) or isinstance(b, bool):
        return a is b
    return a == b


def _drop_method(base: Dict[str, Any]) -> Dict[str, Any]:
    base.pop("method", None)  # checked separately, with a message naming [base] method
    return base


def _apply(cfg: EpisodeConfig, key: str, value: Any) -> None:
    if key == "start":
        cfg.start = parse_start(value)
    elif key in TOP_LEVEL:
        setattr(cfg, key, value)
    else:
        group = key.split(".", 1)[0]
        if group not in known_groups():
            raise DexploreError(f"unknown parameter group '{group}'; known: {', '.join(known_groups())}")
        cfg.set(key, value)


# ---------------------------------------------------------------------------
# Canonical configs and trial ids
# ---------------------------------------------------------------------------
def _structs(cfg: EpisodeConfig):
    """(EpisodeParams, MethodParams) with defaults for cfg's world kind and no user overrides.
    Shared between calls: read them, never change them."""
    return _default_structs(cfg.env, cfg.method)


@functools.lru_cache(maxsize=64)
def _default_structs(env: str, method: str):
    # They depend on the world kind and the method only; a sweep asks for them per trial and key.
    bare = EpisodeConfig(env=env, method=method)
    kind = env if env in world_kinds() else None
    return bare.lower(kind)


def _field(structs, group: str, name: str) -> Any:
    episode, method = structs
    obj = {g: getattr(episode, g, None) for g in ("robot", "radio", "agent", "base", "localization")}
    obj["episode"] = episode
    if group == "lidar":
        target = episode.robot.lidar
    elif group in obj:
        target = obj[group]
    else:
        target = getattr(method, group)
    return getattr(target, name)


def _normalized_dict(cfg: EpisodeConfig) -> Dict[str, Any]:
    """cfg.to_dict() with numbers typed as the C++ fields (1 -> 1.0 for a double)."""
    out = cfg.to_dict()
    out["duration_s"] = float(out["duration_s"])
    if "resolution_m" in out:
        out["resolution_m"] = float(out["resolution_m"])
    if "world_size_m" in out:
        out["world_size_m"] = [float(v) for v in out["world_size_m"]]
    defaults = _structs(cfg)
    for group, values in list(out.items()):
        if not isinstance(values, dict):
            continue
        for name, v in list(values.items()):
            default = _field(defaults, group, name)
            if isinstance(default, float) and not isinstance(default, bool) and isinstance(v, int):
                values[name] = float(v)
    return out


def canonical_config(cfg: EpisodeConfig) -> Dict[str, Any]:
    """The config that identifies an episode: normalized, overrides equal to their default dropped."""
    out = _normalized_dict(cfg)
    defaults = _structs(cfg)
    for group in [k for k, v in out.items() if isinstance(v, dict)]:
        kept = {n: v for n, v in out[group].items() if not _same(_field(defaults, group, n), v)}
        if kept:
            out[group] = kept
        else:
            del out[group]
    return out


def trial_id(cfg: EpisodeConfig) -> str:
    """16 hex digits of the SHA-256 of the canonical config (stable across runs and machines).

    A learned method's id also covers its policy file's content: a new policy
    is a new trial, never a stale result."""
    canonical = canonical_config(cfg)
    if cfg.method in _core.method_names() and \
            _core.method_traits(cfg.method).planner == _core.PlannerKind.MARVEL:
        from ..policy_file import effective_policy_path, policy_digest

        canonical["marvel_policy"] = policy_digest(effective_policy_path(cfg))
    text = json.dumps(canonical, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]


def effective_value(cfg: EpisodeConfig, key: str) -> Any:
    """The value an episode uses for a top-level field or "group.field" (override or default)."""
    if "." not in key:
        value = getattr(cfg, key)
        return list(value) if isinstance(value, tuple) else value
    group, name = key.split(".", 1)
    if name in cfg.params.get(group, {}):
        v = cfg.params[group][name]
        default = _field(_structs(cfg), group, name)
        return float(v) if isinstance(default, float) and isinstance(v, int) and not isinstance(v, bool) else v
    return _field(_structs(cfg), group, name)

