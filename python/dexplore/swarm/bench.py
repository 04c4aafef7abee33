"""Benchmark of the onboard daemon: per-decision planning time and memory of
each dexplored in a swarm run (default: 5 robots, forest, dmce+ppi+mh).

``python -m dexplore.swarm.bench`` (or scripts/bench_daemon.py) runs the swarm
in a private network namespace and prints one table; ``--json`` for machines.
Planning time per decision = the wall time of the Think() calls since the
previous decision plus Decide(), as the daemon reports it in status_t; the
budget itself is fixed in iterations (iterations_per_s of sim time, and the
planner's own minimum per decision), so the time measures this machine.
"""
from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path
from typing import Any, Dict, List, Optional

import numpy as np

from .. import _core


def decision_times(log_path: "str | Path") -> Dict[int, List[float]]:
    """Per robot, the planning wall time of every decision in a swarm log, milliseconds."""
    import lcm

    from ..msgs import status_t

    seen: Dict[int, int] = {}
    out: Dict[int, List[float]] = {}
    log = lcm.EventLog(str(log_path), "r")
    for event in log:
        if (_core.ChannelNames.parse(event.channel) or {}).get("name") != "STATUS":
            continue
        s = status_t.decode(event.data)
        if s.decisions > seen.get(s.robot_id, 0):
            seen[s.robot_id] = s.decisions
            out.setdefault(s.robot_id, []).append(s.plan_wall_us_last / 1000.0)
    log.close()
    return out


def bench_daemon(robots: int = 5, env: str = "forest", method: str = "dmce+ppi+mh", duration_s: float = 120.0,
                 seed: int = 1, out_dir: Optional[str] = None, daemon: Optional[str] = None) -> Dict[str, Any]:
    """Run the swarm (must already be inside a network with a multicast route) and summarise."""
    from ..config import EpisodeConfig
    from .launcher import SwarmConfig, run_swarm

    out = Path(out_dir) if out_dir else Path(tempfile.mkdtemp(prefix="dexplore_bench_daemon_"))
    cfg = SwarmConfig(episode=EpisodeConfig(env=env, robots=robots, method=method, seed=seed, duration_s=duration_s),
                      out_dir=out, picture=False, daemon=daemon)
    result = run_swarm(cfg)
    times = decision_times(result.log_path)
    rows = []
    for i, s in enumerate(result.statuses):
        t = np.asarray(times.get(i, []), dtype=float)
        rows.append({
            "robot": i, "decisions": int(s.decisions),
            "iterations": int(s.planner_iterations if s.planner_iterations >= 0 else s.iterations),
            "iterations_per_decision": float(s.planner_iterations if s.planner_iterations >= 0 else s.iterations)
            / max(int(s.decisions), 1),
            "plan_ms_mean": float(t.mean()) if len(t) else None,
            "plan_ms_p50": float(np.percentile(t, 50)) if len(t) else None,
            "plan_ms_p95": float(np.percentile(t, 95)) if len(t) else None,
            "plan_ms_max": float(s.plan_wall_us_max) / 1000.0,
            "rss_mb": float(s.rss_kb) / 1024.0,
        })
    all_t = np.concatenate([np.asarray(v, dtype=float) for v in times.values()]) if times else np.zeros(0)
    m = result.metrics
    return {
        "robots": robots, "env": env, "method": method, "duration_s": duration_s, "seed": seed,
        "sim_s": m["sim_s"], "wall_s": m["wall_s"], "coverage_final": m["coverage_final"],
        "decisions": int(sum(r["decisions"] for r in rows)),
        "plan_ms_mean": float(all_t.mean()) if len(all_t) else None,
        "plan_ms_p50": float(np.percentile(all_t, 50)) if len(all_t) else None,
        "plan_ms_p95": float(np.percentile(all_t, 95)) if len(all_t) else None,
        "plan_ms_max": float(all_t.max()) if len(all_t) else None,
        "rss_mb_max": max(r["rss_mb"] for r in rows),
        "per_robot": rows, "out_dir": str(out),
    }


def format_report(r: Dict[str, Any]) -> str:
    lines = [f"dexplored benchmark: {r['robots']} robots, {r['env']}, {r['method']}, {r['sim_s']:.0f} s sim in "
             f"{r['wall_s']:.1f} s wall, coverage {r['coverage_final']:.3f}",
             f"  {'robot':>5} {'decisions':>9} {'iter/dec':>8} {'mean ms':>8} {'p50 ms':>7} {'p95 ms':>7} "
             f"{'max ms':>7} {'RSS MB':>7}"]
    for row in r["per_robot"]:
        f = lambda v: f"{v:.1f}" if v is not None else "-"  # noqa: E731
        lines.append(f"  {row['robot']:>5} {row['decisions']:>9} {row['iterations_per_decision']:>8.0f} "
                     f"{f(row['plan_ms_mean']):>8} {f(row['plan_ms_p50']):>7} {f(row['plan_ms_p95']):>7} "
                     f"{row['plan_ms_max']:>7.1f} {row['rss_mb']:>7.1f}")
    f = lambda v: f"{v:.1f}" if v is not None else "-"  # noqa: E731
    lines.append(f"  all: {r['decisions']} decisions, planning per decision mean {f(r['plan_ms_mean'])} ms, "
                 f"p50 {f(r['plan_ms_p50'])} ms, p95 {f(r['plan_ms_p95'])} ms, max {f(r['plan_ms_max'])} ms; "
                 f"max RSS {r['rss_mb_max']:.1f} MB")
    return "\n".join(lines)


def main(argv: Optional[List[str]] = None) -> int:
    from .netns import inside_private_net, run_in_private_net

    p = argparse.ArgumentParser(prog="python -m dexplore.swarm.bench", description=__doc__,
                                formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    p.add_argument("--robots", type=int, default=5)
    p.add_argument("--env", default="forest")
    p.add_argument("--method", default="dmce+ppi+mh")
    p.add_argument("--duration", type=float, default=120.0, help="sim seconds")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--out", help="output directory of the swarm run [a temporary one]")
    p.add_argument("--daemon", help="dexplored binary")
    p.add_argument("--json", action="store_true", help="print JSON")
    p.add_argument("--host-net", action="store_true", help="use the host network (needs a multicast route)")
    args = p.parse_args(argv)
    if not args.host_net and not inside_private_net():
        forwarded = [a for a in (argv if argv is not None else sys.argv[1:]) if a != "--json"]
        proc = run_in_private_net([sys.executable, "-m", "dexplore.swarm.bench", "--json", *forwarded],
                                  capture_output=True, text=True)
        if proc.returncode != 0:
            sys.stderr.write(proc.stderr)
            return proc.returncode
        report = json.loads(proc.stdout.strip().splitlines()[-1])
    else:
        report = bench_daemon(args.robots, args.env, args.method, args.duration, args.seed, args.out, args.daemon)
    print(json.dumps(report) if args.json else format_report(report))
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
