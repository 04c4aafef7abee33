#!/usr/bin/env python3
"""The evidence of docs/ppi-investigation.md: how PPI's penalty compares with the information gain.

    .venv/bin/python scripts/ppi_investigation.py [--out docs/images] [--seeds 1 2 3] [--set group.field=value ...]

1. Pictures: the PPI field robot 0 plans with, its candidate root branches (mean gain and mean
   penalty of each) and the branch it chose, at its first decisions with peer plans in an open world.
2. Per rollout: IG against lambda_PPI * C (m^2), per world, from the planners' rollout logs.
3. Per decision: the chosen branch's gain and penalty, the best-gain branch's, whether PPI changed
   the choice, and the fallbacks; printed as Markdown tables.

Everything is deterministic (seeded episodes); extra --set overrides apply to every run.
"""
from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from dexplore import EpisodeConfig, _core  # noqa: E402
from dexplore.episode import build_episode  # noqa: E402
from dexplore.plots import distinct_colors, show_grid  # noqa: E402

WORLDS = ("open", "forest", "urban", "tunnel")


def config(env: str, seed: int, method: str, overrides, rollouts: int = 0) -> EpisodeConfig:
    cfg = EpisodeConfig(env=env, seed=seed, method=method, robots=5, duration_s=450)
    for item in overrides:
        key, value = item.split("=", 1)
        cfg.set(key, _parse(value))
    if rollouts:
        cfg.set("mcts.rollout_log_limit", rollouts)
    return cfg


def _parse(text: str):
    for cast in (int, float):
        try:
            return cast(text)
        except ValueError:
            pass
    return {"true": True, "false": False}.get(text.lower(), text)


def freshest(plans, now_s: float, fresh_s: float = 5.0):
    """Each source's newest plan if it is at most fresh_s old (what the PPI field is built from)."""
    best = {}
    for p in plans:
        if p.source_id not in best or p.generation_time_s > best[p.source_id].generation_time_s:
            best[p.source_id] = p
    return [p for _, p in sorted(best.items()) if now_s - p.generation_time_s <= fresh_s]


def decision_pictures(out: Path, overrides, method: str = "dmce+ppi", seed: int = 1, robot: int = 0,
                      count: int = 4) -> Path:
    """A 2 x 2 figure of robot `robot`'s first `count` decisions that had a PPI field."""
    episode, world = build_episode(config("open", seed, method, overrides))
    res = episode.belief_geometry.resolution
    origin = np.asarray(episode.belief_geometry.origin)
    snaps = []
    while not episode.done and len(snaps) < count:
        before = len(episode.decision_log(robot))
        episode.step()
        log = episode.decision_log(robot)
        field = _core.ppi_field(episode, robot)  # the field of this step's planning (the decision's)
        if len(log) > before and log[-1].branches and field is not None and float(np.max(field)) > 0.0:
            snaps.append(dict(record=log[-1], field=field, belief=episode.belief(robot).cells(),
                              plans=freshest(episode.peer_plans(robot), episode.time_s),
                              position=episode.position(robot), plan=episode.current_plan(robot)))
    fig, axes = plt.subplots(2, 2, figsize=(13, 12))
    colors = distinct_colors(episode.num_robots)
    for ax, snap in zip(axes.flat, snaps):
        show_grid(ax, snap["belief"], res, origin)
        h, w = snap["field"].shape
        extent = (origin[0], origin[0] + w * res, origin[1], origin[1] + h * res)
        ax.imshow(np.ma.masked_less_equal(snap["field"], 1e-3), origin="lower", extent=extent, cmap="inferno_r",
                  vmin=0, vmax=1, alpha=0.75, interpolation="nearest")
        for p in snap["plans"]:
            wp = np.asarray(p.waypoints)
            ax.plot(wp[:, 0], wp[:, 1], "--", color=colors[p.source_id], lw=1.2)
            ax.plot(wp[0, 0], wp[0, 1], "o", color=colors[p.source_id], ms=6, mec="black", mew=0.5)
        r = snap["record"]
        for c in r.branches:
            end = np.asarray(c["end"])
            chosen = r.kind != "fallback" and np.linalg.norm(end - np.asarray(r.goal)) < 1e-6
            ax.plot([snap["position"][0], end[0]], [snap["position"][1], end[1]],
                    "-" if chosen else ":", color="black" if chosen else "grey", lw=2.2 if chosen else 1.0)
            ax.annotate(f"{c['gain_m2']:.0f} / {c['penalty_m2']:.0f}", end, fontsize=7,
                        color="black" if chosen else "dimgrey")
        if len(snap["plan"]) > 1:  # the plan it shares from now on (the chosen branch, or the fallback)
            plan = np.asarray(snap["plan"])
            ax.plot(plan[:, 0], plan[:, 1], "-", color=colors[robot], lw=1.5, alpha=0.8)
        ax.plot(snap["position"][0], snap["position"][1], "*", color=colors[robot], ms=15, mec="black", mew=0.6)
        pos = np.asarray(snap["position"])
        lo = np.maximum(pos - 25, origin)  # a 50 m window around the robot, inside the map
        hi = np.minimum(lo + 50, origin + res * np.asarray([w, h]))
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_title(f"t = {r.time_s:.1f} s: {r.kind}{' (' + r.reason + ')' if r.reason else ''}, chosen gain "
                     f"{r.gain_m2:.0f} m2, penalty {r.penalty_m2:.0f} m2\nbest gain {r.best_gain_m2:.0f} m2 "
                     f"(penalty {r.best_penalty_m2:.0f} m2), PPI changed the choice: {r.ppi_changed}", fontsize=9)
    fig.suptitle(f"{method}, open world, seed {seed}: robot {robot}'s candidate root branches "
                 "(labels: mean gain / mean penalty lambda*C, m2; solid: chosen), the PPI field and the peers' "
                 "fresh plans (dashed)", fontsize=10)
    fig.tight_layout()
    path = out / f"ppi_decisions_open_{method.replace('+', '_')}.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def run_logged(env: str, seed: int, method: str, overrides, rollouts: int):
    episode, _ = build_episode(config(env, seed, method, overrides, rollouts))
    while not episode.done:
        episode.run_until(episode.time_s + 50.0)
    rollouts_ = [(r.gain_m2, r.penalty_m2) for i in range(episode.num_robots) for r in episode.rollout_log(i)]
    decisions = [r for i in range(episode.num_robots) for r in episode.decision_log(i)]
    return np.asarray(rollouts_, dtype=float).reshape(-1, 2), decisions, episode.metrics()


