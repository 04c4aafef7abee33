"""``dexplore swarm``: N dexplored processes, an lcm-logger, and the world
process (this one) on real LCM. Writes the same files as ``dexplore run``
(metrics.json, timeseries.csv, episode.png) plus the LCM log of the run."""
from __future__ import annotations

import dataclasses
import json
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
from ..episode import EpisodeResult, build_episode, planner_diagnostics
from ..errors import DexploreError
from ..io import write_atomic
from .binaries import daemon_env, find_dexplored, lcm_tool
from .world import RadioWorld

#: Loopback multicast with ttl=0: nothing leaves the host (or the private namespace).
DEFAULT_LCM_URL = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304"



@dataclasses.dataclass
class SwarmConfig:
    """One swarm run: an episode config plus the radio, faults and processes."""

    episode: EpisodeConfig
    out_dir: Path
    lcm_url: str = DEFAULT_LCM_URL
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

    def validate(self) -> None:
        if self.key_file is not None:
            from ..auth import load_keys

            load_keys(self.key_file)  # the daemons' checks, before any process starts
            self.episode.set("gossip.authenticate", True)
            self.episode.set("gossip.key_file", str(Path(self.key_file).resolve()))
        if self.key_file is not None:
            window = float(self.episode.params.get("gossip", {}).get("auth_window_s", 2.0))
            if self.delay_s >= window:
                raise DexploreError(f"--delay {self.delay_s:g} s is not below the authentication window "
                                    f"({window:g} s): every message would arrive too old and be rejected; "
                                    f"raise it with --set gossip.auth_window_s=SECONDS or shorten --delay")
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
        for robot, t in self.kills:
            if not 0 <= robot < self.episode.robots:
                raise DexploreError(f"--kill {robot}@{t}: robot must be in [0, {self.episode.robots})")
        if not isinstance(self.episode.relay_policy, (str, type(None))):
            raise DexploreError("a Python relay policy cannot run inside dexplored; give a built-in policy name")
        if not self.lcm_url.startswith(("udpm://", "udp://", "tcpq://")):
            raise DexploreError(f"--lcm-url {self.lcm_url}: the processes need a network provider (udpm://...)")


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
        "lcm_url": cfg.lcm_url, "radio": "world", "input": "scan", "status_period_s": 0.0,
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

    def start(self, procs: "_Processes", robot: int, config_text: str) -> None:
        conf = self.out / "daemons" / f"robot{robot}.toml"
        write_atomic(conf, config_text)
        argv = [str(self.daemon), "--config", str(conf)]
        for item in self.cfg.daemon_sets:
            argv += ["--set", item]
        procs.daemons.append(start_child(argv, env=self.env, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                         stderr=procs.open(self.out / "daemons" / f"robot{robot}.log")))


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
        self.logger: Optional[subprocess.Popen] = None
        self._files = []

    def start_rogues(self, cfg: "SwarmConfig", out: Path) -> None:
        """cfg.rogues rogue nodes (dexplore.swarm.rogue), each with an old, rotated-out key of its own."""
        if cfg.rogues == 0:
            return
        from ..auth import KEY_BYTES, TeamKey, load_keys

        ring = load_keys(cfg.key_file)
        ids = {k.id for k in ring}
        old_id = min(ids) - 1 if min(ids) > 0 else max(ids) + 1000
        kinds = "PLAN,MAP" if _core.method_traits(cfg.episode.method).shares_plans else "MAP"
        for k in range(cfg.rogues):
            old_key = out / "daemons" / f"rogue{k}.oldkey"
            fd = os.open(old_key, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o600)
            with os.fdopen(fd, "w") as f:
                f.write(f"key {old_id} {os.urandom(KEY_BYTES).hex()}\n")
            report = out / "daemons" / f"rogue{k}.json"
            report.unlink(missing_ok=True)
            argv = [sys.executable, "-m", "dexplore.swarm.rogue", "--lcm-url", cfg.lcm_url,
                    "--robots", str(cfg.episode.robots), "--kinds", kinds, "--old-key", str(old_key),
                    "--current-key-id", str(ring[0].id), "--seed", str(cfg.episode.seed * 100 + k),
                    "--report", str(report)]
            self.rogues.append((start_child(argv, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                            stderr=self.open(out / "daemons" / f"rogue{k}.log")), report))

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

    def stop_logger(self) -> Optional[int]:
        if self.logger is None:
            return None
        if self.logger.poll() is None:
            self.logger.send_signal(signal.SIGTERM)  # lcm-logger ignores SIGINT from scripts
        try:
            return self.logger.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.logger.kill()
            return self.logger.wait()

    def close(self) -> None:
        for p, _ in self.rogues:
            if p.poll() is None:
                p.kill()
                p.wait()
        for p in self.daemons:
            if p.poll() is None:
                p.kill()
                p.wait()
        if self.logger is not None and self.logger.poll() is None:
            self.logger.kill()
            self.logger.wait()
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
              on_step: Optional[Callable[[RadioWorld], None]] = None) -> SwarmResult:
    """Run one swarm episode (see the module docstring) and write its files into cfg.out_dir.

    ``on_step(world)`` runs once per step after every daemon acknowledged the
    step's sensor tick, before motion (e.g. to inject messages with world.lc)."""
    cfg.validate()
    wall0 = time.perf_counter()
    episode, world_info = build_episode(cfg.episode)
    params = episode.params
    _, method_params = cfg.episode.lower(world_info.kind, world_info.defaults)
    truth = world_info.truth
    n = cfg.episode.robots
    starts = np.asarray([episode.start(i) for i in range(n)], dtype=float)
    explorable = episode.explorable()

    daemons = DaemonLauncher(cfg)
    out = daemons.out
    lc = open_lcm(cfg.lcm_url)
    procs = _Processes()
    log_path = out / "swarm.lcmlog" if cfg.log else None
    try:
        if log_path is not None:
            if log_path.exists():
                log_path.unlink()
            procs.logger = start_child(
                [str(lcm_tool("lcm-logger")), "-q", "-f", f"--lcm-url={cfg.lcm_url}", str(log_path)],
                stdout=procs.open(out / "daemons" / "lcm-logger.log"), stderr=subprocess.STDOUT)
        # The world subscribes before any daemon starts, so no announcement is missed.
        world = RadioWorld(lc, truth, starts, params, explorable, loss=cfg.loss, delay_s=cfg.delay_s,
                           method=cfg.episode.method,
                           seed=cfg.episode.seed)
        for i in range(n):
            daemons.start(procs, i, daemon_config_text(cfg, i, truth, params, method_params))
        def poll() -> None:
            for i, p in enumerate(procs.daemons):
                if world.robots[i].alive and p.poll() is not None:
                    world.robots[i].alive = False
                    print(f"dexplore swarm: daemon {i} exited with {p.returncode} at t = {world.time_s:.1f} s "
                          f"(see {out / 'daemons' / f'robot{i}.log'})", file=sys.stderr)

        # Every daemon announces itself once it has subscribed; the logger gets a moment to subscribe too.
        up = world.wait_for(lambda: all(r.status is not None or not r.alive for r in world.robots), 30.0, poll)
        if not up or not any(r.alive for r in world.robots):
            raise DexploreError(f"the daemons did not start; see {out / 'daemons'}/robot*.log")
        if procs.logger is not None:
            time.sleep(0.3)
            if procs.logger.poll() is not None:
                raise DexploreError(f"lcm-logger exited early; see {out / 'daemons' / 'lcm-logger.log'}")
        procs.start_rogues(cfg, out)
        kills = sorted(cfg.kills, key=lambda k: k[1])
        next_progress = 0.0
        sim_wall0 = time.monotonic()
        while not world.done:
            while kills and world.time_s + 1e-9 >= kills[0][1]:
                robot, _ = kills.pop(0)
                if world.robots[robot].alive:
                    procs.daemons[robot].kill()
                    procs.daemons[robot].wait()
                    world.robots[robot].alive = False
            world.update_neighbors()
            world.deliver_due()
            world.publish_sensors()
            # A scan lost on the way (UDP) would stall the clock: repeat it every second until acknowledged.
            acked = False
            deadline = time.monotonic() + cfg.ack_timeout_s
            while not acked and time.monotonic() < deadline:
                acked = world.wait_for(lambda: not world.pending_acks(), min(1.0, deadline - time.monotonic()), poll)
                if not acked:
                    world.publish_sensors(only=world.pending_acks())
            if not acked:
                for i in world.pending_acks():
                    print(f"dexplore swarm: daemon {i} did not acknowledge t = {world.time_s:.1f} s within "
                          f"{cfg.ack_timeout_s:g} s; stopping it", file=sys.stderr)
                    procs.daemons[i].kill()
                    world.robots[i].alive = False
            if not any(r.alive for r in world.robots):
                raise DexploreError(f"every daemon died; see {out / 'daemons'}/robot*.log")
            if on_step is not None:
                on_step(world)
            world.advance()
            if cfg.pace > 0:
                ahead = world.time_s / cfg.pace - (time.monotonic() - sim_wall0)
                if ahead > 0:
                    world.drain(ahead)
            if progress is not None and world.time_s + 1e-9 >= next_progress:
                progress(world.time_s, world.coverage)
                next_progress = world.time_s + 5.0
        rogue_sent = procs.stop_rogues()
        world.drain(0.3 if procs.rogues else 0.1)  # the daemons handle what the rogues sent last
        codes = procs.stop_daemons()
        world.drain(0.3)  # the daemons' last statuses and tiles
        procs.stop_logger()
    finally:
        procs.close()
    killed = {robot for robot, _ in cfg.kills}
    for i, code in enumerate(codes):
        if code not in (0, None) and i not in killed and world.robots[i].status is not None:
            print(f"dexplore swarm: daemon {i} exited with {code}", file=sys.stderr)
    wall_s = time.perf_counter() - wall0
    result = _collect(cfg, world_info, world, wall_s, log_path, codes)
    if cfg.rogues:
        result.metrics["swarm"]["rogues"] = rogue_report(cfg, rogue_sent, [r.status for r in world.robots])
    result.save(out)
    if cfg.picture:
        from ..plots import plot_episode

        plot_episode(result, out / "episode.png")
    return SwarmResult(result, log_path, codes, [r.status for r in world.robots])


