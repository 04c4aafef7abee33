"""Frames from an LCM log of a swarm or of real robots (``lcm-logger`` files).

What each channel contributes (``<P><i>_...``, P the channel prefix, e.g. DX):

- ``_POSE`` (or, without it, ``_TX_BEACON``): the robot's pose and trajectory;
- ``_TX_MAP`` / ``_BELIEF``: the map tiles a daemon broadcasts, merged into its belief;
- ``_TX_PLAN``: its own plans (hop 0) and its relays (hop >= 1, an event each);
- ``<P><j>_RX<i>_*``: what the radio delivered to j from i: the radio link (i, j)
  while deliveries keep coming, map-merge events, and the plans j holds;
- ``_STATUS``: decisions (the change of the planner's counters between two
  statuses: action type, gain, fallback reason), knowledge, goal.

Times are the messages' own ``utime`` (the robots' clock). Unknown channels and
types are skipped; a file that is not an LCM log is an error."""
from __future__ import annotations

import dataclasses
from pathlib import Path
from typing import Dict, Iterator, List, Optional, Tuple

import numpy as np

from .. import _core, msgs
from ..auth import unseal
from ..errors import DexploreError
from ..lcmlog import message_types
from .scene import Decision, Event, MapGeometry, PlanView, SceneFrame, SceneHeader

#: The robot's own channels this reader draws (names as _core.ChannelNames.parse gives them).
_OWN = ("POSE", "SCAN", "GOAL", "STATUS", "BELIEF", "TX_PLAN", "TX_MAP", "TX_BEACON")


def _parse(channel: str):
    """{prefix, robot, name, transmitter} of a drawn channel (own or RX), else None."""
    m = _core.ChannelNames.parse(channel)
    return m if m is not None and (m["name"] in _OWN or m["name"].startswith("RX_")) else None

#: A link is shown while deliveries over it are at most this old (beacons come every second).
LINK_TIMEOUT_S = 2.5
MAX_ROBOTS = 128
#: A message this far ahead of the log's clock is a corrupt stamp, unless JUMP_CONFIRMATIONS in a row agree.
MAX_GAP_S = 60.0
#: Cells of all the grids a conversion holds (every robot's belief and the team map).
MAX_TOTAL_CELLS = 1 << 28
JUMP_CONFIRMATIONS = 20



def _plan_view(msg) -> PlanView:
    """A plan_t or plan_intent_t as a PlanView (age 0: the caller ages it)."""
    def points(xs, ys, count):
        return np.column_stack([xs, ys]).astype(float) if count else np.zeros((0, 2))

    intent = {}
    if isinstance(msg, msgs.plan_intent_t):
        intent = {"intent": points(msg.claim_x, msg.claim_y, msg.num_claims),
                  "intent_radius_m": float(msg.claim_radius_m)}
    return PlanView(source=int(msg.source_id), hop_count=int(msg.hop_count), age_s=0.0,
                    waypoints=points(msg.x, msg.y, msg.num_waypoints), **intent)

class _Robot:
    def __init__(self) -> None:
        self.pose: Optional[Tuple[float, float, float]] = None
        self.has_pose_channel = False
        self.trajectory: List[Tuple[float, float]] = []
        self.belief = None                       # _core.OccupancyGrid once its first tile arrives
        self.own_plan: Optional[Tuple[float, PlanView]] = None
        self.heard: Dict[int, Tuple[int, float, PlanView]] = {}  # source -> (sequence, generation s, plan)
        self.diagnostics: Optional[Dict[str, float]] = None
        self.knowledge: Optional[float] = None


