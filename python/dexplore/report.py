"""Paper-ready tables and figures from a sweep directory (DIR/results.csv and DIR/trials/).

Tables (Markdown and LaTeX): one row per method (and per value of every swept
parameter), grouped by world (and team size), each cell ``mean ± std`` over the
seeds (sample std; the mean alone for one run). A threshold time (T90/T95) is
"--" unless it was reached in every run of the cell. In every group, the best
value of a column is bold — lowest for times, overlap, payload (among the
methods that send plans) and knowledge gap; highest for coverage and knowledge
— compared as displayed; ties are all bold; no bold when fewer than two values
or all are equal.

Figures (PNG and PDF, matplotlib Agg), each only when its data exists:
``coverage_r<N>``: coverage over time per method, mean ± std band across seeds,
one panel per world; ``knowledge_r<N>``: per-robot knowledge at T95 (or at the
end when T95 is not reached), robots ranked, one point per rank (mean ± std over
seeds); ``communication_r<N>``: payload and relay fraction per world for the
methods that send plans; ``sweep_<param>``: every swept numeric parameter as
lines with error bars (T90, T95, coverage, overlap).
"""
from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path
from typing import Any, Dict, Iterable, List, Optional, Sequence, Tuple

import numpy as np

from .errors import DexploreError
from .io import write_atomic
from .study.results import load_trials, read_results, write_results

#: Table names, in output order.
TABLES = ("performance", "communication", "diagnostics")

#: Figure kinds.
FIGURES = ("coverage", "knowledge", "communication", "sweeps")

#: Preferred order of generated worlds (others follow in order of appearance).
WORLD_ORDER = ("open", "forest", "urban", "tunnel")


@dataclasses.dataclass(frozen=True)
class Column:
    """A table column: a metric, how it is shown, and which way is better."""

    key: str
    title: str
    latex: str
    scale: float = 1.0
    digits: int = 1
    better: Optional[str] = None
    """"low", "high" or None (no bold)."""
    threshold: bool = False
    """A first-passage time: "--" unless reached in every run."""
    nonzero: bool = False
    """Best only among non-zero values (payload: methods that send no plans are not "best")."""


COLUMNS: Dict[str, Tuple[Column, ...]] = {
    "performance": (
        Column("t90_s", "T90 [s]", r"$T_{90}$ [s]", better="low", threshold=True),
        Column("t95_s", "T95 [s]", r"$T_{95}$ [s]", better="low", threshold=True),
        Column("coverage_final", "Coverage [%]", r"Coverage [\%]", scale=100.0, better="high"),
        Column("overlap", "Overlap [%]", r"Overlap [\%]", scale=100.0, better="low"),
        Column("overlap_t95", "Overlap@T95 [%]", r"Overlap@$T_{95}$ [\%]", scale=100.0, better="low",
               threshold=True),
        Column("tail_s", "Tail [s]", r"Tail [s]", better="low", threshold=True),
    ),
    "communication": (
        Column("payload_kBps", "Payload [kB/s]", r"Payload [kB/s]", digits=2, better="low", nonzero=True),
        Column("relay_fraction", "Relayed [%]", r"Relayed [\%]", scale=100.0),
        Column("knowledge_mean", "Knowledge mean [%]", r"$K_\mathrm{mean}$ [\%]", scale=100.0, better="high"),
        Column("knowledge_worst", "Knowledge worst [%]", r"$K_\mathrm{worst}$ [\%]", scale=100.0, better="high"),
        Column("knowledge_gap", "Knowledge gap [%]", r"$K_\mathrm{gap}$ [\%]", scale=100.0, better="low"),
    ),
    "diagnostics": (
        Column("fresh_peer_plans_mean", "Fresh peer plans / iteration", r"Fresh peer plans", digits=2),
        Column("ppi_exposure_mean", "PPI exposure / rollout", r"PPI exposure", digits=3),
        Column("ppi_nonzero_fraction", "Non-zero exposure [%]", r"Non-zero exposure [\%]", scale=100.0),
        Column("mcts_iterations_per_decision", "Iterations / decision", r"Iterations / decision", digits=0),
        Column("fallback_fraction", "Fallback [%]", r"Fallback [\%]", scale=100.0),
        Column("frontier_action_fraction", "Frontier actions [%]", r"Frontier actions [\%]", scale=100.0),
        Column("idle_fraction", "Idle [%]", r"Idle [\%]", scale=100.0),
    ),
}

