"""Seed-matched experiment sweeps: a grid of episode configs, run resumably on a process pool or Dask.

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
same episode appearing in two variants runs once. Seeds are matched across
methods: the world and the starts depend on the seed only.

Results: ``DIR/trials/<id>/metrics.json`` and ``timeseries.csv``, each trial
written by renaming a finished temporary directory (so a trial is either
completely there or absent), ``DIR/sweep.json`` (the expanded sweep) and
``DIR/results.csv`` (one row per finished trial: its swept fields and its
scalar metrics). Re-running the same sweep skips finished trials.
"""
from __future__ import annotations

import copy
import csv
import dataclasses
import hashlib
import io
import itertools
import json
import math
import os
import shutil
import sys
import tempfile
import time
import traceback
import uuid
from pathlib import Path
from typing import Any, Callable, Dict, Iterable, List, Optional, Sequence, Tuple

from .config import EPISODE_GROUPS, TOP_LEVEL, EpisodeConfig, load_table
from .errors import DexploreError
from .io import fsync_dir, write_atomic

#: Keys of a sweep file.
SWEEP_KEYS = ("name", "description", "base", "grid", "variants", "report")

#: Keys of a [report] table (see dexplore.report).
REPORT_KEYS = ("tables", "figures")

#: Grid keys that are aliases of episode fields.
ALIASES = {"world": "env"}

#: Swept fields every results row has, in this order.
CORE_FIELDS = ("method", "env", "robots", "seed", "duration_s")

#: Per-trial files.
METRICS_FILE = "metrics.json"
TIMESERIES_FILE = "timeseries.csv"

#: Metrics that differ between identical runs (timings), left out of comparisons.
TIMING_KEYS = ("wall_s", "python_share")


# ---------------------------------------------------------------------------
# The sweep specification
# ---------------------------------------------------------------------------
@dataclasses.dataclass
class Trial:
    """One episode of a sweep."""

    id: str
    """Hash of the canonical config: the name of its result directory."""
    config: Dict[str, Any]
    """The episode config (EpisodeConfig.to_dict form) that runs."""
    fields: Dict[str, Any]
    """Swept values: method, env, robots, seed, duration_s and every swept parameter (effective value)."""
    variants: List[str] = dataclasses.field(default_factory=list)
    """Names of the variants this trial belongs to (empty without variants)."""

    def episode_config(self) -> EpisodeConfig:
        return EpisodeConfig.from_dict(copy.deepcopy(self.config), source=f"trial {self.id}")

    def cost(self) -> float:
        """A rough relative cost, to start long trials first."""
        return float(self.fields.get("robots", 1)) * float(self.fields.get("duration_s", 1.0))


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
                    if key in TOP_LEVEL or key in EPISODE_GROUPS else ""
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
        from . import report as report_mod

        for key, known in (("tables", report_mod.TABLES), ("figures", report_mod.FIGURES)):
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
        from . import _core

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
        if isinstance(value, list) and key != "start":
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
        values = value if isinstance(value, list) and key != "start" else [value]
        if key == "start" and isinstance(value, list) and value and isinstance(value[0], list):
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
        from .config import parse_start

        cfg.start = parse_start(value)
    elif key in TOP_LEVEL:
        setattr(cfg, key, value)
    else:
        from .config import known_groups

        group = key.split(".", 1)[0]
        if group not in known_groups():
            raise DexploreError(f"unknown parameter group '{group}'; known: {', '.join(known_groups())}")
        cfg.set(key, value)


# ---------------------------------------------------------------------------
# Canonical configs and trial ids
# ---------------------------------------------------------------------------
def _structs(cfg: EpisodeConfig):
    """(EpisodeParams, MethodParams) with defaults for cfg's world kind and no user overrides."""
    from .worlds import world_kinds

    bare = EpisodeConfig(env=cfg.env, method=cfg.method)
    kind = cfg.env if cfg.env in world_kinds() else None
    return bare.lower(kind)


def _field(structs, group: str, name: str) -> Any:
    episode, method = structs
    obj = {"episode": episode, "robot": getattr(episode, "robot", None), "radio": getattr(episode, "radio", None)}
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
    """16 hex digits of the SHA-256 of the canonical config (stable across runs and machines)."""
    text = json.dumps(canonical_config(cfg), sort_keys=True, separators=(",", ":"))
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


