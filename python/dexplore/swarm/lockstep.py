"""``dexplore swarm --lockstep``: the C++ world of ``dexplore run`` driving N
dexplored processes over real LCM, tick by tick, with no message lost on the
way (``--loss`` and ``--delay`` are the Episode's own seeded radio, as
``radio.loss`` and ``radio.delay_s`` in ``dexplore run``; ``--clock-skew`` puts
each daemon on its own clock, which must change nothing).

The Episode is the same C++ world as in ``dexplore run`` (truth, motion,
lidar, radio, metrics); only its agents run elsewhere: each robot's
:class:`LcmAgentPort` hands a tick's inputs to its daemon as LCM messages (the
radio deliveries on ``DX<i>_RX<j>_<KIND>`` and the ``DX<i>_RADIO_TICK`` marker
on the radio bus, then ``DX<i>_POSE`` and ``DX<i>_SCAN`` on the robot bus; the
daemon ticks once it has both the scan and the marker, so every delivery
counts in its tick) and waits until the daemon's status acknowledges the tick and
everything the tick produced has arrived: its broadcasts (``DX<i>_TX_*``), its
goal (``DX<i>_GOAL``) and its changed belief tiles (``DX<i>_BELIEF``, which
the world measures knowledge on). A message that does not arrive is an error,
never a silently different episode. Same config and seed, the same
metrics.json as ``dexplore run`` (every field but wall-clock ones): that is the
proof that the robot studied in simulation is the robot that runs onboard.
"""
from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import Callable, Dict, List, Optional

import numpy as np

from .. import _core
from ..episode import EpisodeResult, build_episode, collect
from ..errors import DexploreError
from ..msgs import goal_t, status_t
from .launcher import DaemonLauncher, SwarmConfig, _Processes, _status_summary, daemon_config_text, open_lcm, rogue_report
from .world import KIND_NAMES, Buses, agent_goal, agent_report, publish_tick

KINDS = {name: kind for kind, name in KIND_NAMES.items()}
#: The order an agent emits its broadcasts in one tick (plans, beacon, map tiles).
EMIT_ORDER = {"PLAN": 0, "BEACON": 1, "MAP": 2}


class _Robot:
    """What the world has heard from one daemon."""

    def __init__(self, geometry):
        self.status: Optional[status_t] = None
        self.tx: List[tuple] = []  # (kind name, bytes) since the last tick
        self.tx_total = 0
        self.belief_patches = 0
        self.goal: Optional[goal_t] = None
        self.belief = _core.OccupancyGrid(np.zeros((geometry.height, geometry.width), np.uint8),
                                          geometry.resolution, geometry.origin)
        self.delivered = 0  # radio messages handed to the daemon so far


class LcmHub:
    """The world process's LCM handles (the radio, the robots' own I/O) and what it received, per robot."""

    def __init__(self, buses: Buses, n: int, geometry, prefix: str = _core.DEFAULT_CHANNEL_PREFIX):
        self.buses, self.prefix = buses, prefix
        self.channels = _core.ChannelNames(prefix)
        self.robots = [_Robot(geometry) for _ in range(n)]
        buses.radio.subscribe(self.channels.tx_pattern(), self._on_tx)
        buses.robot.subscribe(self.channels.goal_pattern(), self._on_goal)
        buses.robot.subscribe(self.channels.status_pattern(), self._on_status)
        buses.robot.subscribe(self.channels.belief_pattern(), self._on_belief)

    def _robot(self, channel: str, name: str) -> Optional[int]:
        """The team's robot whose channel `name` (GOAL, TX_PLAN, ...) this is, else None."""
        parsed = _core.ChannelNames.parse(channel)
        if parsed is None or parsed["prefix"] != self.prefix or parsed["name"] != name \
                or parsed["robot"] >= len(self.robots):
            return None
        return parsed["robot"]

    def _on_tx(self, channel: str, data: bytes) -> None:
        parsed = _core.ChannelNames.parse(channel)
        kind = parsed["name"][len("TX_"):] if parsed is not None else ""
        i = self._robot(channel, "TX_" + kind)
        if i is not None and kind in KINDS:
            self.robots[i].tx.append((kind, data))
            self.robots[i].tx_total += 1

    def _on_goal(self, channel: str, data: bytes) -> None:
        i = self._robot(channel, "GOAL")
        if i is not None:
            self.robots[i].goal = goal_t.decode(data)

    def _on_status(self, channel: str, data: bytes) -> None:
        i = self._robot(channel, "STATUS")
        if i is not None:
            self.robots[i].status = status_t.decode(data)

    def _on_belief(self, channel: str, data: bytes) -> None:
        i = self._robot(channel, "BELIEF")
        if i is not None:
            _core.merge_map_patch(self.robots[i].belief, data)
            self.robots[i].belief_patches += 1

    def wait_for(self, condition: Callable[[], bool], timeout_s: float, what: Callable[[], str],
                 alive: Callable[[], None]) -> None:
        deadline = time.monotonic() + timeout_s
        while not condition():
            if time.monotonic() > deadline:
                raise DexploreError(f"lockstep: {what()} within {timeout_s:g} s (a message was lost or a daemon "
                                    "hangs; see the daemons' logs)")
            self.buses.handle(20)
            alive()


