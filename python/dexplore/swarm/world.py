"""The free-running world of ``dexplore swarm``: the C++ Episode of ``dexplore
run`` (truth, motion, lidar, the radio, coverage and T90/T95) stepping over one
:class:`FreeRunningPort` per dexplored process, on the world's clock.

Two buses, as on a robot: the radio (``lcm_url``: ``DX<i>_TX_*`` and
``DX<i>_RX<j>_*``) and the robots' own I/O (``robot_lcm_url``: pose, scan,
goal, status, belief), which the daemons accept on that bus only. Every step
the Episode hands each live robot its tick: the port publishes the radio's
deliveries (``DX<i>_RX<j>_<KIND>``; the Episode's radio routes by line of
sight within range, or to everyone for the method's global kinds, and loses
and delays copies as ``radio.loss`` and ``radio.delay_s`` say) on the radio,
then its pose and scan (``DX<i>_POSE``, ``DX<i>_SCAN``, stamped with sim time)
on the robot bus. The port then
waits only for the daemon's acknowledgement (its status for that tick) and
returns whatever the daemon sent so far: its broadcasts (``DX<i>_TX_*``) and
its latest goal. The daemons plan asynchronously: a goal that arrives later is
driven from a later tick on. Unlike ``--lockstep``, nothing waits for a
decision, so runs are not deterministic.

Each robot's knowledge is measured on the map it broadcasts (its tiles as the
radio carried them). This module also keeps the radio's statistics
(:class:`RadioStats`) from the Episode's counters and what the ports saw.
"""
from __future__ import annotations

import dataclasses
import select
import sys
import time
from typing import Callable, Dict, List, Optional, Tuple

import numpy as np

from .. import _core
from ..auth import KINDS as SEALED_KINDS, TeamKey, unseal, verify
from ..msgs import decode_plan, goal_t, pose_t, scan_t, signed_t, status_t

SIGNED_FINGERPRINT = signed_t._get_packed_fingerprint()

KINDS = ("PLAN", "MAP", "BEACON")
KIND_NAMES = {_core.RadioKind.PLAN: "PLAN", _core.RadioKind.MAP: "MAP", _core.RadioKind.BEACON: "BEACON"}
RADIO_KINDS = {name: kind for kind, name in KIND_NAMES.items()}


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
    unauthentic: int = 0
    """Authenticated team: TX messages the world dropped unread, not sealed by the team key for their channel's
    robot and kind (forged or unsealed; the radio carries none of them)."""

    def add_counters(self, counters: Dict[str, object]) -> None:
        """The Episode's radio_counters() (transmissions, copies, bytes, lost, delivered)."""
        for key in ("transmissions", "copies", "copy_bytes"):
            getattr(self, key).update({k: int(v) for k, v in counters[key].items()})
        self.dropped = int(counters["lost"])
        self.delivered = int(counters["delivered"])


def inner_bytes(data: bytes) -> bytes:
    """A message from inside its seal (an authenticated team's), else as it is; b"" if the seal is broken."""
    if data[:8] != SIGNED_FINGERPRINT:
        return data
    opened = unseal(data)
    return opened[1] if opened is not None else b""


class Buses:
    """The world's two LCM handles: the radio (peers' TX / RX) and the robots' own I/O."""

    def __init__(self, radio, robot):
        self.radio, self.robot = radio, robot

    def handle(self, timeout_ms: int) -> None:
        """Handle what arrived on either bus, waiting at most timeout_ms for something."""
        ready, _, _ = select.select([self.radio.fileno(), self.robot.fileno()], [], [], max(0, timeout_ms) / 1000.0)
        for fd in ready:
            (self.radio if fd == self.radio.fileno() else self.robot).handle()


