#!/usr/bin/env python3
"""Statistics of the generated worlds over seeds: size, occupied fraction, free and
explorable area, corridor width, and what the generator built (tunnel junctions,
loops, caverns; indoor rooms, doors, loops, corridors). Prints Markdown tables
(docs/worlds.md keeps the output).

    .venv/bin/python scripts/world_stats.py [--seeds 1-10] [--kinds indoor] [--indoor-sizes 15x10 30x20 60x40]

Corridor width: twice the clearance (Euclidean distance to the nearest occupied
cell, by a two-pass chamfer transform) at ridge cells, i.e. free cells whose
clearance no 8-neighbour exceeds: the width of the passage they are the middle of.
"""
from __future__ import annotations

import argparse

import numpy as np

import dexplore
from dexplore import _core
from dexplore.config import parse_world_size

#: Indoor statistics in the order docs/worlds.md shows them.
INDOOR = ("free_area_m2", "rooms", "doors", "door_width_min_m", "door_width_max_m", "loops", "corridors",
          "corridor_length_m", "dead_ends", "furniture", "hall_area_m2", "wall_thickness_m")


def clearance(free: np.ndarray, res: float) -> np.ndarray:
    """Chamfer (1, sqrt 2) distance from each free cell to the nearest non-free cell, metres."""
    h, w = free.shape
    inf = 1e9
    d = np.where(free, inf, 0.0)
    s2 = np.sqrt(2.0)
    for y in range(h):  # forward pass, row by row (vectorised along x where the recurrence allows)
        if y > 0:
            up = d[y - 1]
            d[y] = np.minimum(d[y], up + 1.0)
            d[y, 1:] = np.minimum(d[y, 1:], up[:-1] + s2)
            d[y, :-1] = np.minimum(d[y, :-1], up[1:] + s2)
        row = d[y]
        for x in range(1, w):
            if row[x - 1] + 1.0 < row[x]:
                row[x] = row[x - 1] + 1.0
    for y in range(h - 1, -1, -1):
        if y < h - 1:
            dn = d[y + 1]
            d[y] = np.minimum(d[y], dn + 1.0)
            d[y, 1:] = np.minimum(d[y, 1:], dn[:-1] + s2)
            d[y, :-1] = np.minimum(d[y, :-1], dn[1:] + s2)
        row = d[y]
        for x in range(w - 2, -1, -1):
            if row[x + 1] + 1.0 < row[x]:
                row[x] = row[x + 1] + 1.0
    return d * res


def ridge_widths(free: np.ndarray, res: float) -> np.ndarray:
    c = clearance(free, res)
    padded = np.pad(c, 1, constant_values=0.0)
    h, w = c.shape
    neighbours = np.stack([padded[1 + dy:1 + dy + h, 1 + dx:1 + dx + w]
                           for dy in (-1, 0, 1) for dx in (-1, 0, 1) if dy or dx])
    ridge = free & (c >= neighbours.max(axis=0)) & (c > res)
    return 2.0 * c[ridge]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", default="1-10", help="seed range, e.g. 1-10")
    ap.add_argument("--kinds", nargs="+", default=None, help="world kinds (default all)")
    ap.add_argument("--indoor-sizes", nargs="*", default=[], metavar="WxH",
                    help="also the indoor statistics at these sizes (each over the same seeds)")
    args = ap.parse_args()
    lo, _, hi = args.seeds.partition("-")
    seeds = range(int(lo), int(hi or lo) + 1)
    kinds = args.kinds or dexplore.world_kinds()
    print("| world | size [m] | occupied [%] | free [m²] | explorable [m²] | corridor width p10–p50–p90 [m] | built |")
    print("| --- | --- | ---: | ---: | ---: | --- | --- |")
    for kind in kinds:
        rows = []
        for seed in seeds:
            gen = _core.generate_world(kind, seed, 0.0)
            grid = gen.truth
            cells = grid.cells()
            res = grid.resolution
            cfg = dexplore.EpisodeConfig(env=kind, robots=1, method="frontier", seed=seed, duration_s=1)
            episode, _ = dexplore.build_episode(cfg)
            explorable = episode.explorable().astype(bool)
            widths = ridge_widths(cells == 1, res) if kind != "open" else np.array([np.nan])
            rows.append(dict(
                size=(grid.width * res, grid.height * res), occupied=(cells == 2).mean(),
                free=(cells == 1).sum() * res * res, explorable=explorable.sum() * res * res,
                widths=widths, stats=dict(gen.stats)))
        w_all = np.concatenate([r["widths"] for r in rows])
        width = "--" if np.isnan(w_all).all() else "–".join(f"{np.percentile(w_all, q):.1f}" for q in (10, 50, 90))
        stats = {k: np.mean([r["stats"][k] for r in rows]) for k in rows[0]["stats"]}
        built = "see below" if kind == "indoor" else ", ".join(f"{k} {v:.1f}" for k, v in stats.items()) or "--"
        sx, sy = rows[0]["size"]
        mean = lambda key: np.mean([r[key] for r in rows])  # noqa: E731
        print(f"| {kind} | {sx:g} × {sy:g} | {100 * mean('occupied'):.1f} | {mean('free'):.0f} | "
              f"{mean('explorable'):.0f} | {width} | {built} |")
    print(f"\nMeans over seeds {args.seeds}.")
    if args.indoor_sizes:
        indoor_table(seeds, args.seeds, [parse_world_size(s) for s in args.indoor_sizes])


def indoor_table(seeds, label: str, sizes) -> None:
    """The indoor generator's own statistics per size: mean (min–max) over the seeds."""
    print(f"\n| indoor size [m] | duration [s] | " + " | ".join(INDOOR) + " |")
    print("| --- | ---: | " + " | ".join("---:" for _ in INDOOR) + " |")
    for size in sizes:
        stats = [dict(_core.generate_world("indoor", seed, 0.0, size).stats) for seed in seeds]
        cells = []
        for key in INDOOR:
            values = np.array([s[key] for s in stats])
            digits = 2 if key.endswith("_m") else 0
            cells.append(f"{values.mean():.{digits}f} ({values.min():.{digits}f}–{values.max():.{digits}f})"
                         if len(values) > 1 else f"{values[0]:.{digits}f}")
        print(f"| {size[0]:g} × {size[1]:g} | {_core.suggested_duration_s('indoor', size):.0f} | "
              + " | ".join(cells) + " |")
    print(f"\nIndoor: mean (min–max) over seeds {label}.")


if __name__ == "__main__":
    main()