TABLE_TITLES = {
    "performance": "Exploration performance",
    "communication": "Communication and knowledge",
    "diagnostics": "Planner diagnostics",
}


# ---------------------------------------------------------------------------
# Reading results
# ---------------------------------------------------------------------------
def override_columns(rows: Sequence[Dict[str, Any]]) -> List[str]:
    """Swept parameter columns ("group.field") present in the rows."""
    cols: List[str] = []
    for r in rows:
        for k in r:
            if "." in k and k not in cols:
                cols.append(k)
    return cols


def _distinct(rows: Sequence[Dict[str, Any]], key: str) -> List[Any]:
    out: List[Any] = []
    for r in rows:
        v = r.get(key)
        if v not in out:
            out.append(v)
    return out


def _world_sort(envs: List[Any]) -> List[Any]:
    def rank(e):
        return (WORLD_ORDER.index(e) if e in WORLD_ORDER else len(WORLD_ORDER), envs.index(e))

    return sorted(envs, key=rank)


@dataclasses.dataclass
class Layout:
    """Which fields group the table (conditions) and which tell rows apart."""

    condition_keys: List[str]
    row_keys: List[str]
    shown_condition_keys: List[str]


def layout(rows: Sequence[Dict[str, Any]]) -> Layout:
    """Conditions: world, team size and any other varying top-level field; rows: method and varying parameters."""
    cond = ["env", "robots"]
    for k in ("duration_s",):
        if len(_distinct(rows, k)) > 1:
            cond.append(k)
    row_keys = ["method"] + [k for k in override_columns(rows) if len(_distinct(rows, k)) > 1]
    shown = ["env"] + [k for k in cond[1:] if len(_distinct(rows, k)) > 1]
    return Layout(condition_keys=cond, row_keys=row_keys, shown_condition_keys=shown)


def _group(rows: Sequence[Dict[str, Any]], keys: Sequence[str]) -> Dict[Tuple, List[Dict[str, Any]]]:
    out: Dict[Tuple, List[Dict[str, Any]]] = {}
    for r in rows:
        out.setdefault(tuple(r.get(k) for k in keys), []).append(r)
    return out


def _conditions_in_order(rows, lay: Layout) -> List[Tuple]:
    groups = _group(rows, lay.condition_keys)
    envs = _world_sort(_distinct(rows, "env"))
    return sorted(groups, key=lambda c: (envs.index(c[0]),) + tuple(
        _sort_key(v) for v in c[1:]))


def _sort_key(v: Any):
    return (0, v, "") if isinstance(v, (int, float)) and not isinstance(v, bool) else (1, 0, str(v))


# ---------------------------------------------------------------------------
# Tables
# ---------------------------------------------------------------------------
@dataclasses.dataclass
class Cell:
    mean: Optional[float]
    std: Optional[float]
    n: int
    digits: int
    bold: bool = False

    @property
    def missing(self) -> bool:
        return self.mean is None

    def rounded(self) -> Optional[float]:
        return None if self.mean is None else round(self.mean, self.digits)

    def text(self) -> str:
        if self.mean is None:
            return "--"
        if self.n <= 1 or self.std is None:
            return f"{self.mean:.{self.digits}f}"
        return f"{self.mean:.{self.digits}f} ± {self.std:.{self.digits}f}"

    def markdown(self) -> str:
        t = self.text()
        return f"**{t}**" if self.bold and not self.missing else t

    def latex(self) -> str:
        if self.mean is None:
            return "--"
        body = f"{self.mean:.{self.digits}f}"
        if self.n > 1 and self.std is not None:
            body += rf" \pm {self.std:.{self.digits}f}"
        return rf"$\mathbf{{{body}}}$" if self.bold else f"${body}$"


