#!/usr/bin/env python3
"""The goal-intent study's tables: the design selection (seeds 1-10) and the report (seeds 11-30).

    python scripts/intent_report.py select runs/sweeps/intent_selection
    python scripts/intent_report.py report runs/sweeps/intent [--figure docs/results/intent/t95_overlap.png]

Every comparison is paired over the seeds both sides ran: the difference A - B, its mean and
standard error over seeds. A T95 that is not reached counts as the episode's duration in a mean
(the count of such runs is shown as "k miss"). Prints Markdown.

The selection rule (docs/results/intent/README.md, fixed before the selection ran): every variant
is compared with `default` by the paired T95 difference, each cell (world x team size) divided by
its episode duration and the ten cells averaged per seed; a variant replaces the default only if
that mean is below zero by more than one standard error, and the lowest such variant wins.
"""
from __future__ import annotations

import argparse
import csv
import math
from collections import defaultdict
from pathlib import Path

WORLDS = ("open", "forest", "urban", "tunnel", "indoor")
STRUCTURED = ("urban", "tunnel", "indoor")
REALISABLE = ("dmce", "dmce+ppi", "dmce+mh", "dmce+ppi+mh", "dmce+gi", "dmce+gi+mh")
GOAL_INTENT = ("dmce+gi", "dmce+gi+mh")
METRICS = (("t95_s", "T95 [s]", 1.0), ("overlap", "overlap [%]", 100.0),
           ("overlap_transit_share", "transit share of overlap [%]", 100.0),
           ("payload_kBps", "payload [kB/s]", 1.0), ("knowledge_mean", "knowledge [%]", 100.0))


def value(row, key):
    v = row.get(key, "")
    if v in ("", "None", "nan"):
        return float(row["duration_s"]) if key == "t95_s" else math.nan
    return float(v)


def missed(row):
    return row.get("t95_s", "") in ("", "None", "nan")


def load(directory, by_variant: bool):
    """{(name, env, robots): {seed: row}}; name is the variant (by_variant) or the method."""
    runs = defaultdict(dict)
    with open(Path(directory) / "results.csv") as f:
        for row in csv.DictReader(f):
            name = row["variants"] if by_variant else row["method"]
            runs[name, row["env"], int(row["robots"])][int(row["seed"])] = row
    return runs


def mean_se(xs):
    xs = [x for x in xs if not math.isnan(x)]
    if not xs:
        return math.nan, math.nan, 0
    m = sum(xs) / len(xs)
    se = math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1) / len(xs)) if len(xs) > 1 else math.nan
    return m, se, len(xs)


def paired(ra, rb, key, scale=1.0):
    seeds = sorted(set(ra) & set(rb))
    return mean_se([(value(ra[s], key) - value(rb[s], key)) * scale for s in seeds])


def fmt(p, digits=1):
    m, se, n = p
    if n == 0:
        return "n/a"
    return f"{m:+.{digits}f} ± {se:.{digits}f}"


def cell_text(rows, key, scale):
    m, _, n = mean_se([value(r, key) * scale for r in rows.values()])
    if n == 0:
        return "n/a"
    text = f"{m:.1f}"
    if key == "t95_s":
        k = sum(missed(r) for r in rows.values())
        text += f" ({k} miss)" if k else ""
    return text


def cells(runs):
    return sorted({(e, n) for (_, e, n) in runs}, key=lambda c: (WORLDS.index(c[0]) if c[0] in WORLDS else 99, c[1]))


def means_table(runs, names, key, scale):
    """One row per cell (world, team size), one column per name (variant or method): the mean."""
    print("| world | robots | " + " | ".join(names) + " |")
    print("| --- | ---: | " + " | ".join("---:" for _ in names) + " |")
    for env, n in cells(runs):
        print(f"| {env} | {n} | " + " | ".join(cell_text(runs.get((name, env, n), {}), key, scale)
                                           for name in names) + " |")


def pooled_t95(runs, a, b, only=None):
    """Per seed: the mean over cells (all, or those in `only`) of (T95_a - T95_b) / duration; then
    mean, SE over seeds."""
    per_seed = defaultdict(list)
    for env, n in cells(runs):
        if only is not None and (env, n) not in only:
            continue
        ra, rb = runs.get((a, env, n), {}), runs.get((b, env, n), {})
        for s in set(ra) & set(rb):
            per_seed[s].append((value(ra[s], "t95_s") - value(rb[s], "t95_s")) / float(ra[s]["duration_s"]))
    return mean_se([sum(v) / len(v) for v in per_seed.values()])


def select(directory):
    runs = load(directory, by_variant=True)
    variants = sorted({v for (v, _, _) in runs}, key=lambda v: (v != "default", v))
    print("#### Means per variant (T95: unreached = the duration)\n")
    for key, title, scale in METRICS:
        print(f"\n{title}\n")
        means_table(runs, variants, key, scale)
    print("\n#### Paired against `default` (variant - default, mean ± SE over seeds)\n")
    print("| world | robots | " + " | ".join(f"{v}: T95 [s] / overlap [pp]" for v in variants[1:]) + " |")
    print("| --- | ---: | " + " | ".join("---:" for _ in variants[1:]) + " |")
    for env, n in cells(runs):
        base = runs.get(("default", env, n), {})
        print(f"| {env} | {n} | " + " | ".join(
            f"{fmt(paired(runs.get((v, env, n), {}), base, 't95_s'))} / "
            f"{fmt(paired(runs.get((v, env, n), {}), base, 'overlap', 100.0))}" for v in variants[1:]) + " |")
    print("\n#### The rule: pooled T95 / duration, variant - default, per seed over all cells\n")
    print("| variant | pooled T95 difference [% of duration] | replaces the default |")
    print("| --- | ---: | --- |")
    winner, best = "default", 0.0
    for v in variants[1:]:
        m, se, n = pooled_t95(runs, v, "default")
        wins = n > 1 and m + se < 0.0
        print(f"| {v} | {100 * m:+.2f} ± {100 * se:.2f} (n={n}) | {'yes' if wins else 'no'} |")
        if wins and m < best:
            winner, best = v, m
    print(f"\nSelected: **{winner}**")