def _drain(hub: "LcmHub", seconds: float) -> None:
    end = time.monotonic() + seconds
    while time.monotonic() < end:
        hub.buses.handle(20)


class LcmAgentPort(_core.AgentPort):
    """One dexplored process as an agent of the C++ Episode (see the module docstring)."""

    def __init__(self, hub: LcmHub, robot_id: int, timeout_s: float, alive: Callable[[], None],
                 clock_offset_s: float = 0.0):
        super().__init__()
        self.hub, self.id, self.timeout_s, self.alive = hub, robot_id, timeout_s, alive
        self.clock_offset_us = int(round(clock_offset_s * 1e6))  # the robot's clock minus the world's
        self.robot = hub.robots[robot_id]
        self.ticks = 0
        self._scan = None  # the last scan sent (repeated on ticks without a new one)

    def send(self, inp) -> None:
        r = self.robot
        r.tx = []
        _, self._scan = publish_tick(self.hub.buses, self.hub.channels, self.id, inp, radio_tick=True,
                                     clock_offset_us=self.clock_offset_us, previous_scan=self._scan)
        r.delivered += len(inp.inbox)
        self.ticks += 1
        self.sent_utime = inp.utime
        # Wait here, not in collect(): with every daemon planning at once, bursts of multicast
        # traffic overflowed a socket buffer (a lost message after ~1,100 ticks); one robot at
        # a time has never lost one.
        self._output = self._wait()

    def collect(self) -> "_core.TickOutput":
        return self._output

    def _wait(self) -> "_core.TickOutput":
        r, me = self.robot, self.id

        def complete() -> bool:
            s = r.status
            if s is None or s.ticks < self.ticks:
                return False
            sent = s.plans_sent + s.plans_relayed + s.patches_sent + s.beacons_sent
            goal_ok = s.goal_sequence == 0 or (r.goal is not None and r.goal.sequence == s.goal_sequence)
            return r.tx_total >= sent and r.belief_patches >= s.belief_patches_sent and goal_ok

        self.hub.wait_for(complete, self.timeout_s,
                          lambda: f"robot {me} did not complete tick {self.ticks} (t = {self.sent_utime * 1e-6:.1f} s)",
                          self.alive)
        s = r.status
        # Messages that failed authentication came from someone else than the world (rogue nodes,
        # dexplore swarm --rogue); every message the world delivers is authentic.
        foreign = sum(int(s.rejects[i]) for i in (status_t.REJECT_UNAUTHENTICATED, status_t.REJECT_WRONG_KEY,
                                                    status_t.REJECT_REPLAYED) if i < len(s.rejects))
        if s.ticks != self.ticks or s.radio_received - foreign != r.delivered:
            raise DexploreError(f"lockstep: robot {me} saw {s.ticks} ticks and {s.radio_received - foreign} radio "
                                f"messages, the world sent {self.ticks} and {r.delivered} (a message was lost)")
        out = _core.TickOutput()
        for kind, data in sorted(r.tx, key=lambda m: EMIT_ORDER[m[0]]):  # stable: the daemon's order per kind
            out.add_message(KINDS[kind], data)
        out.goal = agent_goal(r.goal)
        return out

    def belief(self):
        return self.robot.belief

    def report(self) -> "_core.AgentReport":
        return agent_report(self.robot.status)