def rogue_report(cfg: "SwarmConfig", sent: Dict[str, int], statuses: List[Any]) -> Dict[str, Any]:
    """What the rogues sent by kind, next to what the daemons rejected for that reason."""
    from ..msgs import status_t

    index = {"unauthenticated": status_t.REJECT_UNAUTHENTICATED, "wrong_key": status_t.REJECT_WRONG_KEY,
             "replayed": status_t.REJECT_REPLAYED}
    rejected = {kind: sum(int(s.rejects[i]) for s in statuses if s is not None and len(s.rejects) > i)
                for kind, i in index.items()}
    return {"processes": cfg.rogues, "sent": sent, "rejected": rejected}


def _collect(cfg: SwarmConfig, world_info, world: RadioWorld, wall_s: float, log_path: Optional[Path],
             codes: List[Optional[int]]) -> EpisodeResult:
    ep = cfg.episode
    statuses = [r.status for r in world.robots]
    knowledge = world.knowledge_at_t95 or world.knowledge()
    accepted = sum(int(s.plans_accepted) for s in statuses if s is not None)
    accepted_relayed = sum(int(s.plans_accepted_relayed) for s in statuses if s is not None)
    decisions = sum(int(s.decisions) for s in statuses if s is not None)
    iterations = sum(int(s.planner_iterations if s.planner_iterations >= 0 else s.iterations)
                     for s in statuses if s is not None)
    rejected = sum(int(sum(s.rejects)) for s in statuses if s is not None)
    radio = world.radio
    sim_s = world.time_s
    metrics: Dict[str, Any] = {
        "method": ep.method, "env": ep.env, "robots": ep.robots, "seed": ep.seed,
        "duration_s": float(ep.duration_s),
        "t90_s": world.t90_s, "t95_s": world.t95_s,
        "coverage_final": world.coverage, "overlap": world.overlap(), "overlap_t95": world.overlap_t95,
        "tail_s": sim_s - world.t95_s if world.t95_s is not None else None,
        "knowledge_mean": float(np.mean(knowledge)), "knowledge_worst": float(np.min(knowledge)),
        "knowledge_gap": float(np.max(knowledge) - np.min(knowledge)),
        "payload_kBps": radio.copy_bytes["PLAN"] / 1000.0 / sim_s if sim_s > 0 else 0.0,
        "payload_kBps_per_robot": radio.copy_bytes["PLAN"] / 1000.0 / sim_s / len(world.robots) if sim_s > 0 else 0.0,
        "relay_fraction": accepted_relayed / accepted if accepted else 0.0,
        # The seed's overlap and relay share need what each robot mapped itself and which plans
        # its planner used: both stay inside the daemons, so a free-running swarm does not report them.
        "overlap_mapped": None, "overlap_mapped_t95": None, "relay_fraction_used": None,
        "sim_s": sim_s, "wall_s": wall_s,
        "explorable_cells": world.explorable_count,
        "distance_mean_m": float(np.mean([r.distance_m for r in world.robots])),
        "decisions": decisions,
        "plan_messages": radio.copies["PLAN"], "plan_bytes": radio.copy_bytes["PLAN"],
        "plans_accepted": accepted, "plans_relayed": accepted_relayed, "plans_rejected": rejected,
    }
    from ..msgs import status_t

    for kind, index in (("unauthenticated", status_t.REJECT_UNAUTHENTICATED), ("wrong_key", status_t.REJECT_WRONG_KEY),
                        ("replayed", status_t.REJECT_REPLAYED)):
        metrics[f"auth_{kind}"] = sum(int(s.rejects[index]) for s in statuses if s is not None and len(s.rejects) > index)
    metrics.update(planner_diagnostics({"diag_iterations": float(iterations), "decisions": float(decisions)}))
    walls = [s.plan_wall_us_mean for s in statuses if s is not None and s.decisions > 0]
    metrics["swarm"] = {
        "lcm_url": cfg.lcm_url, "loss": cfg.loss, "delay_s": cfg.delay_s,
        "kills": [[r, t] for r, t in cfg.kills],
        "log": str(log_path) if log_path else None,
        "exit_codes": codes,
        "radio": dataclasses.asdict(radio),
        "plans_relayed_out_of_range": radio.relayed_out_of_range,
        "max_hop_count": radio.max_hop_count,
        "repeated_ticks": world.repeats,
        "plan_wall_us_mean": float(np.mean(walls)) if walls else None,
        "plan_wall_us_max": max((int(s.plan_wall_us_max) for s in statuses if s is not None), default=None),
        "rss_kb_max": max((int(s.rss_kb) for s in statuses if s is not None), default=None),
        "robots": [_status_summary(s) for s in statuses],
    }
    metrics["world_source"] = world_info.source
    metrics["config"] = ep.to_dict()
    metrics["version"] = _core.__version__
    n = len(world.robots)
    return EpisodeResult(
        config=ep, world=world_info, metrics=metrics,
        times=np.asarray(world.times, dtype=float),
        coverage=np.asarray(world.coverage_series, dtype=float),
        knowledge=np.asarray(world.knowledge_series, dtype=float).reshape(len(world.times), n),
        trajectories=[np.vstack([np.asarray(r.trajectory, dtype=float), r.position[None, :]]) for r in world.robots],
        starts=np.asarray([r.start for r in world.robots], dtype=float),
        plans=[np.asarray(r.last_plan, dtype=float).reshape(-1, 2) for r in world.robots],
        team_map=world.beliefs.max(axis=0),
        belief_resolution_m=world.belief_resolution,
        explorable=np.asarray(world.explorable.reshape(world.height, world.width), dtype=np.uint8),
    )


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
