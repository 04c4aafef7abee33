#!/usr/bin/env python3
"""The seed's orderings, checked on seed-matched sweeps (configs/seed_claims.toml).

    .venv/bin/python scripts/seed_claims.py AFTER_DIR [--before BEFORE_DIR] [--baselines DIR]

Each claim compares two methods in one world over the seeds both ran: the paired
difference A - B (mean and standard error over seeds) and whether the claim holds
on the means. A T95 that is not reached counts as the episode's duration (450 s)
in a mean, and the count of such runs is shown. Prints a Markdown table.
"""
from __future__ import annotations

import argparse
import csv
import math
from collections import defaultdict
from pathlib import Path

DMCE = ("dmce", "dmce+ppi", "dmce+mh", "dmce+ppi+mh")
CLASSIC = ("frontier", "rrt", "mmpf")
WORLDS = ("open", "forest", "urban", "tunnel")


SEEDS = None  # restrict every table to these seeds (--seeds)


def load(d, baselines=None):
    """{(method, env): {seed: row}} from a sweep's results.csv; the classic baselines' runs it
    lacks come from `baselines` (they do not depend on the DMCE family's code)."""
    runs = defaultdict(dict)
    for source, only in ((d, None), (baselines, CLASSIC)):
        if source is None:
            continue
        with open(Path(source) / "results.csv") as f:
            for row in csv.DictReader(f):
                if row.get("variants") or (only is not None and row["method"] not in only):
                    continue
                if SEEDS is not None and int(row["seed"]) not in SEEDS:
                    continue
                runs[row["method"], row["env"]].setdefault(int(row["seed"]), row)
    return runs


def value(row, key):
    v = row.get(key, "")
    if v in ("", "None", "nan"):
        return float(row["duration_s"]) if key == "t95_s" else math.nan
    return float(v)


def paired(runs, a, b, env, key):
    return paired_rows(runs.get((a, env), {}), runs.get((b, env), {}), key)


def paired_rows(ra, rb, key):
    """A - B over the seeds both {seed: row} maps have: (mean, standard error, n), or None."""
    seeds = sorted(set(ra) & set(rb))
    d = [value(ra[s], key) - value(rb[s], key) for s in seeds]
    d = [x for x in d if not math.isnan(x)]
    if not d:
        return None
    mean = sum(d) / len(d)
    se = math.sqrt(sum((x - mean) ** 2 for x in d) / (len(d) - 1) / len(d)) if len(d) > 1 else math.nan
    return mean, se, len(d)


def mean(runs, m, env, key):
    vals = [value(r, key) for r in runs.get((m, env), {}).values()]
    vals = [v for v in vals if not math.isnan(v)]
    return sum(vals) / len(vals) if vals else math.nan


def fmt(p, scale=1.0, unit=""):
    if p is None:
        return "n/a"
    m, se, n = p
    return f"{m * scale:+.1f} ± {se * scale:.1f}{unit} (n={n})"


def claims(runs, overlap_key):
    """(claim, world, [(A, B, key, want)]) rows; want '<': A below B on the mean."""
    out = []
    out.append(("dmce+ppi overlap below dmce's", "open", [("dmce+ppi", "dmce", overlap_key, "<")]))
    out.append(("dmce+ppi T95 within 10 % of dmce's", "open", [("dmce+ppi", "dmce", "t95_s", "within10")]))
    for m in ("dmce+ppi", "dmce+mh"):
        out.append((f"{m} T95 below dmce's", "forest", [(m, "dmce", "t95_s", "<")]))
    for env in ("open", "forest", "urban"):
        out.append(("dmce+ppi+mh lowest overlap of the DMCE variants", env,
                    [("dmce+ppi+mh", m, overlap_key, "<") for m in DMCE if m != "dmce+ppi+mh"]))
    for env in WORLDS:
        out.append(("dmce-global T95 below dmce's", env, [("dmce-global", "dmce", "t95_s", "<")]))
        out.append(("dmce T95 below mcts's", env, [("dmce", "mcts", "t95_s", "<")]))
        out.append(("dmce overlap below mcts's", env, [("dmce", "mcts", overlap_key, "<")]))
        out.append(("every DMCE variant's T95 below every classic baseline's", env,
                    [(m, c, "t95_s", "<") for m in DMCE for c in CLASSIC]))
    return out


def holds(runs, a, b, env, key, want):
    ma, mb = mean(runs, a, env, key), mean(runs, b, env, key)
    if math.isnan(ma) or math.isnan(mb):
        return None
    if want == "within10":
        return abs(ma - mb) <= 0.10 * mb
    return ma < mb


def report(after, before, overlap_key):
    print(f"\n#### Orderings (overlap = `{overlap_key}`; A - B paired over seeds, mean ± standard error)\n")
    print("| claim | world | after: A - B | holds after | before: A - B | holds before |")
    print("| --- | --- | --- | :---: | --- | :---: |")
    for claim, env, parts in claims(after, overlap_key):
        cells_a, cells_b, ok_a, ok_b = [], [], [], []
        for a, b, key, want in parts:
            scale, unit = (100.0, " pp") if "overlap" in key else (1.0, " s")
            tag = f"{a} - {b}: " if len(parts) > 1 else ""
            pa = paired(after, a, b, env, key)
            if len(parts) <= 3:
                cells_a.append(tag + fmt(pa, scale, unit))
            ok_a.append(holds(after, a, b, env, key, want))
            if before is not None:
                pb = paired(before, a, b, env, key)
                if len(parts) <= 3:
                    cells_b.append(tag + fmt(pb, scale, unit))
                ok_b.append(holds(before, a, b, env, key, want))
        if len(parts) > 3:  # the baselines claim: summarise
            cells_a = [f"{sum(bool(x) for x in ok_a)}/{len(ok_a)} pairs hold"]
            cells_b = [f"{sum(bool(x) for x in ok_b)}/{len(ok_b)} pairs hold"] if before is not None else []

        def verdict(oks):
            if not oks or any(x is None for x in oks):
                return "n/a"
            return "yes" if all(oks) else "**no**"

        print(f"| {claim} | {env} | {'<br>'.join(cells_a)} | {verdict(ok_a)} | "
              f"{'<br>'.join(cells_b) if before is not None else ''} | {verdict(ok_b) if before is not None else ''} |")