def methods_in(runs):
    """The study's methods that ran, in table order."""
    return [m for m in REALISABLE + ("dmce-global",) if any(k[0] == m for k in runs)]


def report(runs):
    methods = methods_in(runs)
    for key, title, scale in METRICS:
        print(f"\n#### {title} (mean over seeds{'; unreached = the duration' if key == 't95_s' else ''})\n")
        means_table(runs, methods, key, scale)
    print("\n#### The acceptance: the best goal-intent method against the realisable DMCE family\n")
    print("| world | robots | best gi method | T95 - best other realisable [s] | lowest T95 of the family | "
          "overlap - dmce+ppi's [pp] | lower overlap than dmce+ppi |")
    print("| --- | ---: | --- | ---: | --- | ---: | --- |")
    for env, n in cells(runs):
        def t95(m):
            return mean_se([value(r, "t95_s") for r in runs.get((m, env, n), {}).values()])[0]
        present = [m for m in REALISABLE if runs.get((m, env, n))]
        gi = [m for m in GOAL_INTENT if m in present]
        if not gi:
            continue
        best_gi = min(gi, key=t95)
        others = [m for m in present if m not in GOAL_INTENT]
        best_other = min(others, key=t95)
        d_t95 = paired(runs[best_gi, env, n], runs[best_other, env, n], "t95_s")
        d_ov = paired(runs[best_gi, env, n], runs.get(("dmce+ppi", env, n), {}), "overlap", 100.0)
        mark = "**" if env in STRUCTURED and n == 12 else ""
        print(f"| {mark}{env}{mark} | {n} | {best_gi} | {fmt(d_t95)} vs {best_other} | "
              f"{'yes' if t95(best_gi) < t95(best_other) else 'no'} | {fmt(d_ov)} | "
              f"{'yes' if d_ov[0] < 0 else 'no'} |")
    print("\n(bold: the cells the acceptance names, structured worlds at 12 robots)")
    structured12 = {(e, 12) for e in STRUCTURED}
    print("\n#### Pooled T95 (the selection's statistic): goal intent - each other method [% of the duration]\n")
    print("| goal-intent method | against | all cells | structured worlds, 12 robots |")
    print("| --- | --- | ---: | ---: |")
    for g in [m for m in GOAL_INTENT if m in methods]:
        for other in [m for m in methods if m not in GOAL_INTENT]:
            a, st = pooled_t95(runs, g, other), pooled_t95(runs, g, other, structured12)
            print(f"| {g} | {other} | {100 * a[0]:+.2f} ± {100 * a[1]:.2f} | {100 * st[0]:+.2f} ± {100 * st[1]:.2f} |")


def figure(runs, path):
    """T95 and overlap per world and team size, one bar per method (mean ± SE over seeds)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    methods = methods_in(runs)
    teams = sorted({n for (_, _, n) in runs})
    fig, axes = plt.subplots(2, len(teams), figsize=(6.5 * len(teams), 7), squeeze=False)
    width = 0.8 / len(methods)
    for col, n in enumerate(teams):
        worlds = [e for e in WORLDS if any(k[1] == e and k[2] == n for k in runs)]
        for row, (key, title, scale) in enumerate((METRICS[0], METRICS[1])):
            ax = axes[row][col]
            for i, m in enumerate(methods):
                stats = [mean_se([value(r, key) * scale for r in runs.get((m, e, n), {}).values()]) for e in worlds]
                xs = [w + (i - (len(methods) - 1) / 2) * width for w in range(len(worlds))]
                ax.bar(xs, [s[0] for s in stats], width, yerr=[s[1] for s in stats], label=m, capsize=2,
                       hatch="//" if m in GOAL_INTENT else None, edgecolor="black", linewidth=0.4)
            ax.set_xticks(range(len(worlds)), worlds)
            ax.set_ylabel(title)
            ax.set_title(f"{title.split(' [')[0]}, {n} robots")
            ax.grid(axis="y", alpha=0.3)
            if key == "overlap":
                ax.set_ylim(40, 100)
    axes[0][0].legend(fontsize=8, ncol=2)
    fig.suptitle("Goal-level intent against the DMCE family (seeds 11-30; mean ± SE; hatched: goal intent)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    print(f"\nfigure -> {path}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("mode", choices=("select", "report"))
    ap.add_argument("sweep", help="a sweep directory with results.csv")
    ap.add_argument("--figure", help="report: also draw T95 and overlap per method into this PNG")
    args = ap.parse_args()
    if args.mode == "select":
        select(args.sweep)
    else:
        runs = load(args.sweep, by_variant=False)
        report(runs)
        if args.figure:
            figure(runs, args.figure)


if __name__ == "__main__":
    main()
