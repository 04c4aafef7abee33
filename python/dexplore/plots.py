"""Pictures of episodes (matplotlib, Agg: works headless)."""
from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Optional

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402

if TYPE_CHECKING:  # pragma: no cover
    from .episode import EpisodeResult

#: unknown, free, occupied
MAP_COLORS = ListedColormap(["#b9b9b9", "#ffffff", "#2b2b2b"])


def distinct_colors(n: int):
    """n colours told apart easily (tab10, tab20 beyond ten), for robots or methods."""
    cmap = plt.get_cmap("tab10" if n <= 10 else "tab20")
    return [cmap(i % cmap.N) for i in range(n)]


def show_grid(ax, cells: np.ndarray, resolution: float, origin, title: Optional[str] = None) -> None:
    """Draw a (height, width) 0/1/2 grid in metres, row 0 at the bottom."""
    h, w = cells.shape
    extent = (origin[0], origin[0] + w * resolution, origin[1], origin[1] + h * resolution)
    ax.imshow(cells, origin="lower", cmap=MAP_COLORS, vmin=0, vmax=2, extent=extent, interpolation="nearest")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_aspect("equal")
    if title:
        ax.set_title(title, fontsize=10)


#: Metrics every episode picture carries in its PNG text chunks, so a committed picture can be
#: checked against the run it claims to show (tests/python/test_docs_pictures.py).
STAMPED = ("method", "env", "robots", "seed", "duration_s", "t90_s", "t95_s", "coverage_final", "overlap")


def picture_stamp(metrics: dict) -> dict:
    """PNG text chunks naming the episode a picture shows: "dexplore:<metric>" -> repr of its value."""
    return {f"dexplore:{k}": repr(metrics.get(k)) for k in STAMPED}


def draw_team_map_rgb(episode, world, size_px: int = 480) -> np.ndarray:
    """A live episode's team map with every robot's trajectory and position, as an (H, W, 3) uint8 image."""
    truth = world.truth
    fig = plt.figure(figsize=(size_px / 100, size_px / 100), dpi=100)
    ax = fig.add_axes([0, 0, 1, 1])
    show_grid(ax, episode.team_map().cells(), episode.belief_geometry.resolution,
              np.asarray(truth.geometry.origin), "")
    ax.set_axis_off()
    for i, color in enumerate(distinct_colors(episode.num_robots)):
        x, y = episode.position(i)
        traj = episode.trajectory(i)
        if len(traj):
            ax.plot(traj[:, 0], traj[:, 1], "-", color=color, lw=1.0)
        ax.plot([x], [y], "^", color=color, ms=6, mec="black", mew=0.5)
    fig.canvas.draw()
    image = np.asarray(fig.canvas.buffer_rgba())[:, :, :3].copy()
    plt.close(fig)
    return image


