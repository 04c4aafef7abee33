"""The world process of ``dexplore swarm``: it simulates the robots' motion and
lidar on the ground truth, is the team's clock, and acts as the radio.

Every step (dt of the episode config) the world publishes each live robot's
pose and scan (``DX<i>_POSE``, ``DX<i>_SCAN``, stamped with sim time), waits
until every live daemon has acknowledged the tick with its status, then moves
the robots along the paths of their latest goals at their speed. Each robot
transmits on its own channels (``DX<i>_TX_PLAN|MAP|BEACON``); the world forwards
a transmission to robot j as ``DX<j>_RX<i>_<KIND>`` only if the two can talk
(line of sight within radio range, the C++ ``can_talk``; plans and map tiles of
methods with global delivery, e.g. dmce-global, reach everyone), dropping each copy
with probability ``loss`` (seeded) and delaying it by ``delay_s`` of sim time.

Coverage comes from the robots' own sensor footprints on the truth (the same
definition as ``dexplore run``); each robot's knowledge is measured on the map
it broadcasts (its tiles as the radio carried them).
"""
from __future__ import annotations

import dataclasses
import heapq
import math
import random
import time
from typing import Callable, Dict, List, Optional, Tuple

import numpy as np

from .. import _core
from ..auth import unseal
from ..msgs import goal_t, map_patch_t, plan_t, pose_t, scan_t, signed_t, status_t

SIGNED_FINGERPRINT = signed_t._get_packed_fingerprint()

KINDS = ("PLAN", "MAP", "BEACON")


@dataclasses.dataclass
class RadioStats:
    """What the radio carried (copies: one per transmission per receiver in range)."""

    transmissions: Dict[str, int] = dataclasses.field(default_factory=lambda: {k: 0 for k in KINDS})
    copies: Dict[str, int] = dataclasses.field(default_factory=lambda: {k: 0 for k in KINDS})
    copy_bytes: Dict[str, int] = dataclasses.field(default_factory=lambda: {k: 0 for k in KINDS})
    dropped: int = 0
    delivered: int = 0
    relayed_delivered: int = 0
    """Plan copies delivered with hop_count >= 1."""
    relayed_out_of_range: int = 0
    """... of which reached a robot that could not talk to the plan's source at that moment."""
    max_hop_count: int = 0
    malformed: int = 0


@dataclasses.dataclass
class RobotBody:
    id: int
    position: np.ndarray
    start: np.ndarray
    heading: float = 0.0
    path: List[Tuple[float, float]] = dataclasses.field(default_factory=list)
    goal_sequence: int = -1
    alive: bool = True
    scans_sent: int = 0
    acked_ticks: int = 0
    distance_m: float = 0.0
    trajectory: List[Tuple[float, float]] = dataclasses.field(default_factory=list)
    last_plan: List[Tuple[float, float]] = dataclasses.field(default_factory=list)
    status: Optional[status_t] = None