# ---------------------------------------------------------------------------
# Running one trial (on a pool process or a Dask worker)
# ---------------------------------------------------------------------------
def execute_trial(trial_id_: str, config: Dict[str, Any]) -> Dict[str, Any]:
    """Run one trial; return its files' contents (the caller writes them). Never raises."""
    try:
        from .episode import run_episode

        cfg = EpisodeConfig.from_dict(copy.deepcopy(config), source=f"trial {trial_id_}")
        result = run_episode(cfg)
        with tempfile.TemporaryDirectory(prefix="dexplore-trial-") as tmp:
            result.save(tmp, picture=False)
            metrics = json.loads((Path(tmp) / METRICS_FILE).read_text(encoding="utf-8"))
            timeseries = (Path(tmp) / TIMESERIES_FILE).read_text(encoding="utf-8")
        metrics["trial_id"] = trial_id_
        return {"id": trial_id_, "metrics": json.dumps(metrics, indent=2, sort_keys=True) + "\n",
                "timeseries": timeseries, "wall_s": float(metrics.get("wall_s", 0.0))}
    except BaseException as err:  # noqa: BLE001 - reported per trial, the sweep goes on
        if isinstance(err, KeyboardInterrupt):
            raise
        return {"id": trial_id_, "error": f"{type(err).__name__}: {err}",
                "traceback": traceback.format_exc()}


# ---------------------------------------------------------------------------
# The sweep directory
# ---------------------------------------------------------------------------
class SweepDir:
    """DIR/sweep.json, DIR/trials/<id>/{metrics.json,timeseries.csv}, DIR/results.csv, DIR/errors/<id>.txt."""

    def __init__(self, root: "str | Path"):
        self.root = Path(root)
        self.trials = self.root / "trials"
        self.errors = self.root / "errors"

    def trial_dir(self, tid: str) -> Path:
        return self.trials / tid

    def finished(self, tid: str) -> Optional[Dict[str, Any]]:
        """The trial's metrics if it finished, else None."""
        path = self.trial_dir(tid) / METRICS_FILE
        try:
            metrics = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return None
        if metrics.get("trial_id") != tid or not (self.trial_dir(tid) / TIMESERIES_FILE).is_file():
            return None
        return metrics

    def prepare(self) -> None:
        self.trials.mkdir(parents=True, exist_ok=True)
        for stale in self.trials.glob(".tmp-*"):  # left by a killed sweep; we hold the lock
            shutil.rmtree(stale, ignore_errors=True)
        for tid_dir in self.trials.iterdir():
            if tid_dir.is_dir() and not tid_dir.name.startswith(".") and self.finished(tid_dir.name) is None:
                shutil.rmtree(tid_dir, ignore_errors=True)  # not ours (hand-edited); redo it

    def write_trial(self, tid: str, metrics_text: str, timeseries_text: str) -> bool:
        """Publish a trial's files atomically (rename of a complete directory). False if it already exists."""
        final = self.trial_dir(tid)
        if final.exists():
            return False
        tmp = self.trials / f".tmp-{tid}-{uuid.uuid4().hex[:8]}"
        tmp.mkdir()
        try:
            for name, text in ((TIMESERIES_FILE, timeseries_text), (METRICS_FILE, metrics_text)):
                with open(tmp / name, "w", encoding="utf-8") as f:
                    f.write(text)
                    f.flush()
                    os.fsync(f.fileno())
            os.rename(tmp, final)
        except OSError:
            shutil.rmtree(tmp, ignore_errors=True)
            if final.exists():
                return False
            raise
        fsync_dir(self.trials)
        err = self.errors / f"{tid}.txt"
        if err.exists():
            err.unlink()
        return True

    def write_error(self, tid: str, text: str) -> None:
        self.errors.mkdir(parents=True, exist_ok=True)
        write_atomic(self.errors / f"{tid}.txt", text)