def plot_episode(result: "EpisodeResult", path: "str | Path") -> Path:
    """Ground truth, the team's map with trajectories, starts and last plans, and coverage over time."""
    truth = result.world.truth
    res, origin = truth.resolution, np.asarray(truth.geometry.origin)
    m = result.metrics
    colors = distinct_colors(len(result.trajectories))
    fig = plt.figure(figsize=(15, 5.2))
    grid = fig.add_gridspec(1, 3, width_ratios=[1, 1, 0.9])
    ax_truth, ax_team, ax_cov = fig.add_subplot(grid[0]), fig.add_subplot(grid[1]), fig.add_subplot(grid[2])
    show_grid(ax_truth, truth.cells(), res, origin, f"ground truth ({result.world.source})")
    show_grid(ax_team, result.team_map, result.belief_resolution_m or res, origin,
              "team map, trajectories and last plans")
    for i, (traj, color) in enumerate(zip(result.trajectories, colors)):
        for ax in (ax_truth, ax_team):
            ax.plot(traj[:, 0], traj[:, 1], "-", color=color, lw=1.0, alpha=0.9)
            ax.plot(result.starts[i, 0], result.starts[i, 1], "o", color=color, ms=5, mec="black", mew=0.5)
            ax.plot(traj[-1, 0], traj[-1, 1], "^", color=color, ms=6, mec="black", mew=0.5)
        estimated = result.estimated_trajectories[i] if result.estimated_trajectories else []
        if len(estimated) > 1 and not np.array_equal(estimated, traj):  # the robot's own belief of its path
            ax_team.plot(estimated[:, 0], estimated[:, 1], ":", color=color, lw=1.0,
                         label="estimated trajectory" if i == 0 else None)
        plan = result.plans[i]
        if len(plan) > 1:
            ax_team.plot(plan[:, 0], plan[:, 1], "--", color=color, lw=1.6)
            ax_team.plot(plan[1:, 0], plan[1:, 1], "x", color=color, ms=5)
    if ax_team.get_legend_handles_labels()[0]:
        ax_team.legend(loc="upper right", fontsize=7)
    ax_cov.plot(result.times, result.coverage, color="black", lw=2, label="team coverage")
    for i, color in enumerate(colors):
        ax_cov.plot(result.times, result.knowledge[:, i], color=color, lw=0.8, alpha=0.8,
                    label="robot knowledge" if i == 0 else None)
    for key, style in (("t90_s", ":"), ("t95_s", "--")):
        if m.get(key) is not None:
            ax_cov.axvline(m[key], color="grey", ls=style, lw=1, label=f"{key[:3].upper()} = {m[key]:.1f} s")
    ax_cov.set_xlabel("time [s]")
    ax_cov.set_ylabel("fraction of explorable area")
    ax_cov.set_ylim(0, 1.02)
    ax_cov.grid(alpha=0.3)
    ax_cov.legend(loc="lower right", fontsize=8)
    ax_cov.set_title(  # two lines: one would run past the figure's right edge
        f"{m['method']}, {m['robots']} robots, seed {m['seed']}\n"
        f"coverage {m['coverage_final']:.3f}, overlap {m['overlap']:.2f}", fontsize=10)
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out, dpi=110, metadata=picture_stamp(m))
    plt.close(fig)
    return out


def plot_ppi_snapshot(result: "EpisodeResult", snap: dict, path: "str | Path") -> Path:
    """The PPI field one robot planned with at one time, over its belief map, with its plan and the peer plans it holds."""
    truth = result.world.truth
    res, origin = snap.get("resolution", truth.resolution), np.asarray(truth.geometry.origin)
    h, w = snap["belief"].shape
    extent = (origin[0], origin[0] + w * res, origin[1], origin[1] + h * res)
    fig, ax = plt.subplots(figsize=(7.5, 6.5))
    show_grid(ax, snap["belief"], res, origin)
    field = np.ma.masked_less_equal(snap["field"], 1e-3)
    im = ax.imshow(field, origin="lower", extent=extent, cmap="inferno_r", vmin=0.0, vmax=1.0, alpha=0.75,
                   interpolation="nearest")
    fig.colorbar(im, ax=ax, fraction=0.046, pad=0.04, label="PPI field P(x)")
    colors = distinct_colors(len(result.trajectories))
    for source, hops, age, plan in snap["peer_plans"]:
        if len(plan):
            ax.plot(plan[:, 0], plan[:, 1], "--", color=colors[source], lw=1.2,
                    label=f"robot {source}: {hops} hop{'s' if hops != 1 else ''}, {age:g} s old")
            ax.plot(plan[0, 0], plan[0, 1], "o", color=colors[source], ms=6, mec="black", mew=0.5)
    me = snap["robot"]
    if len(snap["plan"]) > 1:
        ax.plot(snap["plan"][:, 0], snap["plan"][:, 1], "-", color=colors[me], lw=2.0, label=f"robot {me}'s plan")
    ax.plot(snap["position"][0], snap["position"][1], "*", color=colors[me], ms=15, mec="black", mew=0.6)
    if snap["peer_plans"] or len(snap["plan"]) > 1:
        ax.legend(loc="upper right", fontsize=7)
    m = result.metrics
    ax.set_title(f"PPI seen by robot {snap['robot']} at t = {snap['time_s']:g} s ({m['method']}, seed {m['seed']})",
                 fontsize=10)
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out
