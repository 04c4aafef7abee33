"""Hostile input for a running dexplored: random, truncated, wrong-type,
oversized and semantically invalid messages on every channel it subscribes
to, injected into a real swarm run (``python -m dexplore.swarm.fuzz OUT``
inside a network with a multicast route, e.g. ``dexplore swarm --private-net``'s).

Every injected message is invalid by construction, so the target daemon must
reject exactly as many as were sent, per input, and keep planning."""
from __future__ import annotations

import argparse
import collections
import json
import math
import random
import struct
import sys
import time
from pathlib import Path
from typing import Callable, Dict, List, Optional, Tuple

from ..config import EpisodeConfig
from ..msgs import goal_result_t, map_patch_t, plan_t, pose_t, scan_t, status_t
from .launcher import SwarmConfig, run_swarm
from .world import SwarmWorld

#: status_t INPUT_ index of each target channel kind.
INPUTS = {"POSE": status_t.INPUT_POSE, "SCAN": status_t.INPUT_SCAN, "PLAN": status_t.INPUT_PLAN,
          "MAP": status_t.INPUT_MAP, "BEACON": status_t.INPUT_BEACON, "GOAL_RESULT": status_t.INPUT_GOAL_RESULT}


class HostileInput:
    """Generators of invalid messages for robot ``target`` of a team of ``robots``
    (``peer`` is the transmitter forged on its radio channels)."""

    def __init__(self, world: SwarmWorld, target: int, peer: int, seed: int):
        self.w = world
        self.geometry = world.episode.truth.geometry
        self.target, self.peer = target, peer
        self.rng = random.Random(seed)
        self.sent: Dict[str, int] = collections.Counter()
        self.by_case: Dict[str, int] = collections.Counter()

    # -- valid messages to mutate ------------------------------------------------
    def _now(self) -> int:
        return int(round(self.w.time_s * 1e6))

    def _pose(self, robot: int, utime: Optional[int] = None) -> pose_t:
        m = pose_t()
        m.utime = self._now() if utime is None else utime
        m.robot_id = robot
        p = self.w.position(robot)
        m.x, m.y, m.yaw = float(p[0]), float(p[1]), 0.0
        return m

    def _scan(self) -> scan_t:
        m = scan_t()
        m.utime, m.robot_id = self._now(), self.target
        p = self.w.position(self.target)
        m.x, m.y, m.yaw = float(p[0]), float(p[1]), 0.0
        m.angle_min, m.angle_increment, m.range_min, m.range_max = 0.0, 2 * math.pi / 90, 0.0, 8.0
        m.num_ranges = 90
        m.ranges = [3.0] * 90
        return m

    def _plan(self) -> plan_t:
        m = plan_t()
        m.utime = self._now()
        m.source_id = m.sender_id = self.peer
        m.hop_count, m.sequence = 0, 10**6 + self.rng.randrange(10**6)
        p = self.w.position(self.peer)
        m.num_waypoints = 3
        m.x = [float(p[0]), float(p[0]) + 1.0, float(p[0]) + 2.0]
        m.y = [float(p[1])] * 3
        return m

    def _patch(self) -> map_patch_t:
        m = map_patch_t()
        m.utime, m.robot_id, m.sequence = self._now(), self.peer, 10**6
        g = self.geometry
        m.resolution = g.resolution
        m.map_origin_x, m.map_origin_y = float(g.origin[0]), float(g.origin[1])
        m.map_width, m.map_height = g.width, g.height
        m.ix0, m.iy0, m.width, m.height = 0, 0, 8, 8
        m.encoding = map_patch_t.ENCODING_PACKED2
        m.num_bytes = 16
        m.data = bytes([0b01010101] * 16)
        return m

    def _goal_result(self) -> goal_result_t:
        """A navigation stack's report about a goal the daemon never published (sequence -1): stale."""
        m = goal_result_t()
        m.utime, m.robot_id, m.sequence = self._now(), self.target, -1
        m.outcome = goal_result_t.OUTCOME_UNREACHABLE
        p = self.w.position(self.target)
        m.x, m.y = float(p[0]), float(p[1])
        m.error_code, m.reason = 0, "fuzz"
        return m

    # -- the cases: (name, channel kind, bytes) ---------------------------------
    def _generic(self, valid: bytes, other: bytes) -> List[Tuple[str, bytes]]:
        r = self.rng
        return [
            ("random", bytes(r.randrange(256) for _ in range(r.randrange(1, 400)))),
            ("truncated", valid[: r.randrange(len(valid))]),
            ("trailing", valid + b"\0"),
            ("wrong_fingerprint", other),
            ("oversized", bytes(r.randrange(256) for _ in range(8)) + bytes(70000)),
        ]

    def cases(self) -> Dict[str, List[Tuple[str, bytes]]]:
        g, r = self.geometry, self.rng
        big = 1.0e5
        out: Dict[str, List[Tuple[str, bytes]]] = {}
        pose = self._pose(self.target)
        out["POSE"] = self._generic(pose.encode(), self._plan().encode())
        for name, field, value in (("nan", "x", float("nan")), ("out_of_map", "y", big), ("wrong_robot", "robot_id", self.peer),
                                   ("stale", "utime", max(0, self._now() - 10**6)),
                                   ("future", "utime", self._now() + 10**9 + r.randrange(10**12))):
            m = self._pose(self.target)
            setattr(m, field, value)
            out["POSE"].append((name, m.encode()))
        out["SCAN"] = self._generic(self._scan().encode(), pose.encode())
        for name, field, value in (("nan", "yaw", float("nan")), ("out_of_map", "x", -big), ("wrong_robot", "robot_id", self.peer),
                                   ("negative_range_max", "range_max", -1.0),
                                   ("future", "utime", self._now() + 10**9 + r.randrange(10**12))):
            m = self._scan()
            setattr(m, field, value)
            out["SCAN"].append((name, m.encode()))
        huge = bytearray(self._scan().encode())
        huge[68:72] = struct.pack(">i", 2**30)  # num_ranges: must be refused before allocating
        out["SCAN"].append(("huge_count", bytes(huge)))
        out["PLAN"] = self._generic(self._plan().encode(), pose.encode())
        for name, field, value in (("nan", "x", [float("nan")] * 3), ("out_of_map", "y", [big] * 3),
                                   ("future", "age_us", -10**8), ("bad_hop", "hop_count", -1),
                                   ("wrong_sender", "sender_id", self.target), ("bad_source", "source_id", 99)):
            m = self._plan()
            setattr(m, field, value)
            out["PLAN"].append((name, m.encode()))
        m = self._plan()
        m.num_waypoints, m.x, m.y = 0, [], []
        out["PLAN"].append(("no_waypoints", m.encode()))
        out["MAP"] = self._generic(self._patch().encode(), pose.encode())
        for name, field, value in (("bad_geometry", "resolution", g.resolution * 2), ("out_of_map", "ix0", g.width - 2),
                                   ("wrong_robot", "robot_id", self.target), ("bad_value", "data", bytes([0xFF] * 16))):
            m = self._patch()
            setattr(m, field, value)
            out["MAP"].append((name, m.encode()))
        out["BEACON"] = self._generic(self._pose(self.peer).encode(), self._plan().encode())
        # (A peer's tile or beacon stamp is its own clock's, not judged: no "future" variant of them.)
        for name, field, value in (("nan", "yaw", float("inf")), ("out_of_map", "x", big),
                                   ("wrong_robot", "robot_id", self.target)):
            m = self._pose(self.peer)
            setattr(m, field, value)
            out["BEACON"].append((name, m.encode()))
        out["GOAL_RESULT"] = self._generic(self._goal_result().encode(), pose.encode())
        out["GOAL_RESULT"].append(("stale", self._goal_result().encode()))
        for name, field, value in (("nan", "x", float("nan")), ("out_of_map", "y", big),
                                   ("wrong_robot", "robot_id", self.peer), ("future", "sequence", 10**12),
                                   ("bad_outcome", "outcome", 7)):
            m = self._goal_result()
            setattr(m, field, value)
            out["GOAL_RESULT"].append((name, m.encode()))
        huge = bytearray(self._goal_result().encode())
        huge[-9:-5] = struct.pack(">i", 2**31 - 1)  # the length of the reason ("fuzz"): refused before allocating
        out["GOAL_RESULT"].append(("huge_string", bytes(huge)))
        return out

    def channel(self, kind: str, transmitter: Optional[int] = None) -> str:
        names, t = self.w.channels, self.target
        if kind == "POSE":
            return names.pose(t)
        if kind == "SCAN":
            return names.scan(t)
        if kind == "GOAL_RESULT":
            return names.goal_result(t)
        return names.rx(t, self.peer if transmitter is None else transmitter, kind)

    def inject(self, count: int) -> None:
        """Publish `count` hostile messages: random cases on random channels (at most one
        forged future time per own channel per step, so three can never agree on a jump)."""
        cases = self.cases()
        kinds = list(cases)
        future_used = set()
        for _ in range(count):
            kind = self.rng.choice(kinds)
            name, data = self.rng.choice(cases[kind])
            if kind in ("POSE", "SCAN") and name == "future":
                if kind in future_used:
                    continue
                future_used.add(kind)
            channel = self.channel(kind)
            if kind == "PLAN" and self.rng.random() < 0.1:
                channel = self.channel(kind, transmitter=self.w.episode.num_robots + 3)  # not a team member
                name = "bad_transmitter"
            # The daemon's own inputs on its robot bus (a broken bridge on the robot), the rest on the radio.
            own = kind in ("POSE", "SCAN", "GOAL_RESULT")
            (self.w.robot_lc if own else self.w.lc).publish(channel, data)
            self.sent[kind] += 1
            self.by_case[f"{kind}/{name}"] += 1


