"""``dexplore swarm``: N dexplored processes, an lcm-logger, and the world
process (this one) on real LCM. Writes the same files as ``dexplore run``
(metrics.json, timeseries.csv, episode.png) plus the LCM log of the run."""
from __future__ import annotations

import dataclasses
import itertools
import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any, Callable, Dict, List, Optional, Tuple

import numpy as np

from .. import _core
from ..config import EpisodeConfig
from ..episode import EpisodeResult, build_episode, collect, load_decisions_csv
from ..errors import DexploreError
from ..io import write_atomic
from .binaries import daemon_env, find_dexplored, lcm_tool
from .world import Buses, FreeRunningHub, FreeRunningPort, SwarmWorld

#: Loopback multicast with ttl=0: nothing leaves the host (or the private namespace). The radio ...
DEFAULT_LCM_URL = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304"
#: ... and the robots' own I/O (pose, scan, goal, status, belief), on a group and port of their own,
#: as dexplored's robot_lcm_url default is: a daemon accepts robot I/O only there.
DEFAULT_ROBOT_LCM_URL = "udpm://239.255.76.68:7668?ttl=0&recv_buf_size=4194304"



@dataclasses.dataclass
class SwarmConfig:
    """One swarm run: an episode config plus the radio, faults and processes."""

    episode: EpisodeConfig
    out_dir: Path
    lcm_url: str = DEFAULT_LCM_URL
    """The radio: the daemons' TX, the world's RX deliveries (and the rogues)."""
    robot_lcm_url: str = DEFAULT_ROBOT_LCM_URL
    """The robots' own I/O: the world's poses and scans, the daemons' goals, statuses and beliefs."""
    loss: float = 0.0
    """Probability that the radio drops one copy of a transmission (seeded by the episode seed)."""
    delay_s: float = 0.0
    """Radio latency, seconds of sim time."""
    kills: List[Tuple[int, float]] = dataclasses.field(default_factory=list)
    """(robot, sim time s): SIGKILL that robot's daemon then (its body stays where it is)."""
    log: bool = True
    """Record the run with lcm-logger into out_dir/swarm.lcmlog."""
    pace: float = 0.0
    """Sim seconds per wall second at most (e.g. 1 = real time, to watch with lcm-spy); 0 = as fast as possible."""
    ack_timeout_s: float = 60.0
    """A daemon that does not acknowledge a tick within this wall time is declared dead, seconds."""
    daemon: Optional[str] = None
    """Path of dexplored (default: the installed one)."""
    daemon_sets: List[str] = dataclasses.field(default_factory=list)
    """Extra KEY=VALUE settings for every daemon (dexplored --set)."""
    picture: bool = True
    verbose: int = 0
    key_file: Optional[str] = None
    """Team key file: every daemon authenticates its radio messages with it (gossip.authenticate)."""
    rogues: int = 0
    """Extra processes without the key that forge, replay and re-seal messages with an old key."""
    restarts: List[Tuple[int, float, float, Optional[str]]] = dataclasses.field(default_factory=list)
    """(robot, sim time s, clock step s, key file or None): SIGKILL that robot's daemon then and start it
    again at once, its clock stepped by the step (e.g. -60: set back a minute), with that key file if one
    is given (a robot taking a rotated key); needs key_file (the boot epoch tells the new daemon's
    statuses from the old one's)."""
    clock_skew_s: float = 0.0
    """Robots whose clocks disagree: robot i's clock reads the world's plus clock_offset_s(i), spread evenly
    over [-skew, +skew] (plus skew, so no stamp is negative). The world stamps its scans and poses with it,
    and its dexplored runs under libfaketime (Debian faketime) at that offset."""

    def clock_offset_s(self, robot: int) -> float:
        """Robot's clock minus the world's, seconds, in whole milliseconds: a daemon writes its decision
        times to the millisecond, so they map back onto the world's clock exactly."""
        n = self.episode.robots
        spread = 2.0 * robot / (n - 1) - 1.0 if n > 1 else 0.0
        return round(self.clock_skew_s * (1.0 + spread), 3)

    def apply_radio_faults(self) -> None:
        """--loss and --delay as the Episode's radio.loss and radio.delay_s (its radio loses and delays copies)."""
        if self.loss > 0:
            self.episode.set("radio.loss", self.loss)
        if self.delay_s > 0:
            self.episode.set("radio.delay_s", self.delay_s)

    def validate(self) -> None:
        if self.key_file is not None:
            from ..auth import load_keys

            load_keys(self.key_file)  # the daemons' checks, before any process starts
            self.episode.set("gossip.authenticate", True)
            self.episode.set("gossip.key_file", str(Path(self.key_file).resolve()))
        if self.rogues < 0:
            raise DexploreError(f"--rogue must be >= 0, got {self.rogues}")
        if self.rogues > 0 and self.key_file is None:
            raise DexploreError("--rogue needs --key FILE: rogue nodes test an authenticated team "
                                "(create a key with dexplore keygen FILE)")
        self.episode.validate()
        if not 0.0 <= self.loss < 1.0:
            raise DexploreError(f"--loss must be in [0, 1), got {self.loss}")
        if not self.delay_s >= 0.0:
            raise DexploreError(f"--delay must be >= 0 seconds, got {self.delay_s}")
        if not self.pace >= 0.0:
            raise DexploreError(f"--pace must be >= 0 (sim seconds per wall second), got {self.pace}")
        if not (0.0 <= self.clock_skew_s <= 1e6):
            raise DexploreError(f"--clock-skew must be in [0, 1e6] seconds, got {self.clock_skew_s}")
        for robot, t in self.kills:
            if not 0 <= robot < self.episode.robots:
                raise DexploreError(f"--kill {robot}@{t}: robot must be in [0, {self.episode.robots})")
        for robot, t, step, restart_key in self.restarts:
            if restart_key is not None:
                from ..auth import load_keys

                load_keys(restart_key)
            if not 0 <= robot < self.episode.robots:
                raise DexploreError(f"--restart {robot}@{t}: robot must be in [0, {self.episode.robots})")
            if robot in {k for k, _ in self.kills}:
                raise DexploreError(f"--restart {robot}@{t}: robot {robot} is also killed (--kill); choose one")
            if not math.isfinite(step) or abs(step) > 1e6:
                raise DexploreError(f"--restart {robot}@{t}:{step}: the clock step must be within +-1e6 s")
        if self.restarts and self.key_file is None:
            raise DexploreError("--restart needs --key FILE: a restarted robot rejoins by its boot epoch, which only "
                                "authenticated daemons keep (create a key with dexplore keygen FILE)")
        if not isinstance(self.episode.relay_policy, (str, type(None))):
            raise DexploreError("a Python relay policy cannot run inside dexplored; give a built-in policy name")
        for flag, url in (("--lcm-url", self.lcm_url), ("--robot-lcm-url", self.robot_lcm_url)):
            if not url.startswith(("udpm://", "udp://", "tcpq://")):
                raise DexploreError(f"{flag} {url}: the processes need a network provider (udpm://...)")
        if self.lcm_url == self.robot_lcm_url:
            raise DexploreError(f"--lcm-url and --robot-lcm-url are both {self.lcm_url}: the robots' own I/O must "
                                "not travel on the radio; give it another group or port")