class RadioWorld:
    """Simulator, clock and radio of one swarm run (see the module docstring).

    ``truth``: the ground-truth grid; ``starts``: (n, 2) metres; ``params``: the
    episode's EpisodeParams (dt, duration, radio range, robot, lidar);
    ``explorable``: (h, w) mask. ``lc``: an lcm.LCM the world publishes and
    receives on.
    """

    def __init__(self, lc, truth, starts: np.ndarray, params, explorable: np.ndarray, loss: float = 0.0,
                 delay_s: float = 0.0, seed: int = 1, prefix: str = _core.DEFAULT_CHANNEL_PREFIX, method: str = ""):
        self.lc = lc
        self.truth = truth
        # The kinds the method delivers to everyone, in range or not (dmce-global's unrestricted radio).
        traits = _core.method_traits(method) if method else None
        self.global_kinds = {k for k, on in (("PLAN", traits and traits.global_plans),
                                             ("MAP", traits and traits.global_maps)) if on}
        self.params = params
        self.prefix = prefix
        self.channels = _core.ChannelNames(prefix)
        self.loss = float(loss)
        self.delay_s = float(delay_s)
        self.rng = random.Random(seed * 7919 + 17)
        g = truth.geometry
        self.width, self.height, self.resolution = g.width, g.height, g.resolution
        self.origin = np.asarray(g.origin, dtype=float)
        self.lidar = _core.Lidar(params.robot.lidar, g)
        self.explorable = explorable.ravel().astype(bool)
        self.explorable_count = int(self.explorable.sum())
        n = len(starts)
        self.robots = [RobotBody(i, np.array(s, dtype=float), np.array(s, dtype=float)) for i, s in enumerate(starts)]
        for r in self.robots:
            r.trajectory.append(tuple(r.position))
        self.tracker = _core.CoverageTracker(explorable, n)  # the same counting as `dexplore run`
        self._footprints = [_core.OccupancyGrid(np.zeros((g.height, g.width), np.uint8), g.resolution, g.origin)
                            for _ in range(n)]
        # The daemons map at the planning resolution: knowledge counts the explorable truth
        # cells whose centre lies in a known cell of the map a robot broadcasts (as `dexplore run`).
        bg = _core.belief_geometry(params, g)
        self.belief_width, self.belief_height, self.belief_resolution = bg.width, bg.height, bg.resolution
        self.beliefs = np.zeros((n, bg.height, bg.width), dtype=np.uint8)
        ys, xs = np.divmod(np.flatnonzero(self.explorable), g.width)
        bx = np.floor((self.origin[0] + (xs + 0.5) * g.resolution - bg.origin[0]) / bg.resolution).astype(int)
        by = np.floor((self.origin[1] + (ys + 0.5) * g.resolution - bg.origin[1]) / bg.resolution).astype(int)
        self._explorable_in_belief = by * bg.width + bx
        self.neighbors = np.zeros((n, n), dtype=bool)
        self.radio = RadioStats()
        self.time_s = 0.0
        self.step_index = 0
        self._pending: List[Tuple[float, int, str, bytes]] = []
        self._pending_id = 0
        self.times: List[float] = []
        self.coverage_series: List[float] = []
        self.knowledge_series: List[List[float]] = []
        self.t90 = _core.ThresholdCrossing(0.90)  # the same interpolation as `dexplore run`
        self.t95 = _core.ThresholdCrossing(0.95)
        self.knowledge_at_t95: Optional[List[float]] = None
        self.overlap_t95: Optional[float] = None
        self._prev_coverage = 0.0
        self._next_sample = 0.0
        self._next_trajectory = params.trajectory_period_s
        self.statuses_seen = 0
        self.repeats = 0
        lc.subscribe(self.channels.tx_pattern(), self._on_tx)
        lc.subscribe(self.channels.goal_pattern(), self._on_goal)
        lc.subscribe(self.channels.status_pattern(), self._on_status)
        self._sense_all()
        self._prev_coverage = self.coverage
        self._sample()

    # -- metrics ---------------------------------------------------------------
    @property
    def t90_s(self) -> Optional[float]:
        return self.t90.time_s

    @property
    def t95_s(self) -> Optional[float]:
        return self.t95.time_s

    @property
    def coverage(self) -> float:
        return self.tracker.coverage

    def overlap(self) -> float:
        return self.tracker.overlap

    def knowledge(self) -> List[float]:
        flat = self.beliefs.reshape(len(self.robots), -1)[:, self._explorable_in_belief]
        return [float((row != 0).sum()) / self.explorable_count for row in flat]

    def _sample(self) -> None:
        self.times.append(self.time_s)
        self.coverage_series.append(self.coverage)
        self.knowledge_series.append(self.knowledge())
        self._next_sample = self.time_s + self.params.sample_period_s

    # -- sensing and clock ---------------------------------------------------------
    def _sense_all(self) -> None:
        for r in self.robots:
            if not r.alive:
                continue
            _, observed = self.lidar.scan_observed(self.truth, r.position, self._footprints[r.id])
            self.tracker.mark(observed, r.id)

    def publish_sensors(self, only: Optional[List[int]] = None) -> None:
        """Pose and scan of every live robot (or of `only`, as a repeat) at the current sim time.
        A repeat has the same time stamp: the daemon acknowledges it without a second tick."""
        utime = int(round(self.time_s * 1e6))
        beams = self.params.robot.lidar.beams
        for r in self.robots:
            if not r.alive or (only is not None and r.id not in only):
                continue
            pose = pose_t()
            pose.utime, pose.robot_id = utime, r.id
            pose.x, pose.y, pose.yaw = float(r.position[0]), float(r.position[1]), r.heading
            self.lc.publish(self.channels.pose(r.id), pose.encode())
            ix = int(math.floor((r.position[0] - self.origin[0]) / self.resolution))
            iy = int(math.floor((r.position[1] - self.origin[1]) / self.resolution))
            centre = self.origin + (np.array([ix, iy]) + 0.5) * self.resolution  # the lidar casts from the cell centre
            ranges = self.lidar.ranges(self.truth, centre)
            scan = scan_t()
            scan.utime, scan.robot_id = utime, r.id
            scan.x, scan.y, scan.yaw = float(centre[0]), float(centre[1]), 0.0
            scan.angle_min, scan.angle_increment = 0.0, 2.0 * math.pi / beams
            scan.range_min, scan.range_max = 0.0, float(self.params.robot.lidar.range_m)
            scan.num_ranges = len(ranges)
            scan.ranges = ranges.tolist()
            self.lc.publish(self.channels.scan(r.id), scan.encode())
            if only is None:
                r.scans_sent += 1
            else:
                self.repeats += 1

    def pending_acks(self) -> List[int]:
        return [r.id for r in self.robots if r.alive and r.acked_ticks < r.scans_sent]

    def update_neighbors(self) -> None:
        n = len(self.robots)
        self.neighbors[:] = False
        rng = self.params.radio.range_m
        for i in range(n):
            for j in range(i + 1, n):
                a, b = self.robots[i], self.robots[j]
                if a.alive and b.alive and _core.can_talk(self.truth, a.position, b.position, rng):
                    self.neighbors[i, j] = self.neighbors[j, i] = True

    def deliver_due(self) -> None:
        while self._pending and self._pending[0][0] <= self.time_s + 1e-9:
            _, _, channel, data = heapq.heappop(self._pending)
            self.lc.publish(channel, data)

    def advance(self) -> None:
        """Motion over one step, then time, sensing for coverage, and samples."""
        dt = self.params.dt_s
        speed = self.params.robot.speed_mps
        for r in self.robots:
            if r.alive:
                self._move(r, speed * dt)
        self.step_index += 1
        self.time_s = self.step_index * dt
        self._sense_all()
        cov = self.coverage
        self.t90.update(self._prev_coverage, cov, self.time_s, dt)
        if self.t95.update(self._prev_coverage, cov, self.time_s, dt):
            self.knowledge_at_t95 = self.knowledge()
            self.overlap_t95 = self.overlap()
        self._prev_coverage = cov
        if self.time_s + 1e-9 >= self._next_trajectory:
            for r in self.robots:
                r.trajectory.append(tuple(r.position))
            self._next_trajectory = self.time_s + self.params.trajectory_period_s
        if self.time_s + 1e-9 >= self._next_sample or self.done:
            self._sample()

    @property
    def done(self) -> bool:
        return self.time_s + 1e-9 >= self.params.duration_s or self.coverage >= self.params.stop_coverage

    def _move(self, r: RobotBody, budget: float) -> None:
        """The simulator's motion (C++ FollowPath): along the goal's path, stopping before truth obstacles."""
        if not r.path:
            return
        position, heading, reached, moved = _core.follow_path(self.truth, r.path, 0, r.position, r.heading, budget)
        r.position, r.heading = np.asarray(position, dtype=float), float(heading)
        r.distance_m += moved
        del r.path[:reached]

    # -- what the daemons send ---------------------------------------------------------
    def _parse_tx(self, channel: str) -> Tuple[int, str]:
        parsed = _core.ChannelNames.parse(channel)
        if parsed is None or parsed["prefix"] != self.prefix or not parsed["name"].startswith("TX_"):
            raise ValueError(f"not a TX channel: {channel}")
        return parsed["robot"], parsed["name"][len("TX_"):]

    def _on_tx(self, channel: str, data: bytes) -> None:
        try:
            sender, kind = self._parse_tx(channel)
        except ValueError:
            self.radio.malformed += 1
            return
        if kind not in KINDS or not 0 <= sender < len(self.robots) or not self.robots[sender].alive:
            return
        self.radio.transmissions[kind] += 1
        # An authenticated team seals what it sends: the radio carries the sealed bytes as they are;
        # what it observes (plans, tiles for the knowledge metric) it reads from inside the seal.
        inner = data
        if data[:8] == SIGNED_FINGERPRINT:
            opened = unseal(data)
            inner = opened[1] if opened is not None else b""
        plan = None
        if kind == "PLAN":
            try:
                plan = plan_t.decode(inner)
            except ValueError:
                self.radio.malformed += 1
            else:
                if plan.hop_count == 0:
                    self.robots[sender].last_plan = list(zip(plan.x, plan.y))
        elif kind == "MAP":
            self._record_patch(sender, inner)
        for j, receiver in enumerate(self.robots):
            if j == sender or not (self.neighbors[sender, j] or kind in self.global_kinds):
                continue
            self.radio.copies[kind] += 1
            self.radio.copy_bytes[kind] += len(data)
            if self.loss > 0.0 and self.rng.random() < self.loss:
                self.radio.dropped += 1
                continue
            self.radio.delivered += 1
            if plan is not None and plan.hop_count >= 1:
                self.radio.relayed_delivered += 1
                self.radio.max_hop_count = max(self.radio.max_hop_count, plan.hop_count)
                src = plan.source_id
                if 0 <= src < len(self.robots) and src != j and not self.neighbors[src, j]:
                    self.radio.relayed_out_of_range += 1
            out = self.channels.rx(j, sender, kind)
            if self.delay_s > 0.0:
                self._pending_id += 1
                heapq.heappush(self._pending, (self.time_s + self.delay_s, self._pending_id, out, data))
            else:
                self.lc.publish(out, data)

    def _record_patch(self, sender: int, data: bytes) -> None:
        try:
            m = map_patch_t.decode(data)
        except ValueError:
            self.radio.malformed += 1
            return
        w, h, x0, y0 = m.width, m.height, m.ix0, m.iy0
        if w < 1 or h < 1 or x0 < 0 or y0 < 0 or x0 + w > self.belief_width or y0 + h > self.belief_height:
            self.radio.malformed += 1
            return
        raw = np.frombuffer(m.data, dtype=np.uint8)
        cells = np.stack([(raw >> (2 * k)) & 3 for k in range(4)], axis=1).ravel()[: w * h]
        if len(cells) != w * h:
            self.radio.malformed += 1
            return
        region = self.beliefs[sender, y0:y0 + h, x0:x0 + w]
        np.maximum(region, cells.reshape(h, w), out=region)

    def _on_goal(self, channel: str, data: bytes) -> None:
        try:
            g = goal_t.decode(data)
        except ValueError:
            return
        if not 0 <= g.robot_id < len(self.robots) or channel != self.channels.goal(g.robot_id):
            return
        r = self.robots[g.robot_id]
        if g.sequence == r.goal_sequence:
            return  # a republished copy
        r.goal_sequence = g.sequence
        r.path = list(zip(g.path_x, g.path_y)) if g.state == goal_t.STATE_ACTIVE else []

    def _on_status(self, channel: str, data: bytes) -> None:
        try:
            s = status_t.decode(data)
        except ValueError:
            return
        if not 0 <= s.robot_id < len(self.robots) or channel != self.channels.status(s.robot_id):
            return
        r = self.robots[s.robot_id]
        r.status = s
        r.acked_ticks = max(r.acked_ticks, int(s.ticks))
        self.statuses_seen += 1

    # -- the loop --------------------------------------------------------------------
    def wait_for(self, condition: Callable[[], bool], timeout_s: float, poll: Callable[[], None]) -> bool:
        """Handle LCM messages until condition() holds (True) or timeout_s of wall time passed (False).
        ``poll`` runs between handles (e.g. to notice dead processes)."""
        deadline = time.monotonic() + timeout_s
        while not condition():
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                return False
            self.lc.handle_timeout(int(max(1, min(50, remaining * 1000))))
            poll()
        return True

    def drain(self, seconds: float) -> None:
        """Handle whatever arrives for `seconds` of wall time."""
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            self.lc.handle_timeout(int(max(1, (deadline - time.monotonic()) * 1000)))