def fuzz_swarm(out_dir: "str | Path", duration_s: float = 40.0, per_step: int = 4, start_s: float = 3.0,
               method: str = "dmce+ppi+mh", seed: int = 3, daemon: Optional[str] = None,
               lcm_url: Optional[str] = None, stop_margin_s: float = 2.0) -> Dict[str, object]:
    """A 2-robot swarm run whose robot 0 receives `per_step` hostile messages every step
    from `start_s` until `stop_margin_s` before the end (so it has handled them all when it
    stops). Returns what was sent and what robot 0 reported: every message is either
    rejected and counted, counted as an error (its handling threw and was contained), or
    dropped by the kernel (its socket's drop counter)."""
    episode = EpisodeConfig(env="forest", robots=2, method=method, seed=1, duration_s=duration_s)
    cfg = SwarmConfig(episode=episode, out_dir=Path(out_dir), log=False, picture=False, daemon=daemon)
    if lcm_url:
        cfg.lcm_url = lcm_url
    state: Dict[str, object] = {}

    def on_step(world: SwarmWorld) -> None:
        if "hostile" not in state:
            state["hostile"] = HostileInput(world, target=0, peer=1, seed=seed)
        if world.time_s + 1e-9 < start_s or world.time_s + 1e-9 >= duration_s - stop_margin_s:
            if "decisions_at_start" in state and "wall_end" not in state:
                state["wall_end"] = time.perf_counter()
            return
        if "decisions_at_start" not in state:
            s = world.status(0)
            state["decisions_at_start"] = int(s.decisions) if s is not None else 0
            state["wall_start"] = time.perf_counter()
        state["hostile"].inject(per_step)

    result = run_swarm(cfg, on_step=on_step)
    hostile: HostileInput = state["hostile"]
    final = result.statuses[0]
    sent_total = sum(hostile.sent.values())
    rejected_total = int(sum(final.rejects))
    wall = state.get("wall_end", time.perf_counter()) - state.get("wall_start", time.perf_counter())
    drops = int(final.kernel_drops)
    # A message whose handling threw is contained and counted as an error, not a reject (none should be).
    errors = int(final.errors)
    return {
        "sent": dict(hostile.sent),
        "sent_total": sent_total,
        "kernel_drops": drops,
        "errors": errors,
        "accounted_total": rejected_total + errors + max(drops, 0),
        "inject_wall_s": wall,
        "handled_per_s": rejected_total / wall if wall > 0 else 0.0,
        "rss_kb": int(final.rss_kb),
        "by_case": dict(sorted(hostile.by_case.items())),
        "rejected_total": rejected_total,
        "rejects": [int(v) for v in final.rejects],
        "rejected_by_input": {k: int(final.rejects_by_input[i]) for k, i in INPUTS.items()},
        "decisions_at_start": state.get("decisions_at_start", 0),
        "decisions_final": int(final.decisions),
        "state_final": int(final.state),
        "exit_codes": result.exit_codes,
        "coverage_final": result.metrics["coverage_final"],
        "plans_accepted": int(final.plans_accepted),
    }


def main(argv: Optional[List[str]] = None) -> int:
    p = argparse.ArgumentParser(prog="python -m dexplore.swarm.fuzz", description=__doc__)
    p.add_argument("out", help="output directory")
    p.add_argument("--duration", type=float, default=40.0, help="sim seconds")
    p.add_argument("--per-step", type=int, default=4, help="hostile messages per 0.1 s step")
    p.add_argument("--method", default="dmce+ppi+mh")
    p.add_argument("--daemon", help="dexplored binary")
    args = p.parse_args(argv)
    report = fuzz_swarm(args.out, duration_s=args.duration, per_step=args.per_step, method=args.method,
                        daemon=args.daemon)
    print(json.dumps(report))
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