def parse_restart(text: str) -> Tuple[int, float, float, Optional[str]]:
    """"ROBOT@SECONDS[:CLOCK_STEP[:KEY_FILE]]" -> (robot, seconds, clock step seconds, key file or None)."""
    try:
        robot, rest = text.split("@", 1)
        t, _, rest = rest.partition(":")
        step, _, key = rest.partition(":")
        return int(robot), float(t), float(step) if step else 0.0, key or None
    except ValueError:
        raise DexploreError(f"--restart {text}: expected ROBOT@SECONDS[:CLOCK_STEP[:KEY_FILE]], e.g. 1@30:-60 or "
                            "0@20:0:staged.key") from None


def parse_kill(text: str) -> Tuple[int, float]:
    """"ROBOT@SECONDS" -> (robot, seconds)."""
    try:
        robot, t = text.split("@")
        return int(robot), float(t)
    except ValueError:
        raise DexploreError(f"--kill {text}: expected ROBOT@SECONDS, e.g. 2@40") from None


def daemon_config_text(cfg: SwarmConfig, robot_id: int, truth, episode_params, method_params,
                       lockstep: bool = False) -> str:
    """One robot's dexplored config file: the episode's robot-side groups (effective values, world
    defaults applied) through the C++ parameter table, then the daemon's own keys."""
    ep = cfg.episode
    run = _core.RunParams()
    run.episode, run.method = episode_params, method_params
    daemon = _core.DaemonConfig()
    daemon.from_text(run.to_text(), "episode config")  # the world's groups ([episode], [radio]) are not the robot's
    g = _core.belief_geometry(episode_params, truth.geometry)  # the daemons map at the planning resolution
    own: Dict[str, Any] = {
        "robot_id": robot_id, "num_robots": ep.robots, "method": ep.method, "seed": ep.seed,
        "map.width": g.width, "map.height": g.height, "map.resolution": g.resolution,
        "map.origin_x": float(g.origin[0]), "map.origin_y": float(g.origin[1]),
        "lcm_url": cfg.lcm_url, "robot_lcm_url": cfg.robot_lcm_url, "radio": "world", "input": "scan",
        "status_period_s": 0.0, "clock": "sim",  # the world's clock, from 0
        "verbose": cfg.verbose, "lockstep": lockstep,
    }
    if isinstance(ep.relay_policy, str):
        own["gossip.relay_policy"] = ep.relay_policy
    try:
        for key, value in own.items():
            daemon.set(key, value)
    except ValueError as err:
        raise DexploreError(f"robot {robot_id}'s dexplored config: {err}") from None
    return daemon.to_text()