def rollout_figure_and_tables(out: Path, overrides, seeds, method: str = "dmce+ppi") -> Path:
    fig, axes = plt.subplots(1, 4, figsize=(18, 4.6))
    rows, drows = [], []
    for ax, env in zip(axes, WORLDS):
        samples, decisions = [], []
        for seed in seeds:
            s, d, _ = run_logged(env, seed, method, overrides, rollouts=300_000)
            samples.append(s)
            decisions.extend(d)
        xy = np.vstack(samples)
        ig, pen = xy[:, 0], xy[:, 1]
        exposed = pen > 0
        ax.hexbin(np.maximum(ig, 0.1), np.maximum(pen, 0.1), xscale="log", yscale="log", bins="log", gridsize=45,
                  cmap="viridis", mincnt=1)
        lim = (0.1, max(1e5, float(pen.max()) * 1.5))
        ax.plot(lim, lim, "r--", lw=1, label="lambda*C = IG")
        ax.set_xlim(0.1, max(1e3, float(ig.max()) * 1.5))
        ax.set_ylim(*lim)
        ax.set_xlabel("IG of the rollout [m2]")
        ax.set_ylabel("lambda_PPI * C [m2] (0 shown at 0.1)")
        ax.set_title(f"{env}: {len(xy)} rollouts, {100 * exposed.mean():.0f} % exposed")
        ax.legend(loc="lower right", fontsize=8)
        rows.append((env, len(xy), np.median(ig), 100 * exposed.mean(),
                     np.median(pen[exposed]) if exposed.any() else 0.0,
                     100 * np.mean(pen[exposed] > ig[exposed]) if exposed.any() else 0.0))
        tree = [d for d in decisions if d.kind in ("displacement", "frontier") or d.reason == "low_gain"]
        drows.append((env, len(decisions), 100 * np.mean([d.ppi_changed for d in tree]),
                      np.mean([d.gain_m2 for d in tree]), np.mean([d.penalty_m2 for d in tree]),
                      np.mean([d.best_gain_m2 for d in tree]), np.mean([d.best_penalty_m2 for d in tree]),
                      100 * np.mean([d.kind == "fallback" for d in decisions]),
                      100 * np.mean([d.reason == "low_gain" for d in decisions])))
    fig.suptitle(f"{method}: information gain against the PPI penalty per rollout (5 robots, seeds "
                 f"{seeds[0]}-{seeds[-1]}, both in m2 of newly known area; value units x the map's area)",
                 fontsize=10)
    fig.tight_layout()
    path = out / f"ppi_ig_vs_penalty_{method.replace('+', '_')}.png"
    fig.savefig(path, dpi=100)
    plt.close(fig)
    print(f"\n#### {method}: per rollout\n")
    print("| world | rollouts | median IG [m2] | exposed [%] | median lambda*C of exposed [m2] | "
          "exposed with lambda*C > IG [%] |")
    print("| --- | ---: | ---: | ---: | ---: | ---: |")
    for r in rows:
        print(f"| {r[0]} | {r[1]} | {r[2]:.1f} | {r[3]:.1f} | {r[4]:.1f} | {r[5]:.1f} |")
    print(f"\n#### {method}: per decision\n")
    print("| world | decisions | PPI changed the choice [%] | chosen IG [m2] | chosen lambda*C [m2] | "
          "best IG [m2] | its lambda*C [m2] | fallbacks [%] | of which low gain [%] |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    for r in drows:
        print(f"| {r[0]} | {r[1]} | {r[2]:.1f} | {r[3]:.1f} | {r[4]:.1f} | {r[5]:.1f} | {r[6]:.1f} | {r[7]:.1f} | "
              f"{r[8]:.1f} |")
    return path


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--out", default="docs/images", help="where the pictures go [docs/images]")
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3], help="seeds of the rollout statistics")
    ap.add_argument("--method", default="dmce+ppi", help="the PPI method to look at [dmce+ppi]")
    ap.add_argument("--set", action="append", default=[], metavar="GROUP.FIELD=VALUE",
                    help="parameter override for every run (e.g. ppi.from_start=true)")
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    print("wrote", decision_pictures(out, args.set, method=args.method))
    print("wrote", rollout_figure_and_tables(out, args.set, args.seeds, method=args.method))


if __name__ == "__main__":
    main()