class LcmLogScene:
    """Reads a log once and yields frames every ``period_s`` of its clock (full ones every ``full_period_s``)."""

    def __init__(self, path: "str | Path", period_s: float = 0.5, full_period_s: float = 1.0):
        import lcm

        self.path = Path(path)
        if not self.path.is_file():
            raise DexploreError(f"log file not found: {self.path}")
        self._open()  # fails here, with a clear message, if it is not a log at all
        self.period_s, self.full_period_s = period_s, full_period_s
        self.types = message_types()
        self.robots: Dict[int, _Robot] = {}
        self.geometry: Optional[MapGeometry] = None
        self.links: Dict[Tuple[int, int], float] = {}
        self.events: List[Event] = []
        self.decisions: List[Decision] = []
        self.plan_rx_bytes = 0
        self.tiles_heard: Dict[Tuple[int, int], int] = {}  # (receiver, transmitter) -> tiles since the last frame
        self.t0: Optional[float] = None
        self.skipped = 0
        self.damaged_at: Optional[int] = None
        """Byte offset where the log stops being readable (None: read to the end)."""

    # -- reading ---------------------------------------------------------------------------
    def _open(self):
        import lcm

        try:
            return lcm.EventLog(str(self.path), "r")
        except (IOError, OSError, ValueError) as err:
            raise DexploreError(f"cannot read {self.path} as an LCM log: {err}") from None

    def _events(self) -> Iterator[Tuple[str, object]]:
        self._log = self._open()
        try:
            for event in self._log:
                data = bytes(event.data)
                cls = self.types.get(data[:8])
                if cls is msgs.signed_t:  # an authenticated team: show the inner message (tags are not checked)
                    opened = unseal(data)
                    if opened is None:
                        self.skipped += 1
                        continue
                    data = opened[1]
                    cls = self.types.get(data[:8])
                if cls is None:  # another program's channel (e.g. LCM_SELF_TEST)
                    continue
                try:
                    yield event.channel, cls.decode(data)
                except (ValueError, Exception):  # lcm raises ValueError; hostile bytes may raise others
                    self.skipped += 1
            if self._log.tell() < self._log.size():  # lcm stops at the first damaged event
                self.damaged_at = self._log.tell()
        except (IOError, OSError) as err:
            raise DexploreError(f"cannot read {self.path} as an LCM log: {err}") from None
        finally:
            self._log.close()

    def _robot(self, rid: int) -> _Robot:
        if not 0 <= rid < MAX_ROBOTS:
            raise DexploreError(f"{self.path}: robot id {rid} out of range 0..{MAX_ROBOTS - 1}")
        return self.robots.setdefault(rid, _Robot())

    def survey(self) -> SceneHeader:
        """A first, light pass: which robots and which map grid the log has (the recording's layout)."""
        robots = set()
        geometry: Optional[MapGeometry] = None
        count = 0
        log = self._open()
        try:
            for event in log:
                count += 1
                m = _parse(event.channel)
                if m:
                    robots.update(r for r in (m["robot"], m["transmitter"]) if r >= 0)
                if geometry is None and m and m["name"] in ("TX_MAP", "BELIEF"):
                    data = bytes(event.data)
                    opened = unseal(data) if data[:8] == msgs.signed_t._get_packed_fingerprint() else None
                    inner = opened[1] if opened is not None else data
                    try:
                        t = msgs.map_patch_t.decode(inner)
                    except Exception:  # noqa: BLE001 - any undecodable tile is just not the one
                        continue
                    g = MapGeometry(int(t.map_width), int(t.map_height), float(t.resolution),
                                    (float(t.map_origin_x), float(t.map_origin_y)))
                    if 0 < g.width <= 20000 and 0 < g.height <= 20000 and g.resolution_m > 0:
                        geometry = g
        except (IOError, OSError) as err:
            raise DexploreError(f"cannot read {self.path} as an LCM log: {err}") from None
        finally:
            log.close()
        if count == 0 and self.path.stat().st_size > 0:
            raise DexploreError(f"cannot read {self.path} as an LCM log: no events found (is it an lcm-logger file?)")
        robots = {r for r in robots if 0 <= r < MAX_ROBOTS}
        if not robots:
            raise DexploreError(f"{self.path}: no dexplore robot channels (<PREFIX><i>_POSE, _TX_PLAN, ...) in the log")
        if geometry is None:
            raise DexploreError(f"{self.path}: no map tiles in the log (no <PREFIX><i>_TX_MAP); nothing to show as a map")
        if geometry.width * geometry.height * (max(robots) + 2) > MAX_TOTAL_CELLS:
            raise DexploreError(f"{self.path}: a {geometry.width} x {geometry.height} map for {max(robots) + 1} robots is "
                                f"too large to convert (more than {MAX_TOTAL_CELLS} cells in all)")
        return SceneHeader(robots=max(robots) + 1, map_geometry=geometry,
                           title=f"{self.path.name}: {len(robots)} robots",
                           metadata={"source": str(self.path), "robots": str(len(robots))})

    def frames(self) -> Iterator[SceneFrame]:
        """The frames in time order, one pass over the log, each as soon as it is due (nothing kept)."""
        next_frame: Optional[float] = None
        next_full = 0.0
        now = 0.0
        beyond = 0  # consecutive messages far ahead of the clock
        for channel, msg in self._events():
            t = getattr(msg, "utime", 0) / 1e6
            if t < 0:
                self.skipped += 1
                continue
            if self.t0 is None:
                self.t0 = t
                next_frame = t
                now = t
            if t > now + MAX_GAP_S:
                # A corrupt time stamp, or a real pause of the whole team: trust it only when
                # the messages that follow agree, and then jump without frames in between.
                beyond += 1
                if beyond < JUMP_CONFIRMATIONS:
                    self.skipped += 1
                    continue
                next_frame = t
            beyond = 0
            now = max(now, t)
            while next_frame is not None and now >= next_frame + self.period_s and self.robots:
                full = next_frame + 1e-9 >= next_full
                if full:
                    next_full = next_frame + self.full_period_s
                yield self._frame(next_frame, full)
                next_frame += self.period_s
            self._apply(channel, msg, t)
        if self.robots:
            yield self._frame(now, True)

    def scan(self) -> Tuple[SceneHeader, List[SceneFrame]]:
        """The header and every frame in memory (short logs, animations); convert() streams instead."""
        header = self.survey()
        return header, list(self.frames())

    # -- state updates ---------------------------------------------------------------------
    def _apply(self, channel: str, msg, t: float) -> None:
        m = _parse(channel)
        if not m:
            return
        if m["name"].startswith("RX_"):
            receiver, transmitter, kind = m["robot"], m["transmitter"], m["name"][len("RX_"):]
            self._robot(receiver)
            self._robot(transmitter)
            self.links[(min(receiver, transmitter), max(receiver, transmitter))] = t
            if kind == "PLAN" and isinstance(msg, msgs.PLAN_TYPES):
                self.plan_rx_bytes += len(msg.encode())  # the plan itself (tags of a sealed team not counted)
                self._heard(receiver, msg, t)
            elif kind == "MAP" and isinstance(msg, msgs.map_patch_t):
                key = (receiver, transmitter)
                self.tiles_heard[key] = self.tiles_heard.get(key, 0) + 1
            return
        rid, what = m["robot"], m["name"]
        robot = self._robot(rid)
        if what == "POSE" and isinstance(msg, msgs.pose_t):
            robot.has_pose_channel = True
            self._pose(robot, msg)
        elif what == "TX_BEACON" and isinstance(msg, msgs.pose_t) and not robot.has_pose_channel:
            self._pose(robot, msg)
        elif what in ("TX_MAP", "BELIEF") and isinstance(msg, msgs.map_patch_t):
            self._tile(robot, msg)
        elif what == "TX_PLAN" and isinstance(msg, msgs.PLAN_TYPES):
            plan = _plan_view(msg)
            if msg.hop_count == 0 and msg.source_id == rid:
                robot.own_plan = (t, plan)
            elif msg.hop_count >= 1:
                self.events.append(Event(rid, "plan_relay", f"robot {rid} relayed robot {msg.source_id}'s plan "
                                                            f"#{msg.sequence} at hop {msg.hop_count}"))
        elif what == "STATUS" and isinstance(msg, msgs.status_t):
            self._status(rid, robot, msg, t)

    def _pose(self, robot: _Robot, msg) -> None:
        robot.pose = (float(msg.x), float(msg.y), float(msg.yaw))
        if not robot.trajectory or np.hypot(robot.trajectory[-1][0] - msg.x, robot.trajectory[-1][1] - msg.y) > 0.25:
            robot.trajectory.append((float(msg.x), float(msg.y)))

    def _tile(self, robot: _Robot, msg) -> None:
        g = MapGeometry(int(msg.map_width), int(msg.map_height), float(msg.resolution),
                        (float(msg.map_origin_x), float(msg.map_origin_y)))
        if not (0 < g.width <= 20000 and 0 < g.height <= 20000 and g.resolution_m > 0):
            self.skipped += 1
            return
        if self.geometry is None:
            self.geometry = g
        elif g != self.geometry:
            self.skipped += 1  # a tile of another map: not this team's
            return
        if robot.belief is None:
            robot.belief = _core.OccupancyGrid(np.zeros((g.height, g.width), dtype=np.uint8), g.resolution_m,
                                               np.asarray(g.origin, dtype=float))
        try:
            _core.merge_map_patch(robot.belief, msg.encode())
        except ValueError:
            self.skipped += 1

    def _heard(self, receiver: int, msg, t: float) -> None:
        robot = self.robots[receiver]
        source = int(msg.source_id)
        if source == receiver:
            return
        old = robot.heard.get(source)
        if old is None or msg.sequence > old[0]:
            robot.heard[source] = (int(msg.sequence), msg.utime / 1e6, _plan_view(msg))

    def _status(self, rid: int, robot: _Robot, msg, t: float) -> None:
        robot.knowledge = float(msg.known_fraction)
        diag = dict(zip(msg.diagnostic_names, msg.diagnostic_values))
        diag["decisions"] = float(msg.decisions)
        before = robot.diagnostics
        robot.diagnostics = diag
        if before is None:
            return
        new = diag["decisions"] - before.get("decisions", 0.0)
        if new < 1:
            return

        def grown(prefix: str) -> List[str]:
            return [k[len(prefix):] for k in sorted(diag) if k.startswith(prefix) and diag[k] > before.get(k, 0.0)]

        gain = diag.get("chosen_gain_sum_m2", 0.0) - before.get("chosen_gain_sum_m2", 0.0)
        self.decisions.append(Decision(robot=rid, time_s=t, kind="+".join(grown("decisions_")) or ("fallback" if grown("fallback_") else "decision"),
                                       reason="+".join(grown("fallback_")), gain_m2=gain / new,
                                       goal=(float(msg.goal_x), float(msg.goal_y))))

    # -- frames ------------------------------------------------------------------------------
    def _frame(self, t: float, full: bool) -> SceneFrame:
        frame = SceneFrame(time_s=t, poses={rid: r.pose for rid, r in sorted(self.robots.items()) if r.pose}, full=full)
        if not full:
            return frame
        for rid, r in sorted(self.robots.items()):
            if r.trajectory:
                frame.trajectories[rid] = np.asarray(r.trajectory, dtype=float)
            if r.own_plan is not None:
                t_plan, plan = r.own_plan
                frame.own_plans[rid] = dataclasses.replace(plan, age_s=max(0.0, t - t_plan))
            frame.held_plans[rid] = [dataclasses.replace(p, age_s=max(0.0, t - gen))
                                     for _, gen, p in (r.heard[s] for s in sorted(r.heard))]
        frame.links = sorted(k for k, last in self.links.items() if t - last <= LINK_TIMEOUT_S
                             and k[0] in frame.poses and k[1] in frame.poses)
        for (receiver, transmitter), tiles in sorted(self.tiles_heard.items()):
            self.events.append(Event(receiver, "map_merge", f"robot {receiver} received {tiles} map tile"
                                                            f"{'s' if tiles != 1 else ''} from robot {transmitter}"))
        self.tiles_heard = {}
        frame.events, self.events = self.events, []
        frame.decisions, self.decisions = self.decisions, []
        known = {rid: r.knowledge for rid, r in self.robots.items() if r.knowledge is not None}
        frame.scalars = {"time_s": t}
        for rid, k in sorted(known.items()):
            frame.scalars[f"knowledge_r{rid}"] = k
        if known:
            frame.scalars["knowledge_mean"] = float(np.mean(list(known.values())))
        if self.t0 is not None and t > self.t0:
            frame.scalars["payload_kBps"] = self.plan_rx_bytes / 1000.0 / (t - self.t0)
        if self.geometry is not None:
            g = self.geometry
            team = _core.OccupancyGrid(np.zeros((g.height, g.width), dtype=np.uint8), g.resolution_m,
                                       np.asarray(g.origin, dtype=float))
            for rid, r in sorted(self.robots.items()):
                if r.belief is not None:
                    team.merge_from(r.belief)
                    frame.beliefs[rid] = r.belief.cells()
            frame.team_map = team.cells()
        return frame


def convert(log_path: "str | Path", out_path: "str | Path") -> Tuple[Path, int, LcmLogScene]:
    """An LCM log as an MCAP recording with the simulator's channel layout; returns (path, frames, reader)."""
    from .record import check_writable, write_frames

    check_writable(out_path, "--mcap")
    scene = LcmLogScene(log_path)
    header = scene.survey()
    counted = _Counted(scene.frames())
    return write_frames(out_path, header, counted, "--mcap"), counted.n, scene


class _Counted:
    """An iterator that counts what passes."""

    def __init__(self, it):
        self.it, self.n = it, 0

    def __iter__(self):
        for x in self.it:
            self.n += 1
            yield x
