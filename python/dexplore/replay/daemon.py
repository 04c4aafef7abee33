"""``dexplore replay --daemon``: a log played into a real dexplored over LCM, as a robot's stack would feed
it (pose_t + scan_t on its robot-side URL, at the log's pace or `rate` times faster), and the goals it
answers with recorded (goal_t, one row per new goal) in DIR/goals.csv.

The daemon is started as ``dexplore swarm`` starts its daemons (swarm.binaries, swarm.launcher.start_child:
it ends with this process) with one robot, ``clock = "sim"`` (the log's stamps are old: any first stamp
starts its clock) and a map grid over the replayed map's extent at ``daemon_resolution``. The robot does
not follow the goals (the log's robot drove where it drove): they are the goals the daemon *would* have
sent, against the log's own poses.
"""
from __future__ import annotations

import csv
import dataclasses
import io
import math
import subprocess
import time
from pathlib import Path
from typing import Any, Dict, List, Optional, Sequence

from .. import _core
from ..errors import DexploreError
from ..io import write_atomic
from ..logs import LaserLog
from . import GridBox

#: Default cell size of the daemon's belief and planning map, metres (the simulator's planning grid for a
#: 0.5 m robot).
DEFAULT_DAEMON_RESOLUTION_M = 0.25
#: Wall time to wait for the daemon's first status (it sends one at least every 0.5 s), seconds.
START_TIMEOUT_S = 15.0
GOALS_CSV_HEADER = ("time_s", "sequence", "instance_id", "state", "x", "y", "yaw", "path_points", "robot_x",
                    "robot_y")


@dataclasses.dataclass
class DaemonReplay:
    """What the daemon did with the log."""

    goals: List[Dict[str, Any]]
    scans_sent: int
    wall_s: float
    status: Optional[Dict[str, Any]]
    """The daemon's last status: ticks, decisions, known_cells, rejects (total)."""
    exit_code: Optional[int]
    goals_csv: Path
    decisions_csv: Path


def daemon_config_text(box: GridBox, log: LaserLog, method: str, seed: int, lcm_url: str, robot_lcm_url: str,
                       daemon_resolution: float, sets: Sequence[str] = ()) -> str:
    """The daemon's config: robot 0 of a team of one, its map over `box` at daemon_resolution, the log's
    range as its lidar's, the sim clock, then `sets` (KEY=VALUE, as dexplored --set)."""
    if not (math.isfinite(daemon_resolution) and daemon_resolution > 0):
        raise DexploreError(f"--daemon-resolution must be a positive number of metres, got {daemon_resolution}")
    width_m, height_m = box.width * box.resolution, box.height * box.resolution
    config = _core.DaemonConfig()
    own: Dict[str, Any] = {
        "robot_id": 0, "num_robots": 1, "method": method, "seed": seed,
        "map.width": max(1, math.ceil(width_m / daemon_resolution - 1e-9)),
        "map.height": max(1, math.ceil(height_m / daemon_resolution - 1e-9)),
        "map.resolution": daemon_resolution, "map.origin_x": box.origin[0], "map.origin_y": box.origin[1],
        "lidar.range_m": max(float(s.range_max) for s in log.scans),
        "lcm_url": lcm_url, "robot_lcm_url": robot_lcm_url, "radio": "direct", "input": "scan", "clock": "sim",
    }
    try:
        for key, value in own.items():
            config.set(key, value)
        for item in sets:
            key, sep, value = item.partition("=")
            if not sep:
                raise ValueError(f"--set {item}: expected KEY=VALUE")
            config.set(key.strip(), value.strip())
    except ValueError as err:
        raise DexploreError(f"the daemon's config: {err}") from None
    return config.to_text()