def merge_lcm_logs(parts: List[Path], out: Path) -> None:
    """One LCM log of the run from the loggers' files (radio, robot I/O), events by receive time;
    the parts are removed. A part that is missing or cut short (a killed logger) adds what it holds."""
    import heapq

    import lcm

    def events(path: Path):
        if not path.exists():
            return
        log = lcm.EventLog(str(path), "r")
        try:
            while True:
                try:
                    e = log.read_next_event()
                except (IOError, ValueError):  # a truncated last event
                    return
                if e is None:
                    return
                yield e.timestamp, e.channel, e.data
        finally:
            log.close()

    writer = lcm.EventLog(str(out), "w", overwrite=True)
    try:
        for timestamp, channel, data in heapq.merge(*(events(p) for p in parts), key=lambda e: e[0]):
            writer.write_event(timestamp, channel, data)
    finally:
        writer.close()
    for p in parts:
        p.unlink(missing_ok=True)


def open_lcm(url: str):
    """An lcm.LCM on url, or a DexploreError that says how to get a multicast route."""
    import lcm

    try:
        return lcm.LCM(url)
    except RuntimeError as err:
        raise DexploreError(
            f"cannot open LCM at {url} ({err}); multicast needs a route: run with --private-net "
            "(a private network namespace) or add one (ip route add 224.0.0.0/4 dev lo)") from None


