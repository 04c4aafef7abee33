#!/usr/bin/env python3
"""Reference episodes: golden metrics and a trace digest, the proof that a refactor changed nothing.

    scripts/reference_episodes.py                 # check the fast subset (what CI runs)
    scripts/reference_episodes.py --full          # check every reference episode (a benchmark, minutes)
    scripts/reference_episodes.py --update [--full] # rewrite the chosen set's goldens (only when behaviour changes on purpose; run both)

The full set is every method in every generated world at 5 robots, plus teams of
12, 25 and 50; the fast subset is every method once, on a shorter clock. Each
golden holds the episode's metrics (wall-clock fields left out) and a SHA-256
over everything it traced: the coverage and knowledge series, every robot's
trajectory, final position and last plan, and every planner decision. Goldens
live in tests/python/golden/reference_episodes.json; a commit that changes them
says why.
"""
from __future__ import annotations

import argparse
import concurrent.futures
import hashlib
import json
import struct
import sys
import time
from pathlib import Path
from typing import Any, Dict, List

import numpy as np

GOLDEN = Path(__file__).resolve().parents[1] / "tests" / "python" / "golden" / "reference_episodes.json"

# New methods go at the end: the fast subset gives method k the world k % 4.
METHODS = ("dmce", "dmce+mh", "dmce+ppi", "dmce+ppi+mh", "dmce-global", "dmce-global-plans", "frontier",
           "marvel", "mcts", "mmpf", "rrt", "dmce+gi", "dmce+gi+mh")
WORLDS = ("open", "forest", "urban", "tunnel")

#: Metrics that depend on the machine's clock, not on the episode.
WALL_CLOCK = ("wall_s", "python_share", "version")


def reference_set(full: bool) -> List[Dict[str, Any]]:
    """The episodes: name -> config fields. The fast subset cycles the worlds over the methods."""
    if not full:
        return [{"name": f"fast/{m}/{WORLDS[k % len(WORLDS)]}", "method": m, "env": WORLDS[k % len(WORLDS)],
                 "robots": 5, "seed": 1, "duration_s": 90.0} for k, m in enumerate(METHODS)]
    out = [{"name": f"full/{m}/{w}/5", "method": m, "env": w, "robots": 5, "seed": 1, "duration_s": 450.0}
           for w in WORLDS for m in METHODS]
    out += [{"name": f"full/dmce+ppi+mh/open/{n}", "method": "dmce+ppi+mh", "env": "open", "robots": n, "seed": 1,
             "duration_s": 450.0} for n in (12, 25, 50)]
    return out


def _pack(h: "hashlib._Hash", a: Any) -> None:
    arr = np.ascontiguousarray(np.asarray(a, dtype=np.float64))
    h.update(struct.pack("<q", arr.size))
    h.update(arr.tobytes())


def trace_digest(result) -> str:
    """SHA-256 over what the episode traced (bit for bit: floats by their bytes)."""
    h = hashlib.sha256()
    _pack(h, result.times)
    _pack(h, result.coverage)
    _pack(h, result.knowledge)
    _pack(h, result.starts)
    for traj, plan in zip(result.trajectories, result.plans):
        _pack(h, traj)
        _pack(h, plan)
    for d in result.decisions:
        h.update(f"{d['robot']}|{d['kind']}|{d['reason']}|{int(d['ppi_changed'])}".encode())
        _pack(h, [d["time_s"], d["gain_m2"], d["goal"][0], d["goal"][1], d["goal_distance_m"], d["penalty_m2"],
                  d["best_gain_m2"], d["best_penalty_m2"]])
    h.update(np.ascontiguousarray(result.team_map).tobytes())
    return h.hexdigest()


def run_one(spec: Dict[str, Any]) -> Dict[str, Any]:
    from dexplore.config import EpisodeConfig
    from dexplore.episode import run_episode

    fields = {k: v for k, v in spec.items() if k != "name"}
    result = run_episode(EpisodeConfig.from_dict(fields))
    metrics = {k: v for k, v in result.metrics.items() if k not in WALL_CLOCK}
    return {"name": spec["name"], "digest": trace_digest(result), "metrics": json.loads(json.dumps(metrics)),
            "wall_s": result.metrics["wall_s"]}


def run_set(specs: List[Dict[str, Any]], workers: int) -> List[Dict[str, Any]]:
    if workers <= 1:
        return [run_one(s) for s in specs]
    with concurrent.futures.ProcessPoolExecutor(workers) as pool:
        return list(pool.map(run_one, specs))


def differences(golden: Dict[str, Any], got: Dict[str, Any]) -> List[str]:
    """What differs between a golden and a re-run, one line each (empty: bit for bit)."""
    out = []
    gm, m = golden["metrics"], got["metrics"]
    for key in sorted(set(gm) | set(m)):
        if gm.get(key, "<absent>") != m.get(key, "<absent>"):
            out.append(f"{got['name']}: metrics[{key!r}] {gm.get(key, '<absent>')!r} -> {m.get(key, '<absent>')!r}")
    if golden["digest"] != got["digest"]:
        out.append(f"{got['name']}: trace digest {golden['digest'][:12]} -> {got['digest'][:12]}")
    return out


def load_goldens(path: Path = GOLDEN) -> Dict[str, Any]:
    return json.loads(path.read_text()) if path.exists() else {}


def check(specs: List[Dict[str, Any]], workers: int, path: Path = GOLDEN) -> List[str]:
    goldens = load_goldens(path)
    missing = [s["name"] for s in specs if s["name"] not in goldens]
    if missing:
        return [f"no golden for {name}: run scripts/reference_episodes.py --update" for name in missing]
    problems: List[str] = []
    for got in run_set(specs, workers):
        problems += differences(goldens[got["name"]], got)
    return problems


def main(argv: "List[str] | None" = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--full", action="store_true", help="every reference episode, not only the fast subset")
    ap.add_argument("--update", action="store_true", help="rewrite the goldens of the chosen set from this build")
    ap.add_argument("--workers", type=int, default=2, help="processes (default 2)")
    args = ap.parse_args(argv)
    specs = reference_set(args.full)
    t0 = time.perf_counter()
    if args.update:
        goldens = load_goldens()
        for got in run_set(specs, args.workers):
            goldens[got["name"]] = {"digest": got["digest"], "metrics": got["metrics"]}
        GOLDEN.parent.mkdir(parents=True, exist_ok=True)
        GOLDEN.write_text(json.dumps(dict(sorted(goldens.items())), indent=1, sort_keys=True) + "\n")
        print(f"reference episodes: {len(specs)} goldens written to {GOLDEN} in {time.perf_counter() - t0:.1f} s")
        return 0
    problems = check(specs, args.workers)
    for line in problems:
        print(line)
    print(json.dumps({"reference_episodes": len(specs), "differ": len(problems),
                      "wall_s": round(time.perf_counter() - t0, 1)}))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
