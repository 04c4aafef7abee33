#!/usr/bin/env python3
"""Renders the generated worlds to PNGs (docs/worlds/<kind>.png by default).

Usage: python scripts/render_worlds.py [--seed 1] [--out docs/worlds] [--kinds forest urban] [--size 60x40]

Occupied cells are dark, free cells light; the default start is marked with its
start area (5 m; indoor 3 m, its WORLD_DEFAULTS); axes are in metres. Prints each world's size and occupied
fraction (add --seeds 1 2 3 4 5 to print the fractions for several seeds).
"""
from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

from dexplore import _core  # noqa: E402
from dexplore.config import WORLD_DEFAULTS, parse_world_size  # noqa: E402

START_AREA_M = 5.0
OCCUPIED = 2


def occupied_fraction(grid) -> float:
    return float((grid.cells() == OCCUPIED).mean())


def render(kind: str, seed: int, out_dir: Path, resolution_m: float = 0.0, size_m=(0.0, 0.0)) -> Path:
    world = _core.generate_world(kind, seed, resolution_m, size_m)
    grid = world.truth
    res = grid.resolution
    w_m, h_m = grid.width * res, grid.height * res
    frac = occupied_fraction(grid)
    ox, oy = (float(v) for v in grid.geometry.origin)

    fig_w = 6.4
    fig, ax = plt.subplots(figsize=(fig_w, 0.8 * fig_w * h_m / w_m + 0.9))
    cmap = ListedColormap(["#f2efe6", "#2b2b2b"])  # free, occupied
    ax.imshow(grid.cells() == OCCUPIED, cmap=cmap, vmin=0, vmax=1, origin="lower", interpolation="nearest",
              extent=(ox, ox + w_m, oy, oy + h_m))
    sx, sy = (float(v) for v in world.default_start)
    area = WORLD_DEFAULTS.get(kind, {}).get("episode", {}).get("start_area_m", START_AREA_M)
    half = area / 2
    ax.add_patch(Rectangle((sx - half, sy - half), area, area, fill=False, ec="#d62728", lw=1.2,
                           label=f"start area ({area:g} m)"))
    ax.plot([sx], [sy], marker="*", ms=11, color="#d62728", mec="white", mew=0.6, ls="none", label="default start")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"{kind}: {w_m:g} x {h_m:g} m at {res:g} m/cell, seed {seed}, {100 * frac:.1f} % occupied",
                 fontsize=10)
    ax.legend(loc="upper right", fontsize=8, framealpha=0.9)
    fig.tight_layout()
    out_dir.mkdir(parents=True, exist_ok=True)
    sized = size_m[0] > 0
    path = out_dir / (f"{kind}_{size_m[0]:g}x{size_m[1]:g}.png" if sized else f"{kind}.png")
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return path


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=1, help="world seed to render (default 1)")
    parser.add_argument("--out", type=Path, default=Path(__file__).resolve().parent.parent / "docs" / "worlds",
                        help="output directory (default docs/worlds)")
    parser.add_argument("--kinds", nargs="+", default=list(_core.world_kinds()), help="kinds to render (default all)")
    parser.add_argument("--resolution", type=float, default=0.0,
                        help="cell size in metres (default 0: each kind's default resolution)")
    parser.add_argument("--size", default=None, metavar="WxH",
                        help="world size in metres (indoor only; writes <kind>_<W>x<H>.png)")
    parser.add_argument("--seeds", type=int, nargs="*", default=[],
                        help="also print the occupied fraction for these seeds")
    args = parser.parse_args(argv)
    size = parse_world_size(args.size) if args.size else (0.0, 0.0)
    for kind in args.kinds:
        path = render(kind, args.seed, args.out, args.resolution, size)
        print(f"{kind:7s} -> {path} ({path.stat().st_size / 1024:.0f} kB)")
        if args.seeds:
            fracs = [occupied_fraction(_core.generate_world(kind, s, args.resolution, size).truth) for s in args.seeds]
            print("         occupied: " + ", ".join(f"seed {s}: {100 * f:.1f} %" for s, f in zip(args.seeds, fracs))
                  + f" (mean {100 * np.mean(fracs):.1f} %)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
