#!/usr/bin/env python3
"""Records a CARMEN log from a simulated robot and replays it with `dexplore replay` (docs/images/replay_example.png).

Usage: python scripts/replay_example.py [--env tunnel] [--seed 1] [--duration 240] [--out runs/replay_example]
                                        [--picture docs/images/replay_example.png]

One `frontier` robot explores the generated world; every 0.2 s of its drive it logs an ODOM line and a
ROBOTLASER1 scan: the simulator's 360-beam, 8 m lidar (cast on the ground truth from the robot's cell) with
Gaussian range noise of 2 cm (a seeded numpy Generator), the laser mounted 0.2 m ahead of a base whose pose
is logged beside it, readings printed to 1 mm as real logs do. Then `dexplore replay` maps the log at
0.05 m and its picture is copied to --picture. Same arguments, same log and picture.
"""
from __future__ import annotations

import argparse
import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

import dexplore
from dexplore import _core

NOISE_M = 0.02
LASER_AHEAD_M = 0.2
PERIOD_S = 0.2


def record(env: str, seed: int, duration_s: float, path: Path) -> int:
    """Writes the CARMEN log; returns the number of scans."""
    cfg = dexplore.EpisodeConfig(env=env, robots=1, method="frontier", seed=seed, duration_s=duration_s)
    cfg.set("episode.stop_coverage", 1.0)
    episode, world = dexplore.build_episode(cfg)
    truth = world.truth
    lidar = _core.Lidar(_core.LidarParams(), truth.geometry)
    n, range_m = lidar.params.beams, lidar.params.range_m
    res, origin = truth.geometry.resolution, np.asarray(truth.geometry.origin)
    rng = np.random.default_rng(seed)
    lines = [f"# CARMEN log recorded from dexplore: {env} seed {seed}, one frontier robot, {duration_s:g} s",
             f"PARAM laser_front_laser_max_range {range_m} dexplore 0.0"]
    heading, last = 0.0, None
    steps = int(round(duration_s / PERIOD_S))
    for k in range(steps + 1):
        t = k * PERIOD_S
        episode.run_until(t)
        p = np.asarray(episode.position(0), dtype=float)
        if last is not None and np.linalg.norm(p - last) > 1e-6:
            heading = math.atan2(p[1] - last[1], p[0] - last[0])
        last = p
        laser = origin + (np.floor((p - origin) / res) + 0.5) * res  # the lidar casts from its cell's centre
        base = laser - LASER_AHEAD_M * np.array([math.cos(heading), math.sin(heading)])
        ranges = lidar.ranges(truth, laser)  # beam i at i * 360 / n degrees in the map frame
        noisy = np.where(ranges < range_m, ranges + rng.normal(0.0, NOISE_M, n), range_m)
        readings = " ".join(f"{v:.3f}" for v in noisy)
        stamp = 1.7e9 + t
        lines.append(f"ODOM {base[0]:.6f} {base[1]:.6f} {heading:.6f} 0 0 0 {stamp:.6f} dexplore {t:.6f}")
        lines.append(f"ROBOTLASER1 0 {-heading:.9f} {2 * math.pi:.9f} {2 * math.pi / n:.9f} {range_m} 0.01 0 {n} "
                     f"{readings} 0 {laser[0]:.6f} {laser[1]:.6f} {heading:.6f} {base[0]:.6f} {base[1]:.6f} "
                     f"{heading:.6f} 0 0 0 0 0 {stamp:.6f} dexplore {t:.6f}")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\n".join(lines) + "\n")
    return steps + 1


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--env", default="tunnel")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--duration", type=float, default=240.0)
    ap.add_argument("--out", default="runs/replay_example")
    ap.add_argument("--picture", default="docs/images/replay_example.png")
    args = ap.parse_args()
    out = Path(args.out)
    log = out / f"{args.env}_seed{args.seed}.log"
    scans = record(args.env, args.seed, args.duration, log)
    print(f"recorded {log} ({scans} scans)", file=sys.stderr)
    proc = subprocess.run([sys.executable, "-m", "dexplore.cli", "replay", str(log), "--out", str(out)], check=False)
    if proc.returncode != 0:
        return proc.returncode
    Path(args.picture).parent.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(out / "replay.png", args.picture)
    print(f"wrote {args.picture}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