def replay_into_daemon(log: LaserLog, box: GridBox, out_dir: "str | Path", *, rate: float = 1.0,
                       method: str = "dmce+ppi+mh", seed: int = 1, lcm_url: Optional[str] = None,
                       robot_lcm_url: Optional[str] = None, daemon_resolution: float = DEFAULT_DAEMON_RESOLUTION_M,
                       sets: Sequence[str] = (), linger_s: float = 2.0, daemon: Optional[str] = None,
                       progress=None) -> DaemonReplay:
    """Plays every scan of `log` (with the base pose first, both at the scan's stamp) into a dexplored and
    records its goals; stops the daemon (SIGTERM) `linger_s` after the last scan."""
    from ..msgs import goal_t, pose_t, scan_t, status_t
    from ..swarm.binaries import daemon_env, find_dexplored
    from ..swarm.launcher import DEFAULT_LCM_URL, DEFAULT_ROBOT_LCM_URL, open_lcm, start_child

    if not (rate > 0 and math.isfinite(rate)):
        raise DexploreError(f"--rate must be a positive factor (1 = the log's pace), got {rate}")
    out = Path(out_dir)
    (out / "daemon").mkdir(parents=True, exist_ok=True)
    lcm_url = lcm_url or DEFAULT_LCM_URL
    robot_lcm_url = robot_lcm_url or DEFAULT_ROBOT_LCM_URL
    conf = out / "daemon" / "robot0.toml"
    write_atomic(conf, daemon_config_text(box, log, method, seed, lcm_url, robot_lcm_url, daemon_resolution, sets))
    decisions = out / "decisions.csv"
    decisions.unlink(missing_ok=True)  # the daemon appends
    binary = find_dexplored(daemon)
    names = _core.ChannelNames(_core.DEFAULT_CHANNEL_PREFIX)
    robot = open_lcm(robot_lcm_url)
    goals: List[Dict[str, Any]] = []
    seen = set()
    last_status: List[Any] = []
    first = log.scans[0].stamp_s
    robot_at = [log.scans[0].base]

    def on_goal(_channel, data):
        try:
            g = goal_t.decode(data)
        except (ValueError, IOError):
            return
        if (g.instance_id, g.sequence) in seen:
            return  # a republished copy
        seen.add((g.instance_id, g.sequence))
        here = robot_at[0]
        goals.append({"time_s": round(g.utime * 1e-6 - first, 6), "sequence": g.sequence, "instance_id": g.instance_id,
                      "state": g.state, "x": g.x, "y": g.y, "yaw": g.yaw, "path_points": g.num_path,
                      "robot_x": here.x, "robot_y": here.y})

    def on_status(_channel, data):
        try:
            last_status[:] = [status_t.decode(data)]
        except (ValueError, IOError):
            pass

    robot.subscribe(names.goal(0), on_goal)
    robot.subscribe(names.status(0), on_status)
    log_file = open(out / "daemon" / "robot0.log", "wb")
    argv = [str(binary), "--config", str(conf), "--set", f"decisions_csv={decisions}",
            "--set", f"state_dir={out / 'daemon'}"]
    proc = start_child(argv, env=daemon_env(), stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=log_file)
    sent = 0
    t_start = time.monotonic()
    exit_code: Optional[int] = None
    try:
        deadline = time.monotonic() + START_TIMEOUT_S
        while not last_status:
            if proc.poll() is not None:
                raise DexploreError(f"dexplored exited with code {proc.returncode} before it started: "
                                    f"{_tail(out / 'daemon' / 'robot0.log')}")
            if time.monotonic() > deadline:
                raise DexploreError(f"dexplored sent no status within {START_TIMEOUT_S:.0f} s on {robot_lcm_url}; "
                                    "multicast needs a route: use --private-net or ip route add 224.0.0.0/4 dev lo")
            robot.handle_timeout(100)
        t_start = time.monotonic()
        for k, s in enumerate(log.scans):
            due = t_start + (s.stamp_s - first) / rate
            while True:
                wait_ms = int((due - time.monotonic()) * 1000)
                if wait_ms <= 0:
                    break
                robot.handle_timeout(min(wait_ms, 100))
            if proc.poll() is not None:
                raise DexploreError(f"dexplored exited with code {proc.returncode} at scan {k} of the log: "
                                    f"{_tail(out / 'daemon' / 'robot0.log')}")
            utime = int(round(s.stamp_s * 1e6))
            robot_at[0] = s.base
            pose = pose_t()
            pose.utime, pose.robot_id, pose.x, pose.y, pose.yaw = utime, 0, s.base.x, s.base.y, s.base.yaw
            robot.publish(names.pose(0), pose.encode())
            scan = scan_t()
            scan.utime, scan.robot_id = utime, 0
            scan.x, scan.y, scan.yaw = s.sensor.x, s.sensor.y, s.sensor.yaw
            scan.angle_min, scan.angle_increment = s.angle_min, s.angle_increment
            scan.range_min, scan.range_max = s.range_min, s.range_max
            scan.num_ranges = len(s.ranges)
            scan.ranges = s.ranges.tolist()
            robot.publish(names.scan(0), scan.encode())
            sent += 1
            while robot.handle_timeout(0) > 0:  # what has arrived meanwhile
                pass
            if progress is not None:
                progress(k + 1, len(log.scans))
        until = time.monotonic() + linger_s
        while time.monotonic() < until:
            robot.handle_timeout(50)
    finally:
        if proc.poll() is None:
            proc.terminate()
            try:
                exit_code = proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                proc.kill()
                exit_code = proc.wait()
        else:
            exit_code = proc.returncode
        # Its STOP goal and last status: on a loaded machine loopback delivers them a moment
        # after the daemon exited, so drain until 0.2 s pass without a message (at most 2 s: off
        # a private network another node may go on publishing on these channels).
        drain_until = time.monotonic() + 2.0
        while time.monotonic() < drain_until and robot.handle_timeout(200) > 0:
            pass
        log_file.close()
    wall_s = time.monotonic() - t_start
    goals_csv = out / "goals.csv"
    text = io.StringIO()
    writer = csv.DictWriter(text, fieldnames=GOALS_CSV_HEADER, lineterminator="\n")
    writer.writeheader()
    writer.writerows(goals)
    write_atomic(goals_csv, text.getvalue())
    status = None
    if last_status:
        st = last_status[0]
        status = {"ticks": st.ticks, "decisions": st.decisions, "known_cells": st.known_cells,
                  "rejects": int(sum(st.rejects)), "errors": st.errors}
    return DaemonReplay(goals=goals, scans_sent=sent, wall_s=wall_s, status=status, exit_code=exit_code,
                        goals_csv=goals_csv, decisions_csv=decisions)


def _tail(path: Path) -> str:
    try:
        lines = path.read_text(errors="replace").strip().splitlines()
    except OSError:
        return "no log"
    return lines[-1] if lines else "no output"