def publish_tick(buses: Buses, names, robot: int, inp, radio_tick: bool = False,
                 clock_offset_us: int = 0, previous_scan: Optional[scan_t] = None) -> Tuple[List[tuple], scan_t]:
    """A tick's deliveries (on the radio), then its pose and scan (on the robot bus, stamped on the
    robot's clock: the world's plus clock_offset_us); returns the (channel, bytes) of its pose and
    scan (to repeat them). With radio_tick (lockstep) the deliveries
    end with the RADIO_TICK marker: the daemon ticks on the scan only once it has handled them
    (two buses, two sockets: the scan may overtake them). A tick without a new scan (a lidar slower
    than the world's step: ``inp.ranges`` empty) repeats ``previous_scan``'s content with the tick's
    stamp: the daemon ticks on scans, and its agent inserts a scan identical to the last one only once.
    Returns the sensors and the scan sent."""
    lc = buses.robot
    for d in inp.inbox:
        buses.radio.publish(names.rx(robot, d.transmitter, KIND_NAMES[d.kind]), d.data)
    if radio_tick:
        marker = pose_t()
        marker.utime, marker.robot_id = inp.utime + clock_offset_us, robot  # compared with the scan's stamp
        buses.radio.publish(names.radio_tick(robot), marker.encode())
    pose = pose_t()
    pose.utime, pose.robot_id = inp.utime + clock_offset_us, robot
    pose.x, pose.y = float(inp.position[0]), float(inp.position[1])
    pose.yaw = inp.heading_rad
    if len(inp.ranges) == 0 and previous_scan is not None:
        scan = scan_t.decode(previous_scan.encode())
    else:
        scan = scan_t()
        scan.x, scan.y = float(inp.scan_origin[0]), float(inp.scan_origin[1])
        scan.yaw, scan.angle_min, scan.angle_increment = inp.scan_yaw, 0.0, inp.angle_increment
        scan.range_min, scan.range_max = inp.range_min, inp.range_max
        scan.ranges = list(inp.ranges)
        scan.num_ranges = len(scan.ranges)
    scan.utime, scan.robot_id = inp.utime + clock_offset_us, robot
    sensors = [(names.pose(robot), pose.encode()), (names.scan(robot), scan.encode())]
    for channel, data in sensors:
        lc.publish(channel, data)
    return sensors, scan


def agent_goal(goal: Optional[goal_t]) -> "_core.AgentGoal":
    out = _core.AgentGoal()
    if goal is not None:
        out.sequence = int(goal.sequence)
        out.active = goal.state == goal_t.STATE_ACTIVE
        out.goal = np.array([goal.x, goal.y]) if out.active else np.zeros(2)
        out.path = [np.array([x, y], dtype=float) for x, y in zip(goal.path_x, goal.path_y)]
    return out


def agent_report(s: Optional[status_t]) -> "_core.AgentReport":
    """A daemon's status as the Episode's per-robot totals."""
    rep = _core.AgentReport()
    if s is not None:
        rep.decisions = int(s.decisions)
        rep.plans_accepted = int(s.plans_accepted)
        rep.plans_accepted_relayed = int(s.plans_accepted_relayed)
        rep.plans_rejected = int(s.plans_rejected)
        if len(s.rejects) > status_t.REJECT_REPLAYED:
            rep.auth_unauthenticated = int(s.rejects[status_t.REJECT_UNAUTHENTICATED])
            rep.auth_wrong_key = int(s.rejects[status_t.REJECT_WRONG_KEY])
            rep.auth_replayed = int(s.rejects[status_t.REJECT_REPLAYED])
        rep.diagnostics = dict(zip(s.diagnostic_names, s.diagnostic_values))
    return rep


class _Daemon:
    """What the world has heard from one daemon."""

    def __init__(self, geometry):
        self.alive = True
        self.status: Optional[status_t] = None
        self.goal: Optional[goal_t] = None
        self.tx: List[tuple] = []  # (RadioKind, bytes) since the last collect
        self.min_boot_epoch = 0  # after a restart: statuses of the old process (a lower epoch) are ignored
        # The map it broadcast, as the radio carried it: its knowledge.
        self.belief = _core.OccupancyGrid(np.zeros((geometry.height, geometry.width), np.uint8),
                                          geometry.resolution, geometry.origin)

    @property
    def acked_ticks(self) -> int:
        return int(self.status.ticks) if self.status is not None else 0