def summarize(values: Sequence[Any], column: Column) -> Cell:
    """mean ± sample std of a column's values over runs ("--" rules for thresholds)."""
    present = [float(v) * column.scale for v in values if isinstance(v, (int, float)) and not isinstance(v, bool)
               and math.isfinite(float(v))]
    if not present or (column.threshold and len(present) < len(values)):
        return Cell(None, None, len(values), column.digits)
    arr = np.asarray(present)
    std = float(arr.std(ddof=1)) if len(arr) > 1 else None
    return Cell(float(arr.mean()), std, len(arr), column.digits)


def mark_best(cells: List[Cell], better: Optional[str], nonzero: bool = False) -> None:
    """Bold the best displayed value(s) among cells (none when fewer than two values or all equal)."""
    if better is None:
        return
    candidates = [c for c in cells if not c.missing and not (nonzero and c.rounded() == 0)]
    shown = [c.rounded() for c in candidates]
    if len(shown) < 2 or len(set(shown)) == 1:
        return
    best = min(shown) if better == "low" else max(shown)
    for c in candidates:
        c.bold = c.rounded() == best


@dataclasses.dataclass
class Table:
    name: str
    title: str
    label_headers: List[str]
    columns: List[Column]
    groups: List[List[Tuple[List[str], List[Cell]]]]
    """Per condition: rows of (labels, cells); condition labels only on a group's first row."""
    seeds: List[int]
    """Distinct run counts per cell (usually one value: the number of seeds)."""

    def caption(self) -> str:
        n = f"{self.seeds[0]}" if len(self.seeds) == 1 else f"{min(self.seeds)}–{max(self.seeds)}"
        rules = []
        if any(c.threshold for c in self.columns):
            rules.append('"--": threshold not reached in every run')
        if any(c.better for c in self.columns):
            rules.append("bold: best per column within each group "
                         + "(" + ", ".join(f"{c.title.split(' [')[0]} {'lowest' if c.better == 'low' else 'highest'}"
                                           + (" non-zero" if c.nonzero else "")
                                           for c in self.columns if c.better) + ")")
        return f"{self.title}: mean ± std over {n} runs (seeds)" + ("; " + "; ".join(rules) if rules else "") + "."

    def to_markdown(self) -> str:
        headers = self.label_headers + [c.title for c in self.columns]
        align = ["---"] * len(self.label_headers) + ["---:"] * len(self.columns)
        lines = [f"### {self.title}", "", self.caption(), "",
                 "| " + " | ".join(headers) + " |", "| " + " | ".join(align) + " |"]
        for group in self.groups:
            for labels, cells in group:
                lines.append("| " + " | ".join(labels + [c.markdown() for c in cells]) + " |")
        return "\n".join(lines) + "\n"

    def to_latex(self, label: str = "") -> str:
        spec = "l" * len(self.label_headers) + "r" * len(self.columns)
        headers = [_tex(h) for h in self.label_headers] + [c.latex for c in self.columns]
        out = [r"% needs \usepackage{booktabs}", r"\begin{table}[t]", r"\centering",
               r"\caption{" + _tex(self.caption()).replace("±", r"$\pm$") + "}"]
        if label:
            out.append(r"\label{" + label + "}")
        out += [r"\begin{tabular}{" + spec + "}", r"\toprule", " & ".join(headers) + r" \\", r"\midrule"]
        for gi, group in enumerate(self.groups):
            if gi:
                out.append(r"\midrule")
            for labels, cells in group:
                out.append(" & ".join([_tex(x) for x in labels] + [c.latex() for c in cells]) + r" \\")
        out += [r"\bottomrule", r"\end{tabular}", r"\end{table}"]
        return "\n".join(out) + "\n"


def _tex(text: str) -> str:
    repl = {"\\": r"\textbackslash{}", "&": r"\&", "%": r"\%", "$": r"\$", "#": r"\#", "_": r"\_",
            "{": r"\{", "}": r"\}", "~": r"\textasciitilde{}", "^": r"\textasciicircum{}"}
    return "".join(repl.get(ch, ch) for ch in text)