class _Lock:
    """An exclusive flock on DIR/.sweep.lock (released by the kernel if the process dies)."""

    def __init__(self, root: Path):
        self.path = root / ".sweep.lock"
        self.fd: Optional[int] = None

    def __enter__(self):
        import fcntl

        self.fd = os.open(str(self.path), os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(self.fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            os.close(self.fd)
            self.fd = None
            raise DexploreError(f"another sweep is running in {self.path.parent}; wait for it or use another --out")
        return self

    def __exit__(self, *exc):
        if self.fd is not None:
            os.close(self.fd)
            self.fd = None


# ---------------------------------------------------------------------------
# The results table
# ---------------------------------------------------------------------------
def results_columns(trials: Sequence[Trial], metrics: Iterable[Dict[str, Any]]) -> List[str]:
    from .episode import METRIC_KEYS

    cols = ["trial_id", "variants"] + list(CORE_FIELDS)
    for t in trials:
        for k in t.fields:
            if k not in cols:
                cols.append(k)
    scalar_keys = set()
    for m in metrics:
        scalar_keys.update(k for k, v in m.items() if v is None or isinstance(v, (bool, int, float, str)))
    scalar_keys.discard("trial_id")
    ordered = [k for k in METRIC_KEYS if k in scalar_keys] + sorted(scalar_keys - set(METRIC_KEYS))
    cols.extend(k for k in ordered if k not in cols)
    return cols


def _cell(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, (list, tuple)):
        return ",".join(_cell(x) for x in v)
    return str(v)


def write_results(sweep_dir: SweepDir, trials: Sequence[Trial],
                  done: Optional[Dict[str, Dict[str, Any]]] = None) -> Path:
    """DIR/results.csv: one row per finished trial (its swept fields, then its scalar metrics)."""
    if done is None:
        done = {t.id: m for t in trials if (m := sweep_dir.finished(t.id)) is not None}
    rows = [(t, done[t.id]) for t in trials if t.id in done]
    cols = results_columns(trials, (m for _, m in rows))
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow(cols)
    for t, m in rows:
        row = {"trial_id": t.id, "variants": ";".join(t.variants), **m, **t.fields}
        writer.writerow([_cell(row.get(c)) for c in cols])
    path = sweep_dir.root / "results.csv"
    write_atomic(path, buf.getvalue())
    return path


# ---------------------------------------------------------------------------
# Progress
# ---------------------------------------------------------------------------
def _clock(seconds: float) -> str:
    if not math.isfinite(seconds):
        return "?"
    s = int(round(seconds))
    h, rem = divmod(s, 3600)
    m, s = divmod(rem, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


class Progress:
    """A progress bar with ETA on a stream (stderr): redrawn in place on a terminal, lines otherwise."""

    def __init__(self, total: int, already: int, stream=None, enabled: bool = True, width: int = 28):
        self.total = total
        self.already = already
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled
        self.width = width
        self.start = time.monotonic()
        self.done = 0
        self.failed = 0
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self._last_draw = -1e9
        self._last_pct = -100.0

    def line(self) -> str:
        finished = self.already + self.done + self.failed
        frac = finished / self.total if self.total else 1.0
        fill = int(round(frac * self.width))
        elapsed = time.monotonic() - self.start
        ran = self.done + self.failed
        remaining = self.total - finished
        eta = elapsed / ran * remaining if ran else (0.0 if remaining == 0 else float("nan"))
        text = (f"[{'#' * fill}{'.' * (self.width - fill)}] {finished}/{self.total} {100 * frac:5.1f}%  "
                f"elapsed {_clock(elapsed)}  ETA {_clock(eta)}")
        if self.failed:
            text += f"  ({self.failed} failed)"
        return text

    def update(self, ok: bool = True) -> None:
        if ok:
            self.done += 1
        else:
            self.failed += 1
        self.draw()

    def draw(self, force: bool = False) -> None:
        if not self.enabled:
            return
        now = time.monotonic()
        finished = self.already + self.done + self.failed
        pct = 100.0 * finished / self.total if self.total else 100.0
        last = finished >= self.total
        if self.tty:
            if force or last or now - self._last_draw >= 0.2:
                print("\r" + self.line(), end="\n" if last else "", file=self.stream, flush=True)
                self._last_draw = now
        elif force or last or pct - self._last_pct >= 10.0 or now - self._last_draw >= 30.0:
            print(self.line(), file=self.stream, flush=True)
            self._last_draw = now
            self._last_pct = pct

    def close(self) -> None:
        if self.enabled and self.tty and self.already + self.done + self.failed < self.total:
            print(file=self.stream, flush=True)


# ---------------------------------------------------------------------------
# Running a sweep
# ---------------------------------------------------------------------------
@dataclasses.dataclass
class SweepOutcome:
    """What run_sweep did."""

    out: Path
    trials: List[Trial]
    ran: List[str]
    """Ids of trials run (and written) by this call."""
    skipped: List[str]
    """Ids already finished before this call."""
    failed: Dict[str, str]
    """Id -> one-line error, for trials that raised (DIR/errors/<id>.txt has the traceback)."""
    elapsed_s: float
    wall_s: List[float]
    """Per-trial wall time, seconds, of every finished trial of the sweep."""
    results: Path

    def wall_summary(self) -> Dict[str, float]:
        import numpy as np

        if not self.wall_s:
            return {}
        w = np.asarray(self.wall_s, dtype=float)
        return {"min": float(w.min()), "median": float(np.median(w)), "p90": float(np.percentile(w, 90)),
                "max": float(w.max()), "sum": float(w.sum())}


def default_workers() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover
        return max(1, os.cpu_count() or 1)


def run_sweep(spec: "SweepSpec | str | Path", out: "str | Path", workers: Optional[int] = None,
              scheduler: Optional[str] = None, executor=None, progress: bool = True, stream=None,
              trials: Optional[List[Trial]] = None, connect_timeout_s: float = 30.0,
              on_result: Optional[Callable[[str, Dict[str, Any]], None]] = None) -> SweepOutcome:
    """Run every unfinished trial of a sweep; write DIR/trials/<id>/, DIR/sweep.json and DIR/results.csv.

    ``workers``: local processes (default: the usable cores). ``scheduler``: a Dask
    scheduler address ("tcp://host:8786"); trials then run on its workers (which
    need dexplore installed; they return results to this process, which writes
    them, so no shared filesystem is needed). ``executor``: any
    concurrent.futures.Executor to use instead. Safe to interrupt at any point:
    re-running resumes. ``on_result(trial_id, metrics)`` is called after each
    trial is written.
    """
    import concurrent.futures as cf

    if not isinstance(spec, SweepSpec):
        spec = load_sweep(spec)
    if trials is None:
        trials = spec.expand()
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise DexploreError(f"--workers must be a positive integer, got {workers!r}")
    stream = stream if stream is not None else sys.stderr
    t0 = time.monotonic()
    client = None
    if executor is None and scheduler:
        executor, client = _dask_executor(scheduler, connect_timeout_s)  # before touching DIR
    sdir = SweepDir(out)
    own = None
    ran: List[str] = []
    failed: Dict[str, str] = {}
    done: Dict[str, Dict[str, Any]] = {}
    try:
        sdir.root.mkdir(parents=True, exist_ok=True)
        with _Lock(sdir.root):
            sdir.prepare()
            manifest = {"sweep": spec.to_dict(), "trials": [dataclasses.asdict(t) for t in trials]}
            write_atomic(sdir.root / "sweep.json", json.dumps(manifest, indent=1, sort_keys=True) + "\n")
            for t in trials:
                m = sdir.finished(t.id)
                if m is not None:
                    done[t.id] = m
            skipped = list(done)
            from . import __version__

            stale = sorted({str(m.get("version")) for m in done.values()} - {__version__})
            if stale and progress:
                n = sum(1 for m in done.values() if m.get("version") != __version__)
                print(f"note: {n} finished trials were produced by dexplore {', '.join(stale)} (this is "
                      f"{__version__}); they are kept; delete their DIR/trials/<id> to redo them",
                      file=stream, flush=True)
            pending = sorted((t for t in trials if t.id not in done), key=lambda t: -t.cost())
            n_workers = min(workers or default_workers(), max(1, len(pending)))
            bar = Progress(len(trials), len(skipped), stream=stream, enabled=progress)
            if progress:
                where = (f"Dask scheduler {scheduler}" if scheduler and client is not None else
                         "the given executor" if executor is not None else f"{n_workers} local processes")
                print(f"sweep '{spec.name}': {len(trials)} trials, {len(skipped)} already done, "
                      f"{len(pending)} to run on {where} -> {sdir.root}", file=stream, flush=True)
                bar.draw(force=True)
            if pending and executor is None:
                import multiprocessing as mp

                executor = own = cf.ProcessPoolExecutor(max_workers=n_workers, mp_context=mp.get_context("spawn"))
            last_table = time.monotonic()
            try:
                futures = {executor.submit(execute_trial, t.id, t.config): t for t in pending}
                for fut in cf.as_completed(futures):
                    t = futures[fut]
                    try:
                        res = fut.result()
                    except Exception as err:  # noqa: BLE001 - a dead worker, a lost Dask connection, ...
                        res = {"id": t.id, "error": f"{type(err).__name__}: {err}",
                               "traceback": traceback.format_exc()}
                    if "error" in res:
                        failed[t.id] = res["error"]
                        sdir.write_error(t.id, f"{json.dumps(t.config)}\n{res.get('traceback', res['error'])}")
                        bar.update(ok=False)
                        continue
                    sdir.write_trial(t.id, res["metrics"], res["timeseries"])
                    done[t.id] = json.loads(res["metrics"])
                    ran.append(t.id)
                    if on_result is not None:
                        on_result(t.id, done[t.id])
                    bar.update(ok=True)
                    if time.monotonic() - last_table > 10.0:
                        write_results(sdir, trials, done)
                        last_table = time.monotonic()
            except BaseException:
                write_results(sdir, trials, done)  # what finished stays in the table; re-run to resume
                bar.close()
                if own is not None:
                    own.shutdown(wait=False, cancel_futures=True)
                    own = None
                raise
            results = write_results(sdir, trials, done)
    finally:
        if own is not None:
            own.shutdown(wait=True)
        if client is not None:
            client.close()
    outcome = SweepOutcome(out=sdir.root, trials=trials, ran=ran, skipped=skipped, failed=failed,
                           elapsed_s=time.monotonic() - t0,
                           wall_s=[float(done[t.id].get("wall_s", 0.0)) for t in trials if t.id in done],
                           results=results)
    if progress:
        print(summary_text(spec.name, outcome), file=stream, flush=True)
    return outcome


def summary_text(name: str, outcome: SweepOutcome) -> str:
    lines = [f"sweep '{name}': {len(outcome.trials)} trials: {len(outcome.ran)} run now, "
             f"{len(outcome.skipped)} already done, {len(outcome.failed)} failed; "
             f"{outcome.elapsed_s:.1f} s elapsed -> {outcome.results}"]
    w = outcome.wall_summary()
    if w:
        lines.append(f"per-trial wall time over {len(outcome.wall_s)} finished trials, s: min {w['min']:.2f}  "
                     f"median {w['median']:.2f}  p90 {w['p90']:.2f}  max {w['max']:.2f}  (sum {w['sum']:.1f})")
    for tid, err in list(outcome.failed.items())[:5]:
        lines.append(f"failed {tid}: {err.splitlines()[0] if err else ''}")
    if len(outcome.failed) > 5:
        lines.append(f"... and {len(outcome.failed) - 5} more; see {outcome.out / 'errors'}")
    return "\n".join(lines)


def _dask_executor(address: str, timeout_s: float = 30.0):
    try:
        from distributed import Client
    except ImportError:
        raise DexploreError("--scheduler needs Dask distributed: pip install 'dexplore[cluster]' "
                            "(or 'dask[distributed]')") from None
    try:
        client = Client(address, timeout=f"{timeout_s}s")
    except (OSError, TimeoutError, ValueError) as err:
        first = str(err).splitlines()[0] if str(err) else type(err).__name__
        raise DexploreError(f"cannot reach the Dask scheduler at {address} ({first}); start one with "
                            f"`dask scheduler` and workers with `dask worker ADDRESS`") from None
    return client.get_executor(pure=False), client


def load_trials(out: "str | Path") -> Tuple[Dict[str, Any], List[Trial]]:
    """(sweep dict, trials) from DIR/sweep.json."""
    path = Path(out) / "sweep.json"
    try:
        manifest = json.loads(path.read_text(encoding="utf-8"))
    except OSError:
        raise DexploreError(f"{path} not found; is {out} a sweep directory (dexplore sweep --out)?") from None
    except ValueError as err:
        raise DexploreError(f"{path}: corrupt ({err})") from None
    return manifest.get("sweep", {}), [Trial(**t) for t in manifest.get("trials", [])]


def comparable_metrics(metrics: Dict[str, Any]) -> Dict[str, Any]:
    """Metrics without the timing keys (equal for every run of the same trial)."""
    return {k: v for k, v in metrics.items() if k not in TIMING_KEYS}