class DaemonLauncher:
    """Starts one dexplored per robot with its config file and log under out_dir/daemons."""

    def __init__(self, cfg: "SwarmConfig"):
        self.cfg = cfg
        self.daemon = find_dexplored(cfg.daemon)
        self.env = daemon_env()
        keys = subprocess.run([str(self.daemon), "--list-keys"], capture_output=True, text=True, env=self.env,
                              check=False)  # a daemon that cannot start fails here, with its reason
        if keys.returncode != 0:
            raise DexploreError(f"{self.daemon} --list-keys failed: {keys.stderr.strip()}")
        self.out = Path(cfg.out_dir)
        (self.out / "daemons").mkdir(parents=True, exist_ok=True)
        self.faketime = ""
        if cfg.clock_skew_s > 0:
            self.faketime = find_libfaketime()
        self.clock_offsets_s: Dict[Tuple[int, int], float] = {}  # (robot, start): its clock minus the world's

    def start(self, procs: "_Processes", robot: int, config_text: str, clock_offset_s: Optional[float] = None,
              start: int = 0, key_file: Optional[str] = None) -> None:
        """Starts robot's daemon (its `start`-th start: a restart replaces the process and keeps the
        decisions so far), on its own clock when clock_offset_s (default: the swarm's skew) is not 0."""
        conf = self.out / "daemons" / f"robot{robot}.toml"
        write_atomic(conf, config_text)
        argv = [str(self.daemon), "--config", str(conf), "--set", f"decisions_csv={self.decisions_csv(robot, start)}",
                "--set", f"state_dir={self.out / 'daemons'}"]  # the boot epoch, kept across restarts

        if key_file is not None:  # a restart with another team key file (a rotation step)
            argv += ["--set", f"gossip.key_file={Path(key_file).resolve()}"]
        for item in self.cfg.daemon_sets:
            argv += ["--set", item]
        env = self.env
        offset = self.cfg.clock_offset_s(robot) if clock_offset_s is None else clock_offset_s
        self.clock_offsets_s[(robot, start)] = offset
        if offset != 0.0:
            # This robot's whole process runs on its own clock. The library, not the faketime
            # wrapper, which would fork: the daemon would not end with the launcher (start_child).
            env = dict(env, LD_PRELOAD=self.faketime or find_libfaketime(), FAKETIME=f"{offset:+.6f}s")
        log = procs.open(self.out / "daemons" / (f"robot{robot}.log" if start == 0 else f"robot{robot}.{start}.log"))
        child = start_child(argv, env=env, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=log)
        if start == 0:
            procs.daemons.append(child)
        else:
            procs.daemons[robot] = child


    def decisions_csv(self, robot: int, start: int = 0) -> Path:
        """Where robot's daemon (its `start`-th start) appends its decisions."""
        return self.out / "daemons" / (f"robot{robot}.decisions.csv" if start == 0 else
                                       f"robot{robot}.{start}.decisions.csv")

    def decisions(self, robots: int) -> List[Dict[str, Any]]:
        """Every robot's decisions, robot by robot as `dexplore run` lists them, their times on the
        world's clock (a daemon stamps them on its own); a daemon that wrote none, or a file that
        cannot be read, is said on stderr and skipped."""
        out: List[Dict[str, Any]] = []
        for robot in range(robots):
            for start in itertools.count():  # a restarted daemon's decisions after its earlier ones
                path = self.decisions_csv(robot, start)
                if not path.exists():
                    break
                try:
                    rows = load_decisions_csv(path)
                except DexploreError as err:
                    print(f"dexplore swarm: robot {robot}'s decisions left out: {err}", file=sys.stderr)
                    continue
                offset = self.clock_offsets_s.get((robot, start), 0.0)
                for row in rows:
                    row["time_s"] -= offset
                out += rows
        return out


def find_libfaketime() -> str:
    """The path of libfaketime (Debian's faketime package), or a DexploreError that says how to get it."""
    import glob

    for pattern in ("/usr/lib/*/faketime/libfaketime.so.1", "/usr/lib/faketime/libfaketime.so.1",
                    "/usr/local/lib/faketime/libfaketime.so.1"):
        found = sorted(glob.glob(pattern))
        if found:
            return found[0]
    raise DexploreError("--clock-skew runs each daemon under libfaketime: install it (apt-get install faketime)")


def _die_with_parent() -> None:
    """In a child before exec (Linux): SIGTERM it when the launcher dies, even by SIGKILL,
    so no daemon outlives the command that started it."""
    import ctypes

    PR_SET_PDEATHSIG = 1
    ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, int(signal.SIGTERM), 0, 0, 0)


def start_child(argv: List[str], **kwargs) -> subprocess.Popen:
    """subprocess.Popen for a swarm's daemons, rogues and logger: they end with the launcher."""
    if sys.platform.startswith("linux"):
        kwargs["preexec_fn"] = _die_with_parent
    return subprocess.Popen(argv, **kwargs)