def _label(key: str, value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, float):
        return f"{value:g}"
    return str(value)


_LABEL_TITLES = {"env": "World", "robots": "Robots", "method": "Method", "duration_s": "Duration [s]"}


def build_table(rows: Sequence[Dict[str, Any]], name: str, columns: Optional[Sequence[Column]] = None,
                title: Optional[str] = None) -> Optional[Table]:
    """A table over the rows; None when none of its columns has data."""
    columns = list(columns if columns is not None else COLUMNS[name])
    # A threshold column stays when never reached (all "--"); other columns need a value somewhere.
    columns = [c for c in columns if any(r.get(c.key) is not None for r in rows)
               or (c.threshold and any(c.key in r for r in rows))]
    if not columns or not rows:
        return None
    lay = layout(rows)
    label_headers = [_LABEL_TITLES.get(k, k) for k in lay.shown_condition_keys] + \
        [_LABEL_TITLES.get(k, k) for k in lay.row_keys]
    groups = []
    counts = set()
    methods = _distinct(rows, "method")
    by_cond = _group(rows, lay.condition_keys)
    for cond in _conditions_in_order(rows, lay):
        crow = by_cond[cond]
        by_row = _group(crow, lay.row_keys)
        entries = []
        for rkey, runs in _rows_in_order(by_row, methods):
            counts.add(len(runs))
            cells = [summarize([r.get(c.key) for r in runs], c) for c in columns]
            entries.append((rkey, cells))
        for ci, col in enumerate(columns):
            mark_best([cells[ci] for _, cells in entries], col.better, col.nonzero)
        group = []
        for i, (rkey, cells) in enumerate(entries):
            cond_labels = [_label(k, v) if i == 0 else "" for k, v in zip(lay.condition_keys, cond)
                           if k in lay.shown_condition_keys]
            group.append((cond_labels + [_label(k, v) for k, v in zip(lay.row_keys, rkey)], cells))
        groups.append(group)
    return Table(name=name, title=title or TABLE_TITLES.get(name, name), label_headers=label_headers,
                 columns=columns, groups=groups, seeds=sorted(counts))


def _rows_in_order(by_row: Dict[Tuple, List[Dict[str, Any]]], methods: List[Any]):
    """Methods in order of first appearance (the sweep's order), then parameter values ascending."""
    return sorted(by_row.items(), key=lambda kv: (methods.index(kv[0][0]),) + tuple(_sort_key(v) for v in kv[0][1:]))


def _has_signal(rows: Sequence[Dict[str, Any]], name: str) -> bool:
    """Diagnostics only when some planner reports them (non-zero)."""
    if name != "diagnostics":
        return True
    return any(isinstance(r.get(c.key), (int, float)) and r.get(c.key) for r in rows for c in COLUMNS[name])


# ---------------------------------------------------------------------------
# Figures
# ---------------------------------------------------------------------------
def _timeseries(trials_dir: Optional[Path], tid: Any) -> Optional[Tuple[np.ndarray, np.ndarray, np.ndarray]]:
    if trials_dir is None or not tid:
        return None
    path = trials_dir / str(tid) / "timeseries.csv"
    try:
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    except (OSError, ValueError):
        return None
    if data.shape[0] == 0 or data.shape[1] < 2:
        return None
    return data[:, 0], data[:, 1], data[:, 2:]


def _row_label(lay_keys: Sequence[str], key: Tuple) -> str:
    parts = [str(key[0])] + [f"{k.split('.', 1)[-1]}={_label(k, v)}" for k, v in zip(lay_keys[1:], key[1:])
                             if v is not None]
    return parts[0] + (f" ({', '.join(parts[1:])})" if len(parts) > 1 else "")


def _save(fig, out: Path, stem: str, formats: Sequence[str]) -> List[Path]:
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    files = []
    for fmt in formats:
        path = out / f"{stem}.{fmt}"
        fig.savefig(path, dpi=150, bbox_inches="tight")
        files.append(path)
    plt.close(fig)
    return files


