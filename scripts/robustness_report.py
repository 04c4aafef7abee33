#!/usr/bin/env python3
"""The robustness study's tables and plots (configs/robustness.toml): T95, overlap, knowledge and map
error against localisation drift, per world and method; lidar noise and the radio model at the ends.

    python scripts/robustness_report.py runs/sweeps/robustness docs/results/robustness

Reads SWEEP/results.csv; writes OUT/report.md, OUT/summary.csv and OUT/drift.png.
T95 not reached counts as the episode's duration (censored), and the table says how many seeds reached it.
"""
from __future__ import annotations

import argparse
import csv
import math
import sys
from collections import defaultdict
from pathlib import Path

DRIFT = ("drift-none", "drift-low", "drift-medium", "drift-high")
ENDS = ("lidar-off", "drift-none", "disk-drift-none", "drift-high", "disk-drift-high")
METRICS = (("t95_s", "T95 [s] (not reached = duration)"), ("overlap", "lifetime overlap"),
           ("knowledge_mean", "knowledge (mean over robots)"), ("map_error", "map error (wrong known cells)"))


def load(path: Path):
    rows = list(csv.DictReader(path.open()))
    if not rows:
        raise SystemExit(f"{path}: no finished trials")
    groups = defaultdict(list)  # (env, method, variant) -> rows
    for r in rows:
        for v in r["variants"].split(";"):
            if v:
                groups[(r["env"], r["method"], v)].append(r)
    return rows, groups


def value(row, key):
    if key == "t95_s":
        return float(row["t95_s"]) if row["t95_s"] not in ("", "None") else float(row["duration_s"])
    return float(row[key])


def stats(rows, key):
    xs = [value(r, key) for r in rows]
    n = len(xs)
    mean = sum(xs) / n
    sd = math.sqrt(sum((x - mean) ** 2 for x in xs) / (n - 1)) if n > 1 else 0.0
    return mean, sd, n


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sweep", type=Path)
    ap.add_argument("out", type=Path)
    args = ap.parse_args(argv)
    rows, groups = load(args.sweep / "results.csv")
    envs = sorted({r["env"] for r in rows}, key=lambda e: (e != "indoor", e))
    methods = list(dict.fromkeys(r["method"] for r in rows))
    manifest = args.sweep / "sweep.json"
    if manifest.is_file():  # the sweep file's order
        import json

        order = json.loads(manifest.read_text())["sweep"]["grid"].get("method", [])
        methods = [m for m in order if m in methods] + [m for m in methods if m not in order]
    args.out.mkdir(parents=True, exist_ok=True)

    with (args.out / "summary.csv").open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["env", "method", "condition", "seeds", "t95_reached", "t95_s_mean", "t95_s_sd",
                    "coverage_final_mean", "overlap_mean", "overlap_sd", "knowledge_mean", "knowledge_sd",
                    "map_error_mean", "map_error_sd"])
        for (env, method, variant), rs in sorted(groups.items()):
            t95 = stats(rs, "t95_s")
            reached = sum(1 for r in rs if r["t95_s"] not in ("", "None"))
            w.writerow([env, method, variant, len(rs), reached, f"{t95[0]:.1f}", f"{t95[1]:.1f}",
                        f"{stats(rs, 'coverage_final')[0]:.3f}",
                        *(f"{x:.4f}" for k in ("overlap", "knowledge_mean", "map_error") for x in stats(rs, k)[:2])])

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(envs), len(METRICS), figsize=(4.2 * len(METRICS), 3.4 * len(envs)), squeeze=False)
    x = list(range(len(DRIFT)))
    for row, env in enumerate(envs):
        env_rows = [r for r in rows if r["env"] == env]
        for col, (key, label) in enumerate(METRICS):
            ax = axes[row][col]
            if key == "t95_s" and not any(r["t95_s"] not in ("", "None") for r in env_rows):
                # No run reached T95 here: a flat line at the duration says nothing; coverage does.
                key, label = "coverage_final", "coverage at the end (no run reached T95)"
            for method in methods:
                pts = [stats(groups[(env, method, v)], key) if groups.get((env, method, v)) else None for v in DRIFT]
                xs = [i for i, p in zip(x, pts) if p]
                if not xs:
                    continue
                means = [p[0] for p in pts if p]
                errs = [1.96 * p[1] / math.sqrt(p[2]) for p in pts if p]
                ax.errorbar(xs, means, yerr=errs, marker="o", ms=4, capsize=2, lw=1.2, label=method)
            ax.set_xticks(x)
            ax.set_xticklabels([v.split("-")[1] for v in DRIFT])
            ax.set_title(f"{env}: {label}", fontsize=9)
            ax.grid(alpha=0.3)
            if row == len(envs) - 1:
                ax.set_xlabel("odometry drift")
    axes[0][0].legend(fontsize=7)
    fig.suptitle("TurtleBot3s, lidar noise on, Wi-Fi radio: mean and 95 % CI over seeds", fontsize=10)
    fig.tight_layout()
    fig.savefig(args.out / "drift.png", dpi=110)

    lines = ["# Robustness study", "",
             "`configs/robustness.toml`: TurtleBot3s (5), indoor world and forest (both at 0.1 m cells), "
             "10 seeds. Drift levels are odometry noise with no correction; lidar on = 3 cm noise, 2 % dropouts, "
             "motion distortion de-skewed by odometry. Mean ± sd over seeds; T95 not reached counts as the "
             "duration, and `reached` says for how many seeds it was reached.", "",
             "![drift](drift.png)", "",
             "Trials finished per world and condition (of 60: 6 methods x 10 seeds); a missing condition "
             "has not run yet (`dexplore sweep configs/robustness.toml` resumes):", "",
             "| world | " + " | ".join(ENDS[:1] + DRIFT + ENDS[2:3] + ENDS[4:]) + " |",
             "|---|" + "---|" * (len(DRIFT) + 3)]
    for env in envs:
        counts = [sum(len(groups.get((env, m, v), [])) for m in methods)
                  for v in ENDS[:1] + DRIFT + ENDS[2:3] + ENDS[4:]]
        lines.append(f"| {env} | " + " | ".join(str(c) for c in counts) + " |")
    lines.append("")
    for env in envs:
        for title, conditions in (("against drift (lidar on, Wi-Fi)", DRIFT),
                                  ("lidar noise and radio model", ENDS)):
            lines += [f"## {env}: {title}", "",
                      "| method | condition | T95 [s] | reached | coverage | overlap | knowledge | map error |",
                      "|---|---|---|---|---|---|---|---|"]
            for method in methods:
                for v in conditions:
                    rs = groups.get((env, method, v))
                    if not rs:
                        continue
                    t, o, k, e = (stats(rs, key) for key, _ in METRICS)
                    reached = sum(1 for r in rs if r["t95_s"] not in ("", "None"))
                    lines.append(f"| {method} | {v} | {t[0]:.0f} ± {t[1]:.0f} | {reached}/{len(rs)} | "
                                 f"{stats(rs, 'coverage_final')[0]:.3f} | {o[0]:.3f} ± {o[1]:.3f} | "
                                 f"{k[0]:.3f} ± {k[1]:.3f} | {e[0]:.4f} ± {e[1]:.4f} |")
            lines.append("")
    (args.out / "report.md").write_text("\n".join(lines))
    print(f"wrote {args.out}/report.md, summary.csv, drift.png ({len(rows)} trials)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
