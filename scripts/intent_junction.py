#!/usr/bin/env python3
"""Where PPI's penalty and goal intent's claims fall, against the world's transit cells.

    python scripts/intent_junction.py [--out docs/results/intent] [--env tunnel] [--seed 1] [--robots 5]

The seed's limitation: PPI cannot tell redundant exploration from shared transit (corridors,
doors, tunnel junctions). This runs one episode of `dmce+ppi` and one of `dmce+gi+mh` on the same
world and seed and, every 5 s, measures for every robot

* PPI: the share of its field's mass (what it penalises) that lies on transit cells;
* goal intent: the share of what peers' claims take from it that lies on transit cells: the
  frontier cells they strike (gi.region "frontier", the design selected on seeds 1-10) or the
  unknown cells it counts as seen (--gi-region disc);

next to the transit share of the world's free cells. Transit cells are metrics/transit.h's (free
cells in no free disc of the world's transit width: 5 m in the tunnel world).

Pictures: the moment of the `dmce+ppi` episode at which one robot's field puts the most mass on
transit cells it already knows to be free (passages it has to use again), and the same robot at
the same time in the `dmce+gi+mh` episode with its peers' claims. Deterministic (seeded).
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from dexplore import EpisodeConfig, _core  # noqa: E402
from dexplore.episode import build_episode  # noqa: E402
from dexplore.plots import distinct_colors, show_grid  # noqa: E402
from ppi_investigation import freshest  # noqa: E402 - scripts/, beside this one: the fresh plans a robot holds

SAMPLE_S = 5.0


def belief_to_truth_index(episode, truth) -> np.ndarray:
    """For each belief cell (row-major), the flat index of the truth cell holding its centre (-1: outside)."""
    g = episode.belief_geometry
    t = truth.geometry
    ys, xs = np.mgrid[0:g.height, 0:g.width]
    cx = g.origin[0] + (xs + 0.5) * g.resolution
    cy = g.origin[1] + (ys + 0.5) * g.resolution
    tx = np.floor((cx - t.origin[0]) / t.resolution).astype(int)
    ty = np.floor((cy - t.origin[1]) / t.resolution).astype(int)
    inside = (tx >= 0) & (tx < t.width) & (ty >= 0) & (ty < t.height)
    return np.where(inside, ty * t.width + tx, -1).ravel()


def run(env: str, seed: int, robots: int, method: str, gi_region: str = "frontier"):
    cfg = EpisodeConfig(env=env, seed=seed, method=method, robots=robots)
    if method != "dmce+ppi":
        cfg.set("gi.region", gi_region)
    episode, world = build_episode(cfg)
    width = cfg.lower(world.kind, world.defaults)[0].transit_width_m
    transit = _core.transit_cells(world.truth, width).ravel().astype(bool)
    to_truth = belief_to_truth_index(episode, world.truth)
    on_transit = np.where(to_truth >= 0, transit[np.maximum(to_truth, 0)], False)
    samples = []  # (time, robot, share on transit, mass on known-free transit, total mass)
    snapshots = {}
    while not episode.done:
        episode.run_until(episode.time_s + SAMPLE_S)
        for i in range(episode.num_robots):
            belief = episode.belief(i).cells().ravel()
            if method == "dmce+ppi":
                mass = _core.ppi_field(episode, i).ravel().astype(float)
            else:  # region disc: the unknown cells counted as seen; frontier: the frontier cells struck
                mass = np.zeros(belief.size)
                claimed = _core.claimed_cells(episode, i) if gi_region == "disc" else \
                    _core.claimed_frontier_cells(episode, i)
                mass[np.asarray(claimed, dtype=int)] = 1.0
            total = float(mass.sum())
            if total <= 0.0:
                continue
            known_free_transit = float(mass[on_transit & (belief == 1)].sum())
            samples.append((episode.time_s, i, float(mass[on_transit].sum()) / total, known_free_transit, total))
            snapshots[(round(episode.time_s, 3), i)] = dict(
                belief=episode.belief(i).cells(), mass=mass.reshape(episode.belief(i).cells().shape),
                position=np.asarray(episode.position(i)), plan=np.asarray(episode.current_plan(i)),
                peers=[(p.source_id, np.asarray(p.waypoints), p.intent if p.has_intent else None)
                       for p in freshest(episode.peer_plans(i), episode.time_s)])
    free = world.truth.cells().ravel() == 1
    return dict(episode=episode, world=world, transit=transit, world_transit_share=float(transit[free].mean()),
                samples=np.asarray(samples, dtype=float).reshape(-1, 5), snapshots=snapshots,
                metrics=episode.metrics(), width=width)


def share(result) -> float:
    """Over the episode, the mean share (%) of what a robot penalises or claims that lies on transit cells."""
    return 100 * float(np.mean(result["samples"][:, 2])) if len(result["samples"]) else float("nan")


def known(result) -> float:
    """The same, on transit cells the robot already knows to be free (passages it must use again)."""
    s = result["samples"]
    return 100 * float(np.mean(s[:, 3] / s[:, 4])) if len(s) else float("nan")


def draw(ax, result, snap, robot, title, field: bool):
    ep, world = result["episode"], result["world"]
    g = ep.belief_geometry
    origin = np.asarray(g.origin)
    show_grid(ax, snap["belief"], g.resolution, origin)
    t = world.truth.geometry
    # Transit tinted only where the robot knows the cell is free (the truth elsewhere would be a spoiler).
    transit = result["transit"].reshape(t.height, t.width).copy()
    if (t.width, t.height) == (g.width, g.height):
        transit &= snap["belief"] == 1
    extent_t = (t.origin[0], t.origin[0] + t.width * t.resolution, t.origin[1], t.origin[1] + t.height * t.resolution)
    ax.imshow(np.ma.masked_equal(transit, 0), origin="lower", extent=extent_t, cmap="winter", alpha=0.18,
              interpolation="nearest")
    h, w = snap["mass"].shape
    extent = (origin[0], origin[0] + w * g.resolution, origin[1], origin[1] + h * g.resolution)
    if field:
        ax.imshow(np.ma.masked_less_equal(snap["mass"], 1e-3), origin="lower", extent=extent, cmap="inferno_r",
                  vmin=0, vmax=1, alpha=0.7, interpolation="nearest")
    else:  # claimed cells: a marker each, visible even when they are a few frontier cells
        iy, ix = np.nonzero(snap["mass"] > 0)
        ax.scatter(origin[0] + (ix + 0.5) * g.resolution, origin[1] + (iy + 0.5) * g.resolution, s=9,
                   color="#e6550d", marker="s", linewidths=0, alpha=0.8)
    colors = distinct_colors(ep.num_robots)
    for source, wp, intent in snap["peers"]:
        if len(wp):
            ax.plot(wp[:, 0], wp[:, 1], "--", color=colors[source], lw=1.2)
        if intent is not None:
            for p in np.asarray(intent.points).reshape(-1, 2):
                ax.add_patch(plt.Circle(p, intent.radius_m, fill=False, color=colors[source], lw=0.8))
    if len(snap["plan"]) > 1:
        ax.plot(snap["plan"][:, 0], snap["plan"][:, 1], "-", color=colors[robot], lw=1.8)
    ax.plot(*snap["position"], "*", color=colors[robot], ms=15, mec="black", mew=0.6)
    lo = np.maximum(snap["position"] - 40, origin)
    hi = np.minimum(lo + 80, origin + g.resolution * np.asarray([w, h]))
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_title(title, fontsize=9)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default="docs/results/intent", help="where the picture and numbers go")
    ap.add_argument("--env", default="tunnel")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--robots", type=int, default=5)
    ap.add_argument("--gi-region", default="frontier", choices=("frontier", "disc"),
                    help="the goal-intent design drawn [frontier: the one selected on seeds 1-10]")
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    ppi = run(args.env, args.seed, args.robots, "dmce+ppi")
    gi = run(args.env, args.seed, args.robots, "dmce+gi+mh", args.gi_region)
    # The PPI moment: the most field mass on transit cells the robot already knows to be free.
    k = int(np.argmax(ppi["samples"][:, 3]))
    time_s, robot = ppi["samples"][k, 0], int(ppi["samples"][k, 1])
    key = (round(time_s, 3), robot)
    # The goal-intent moment: the same robot's sample with the most claimed (or struck) cells.
    mine = gi["samples"][gi["samples"][:, 1] == robot]
    pick = mine if len(mine) else gi["samples"]
    j = int(np.argmax(pick[:, 4]))
    gi_key = (round(pick[j, 0], 3), int(pick[j, 1]))
    fig, axes = plt.subplots(1, 2, figsize=(16, 7.8))
    draw(axes[0], ppi, ppi["snapshots"][key], robot,
         f"dmce+ppi, robot {robot} at t = {time_s:.0f} s: its PPI field (dark = strong penalty) over the transit "
         f"cells (blue tint)\n{100 * ppi['samples'][k, 2]:.0f} % of this field is on transit; over the episode "
         f"{share(ppi):.0f} % on transit, {known(ppi):.0f} % on transit it knows is free", field=True)
    draw(axes[1], gi, gi["snapshots"][gi_key], gi_key[1],
         f"dmce+gi+mh (gi.region = {args.gi_region}), robot {gi_key[1]} at t = {gi_key[0]:.0f} s: "
         f"{'unknown cells counted as claimed' if args.gi_region == 'disc' else 'frontier cells struck'} (orange), "
         f"claims held (rings)\nover the episode {share(gi):.0f} % of claimed cells on transit, "
         f"{known(gi):.0f} % on transit it knows is free", field=False)
    fig.suptitle(f"{args.env} world, seed {args.seed}, {args.robots} robots: transit = free cells in no free disc "
                 f"{ppi['width']:g} m across ({100 * ppi['world_transit_share']:.0f} % of the free cells); dashed: "
                 "peers' plans, solid: the robot's own plan", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.95))
    picture = out / f"junction_{args.env}_seed{args.seed}_{args.gi_region}.png"
    fig.savefig(picture, dpi=100)
    plt.close(fig)
    numbers = dict(env=args.env, seed=args.seed, robots=args.robots, gi_region=args.gi_region,
                   transit_width_m=ppi["width"],
                   world_transit_share=ppi["world_transit_share"],
                   ppi_field_share_on_transit=share(ppi) / 100, gi_claim_share_on_transit=share(gi) / 100,
                   ppi_field_share_on_known_free_transit=known(ppi) / 100,
                   gi_claim_share_on_known_free_transit=known(gi) / 100,
                   ppi_picture=dict(time_s=time_s, robot=robot), gi_picture=dict(time_s=gi_key[0], robot=gi_key[1]),
                   metrics={m: {k2: r["metrics"][k2] for k2 in ("t95_s", "overlap", "overlap_transit_share")}
                            for m, r in (("dmce+ppi", ppi), ("dmce+gi+mh", gi))})
    (out / f"junction_{args.env}_seed{args.seed}_{args.gi_region}.json").write_text(json.dumps(numbers, indent=2) + "\n")
    print("wrote", picture)
    print(json.dumps(numbers, indent=2))


if __name__ == "__main__":
    main()