def _team_sets(rows, lay: Layout) -> Dict[Tuple, List[Dict[str, Any]]]:
    """Rows by every condition key except the world (one figure each, a panel per world)."""
    keys = [k for k in lay.condition_keys if k != "env"]
    return _group(rows, keys)


def _stem(prefix: str, keys: Sequence[str], values: Tuple) -> str:
    parts = [prefix]
    for k, v in zip(keys, values):
        parts.append(f"r{v}" if k == "robots" else f"{k.split('.')[-1]}{_label(k, v)}")
    return _safe("_".join(parts))


def _safe(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.+-]+", "_", text)


def _panels(n: int):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cols = min(n, 4)
    rows = int(math.ceil(n / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.4 * rows), squeeze=False, layout="constrained")
    flat = list(axes.ravel())
    for ax in flat[n:]:
        ax.set_visible(False)
    return fig, flat[:n]


def distinct_colors(n: int):
    """dexplore.plots.distinct_colors, imported when a figure is drawn (keeps the CLI start fast)."""
    from .plots import distinct_colors as colors

    return colors(n)


def figure_coverage(rows, trials_dir: Optional[Path], out: Path, formats) -> List[Path]:
    lay = layout(rows)
    files: List[Path] = []
    team_keys = [k for k in lay.condition_keys if k != "env"]
    for team, trows in _team_sets(rows, lay).items():
        envs = _world_sort(_distinct(trows, "env"))
        series: Dict[Any, Dict[Tuple, List[Tuple[np.ndarray, np.ndarray]]]] = {}
        for r in trows:
            ts = _timeseries(trials_dir, r.get("trial_id"))
            if ts is None:
                continue
            key = tuple(r.get(k) for k in lay.row_keys)
            series.setdefault(r["env"], {}).setdefault(key, []).append((ts[0], ts[1]))
        if not series:
            continue
        envs = [e for e in envs if e in series]
        all_keys = list(_group(trows, lay.row_keys))
        colors = dict(zip(all_keys, distinct_colors(len(all_keys))))
        fig, axes = _panels(len(envs))
        for ax, env in zip(axes, envs):
            t_end = max(float(t[-1]) for runs in series[env].values() for t, _ in runs)
            grid = np.linspace(0.0, t_end, max(2, int(round(t_end)) + 1))
            for key, runs in series[env].items():
                curves = np.vstack([np.interp(grid, t, c, right=c[-1]) for t, c in runs])
                mean = curves.mean(axis=0)
                std = curves.std(axis=0, ddof=1) if len(runs) > 1 else np.zeros_like(mean)
                ax.plot(grid, mean, color=colors[key], lw=1.4, label=_row_label(lay.row_keys, key))
                ax.fill_between(grid, np.clip(mean - std, 0, 1), np.clip(mean + std, 0, 1), color=colors[key],
                                alpha=0.18, lw=0)
            ax.set_title(_panel_title(env, team_keys, team), fontsize=10)
            ax.set_xlabel("time [s]")
            ax.set_ylabel("coverage")
            ax.set_ylim(0, 1.02)
            ax.grid(alpha=0.3)
        axes[0].legend(fontsize=7, loc="lower right")
        fig.suptitle("Coverage over time (mean ± std across seeds)", fontsize=11)
        files += _save(fig, out, _stem("coverage", team_keys, team), formats)
    return files


def _panel_title(env: Any, keys: Sequence[str], values: Tuple) -> str:
    extra = ", ".join(f"{v} robots" if k == "robots" else f"{k}={_label(k, v)}" for k, v in zip(keys, values))
    return f"{env}" + (f" — {extra}" if extra else "")


def knowledge_at_t95(row: Dict[str, Any], ts) -> Optional[np.ndarray]:
    """Per-robot knowledge at T95 (at the end when T95 is not reached), from the time series."""
    if ts is None or ts[2].shape[1] == 0:
        return None
    times, _, knowledge = ts
    t95 = row.get("t95_s")
    at = float(t95) if isinstance(t95, (int, float)) else float(times[-1])
    return np.array([np.interp(at, times, knowledge[:, i]) for i in range(knowledge.shape[1])])


