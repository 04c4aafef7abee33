"""Figures of a sweep's results and time series (PNG and PDF, matplotlib Agg), each only when its data exists.

``coverage_r<N>``: coverage over time per method, mean ± std band across seeds,
one panel per world; ``knowledge_r<N>``: per-robot knowledge at T95 (or at the
end when T95 is not reached), robots ranked, one point per rank (mean ± std over
seeds); ``communication_r<N>``: payload and relay fraction per world for the
methods that send plans; ``sweep_<param>``: every swept numeric parameter as
lines with error bars (T90, T95, coverage, overlap); ``scale_<env>``: against
the team size, per method and relay policy, payload per robot, relay
fraction, T95, overlap and mean knowledge (sweeps over several team sizes).
"""
from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

from .grouping import Layout, distinct_values, group_rows, layout, override_columns, safe_name, sort_worlds, value_label

#: Figure kinds.
FIGURES = ("coverage", "knowledge", "communication", "sweeps", "scale")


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
    parts = [str(key[0])] + [f"{k.split('.', 1)[-1]}={value_label(k, v)}" for k, v in zip(lay_keys[1:], key[1:])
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
    return group_rows(rows, keys)


def _stem(prefix: str, keys: Sequence[str], values: Tuple) -> str:
    parts = [prefix]
    for k, v in zip(keys, values):
        parts.append(f"r{v}" if k == "robots" else f"{k.split('.')[-1]}{value_label(k, v)}")
    return safe_name("_".join(parts))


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
    from ..plots import distinct_colors as colors

    return colors(n)


def figure_coverage(rows, trials_dir: Optional[Path], out: Path, formats) -> List[Path]:
    lay = layout(rows)
    files: List[Path] = []
    team_keys = [k for k in lay.condition_keys if k != "env"]
    for team, trows in _team_sets(rows, lay).items():
        envs = sort_worlds(distinct_values(trows, "env"))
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
        all_keys = list(group_rows(trows, lay.row_keys))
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
    extra = ", ".join(f"{v} robots" if k == "robots" else f"{k}={value_label(k, v)}" for k, v in zip(keys, values))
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
        envs = [e for e in sort_worlds(distinct_values(trows, "env")) if e in data]
        all_keys = list(group_rows(trows, lay.row_keys))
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
        senders = [k for k, runs in group_rows(trows, lay.row_keys).items()
                   if any((r.get("payload_kBps") or 0) > 0 for r in runs)]
        if not senders:
            continue
        envs = sort_worlds(distinct_values(trows, "env"))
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
            values = distinct_values(krows, key)
            if len(values) > 1 and all(_is_number(v) for v in values):
                out.append((name, key, krows))
    return out


def figure_sweeps(rows, out: Path, formats) -> List[Path]:
    files: List[Path] = []
    sets = sweep_sets(rows)
    keys_seen = [k for _, k, _ in sets]
    for variant, key, srows in sets:
        others = [k for k in override_columns(srows) if k != key and len(distinct_values(srows, k)) > 1]
        line_keys = ["method"] + [k for k in ("env", "robots") if len(distinct_values(srows, k)) > 1] + others
        metrics = [m for m in SWEEP_METRICS if any(r.get(m[0]) is not None for r in srows)]
        if not metrics:
            continue
        lines = group_rows(srows, line_keys)
        colors = dict(zip(lines, distinct_colors(len(lines))))
        curves: Dict[str, List[Tuple[Tuple, List[Any], List[float], List[float]]]] = {}
        for metric, _, scale, threshold in metrics:
            for lkey, lrows in lines.items():
                xs = sorted(distinct_values(lrows, key))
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
                label = ", ".join(f"{value_label(k, v)}" if k in ("method", "env") else
                                  (f"{v} robots" if k == "robots" else f"{k.split('.')[-1]}={value_label(k, v)}")
                                  for k, v in zip(line_keys, lkey))
                ax.errorbar(xs, means, yerr=stds, marker="o", ms=4, capsize=3, color=colors[lkey], label=label)
            ax.set_xlabel(key)
            ax.set_ylabel(ylabel)
            ax.grid(alpha=0.3)
        axes[0].legend(fontsize=7)
        fixed = [f"{k}={value_label(k, distinct_values(srows, k)[0])}" for k in override_columns(srows)
                 if k != key and len(distinct_values(srows, k)) == 1]
        fig.suptitle(f"Sweep of {key}" + (f" at {', '.join(fixed)}" if fixed else "")
                     + " (mean ± std over seeds; T90/T95 only where reached in every run)", fontsize=10)
        stem = f"sweep_{key}" if keys_seen.count(key) == 1 else f"sweep_{variant}_{key}"
        files += _save(fig, out, safe_name(stem), formats)
    return files


SCALE_METRICS = (
    ("payload_kBps_per_robot", "plan payload per robot [kB/s]", 1.0, False, True),
    ("relay_fraction", "relay fraction [%]", 100.0, False, False),
    ("t95_s", "T95 [s]", 1.0, True, False),
    ("overlap", "overlap [%]", 100.0, False, False),
    ("knowledge_mean", "mean knowledge at T95 [%]", 100.0, False, False),
)


def figure_scale(rows, out: Path, formats) -> List[Path]:
    """Per world: each metric of SCALE_METRICS against the number of robots, one line per method and
    relay policy (mean ± std over seeds; T95 only where every seed reached it). Payload on a log axis."""
    files: List[Path] = []
    sizes = distinct_values(rows, "robots")
    if len(sizes) < 2:
        return files
    line_keys = ["method"] + (["relay_policy"] if len(distinct_values(rows, "relay_policy")) > 1 else [])
    for env in sort_worlds(distinct_values(rows, "env")):
        erows = [r for r in rows if r.get("env") == env]
        lines = group_rows(erows, line_keys)
        colors = dict(zip(lines, distinct_colors(len(lines))))
        fig, axes = _panels(len(SCALE_METRICS))
        for ax, (metric, ylabel, scale, threshold, log) in zip(axes, SCALE_METRICS):
            for lkey, lrows in lines.items():
                xs = sorted(distinct_values(lrows, "robots"))
                means, stds = [], []
                for n in xs:
                    vals = [r.get(metric) for r in lrows if r.get("robots") == n]
                    got = [float(v) * scale for v in vals if _is_number(v)]
                    ok = got and not (threshold and len(got) < len(vals))
                    means.append(float(np.mean(got)) if ok else np.nan)
                    stds.append(float(np.std(got, ddof=1)) if ok and len(got) > 1 else 0.0)
                label = ", ".join(value_label(k, v) if k == "method" else str(v or "default")
                                  for k, v in zip(line_keys, lkey))
                ax.errorbar(xs, means, yerr=stds, marker="o", ms=4, capsize=3, color=colors[lkey], label=label)
            ax.set_xlabel("robots")
            ax.set_ylabel(ylabel)
            if log:
                ax.set_yscale("log")
            ax.grid(alpha=0.3)
        axes[0].legend(fontsize=6)
        fig.suptitle(f"{env}: team size against payload, relays, T95, overlap, knowledge (mean ± std over seeds)",
                     fontsize=10)
        files += _save(fig, out, safe_name(f"scale_{env}"), formats)
    return files