def relay_share(after):
    print("\n#### The seed's relay share (`relay_fraction_used`) and `relay_fraction`, mean over seeds\n")
    print("| world | " + " | ".join(f"{m} used / accepted [%]" for m in ("dmce+mh", "dmce+ppi+mh")) + " |")
    print("| --- | ---: | ---: |")
    for env in WORLDS:
        cells = []
        for m in ("dmce+mh", "dmce+ppi+mh"):
            cells.append(f"{100 * mean(after, m, env, 'relay_fraction_used'):.1f} / "
                         f"{100 * mean(after, m, env, 'relay_fraction'):.1f}")
        print(f"| {env} | " + " | ".join(cells) + " |")


def means(after):
    keys = ("t95_s", "overlap", "overlap_t95", "overlap_mapped", "overlap_mapped_t95")
    print("\n#### Means over seeds (T95 not reached counts as 450 s; its count in brackets)\n")
    print("| world | method | T95 [s] | overlap [%] | overlap@T95 [%] | overlap_mapped [%] | overlap_mapped@T95 [%] |")
    print("| --- | --- | ---: | ---: | ---: | ---: | ---: |")
    methods = ("mcts",) + CLASSIC + ("dmce-global",) + DMCE
    for env in WORLDS:
        for m in methods:
            rows = after.get((m, env), {})
            if not rows:
                continue
            missed = sum(1 for r in rows.values() if r.get("t95_s", "") in ("", "None"))
            cells = []
            for k in keys:
                v = mean(after, m, env, k)
                cells.append("--" if math.isnan(v) else (f"{v:.1f}" if k == "t95_s" else f"{100 * v:.1f}"))
            if missed:
                cells[0] += f" ({missed} not reached)"
            print(f"| {env} | {m} | " + " | ".join(cells) + " |")


def load_variants(d):
    """{(variant, method, env): {seed: row}} from a sweep with [[variants]] (configs/seed_fidelity.toml)."""
    runs = defaultdict(dict)
    with open(Path(d) / "results.csv") as f:
        for row in csv.DictReader(f):
            for v in (row.get("variants") or "").split(";"):
                if v:
                    runs[v, row["method"], row["env"]][int(row["seed"])] = row
    return runs


def fidelity(d):
    """Each alternative against the seed's reading (variant "seed"), same method and seeds."""
    runs = load_variants(d)
    variants = sorted({v for v, _, _ in runs if v != "seed"})
    keys = (("t95_s", 1.0, "s"), ("overlap_mapped", 100.0, "pp"), ("overlap", 100.0, "pp"),
            ("fallback_fraction", 100.0, "pp"))
    print("\n#### Each choice against the seed's reading: variant - seed, paired over seeds (mean ± se)\n")
    print("| variant | method | world | T95 [s] | overlap_mapped [pp] | overlap [pp] | fallbacks [pp] |")
    print("| --- | --- | --- | ---: | ---: | ---: | ---: |")
    for v in variants:
        for m in DMCE:
            for env in WORLDS:
                if (v, m, env) not in runs or ("seed", m, env) not in runs:
                    continue
                cells = []
                for key, scale, _ in keys:
                    p = paired_rows(runs[v, m, env], runs["seed", m, env], key)
                    cells.append("n/a" if p is None else f"{p[0] * scale:+.1f} ± {p[1] * scale:.1f}")
                print(f"| {v} | {m} | {env} | " + " | ".join(cells) + " |")
    print("\n#### The seed's reading (variant seed), means over seeds\n")
    print("| method | world | T95 [s] | overlap_mapped [%] | overlap [%] | fallbacks [%] |")
    print("| --- | --- | ---: | ---: | ---: | ---: |")
    for m in DMCE:
        for env in WORLDS:
            if ("seed", m, env) in runs:
                r = {(m, env): runs["seed", m, env]}
                print(f"| {m} | {env} | {mean(r, m, env, 't95_s'):.1f} | {100 * mean(r, m, env, 'overlap_mapped'):.1f} | "
                      f"{100 * mean(r, m, env, 'overlap'):.1f} | {100 * mean(r, m, env, 'fallback_fraction'):.1f} |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("after", help="sweep directory of the code under test")
    ap.add_argument("--before", help="sweep directory of the code before, for the before/after columns")
    ap.add_argument("--baselines", help="a sweep directory the classic baselines' runs come from, where AFTER lacks them")
    ap.add_argument("--fidelity", action="store_true",
                    help="AFTER is a configs/seed_fidelity.toml sweep: print each variant against the seed's reading")
    ap.add_argument("--seeds", help="only these seeds, e.g. 1-10 (the acceptance's 10 seeds)")
    args = ap.parse_args()
    if args.seeds:
        global SEEDS
        lo, _, hi = args.seeds.partition("-")
        SEEDS = set(range(int(lo), int(hi or lo) + 1))
    if args.fidelity:
        fidelity(args.after)
        return
    after = load(args.after, args.baselines)
    before = load(args.before, args.baselines) if args.before else None
    for key in ("overlap_mapped", "overlap"):
        report(after, before, key)
    relay_share(after)
    means(after)


if __name__ == "__main__":
    main()