def figure_knowledge(rows, trials_dir: Optional[Path], out: Path, formats) -> List[Path]:
    lay = layout(rows)
    files: List[Path] = []
    team_keys = [k for k in lay.condition_keys if k != "env"]
    for team, trows in _team_sets(rows, lay).items():
        data: Dict[Any, Dict[Tuple, List[np.ndarray]]] = {}
        for r in trows:
            k = knowledge_at_t95(r, _timeseries(trials_dir, r.get("trial_id")))
            if k is None:
                continue
            key = tuple(r.get(x) for x in lay.row_keys)
            data.setdefault(r["env"], {}).setdefault(key, []).append(np.sort(k)[::-1])
        if not data:
            continue
        envs = [e for e in _world_sort(_distinct(trows, "env")) if e in data]
        all_keys = list(_group(trows, lay.row_keys))
        colors = dict(zip(all_keys, distinct_colors(len(all_keys))))
        fig, axes = _panels(len(envs))
        for ax, env in zip(axes, envs):
            keys = list(data[env])
            width = 0.6 / max(1, len(keys))
            for j, key in enumerate(keys):
                runs = [k for k in data[env][key]]
                n = min(len(k) for k in runs)
                arr = np.vstack([k[:n] for k in runs]) * 100.0
                mean = arr.mean(axis=0)
                std = arr.std(axis=0, ddof=1) if len(runs) > 1 else np.zeros_like(mean)
                x = np.arange(1, n + 1) + (j - (len(keys) - 1) / 2) * width
                ax.errorbar(x, mean, yerr=std, fmt="o", ms=4, capsize=2, color=colors[key],
                            label=_row_label(lay.row_keys, key))
            ax.set_title(_panel_title(env, team_keys, team), fontsize=10)
            ax.set_xticks(np.arange(1, max(len(k) for runs in data[env].values() for k in runs) + 1))
            ax.set_xlabel("robot rank (most knowledgeable first)")
            ax.set_ylabel("knowledge at T95 [%]")
            ax.grid(alpha=0.3)
        axes[0].legend(fontsize=7, loc="lower left")
        fig.suptitle("Per-robot knowledge at T95 (end of run where T95 is not reached)", fontsize=11)
        files += _save(fig, out, _stem("knowledge", team_keys, team), formats)
    return files


def figure_communication(rows, out: Path, formats) -> List[Path]:
    lay = layout(rows)
    files: List[Path] = []
    team_keys = [k for k in lay.condition_keys if k != "env"]
    for team, trows in _team_sets(rows, lay).items():
        senders = [k for k, runs in _group(trows, lay.row_keys).items()
                   if any((r.get("payload_kBps") or 0) > 0 for r in runs)]
        if not senders:
            continue
        envs = _world_sort(_distinct(trows, "env"))
        colors = dict(zip(senders, distinct_colors(len(senders))))
        fig, axes = _panels(2)
        width = 0.8 / len(senders)
        for ax, metric, ylabel, scale in ((axes[0], "payload_kBps", "payload [kB/s]", 1.0),
                                          (axes[1], "relay_fraction", "relay fraction [%]", 100.0)):
            for j, key in enumerate(senders):
                means, stds = [], []
                for env in envs:
                    vals = [float(r[metric]) * scale for r in trows if r.get("env") == env
                            and tuple(r.get(x) for x in lay.row_keys) == key and r.get(metric) is not None]
                    means.append(np.mean(vals) if vals else np.nan)
                    stds.append(np.std(vals, ddof=1) if len(vals) > 1 else 0.0)
                x = np.arange(len(envs)) + (j - (len(senders) - 1) / 2) * width
                ax.bar(x, means, width, yerr=stds, capsize=2, color=colors[key], label=_row_label(lay.row_keys, key))
            ax.set_xticks(np.arange(len(envs)))
            ax.set_xticklabels([str(e) for e in envs])
            ax.set_ylabel(ylabel)
            ax.grid(alpha=0.3, axis="y")
        axes[0].legend(fontsize=7)
        extra = _panel_title("", team_keys, team).lstrip(" —")
        fig.suptitle("Plan payload and relay fraction per world" + (f" ({extra})" if extra else ""), fontsize=11)
        files += _save(fig, out, _stem("communication", team_keys, team), formats)
    return files