class _Processes:
    """The daemons, the rogues and the logger, stopped in reverse order whatever happens
    (and, should the launcher be killed outright, ended by the kernel: start_child)."""

    def __init__(self):
        self.daemons: List[subprocess.Popen] = []
        self.rogues: List[Tuple[subprocess.Popen, Path]] = []
        self.loggers: List[subprocess.Popen] = []  # lcm-logger, one per bus
        self._files = []

    def start_rogues(self, cfg: "SwarmConfig", out: Path, timeout_s: float = 30.0) -> None:
        """cfg.rogues rogue nodes (dexplore.swarm.rogue), each with an old, rotated-out key of its own;
        returns once every one listens (DexploreError if one exits or takes over timeout_s)."""
        if cfg.rogues == 0:
            return
        from ..auth import KEY_BYTES, TeamKey, load_keys

        ring = load_keys(cfg.key_file)
        ids = {k.id for k in ring}
        old_id = min(ids) - 1 if min(ids) > 1 else max(ids) + 1000  # never 0: the simulation key's
        kinds = "PLAN,MAP" if _core.method_traits(cfg.episode.method).shares_plans else "MAP"
        starting: List[Tuple[int, subprocess.Popen, Path, Path]] = []  # (k, process, ready file, log)
        for k in range(cfg.rogues):
            old_key = out / "daemons" / f"rogue{k}.oldkey"
            fd = os.open(old_key, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
            with os.fdopen(fd, "w") as f:
                f.write(f"key {old_id} {os.urandom(KEY_BYTES).hex()}\n")
            report = out / "daemons" / f"rogue{k}.json"
            report.unlink(missing_ok=True)
            ready = out / "daemons" / f"rogue{k}.ready"
            ready.unlink(missing_ok=True)
            # On the radio only: robot I/O stays on each robot's host, where no rogue of the network is.
            argv = [sys.executable, "-m", "dexplore.swarm.rogue", "--lcm-url", cfg.lcm_url,
                    "--robots", str(cfg.episode.robots), "--kinds", kinds, "--old-key", str(old_key),
                    "--current-key-id", str(ring[0].id), "--seed", str(cfg.episode.seed * 100 + k),
                    "--report", str(report), "--ready", str(ready)]
            log = out / "daemons" / f"rogue{k}.log"
            p = start_child(argv, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=self.open(log))
            self.rogues.append((p, report))
            starting.append((k, p, ready, log))
        # The episode starts once every rogue listens: a free-running episode can be over in the
        # seconds a loaded machine takes to start a Python process, and a late rogue attacks nothing.
        deadline = time.monotonic() + timeout_s
        for k, p, ready, log in starting:
            while not ready.exists():
                if p.poll() is not None:
                    raise DexploreError(f"rogue node {k} exited with {p.returncode} before it listened; see {log}")
                if time.monotonic() > deadline:
                    raise DexploreError(f"rogue node {k} did not start listening within {timeout_s:g} s; see {log}")
                time.sleep(0.02)

    def stop_rogues(self) -> Dict[str, int]:
        """Stop the rogues; what they sent, summed by kind."""
        sent: Dict[str, int] = {}
        for p, _ in self.rogues:
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        for p, report in self.rogues:
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
            if not report.exists():
                raise DexploreError(f"rogue node exited with {p.returncode} and no report ({report})")
            for kind, n in json.loads(report.read_text())["sent"].items():
                sent[kind] = sent.get(kind, 0) + int(n)
        return sent

    def open(self, path: Path):
        f = open(path, "w")
        self._files.append(f)
        return f

    def stop_daemons(self, timeout_s: float = 10.0) -> List[Optional[int]]:
        for p in self.daemons:
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        codes = []
        deadline = time.monotonic() + timeout_s
        for p in self.daemons:
            try:
                codes.append(p.wait(timeout=max(0.1, deadline - time.monotonic())))
            except subprocess.TimeoutExpired:
                p.kill()
                codes.append(p.wait())
        return codes

    def stop_logger(self) -> List[int]:
        for logger in self.loggers:
            if logger.poll() is None:
                logger.send_signal(signal.SIGTERM)  # lcm-logger ignores SIGINT from scripts
        codes = []
        for logger in self.loggers:
            try:
                codes.append(logger.wait(timeout=10))
            except subprocess.TimeoutExpired:
                logger.kill()
                codes.append(logger.wait())
        return codes

    def close(self) -> None:
        for p, _ in self.rogues:
            if p.poll() is None:
                p.kill()
                p.wait()
        for p in self.daemons:
            if p.poll() is None:
                p.kill()
                p.wait()
        for logger in self.loggers:
            if logger.poll() is None:
                logger.kill()
                logger.wait()
        for f in self._files:
            f.close()


@dataclasses.dataclass
class SwarmResult:
    episode: EpisodeResult
    log_path: Optional[Path]
    exit_codes: List[Optional[int]]
    statuses: List[Any]

    @property
    def metrics(self) -> Dict[str, Any]:
        return self.episode.metrics


def run_swarm(cfg: SwarmConfig, progress: Optional[Callable[[float, float], None]] = None,
              on_step: Optional[Callable[[SwarmWorld], None]] = None) -> SwarmResult:
    """Run one swarm episode (see the module docstring) and write its files into cfg.out_dir.

    ``on_step(world)`` runs before every step, once every live daemon acknowledged the
    previous tick (e.g. to inject messages with world.lc)."""
    cfg.validate()
    wall0 = time.perf_counter()
    cfg.apply_radio_faults()
    probe, world_info = build_episode(cfg.episode)  # validates the config; the starts and geometry of the run
    params = probe.params
    geometry = probe.belief_geometry
    del probe
    _, method_params = cfg.episode.lower(world_info.kind, world_info.defaults)
    truth = world_info.truth
    n = cfg.episode.robots

    daemons = DaemonLauncher(cfg)
    out = daemons.out
    buses = Buses(open_lcm(cfg.lcm_url), open_lcm(cfg.robot_lcm_url))
    procs = _Processes()
    log_path = out / "swarm.lcmlog" if cfg.log else None
    log_parts = [out / "daemons" / f"{side}.lcmlog" for side in ("radio", "robot")]
    try:
        if log_path is not None:
            for path in (log_path, *log_parts):
                path.unlink(missing_ok=True)
            # One logger per bus; merged into swarm.lcmlog (by receive time) once they stopped.
            for url, part in zip((cfg.lcm_url, cfg.robot_lcm_url), log_parts):
                procs.loggers.append(start_child(
                    [str(lcm_tool("lcm-logger")), "-q", "-f", f"--lcm-url={url}", str(part)],
                    stdout=procs.open(out / "daemons" / f"lcm-logger.{part.stem}.log"), stderr=subprocess.STDOUT))
        # The world subscribes before any daemon starts, so no announcement is missed.
        from ..auth import load_keys

        keys = None
        if cfg.key_file is not None:  # every key the team will hold (restarts may bring rotated ones)
            ring = {k.id: k for k in load_keys(cfg.key_file)}
            for *_, restart_key in cfg.restarts:
                if restart_key:
                    ring.update((k.id, k) for k in load_keys(restart_key))
            keys = list(ring.values())
        hub = FreeRunningHub(buses, n, geometry, keys=keys)
        hub.truth, hub.range_m = truth, params.radio.range_m
        configs = [daemon_config_text(cfg, i, truth, params, method_params) for i in range(n)]
        for i in range(n):
            daemons.start(procs, i, configs[i])
        episode = None

        def poll() -> None:
            for i, p in enumerate(procs.daemons):
                if hub.robots[i].alive and p.poll() is not None:
                    hub.robots[i].alive = False
                    t = episode.time_s if episode is not None else 0.0
                    print(f"dexplore swarm: daemon {i} exited with {p.returncode} at t = {t:.1f} s "
                          f"(see {out / 'daemons' / f'robot{i}.log'})", file=sys.stderr)

        def give_up(i: int) -> None:
            procs.daemons[i].kill()
            hub.robots[i].alive = False

        # Every daemon announces itself once it has subscribed; the logger gets a moment to subscribe too.
        up = hub.wait_for(lambda: all(r.status is not None or not r.alive for r in hub.robots), 30.0, poll)
        if not up or not any(r.alive for r in hub.robots):
            raise DexploreError(f"the daemons did not start; see {out / 'daemons'}/robot*.log")
        if procs.loggers:
            time.sleep(0.3)
            if any(p.poll() is not None for p in procs.loggers):
                raise DexploreError(f"lcm-logger exited early; see {out / 'daemons'}/lcm-logger.*.log")
        procs.start_rogues(cfg, out)
        ports = [FreeRunningPort(hub, i, cfg.ack_timeout_s, poll, give_up, clock_offset_s=cfg.clock_offset_s(i))
                 for i in range(n)]
        episode, world_info = build_episode(cfg.episode, world_info, ports=ports)
        hub.episode = episode
        world = SwarmWorld(episode, hub)
        kills = sorted(cfg.kills, key=lambda k: k[1])
        restarts = sorted(cfg.restarts, key=lambda r: r[1])
        starts = [0] * n

        def restart(robot: int, clock_step_s: float, key_file: Optional[str]) -> None:
            """The robot's daemon dies (SIGKILL) and starts again, its clock stepped; the world waits for it."""
            procs.daemons[robot].kill()
            procs.daemons[robot].wait()
            r, port = hub.robots[robot], ports[robot]
            r.min_boot_epoch = int(r.status.boot_epoch) + 1 if r.status is not None else 1
            r.status, r.goal, r.tx = None, None, []
            port.clock_offset_us += int(round(clock_step_s * 1e6))
            port.ticks = 0
            starts[robot] += 1
            daemons.start(procs, robot, configs[robot], clock_offset_s=port.clock_offset_us * 1e-6,
                          start=starts[robot], key_file=key_file)
            if not hub.wait_for(lambda: r.status is not None, 30.0, poll):
                raise DexploreError(f"robot {robot}'s daemon did not come back after its restart; see "
                                    f"{out / 'daemons'}/robot{robot}.{starts[robot]}.log")
        next_progress = 0.0
        sim_wall0 = time.monotonic()
        core_s = 0.0
        while not episode.done:
            while kills and episode.time_s + 1e-9 >= kills[0][1]:
                robot, _ = kills.pop(0)
                if hub.robots[robot].alive:
                    procs.daemons[robot].kill()
                    procs.daemons[robot].wait()
                    hub.robots[robot].alive = False
            while restarts and episode.time_s + 1e-9 >= restarts[0][1]:
                robot, _, clock_step_s, key_file = restarts.pop(0)
                if hub.robots[robot].alive:
                    restart(robot, clock_step_s, key_file)
            for i in range(n):
                if not hub.robots[i].alive and not episode.agent_stopped(i):
                    episode.stop_agent(i)
            if all(episode.agent_stopped(i) for i in range(n)):
                raise DexploreError(f"every daemon died; see {out / 'daemons'}/robot*.log")
            if on_step is not None:
                on_step(world)
            t0 = time.perf_counter()
            episode.step()
            core_s += time.perf_counter() - t0
            if cfg.pace > 0:
                ahead = episode.time_s / cfg.pace - (time.monotonic() - sim_wall0)
                if ahead > 0:
                    hub.drain(ahead)
            if progress is not None and episode.time_s + 1e-9 >= next_progress:
                progress(episode.time_s, episode.coverage_tracker.coverage)
                next_progress = episode.time_s + 5.0
        for i, port in enumerate(ports):  # what the radio carried in the last step reaches its robots too
            if not episode.agent_stopped(i) and hub.robots[i].alive:
                port.deliver(episode.inbox(i))
        rogue_sent = procs.stop_rogues()
        hub.drain(0.3 if procs.rogues else 0.1)  # the daemons handle what the rogues and the radio sent last
        codes = procs.stop_daemons()
        hub.drain(0.3)  # the daemons' last statuses and tiles
        procs.stop_logger()
        if log_path is not None:
            merge_lcm_logs(log_parts, log_path)
    finally:
        procs.close()
    killed = {robot for robot, _ in cfg.kills}
    statuses = [r.status for r in hub.robots]
    for i, code in enumerate(codes):
        if code not in (0, None) and i not in killed and statuses[i] is not None:
            print(f"dexplore swarm: daemon {i} exited with {code}", file=sys.stderr)
    wall_s = time.perf_counter() - wall0
    result = _collect(cfg, world_info, episode, hub, wall_s, core_s, log_path, codes)
    result.decisions = daemons.decisions(cfg.episode.robots)
    if cfg.rogues:
        result.metrics["swarm"]["rogues"] = rogue_report(cfg, rogue_sent, statuses)
    result.save(out)
    if cfg.picture:
        from ..plots import plot_episode

        plot_episode(result, out / "episode.png")
    return SwarmResult(result, log_path, codes, statuses)

def rogue_report(cfg: "SwarmConfig", sent: Dict[str, int], statuses: List[Any]) -> Dict[str, Any]:
    """What the rogues sent by kind, next to what the daemons rejected for that reason."""
    from ..msgs import status_t

    index = {"unauthenticated": status_t.REJECT_UNAUTHENTICATED, "wrong_key": status_t.REJECT_WRONG_KEY,
             "replayed": status_t.REJECT_REPLAYED, "wrong_side": status_t.REJECT_WRONG_SIDE}
    rejected = {kind: sum(int(s.rejects[i]) for s in statuses if s is not None and len(s.rejects) > i)
                for kind, i in index.items()}
    return {"processes": cfg.rogues, "sent": sent, "rejected": rejected}


def _collect(cfg: SwarmConfig, world_info, episode, hub: FreeRunningHub, wall_s: float, core_s: float,
             log_path: Optional[Path], codes: List[Optional[int]]) -> EpisodeResult:
    """The result of `dexplore run` from the Episode, with the swarm's own meanings where
    they differ: the daemons' final statuses, and no seed overlap (robots map inside the daemons)."""
    ep = cfg.episode
    result = collect(ep, world_info, episode, wall_s, core_s)
    metrics = result.metrics
    statuses = [r.status for r in hub.robots]
    accepted = sum(int(s.plans_accepted) for s in statuses if s is not None)
    accepted_relayed = sum(int(s.plans_accepted_relayed) for s in statuses if s is not None)
    from ..msgs import status_t

    metrics.update({
        # The seed's overlap and relay share need what each robot mapped itself and which plans
        # its planner used: both stay inside the daemons (the Episode sees broadcast tiles).
        "overlap_mapped": None, "overlap_mapped_t95": None, "relay_fraction_used": None,
        "decisions": sum(int(s.decisions) for s in statuses if s is not None),
        "plans_accepted": accepted, "plans_relayed": accepted_relayed,
        "plans_rejected": sum(int(sum(s.rejects)) for s in statuses if s is not None),
        "relay_fraction": accepted_relayed / accepted if accepted else 0.0,
    })
    for kind, index in (("unauthenticated", status_t.REJECT_UNAUTHENTICATED), ("wrong_key", status_t.REJECT_WRONG_KEY),
                        ("replayed", status_t.REJECT_REPLAYED)):
        metrics[f"auth_{kind}"] = sum(int(s.rejects[index]) for s in statuses if s is not None and len(s.rejects) > index)
    radio = hub.radio
    radio.add_counters(episode.radio_counters())
    walls = [s.plan_wall_us_mean for s in statuses if s is not None and s.decisions > 0]
    metrics["swarm"] = {
        "lcm_url": cfg.lcm_url, "robot_lcm_url": cfg.robot_lcm_url, "loss": episode.params.radio.loss, "delay_s": episode.params.radio.delay_s,
        "kills": [[r, t] for r, t in cfg.kills],
        "log": str(log_path) if log_path else None,
        "exit_codes": codes,
        "radio": dataclasses.asdict(radio),
        "plans_relayed_out_of_range": radio.relayed_out_of_range,
        "max_hop_count": radio.max_hop_count,
        "repeated_ticks": hub.repeats,
        "plan_wall_us_mean": float(np.mean(walls)) if walls else None,
        "plan_wall_us_max": max((int(s.plan_wall_us_max) for s in statuses if s is not None), default=None),
        "rss_kb_max": max((int(s.rss_kb) for s in statuses if s is not None), default=None),
        "robots": [_status_summary(s) for s in statuses],
    }
    return result

def _status_summary(s) -> Optional[Dict[str, Any]]:
    if s is None:
        return None
    return {
        "utime": int(s.utime), "state": int(s.state), "ticks": int(s.ticks), "decisions": int(s.decisions),
        "iterations": int(s.iterations), "planner_iterations": int(s.planner_iterations),
        "plan_wall_us_mean": int(s.plan_wall_us_mean),
        "plan_wall_us_max": int(s.plan_wall_us_max), "rss_kb": int(s.rss_kb),
        "known_fraction": float(s.known_fraction), "plans_sent": int(s.plans_sent),
        "plans_relayed": int(s.plans_relayed), "plans_received": int(s.plans_received),
        "plans_accepted": int(s.plans_accepted), "plans_accepted_relayed": int(s.plans_accepted_relayed),
        "patches_sent": int(s.patches_sent), "patches_merged": int(s.patches_merged),
        "cells_from_peers": int(s.cells_from_peers), "rejects": [int(v) for v in s.rejects],
        "plan_age_s": [float(v) for v in s.plan_age_s], "plan_hops": [int(v) for v in s.plan_hops],
    }