class FreeRunningHub:
    """The world process's LCM handles and what it heard from each daemon (and the radio's stats)."""

    def __init__(self, buses: Buses, n: int, geometry, prefix: str = _core.DEFAULT_CHANNEL_PREFIX,
                 keys: Optional[List[TeamKey]] = None):
        """`keys`: the team's key ring when it authenticates (gossip.authenticate): TX messages are then
        forwarded and read only if their tag verifies."""
        self.buses, self.prefix = buses, prefix
        self.lc, self.robot_lc = buses.radio, buses.robot
        self.keys = keys
        self.channels = _core.ChannelNames(prefix)
        self.robots = [_Daemon(geometry) for _ in range(n)]
        self.radio = RadioStats()
        self.repeats = 0
        self.episode = None  # set once the Episode exists (positions, for relayed_out_of_range)
        self.truth, self.range_m = None, 0.0
        buses.radio.subscribe(self.channels.tx_pattern(), self._on_tx)
        buses.robot.subscribe(self.channels.goal_pattern(), self._on_goal)
        buses.robot.subscribe(self.channels.status_pattern(), self._on_status)

    def _robot(self, channel: str, name_prefix: str) -> Optional[tuple]:
        """(robot, channel name) of a team robot's channel whose name starts with name_prefix, else None."""
        parsed = _core.ChannelNames.parse(channel)
        if parsed is None or parsed["prefix"] != self.prefix or not parsed["name"].startswith(name_prefix) \
                or not 0 <= parsed["robot"] < len(self.robots):
            return None
        return parsed["robot"], parsed["name"]

    def _on_tx(self, channel: str, data: bytes) -> None:
        found = self._robot(channel, "TX_")
        kind = found[1][len("TX_"):] if found is not None else ""
        if kind not in KINDS:
            self.radio.malformed += 1
            return
        r = self.robots[found[0]]
        if not r.alive:
            return
        if self.keys is not None and not self._authentic(found[0], kind, data):
            # Anyone on the network can publish on a robot's TX channel: only the team key's tag shows it
            # is the robot's, before the radio carries it or the world reads it as that robot's map.
            self.radio.unauthentic += 1
            return
        r.tx.append((RADIO_KINDS[kind], data))
        if kind == "MAP":
            try:
                _core.merge_map_patch(r.belief, inner_bytes(data))
            except ValueError:
                self.radio.malformed += 1
        elif kind == "PLAN":
            try:
                decode_plan(inner_bytes(data))
            except ValueError:
                self.radio.malformed += 1

    def _authentic(self, robot: int, kind: str, data: bytes) -> bool:
        """True if `data` is a signed_t from `robot` of `kind` whose tag a team key made."""
        opened = unseal(data)
        if opened is None:
            return False
        fields, _ = opened
        return fields["sender_id"] == robot and fields["kind"] == SEALED_KINDS[kind] and verify(self.keys, data)

    def _on_goal(self, channel: str, data: bytes) -> None:
        found = self._robot(channel, "GOAL")
        if found is None or found[1] != "GOAL":
            return
        try:
            self.robots[found[0]].goal = goal_t.decode(data)
        except ValueError:
            pass

    def _on_status(self, channel: str, data: bytes) -> None:
        found = self._robot(channel, "STATUS")
        if found is None or found[1] != "STATUS":
            return
        try:
            s = status_t.decode(data)
        except ValueError:
            return
        r = self.robots[found[0]]
        if s.boot_epoch < r.min_boot_epoch:
            return  # the killed process's, still on the way
        if r.status is None or s.ticks >= r.status.ticks:  # a late repeat's status never goes back
            r.status = s

    def count_delivery(self, receiver: int, kind, data: bytes) -> None:
        """Relay statistics of a plan copy handed to `receiver` (hops, and whether it
        reached a robot that cannot talk to the plan's source now)."""
        if kind != _core.RadioKind.PLAN:
            return
        try:
            plan = decode_plan(inner_bytes(data))
        except ValueError:
            return
        if plan.hop_count < 1:
            return
        self.radio.relayed_delivered += 1
        self.radio.max_hop_count = max(self.radio.max_hop_count, int(plan.hop_count))
        src, e = plan.source_id, self.episode
        if e is not None and 0 <= src < len(self.robots) and src != receiver:
            if e.agent_stopped(src) or not _core.can_talk(self.truth, e.position(src), e.position(receiver),
                                                         self.range_m):
                self.radio.relayed_out_of_range += 1

    def wait_for(self, condition: Callable[[], bool], timeout_s: float, poll: Callable[[], None]) -> bool:
        """Handle LCM messages until condition() holds (True) or timeout_s of wall time passed (False).
        ``poll`` runs between handles (e.g. to notice dead processes)."""
        deadline = time.monotonic() + timeout_s
        while not condition():
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                return False
            self.buses.handle(int(max(1, min(50, remaining * 1000))))
            poll()
        return True

    def drain(self, seconds: float) -> None:
        """Handle whatever arrives for `seconds` of wall time."""
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            self.buses.handle(int(max(1, (deadline - time.monotonic()) * 1000)))