SWEEP_METRICS = (
    ("t90_s", "T90 [s]", 1.0, True),
    ("t95_s", "T95 [s]", 1.0, True),
    ("coverage_final", "final coverage [%]", 100.0, False),
    ("overlap", "overlap [%]", 100.0, False),
)


def _is_number(v: Any) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def sweep_sets(rows: Sequence[Dict[str, Any]]) -> List[Tuple[str, str, List[Dict[str, Any]]]]:
    """(variant, parameter, rows) for every numeric parameter that takes several values within a variant."""
    names: List[str] = []
    for r in rows:
        for v in str(r.get("variants") or "").split(";"):
            if v and v not in names:
                names.append(v)
    sets = [(n, [r for r in rows if n in str(r.get("variants") or "").split(";")]) for n in names] or [("", list(rows))]
    out = []
    for name, srows in sets:
        for key in override_columns(srows):
            krows = [r for r in srows if r.get(key) is not None]  # rows without it are not in this sweep
            values = _distinct(krows, key)
            if len(values) > 1 and all(_is_number(v) for v in values):
                out.append((name, key, krows))
    return out


def figure_sweeps(rows, out: Path, formats) -> List[Path]:
    files: List[Path] = []
    sets = sweep_sets(rows)
    keys_seen = [k for _, k, _ in sets]
    for variant, key, srows in sets:
        others = [k for k in override_columns(srows) if k != key and len(_distinct(srows, k)) > 1]
        line_keys = ["method"] + [k for k in ("env", "robots") if len(_distinct(srows, k)) > 1] + others
        metrics = [m for m in SWEEP_METRICS if any(r.get(m[0]) is not None for r in srows)]
        if not metrics:
            continue
        lines = _group(srows, line_keys)
        colors = dict(zip(lines, distinct_colors(len(lines))))
        curves: Dict[str, List[Tuple[Tuple, List[Any], List[float], List[float]]]] = {}
        for metric, _, scale, threshold in metrics:
            for lkey, lrows in lines.items():
                xs = sorted(_distinct(lrows, key))
                means, stds = [], []
                for x in xs:
                    vals = [r.get(metric) for r in lrows if r.get(key) == x]
                    got = [float(v) * scale for v in vals if _is_number(v)]
                    if not got or (threshold and len(got) < len(vals)):
                        means.append(np.nan)
                        stds.append(0.0)
                    else:
                        means.append(float(np.mean(got)))
                        stds.append(float(np.std(got, ddof=1)) if len(got) > 1 else 0.0)
                curves.setdefault(metric, []).append((lkey, xs, means, stds))
        metrics = [m for m in metrics if any(np.isfinite(c[2]).any() for c in curves[m[0]])]
        if not metrics:
            continue
        fig, axes = _panels(len(metrics))
        for ax, (metric, ylabel, scale, threshold) in zip(axes, metrics):
            for lkey, xs, means, stds in curves[metric]:
                label = ", ".join(f"{_label(k, v)}" if k in ("method", "env") else
                                  (f"{v} robots" if k == "robots" else f"{k.split('.')[-1]}={_label(k, v)}")
                                  for k, v in zip(line_keys, lkey))
                ax.errorbar(xs, means, yerr=stds, marker="o", ms=4, capsize=3, color=colors[lkey], label=label)
            ax.set_xlabel(key)
            ax.set_ylabel(ylabel)
            ax.grid(alpha=0.3)
        axes[0].legend(fontsize=7)
        fixed = [f"{k}={_label(k, _distinct(srows, k)[0])}" for k in override_columns(srows)
                 if k != key and len(_distinct(srows, k)) == 1]
        fig.suptitle(f"Sweep of {key}" + (f" at {', '.join(fixed)}" if fixed else "")
                     + " (mean ± std over seeds; T90/T95 only where reached in every run)", fontsize=10)
        stem = f"sweep_{key}" if keys_seen.count(key) == 1 else f"sweep_{variant}_{key}"
        files += _save(fig, out, _safe(stem), formats)
    return files


