"""Frames from a simulated episode (the C++ Episode, sampled while it runs)."""
from __future__ import annotations

from typing import Dict, List, Optional, Set, Tuple

import numpy as np

from .. import _core
from ..errors import DexploreError
from .scene import Decision, Event, MapGeometry, PlanView, SceneFrame, SceneHeader


def geometry_of(g) -> MapGeometry:
    return MapGeometry(int(g.width), int(g.height), float(g.resolution), (float(g.origin[0]), float(g.origin[1])))


def episode_header(episode, config=None, world=None) -> SceneHeader:
    meta = {"method": episode.method, "robots": str(episode.num_robots)}
    if config is not None:
        meta.update(env=str(config.env), seed=str(config.seed), duration_s=f"{config.duration_s:g}")
    if world is not None and getattr(world, "policy_digest", None):
        meta["marvel_policy"] = world.policy_digest
    title = f"{episode.method}, {meta.get('env', '?')}, {episode.num_robots} robots, seed {meta.get('seed', '?')}"
    return SceneHeader(robots=episode.num_robots, map_geometry=geometry_of(episode.belief_geometry),
                       truth=episode.truth.cells(), truth_geometry=geometry_of(episode.truth.geometry),
                       title=title, metadata=meta)


def _intent_of(intent) -> dict:
    """PlanView's intent fields from a GoalIntent (or None: no intent)."""
    if intent is None:
        return {}
    return {"intent": np.asarray(intent.points, dtype=float).reshape(-1, 2), "intent_radius_m": float(intent.radius_m)}


class EpisodeSampler:
    """Turns the live episode into frames; remembers what it saw so events are what changed in between.

    ``ppi_robot``: also sample that robot's PPI field with the maps (PPI methods only)."""

    def __init__(self, episode, ppi_robot: Optional[int] = None):
        n = episode.num_robots
        if ppi_robot is not None:
            if not 0 <= ppi_robot < n:
                raise DexploreError(f"--record-ppi {ppi_robot}: no such robot; the team has robots 0..{n - 1}")
            if not _core.method_traits(episode.method).ppi:
                raise DexploreError(f"--record-ppi: method {episode.method} has no PPI field; pick a method with ppi")
        self.episode = episode
        self.ppi_robot = ppi_robot
        self._decisions_seen = [0] * n
        self._counters: List[Dict[str, int]] = [{} for _ in range(n)]
        self._held_keys: List[Set[Tuple[int, int]]] = [set() for _ in range(n)]
        self._shares_plans = _core.method_traits(episode.method).shares_plans
        self._shares_intent = _core.method_traits(episode.method).goal_intent

    def frame(self, full: bool) -> SceneFrame:
        """The state now; ``full = False``: poses only."""
        ep = self.episode
        now = ep.time_s
        n = ep.num_robots
        frame = SceneFrame(time_s=now, poses={}, full=full)
        for i in range(n):
            x, y = ep.position(i)
            frame.poses[i] = (float(x), float(y), float(ep.heading(i)))
        if not full:
            return frame
        for i in range(n):
            x, y = frame.poses[i][:2]
            traj = ep.trajectory(i)
            frame.trajectories[i] = np.vstack([traj, [[x, y]]]) if len(traj) else np.array([[x, y]])
            plan = ep.current_plan(i)
            if len(plan):
                frame.own_plans[i] = PlanView(source=i, hop_count=0, age_s=0.0, waypoints=plan,
                                              **_intent_of(_core.goal_intent(ep, i) if self._shares_intent else None))
            self._sample_plans(i, now, frame)
            self._sample_decisions(i, frame)
            self._sample_counters(i, frame)
        frame.links = [tuple(link) for link in ep.radio_links()]
        frame.scalars = self._scalars()
        frame.team_map = ep.team_map().cells()
        frame.beliefs = {i: ep.belief(i).cells() for i in range(n)}
        if self.ppi_robot is not None:
            frame.ppi = (self.ppi_robot, _core.ppi_field(ep, self.ppi_robot))
        return frame

    def _sample_plans(self, i: int, now: float, frame: SceneFrame) -> None:
        if not self._shares_plans:
            return
        held = []
        keys = set()
        for p in self.episode.peer_plans(i):
            held.append(PlanView(source=int(p.source_id), hop_count=int(p.hop_count),
                                 age_s=max(0.0, now - float(p.generation_time_s)), waypoints=np.asarray(p.waypoints),
                                 **_intent_of(p.intent if p.has_intent else None)))
            key = (int(p.source_id), int(p.sequence))
            keys.add(key)
            if p.hop_count >= 1 and key not in self._held_keys[i]:
                frame.events.append(Event(i, "relayed_plan_accepted",
                                          f"robot {i} holds robot {p.source_id}'s plan #{p.sequence} via robot "
                                          f"{p.sender_id}, hop {p.hop_count}, age {now - p.generation_time_s:.1f} s"))
        self._held_keys[i] = keys
        frame.held_plans[i] = held

    def _sample_decisions(self, i: int, frame: SceneFrame) -> None:
        log = self.episode.decision_log(i)
        for d in log[self._decisions_seen[i]:]:
            frame.decisions.append(Decision(robot=i, time_s=float(d.time_s), kind=d.kind, reason=d.reason,
                                            gain_m2=float(d.gain_m2), goal=(float(d.goal[0]), float(d.goal[1]))))
        self._decisions_seen[i] = len(log)

    def _sample_counters(self, i: int, frame: SceneFrame) -> None:
        now = self.episode.robot_counters(i)
        before = self._counters[i]
        merged = now.get("patches_merged", 0) - before.get("patches_merged", 0)
        if merged > 0:
            cells = now.get("cells_from_peers", 0) - before.get("cells_from_peers", 0)
            frame.events.append(Event(i, "map_merge", f"robot {i} merged {merged} map tiles from peers "
                                                      f"(+{cells} cells)"))
        relayed = now.get("plans_relayed", 0) - before.get("plans_relayed", 0)
        if relayed > 0:
            frame.events.append(Event(i, "plan_relay", f"robot {i} relayed {relayed} stored plans"))
        self._counters[i] = now

    def _scalars(self) -> Dict[str, float]:
        ep = self.episode
        out: Dict[str, float] = {"time_s": round(ep.time_s, 6), "coverage": float(ep.coverage_series[-1])}
        knowledge = ep.knowledge_series[-1]
        for i, k in enumerate(knowledge):
            out[f"knowledge_r{i}"] = float(k)
        out["knowledge_mean"] = float(np.mean(knowledge))
        stats = _core.comms_stats(ep)
        if stats is not None and ep.time_s > 0:
            out["payload_kBps"] = stats["bytes_sent"] / 1000.0 / ep.time_s
            accepted = stats["accepted_new"]
            out["relay_fraction"] = stats["accepted_relayed"] / accepted if accepted else 0.0
        return out
