"""What a sweep directory holds for its readers: the trials (DIR/sweep.json), their metrics, DIR/results.csv.

``DIR/results.csv`` has one row per finished trial: its swept fields, then its
scalar metrics. The report reads only this module; the runner (dexplore.study) writes through it.
"""
from __future__ import annotations

import copy
import csv
import dataclasses
import io
import json
from pathlib import Path
from typing import Any, Dict, Iterable, List, Optional, Sequence, Tuple

from .config import EpisodeConfig
from .episode import METRIC_KEYS
from .errors import DexploreError
from .io import write_atomic
from .sweep_dir import SweepDir

#: Swept fields every results row has, in this order.
CORE_FIELDS = ("method", "env", "robots", "seed", "duration_s")

#: Metrics that differ between identical runs (timings), left out of comparisons.
TIMING_KEYS = ("wall_s", "python_share")

#: Columns of results.csv read as text, never as numbers.
TEXT_COLUMNS = ("trial_id", "variants", "method", "env", "world_source", "version", "relay_policy")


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


# ---------------------------------------------------------------------------
# DIR/sweep.json: the expanded sweep
# ---------------------------------------------------------------------------
def write_manifest(out: "str | Path", sweep: Dict[str, Any], trials: Sequence[Trial]) -> None:
    """DIR/sweep.json: the sweep (SweepSpec.to_dict()) and every trial it expands to."""
    manifest = {"sweep": sweep, "trials": [dataclasses.asdict(t) for t in trials]}
    write_atomic(Path(out) / "sweep.json", json.dumps(manifest, indent=1, sort_keys=True) + "\n")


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


# ---------------------------------------------------------------------------
# DIR/results.csv: one row per finished trial
# ---------------------------------------------------------------------------
def results_columns(trials: Sequence[Trial], metrics: Iterable[Dict[str, Any]]) -> List[str]:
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


def write_results(out: "str | Path", trials: Sequence[Trial],
                  done: Optional[Dict[str, Dict[str, Any]]] = None) -> Path:
    """DIR/results.csv: one row per finished trial (its swept fields, then its scalar metrics).

    ``done``: trial id -> metrics of the finished trials (default: read from DIR/trials/).
    """
    sweep_dir = SweepDir(out)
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


def _parse(col: str, text: str) -> Any:
    if text == "":
        return None
    if col in TEXT_COLUMNS:
        return text
    if text in ("true", "false"):
        return text == "true"
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


def read_results(path: "str | Path") -> List[Dict[str, Any]]:
    """Rows of a results.csv, numbers parsed, empty cells as None."""
    p = Path(path)
    try:
        with open(p, newline="", encoding="utf-8") as f:
            reader = csv.DictReader(f)
            rows = [{k: _parse(k, v if v is not None else "") for k, v in row.items()} for row in reader]
    except OSError:
        raise DexploreError(f"{p} not found; run `dexplore sweep CONFIG --out DIR` first") from None
    return rows


def comparable_metrics(metrics: Dict[str, Any]) -> Dict[str, Any]:
    """Metrics without the timing keys (equal for every run of the same trial)."""
    return {k: v for k, v in metrics.items() if k not in TIMING_KEYS}