# ---------------------------------------------------------------------------
# The whole report
# ---------------------------------------------------------------------------
@dataclasses.dataclass
class Report:
    out: Path
    tables: Dict[str, Table]
    files: List[Path]


def make_tables(rows: Sequence[Dict[str, Any]], names: Optional[Iterable[str]] = None) -> Dict[str, Table]:
    out: Dict[str, Table] = {}
    for name in (names or TABLES):
        if name not in COLUMNS:
            raise DexploreError(f"unknown table '{name}'; known: {', '.join(TABLES)}")
        if not _has_signal(rows, name):
            continue
        table = build_table(rows, name)
        if table is not None:
            out[name] = table
    return out


def write_report(sweep_dir: "str | Path", out: "str | Path | None" = None, tables: Optional[Sequence[str]] = None,
                 figures: Optional[Sequence[str]] = None, formats: Sequence[str] = ("png", "pdf"),
                 results: "str | Path | None" = None) -> Report:
    """Tables (report.md, <table>.tex) and figures (figures/*.png|pdf) for a sweep directory."""
    root = Path(sweep_dir)
    if not root.is_dir():
        raise DexploreError(f"{root} is not a directory; give the --out DIR of a sweep")
    results_path = Path(results) if results else root / "results.csv"
    name, spec_report = root.name, {}
    if (root / "sweep.json").is_file():
        sweep, trials = load_trials(root)
        name = sweep.get("name", name)
        spec_report = sweep.get("report", {}) or {}
        if not results_path.is_file():
            write_results(root, trials)
    rows = read_results(results_path)
    if not rows:
        raise DexploreError(f"{results_path} has no finished trials yet")
    for kind, chosen, known in (("table", tables, TABLES), ("figure", figures, FIGURES)):
        for item in chosen or ():
            if item not in known:
                raise DexploreError(f"unknown {kind} '{item}'; known: {', '.join(known)}")
    for fmt in formats:
        if fmt not in ("png", "pdf", "svg"):
            raise DexploreError(f"unknown figure format '{fmt}'; use png, pdf or svg")
    tables = list(tables or spec_report.get("tables") or TABLES)
    figures = list(figures or spec_report.get("figures") or FIGURES)
    out_dir = Path(out) if out else root / "report"
    out_dir.mkdir(parents=True, exist_ok=True)
    fig_dir = out_dir / "figures"
    trials_dir = root / "trials" if (root / "trials").is_dir() else None

    made = make_tables(rows, tables)
    files: List[Path] = []
    for tname, table in made.items():
        path = out_dir / f"{tname}.tex"
        write_atomic(path, table.to_latex(label=f"tab:{_safe(name)}-{tname}"))
        files.append(path)
    figs: List[Path] = []
    if "coverage" in figures:
        figs += figure_coverage(rows, trials_dir, fig_dir, formats)
    if "knowledge" in figures:
        figs += figure_knowledge(rows, trials_dir, fig_dir, formats)
    if "communication" in figures:
        figs += figure_communication(rows, fig_dir, formats)
    if "sweeps" in figures:
        figs += figure_sweeps(rows, fig_dir, formats)
    md = [f"# {name}", "", f"{len(rows)} trials from `{results_path.name}`.", ""]
    for table in made.values():
        md += [table.to_markdown()]
    pngs = [f for f in figs if f.suffix == ".png"] or [f for f in figs if f.suffix != ".pdf"]
    if pngs:
        md += ["## Figures", ""]
        for f in pngs:
            md += [f"![{f.stem}](figures/{f.name})", ""]
    md_path = out_dir / "report.md"
    write_atomic(md_path, "\n".join(md).rstrip() + "\n")
    return Report(out=out_dir, tables=made, files=[md_path] + files + figs)