class FreeRunningPort(_core.AgentPort):
    """One dexplored process as a free-running agent of the C++ Episode (see the module docstring).

    ``poll()`` notices daemons that exited (it clears their ``alive``); ``give_up(robot)``
    stops a daemon that did not acknowledge its tick within ``ack_timeout_s``."""

    def __init__(self, hub: FreeRunningHub, robot_id: int, ack_timeout_s: float, poll: Callable[[], None],
                 give_up: Callable[[int], None], clock_offset_s: float = 0.0):
        super().__init__()
        self.clock_offset_us = int(round(clock_offset_s * 1e6))
        self.hub, self.id, self.ack_timeout_s = hub, robot_id, ack_timeout_s
        self.poll, self.give_up = poll, give_up
        self.daemon = hub.robots[robot_id]
        self.ticks = 0
        self._sensors: List[tuple] = []
        self._scan: Optional[scan_t] = None  # the last scan sent (repeated on ticks without a new one)
        self._utime = 0

    def deliver(self, inbox) -> None:
        """Publish deliveries (the radio's, e.g. the last step's after the episode ended)."""
        hub, me = self.hub, self.id
        for d in inbox:
            data = d.data
            hub.count_delivery(me, d.kind, data)
            hub.lc.publish(hub.channels.rx(me, d.transmitter, KIND_NAMES[d.kind]), data)

    def send(self, inp) -> None:
        if not self.daemon.alive:
            return
        for d in inp.inbox:
            self.hub.count_delivery(self.id, d.kind, d.data)
        self._sensors, self._scan = publish_tick(self.hub.buses, self.hub.channels, self.id, inp,
                                                 clock_offset_us=self.clock_offset_us, previous_scan=self._scan)
        self._utime = inp.utime
        self.ticks += 1

    def collect(self) -> "_core.TickOutput":
        r = self.daemon
        # A scan lost on the way (UDP) would stall the clock: repeat it every second until
        # acknowledged; a repeat has the same time stamp, so the daemon acknowledges it without a second tick.
        deadline = time.monotonic() + self.ack_timeout_s
        acked = lambda: not r.alive or r.acked_ticks >= self.ticks  # noqa: E731
        while r.alive and not self.hub.wait_for(acked, min(1.0, max(0.0, deadline - time.monotonic())), self.poll):
            if time.monotonic() >= deadline:
                print(f"dexplore swarm: daemon {self.id} did not acknowledge t = {self._utime * 1e-6:.1f} s within "
                      f"{self.ack_timeout_s:g} s; stopping it", file=sys.stderr)
                self.give_up(self.id)
                break
            for channel, data in self._sensors:
                self.hub.robot_lc.publish(channel, data)
            self.hub.repeats += 1
        out = _core.TickOutput()
        if not r.alive:  # gone: the body stops now (the launcher stops its agent after the step)
            out.goal = _core.AgentGoal()
            out.goal.sequence = -1
            return out
        for kind, data in r.tx:
            out.add_message(kind, data)
        r.tx = []
        out.goal = agent_goal(r.goal)
        return out

    def belief(self):
        return self.daemon.belief

    def report(self) -> "_core.AgentReport":
        return agent_report(self.daemon.status)


class SwarmWorld:
    """What a free-running swarm's ``on_step`` hook sees: the Episode and the world's LCM handles
    (``lc``: the radio, ``robot_lc``: the robots' own I/O)."""

    def __init__(self, episode, hub: FreeRunningHub):
        self.episode, self.hub = episode, hub

    @property
    def lc(self):
        return self.hub.lc

    @property
    def robot_lc(self):
        return self.hub.robot_lc

    @property
    def channels(self):
        return self.hub.channels

    @property
    def time_s(self) -> float:
        return self.episode.time_s

    def position(self, robot: int) -> np.ndarray:
        return np.asarray(self.episode.position(robot), dtype=float)

    def status(self, robot: int) -> Optional[status_t]:
        return self.hub.robots[robot].status