def run_lockstep(cfg: SwarmConfig, progress: Optional[Callable[[float, float], None]] = None) -> EpisodeResult:
    """Run cfg in lockstep; write and return the result like ``dexplore run``."""
    cfg.validate()
    if cfg.kills or cfg.restarts or cfg.pace > 0:
        raise DexploreError("--lockstep runs the exact episode of `dexplore run`: it takes no --kill, --restart "
                            "or --pace (drop them, or run without --lockstep)")
    cfg.apply_radio_faults()  # seeded in the Episode's radio, as radio.loss and radio.delay_s in `dexplore run`
    wall0 = time.perf_counter()
    probe, world = build_episode(cfg.episode)  # validates the config; the starts and geometry of the run
    params = probe.params
    _, method_params = cfg.episode.lower(world.kind, world.defaults)
    geometry = probe.belief_geometry
    if np.any(probe.initial_belief.cells()):
        raise DexploreError("--lockstep needs a map whose extent is a whole number of planning cells (the daemons "
                            "start with an empty belief); set episode.planning_resolution_m to the map's resolution")
    n = cfg.episode.robots
    del probe

    daemons = DaemonLauncher(cfg)
    out = daemons.out
    hub = LcmHub(Buses(open_lcm(cfg.lcm_url), open_lcm(cfg.robot_lcm_url)), n, geometry)
    procs = _Processes()
    try:
        for i in range(n):
            daemons.start(procs, i, daemon_config_text(cfg, i, world.truth, params, method_params, lockstep=True))

        def alive() -> None:
            for i, p in enumerate(procs.daemons):
                if p.poll() is not None:
                    raise DexploreError(f"lockstep: daemon {i} exited with {p.returncode} (see "
                                        f"{out / 'daemons' / f'robot{i}.log'})")

        hub.wait_for(lambda: all(r.status is not None for r in hub.robots), 30.0,
                     lambda: "the daemons did not announce themselves", alive)
        for r in hub.robots:
            r.status = None  # from now on a status acknowledges a tick
        procs.start_rogues(cfg, out)
        ports = [LcmAgentPort(hub, i, cfg.ack_timeout_s, alive, clock_offset_s=cfg.clock_offset_s(i))
                 for i in range(n)]
        episode, world = build_episode(cfg.episode, world, ports=ports)
        core_s = 0.0
        while not episode.done:
            t0 = time.perf_counter()
            episode.run_until(episode.time_s + 5.0)
            core_s += time.perf_counter() - t0
            if progress is not None:
                progress(episode.time_s, episode.coverage_series[-1])
        result = collect(cfg.episode, world, episode, time.perf_counter() - wall0, core_s)
        rogue_sent = procs.stop_rogues()
        codes = procs.stop_daemons()
        _drain(hub, 0.3)  # the daemons' last statuses: every message they handled is counted there
    finally:
        procs.close()
    result.decisions = daemons.decisions(n)  # the planners ran in the daemons
    result.metrics["swarm"] = {"lockstep": True, "lcm_url": cfg.lcm_url, "robot_lcm_url": cfg.robot_lcm_url,
                               "exit_codes": codes, "clock_offsets_s": [cfg.clock_offset_s(i) for i in range(n)],
                               "robots": [_status_summary(r.status) for r in hub.robots]}
    if cfg.rogues:
        report = rogue_report(cfg, rogue_sent, [r.status for r in hub.robots])
        result.metrics["swarm"]["rogues"] = report
        for kind, n in report["rejected"].items():  # the daemons' final counts, after the last rogue message
            result.metrics[f"auth_{kind}"] = n
    if any(code not in (0, None) for code in codes):
        print(f"dexplore swarm: daemon exit codes {codes}", file=sys.stderr)
    result.save(out)
    if cfg.picture:
        from ..plots import plot_episode

        plot_episode(result, out / "episode.png")
    return result
