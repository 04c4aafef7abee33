"""SceneFrames as Foxglove messages on a fixed channel layout.

All geometry is in the ``map`` frame (z = 0 is the floor); each robot also has
a frame ``robot<i>`` (map -> robot<i> on ``/tf``) to follow in the 3D panel.
Log times are the frame's time: simulated seconds from 0 for simulations, the
robots' clock for LCM logs.

| topic | schema | rate |
|---|---|---|
| ``/world/truth`` | foxglove.Grid (``occupancy`` uint8) | once (simulations) |
| ``/tf`` | foxglove.FrameTransforms | every frame (2 Hz) |
| ``/robots`` | foxglove.SceneUpdate | every frame |
| ``/map/team``, ``/map/robot<i>`` | foxglove.Grid | full frames (1 Hz) when the map changed |
| ``/ppi/robot<i>`` | foxglove.Grid (``ppi`` float32) | full frames, ``--record-ppi`` |
| ``/trajectories``, ``/radio/links``, ``/plans``, ``/robot<i>/peer_plans`` | foxglove.SceneUpdate | full frames |
| ``/events``, ``/decisions`` | foxglove.Log | full frames, stamped when they happened |
| ``/decisions/records``, ``/metrics`` | JSON | the same / full frames |

Grid values: 0 free, 50 unknown, 100 occupied (a gradient white -> black shows
a familiar occupancy map).
"""
from __future__ import annotations

import json
from typing import Dict, List, Optional

import numpy as np

from .scene import FREE, OCCUPIED, UNKNOWN, MapGeometry, PlanView, SceneFrame, SceneHeader

TOPIC_TRUTH = "/world/truth"
TOPIC_TEAM_MAP = "/map/team"
TOPIC_TF = "/tf"
TOPIC_ROBOTS = "/robots"
TOPIC_TRAJECTORIES = "/trajectories"
TOPIC_PLANS = "/plans"
TOPIC_RADIO = "/radio/links"
TOPIC_EVENTS = "/events"
TOPIC_DECISIONS = "/decisions"
TOPIC_DECISION_RECORDS = "/decisions/records"
TOPIC_METRICS = "/metrics"
MAP_FRAME = "map"
SCHEMA_DECISION = "dexplore.Decision"
SCHEMA_METRICS = "dexplore.Metrics"


def belief_topic(robot: int) -> str:
    return f"/map/robot{robot}"


def held_plans_topic(robot: int) -> str:
    return f"/robot{robot}/peer_plans"


def ppi_topic(robot: int) -> str:
    return f"/ppi/robot{robot}"


def robot_frame(robot: int) -> str:
    return f"robot{robot}"


#: Belief cell value -> grid value (see the module docstring).
_GRID_VALUE = np.zeros(256, dtype=np.uint8)
_GRID_VALUE[UNKNOWN], _GRID_VALUE[FREE], _GRID_VALUE[OCCUPIED] = 50, 0, 100

_PALETTE = [(0.12, 0.47, 0.71), (1.0, 0.50, 0.05), (0.17, 0.63, 0.17), (0.84, 0.15, 0.16), (0.58, 0.40, 0.74),
            (0.55, 0.34, 0.29), (0.89, 0.47, 0.76), (0.50, 0.50, 0.50), (0.74, 0.74, 0.13), (0.09, 0.75, 0.81)]

_DECISION_SCHEMA = {"type": "object", "properties": {
    "robot": {"type": "integer"}, "time_s": {"type": "number"}, "kind": {"type": "string"},
    "reason": {"type": "string"}, "gain_m2": {"type": "number"}, "goal_x": {"type": "number"},
    "goal_y": {"type": "number"}}}
_METRICS_SCHEMA = {"type": "object", "additionalProperties": {"type": "number"}}


#: A trajectory message carries at most about this many points (the whole path, thinned).
MAX_TRAJECTORY_POINTS = 128


def decimate(points: np.ndarray, limit: int = MAX_TRAJECTORY_POINTS) -> np.ndarray:
    """Every k-th point (k a power of two, so the kept points stay the same as the path grows) and the last.

    Keeps each trajectory message bounded: a full path per message is what a
    viewer needs after a seek, and 450 s at 1 Hz stays a few kB."""
    n = len(points)
    stride = 1
    while n > limit * stride:
        stride *= 2
    if stride == 1:
        return points
    kept = points[::stride]
    return kept if (n - 1) % stride == 0 else np.vstack([kept, points[-1:]])


def robot_color(robot: int) -> tuple:
    return _PALETTE[robot % len(_PALETTE)]


def to_ns(t_s: float) -> int:
    return int(round(t_s * 1e9))


class FoxglovePublisher:
    """Creates the channels in ``context`` and logs frames to whatever sinks it has (MCAP file, live server)."""

    def __init__(self, header: SceneHeader, context=None):
        from . import require

        foxglove = require("foxglove", "recording and live view")
        ch = require("foxglove.channels", "recording and live view")
        self._fm = require("foxglove.messages", "recording and live view")
        self.header = header
        kw = {"context": context} if context is not None else {}
        n = header.robots
        self.truth = ch.GridChannel(TOPIC_TRUTH, **kw)
        self.team_map = ch.GridChannel(TOPIC_TEAM_MAP, **kw)
        self.beliefs = [ch.GridChannel(belief_topic(i), **kw) for i in range(n)]
        self.tf = ch.FrameTransformsChannel(TOPIC_TF, **kw)
        self.robots = ch.SceneUpdateChannel(TOPIC_ROBOTS, **kw)
        self.trajectories = ch.SceneUpdateChannel(TOPIC_TRAJECTORIES, **kw)
        self.plans = ch.SceneUpdateChannel(TOPIC_PLANS, **kw)
        self.held = [ch.SceneUpdateChannel(held_plans_topic(i), **kw) for i in range(n)]
        self.radio = ch.SceneUpdateChannel(TOPIC_RADIO, **kw)
        self.events = ch.LogChannel(TOPIC_EVENTS, **kw)
        self.decisions = ch.LogChannel(TOPIC_DECISIONS, **kw)
        def json_schema(name: str, schema: dict):
            return foxglove.Schema(name=name, encoding="jsonschema", data=json.dumps(schema).encode())

        self.decision_records = foxglove.Channel(TOPIC_DECISION_RECORDS, message_encoding="json",
                                                 schema=json_schema(SCHEMA_DECISION, _DECISION_SCHEMA), **kw)
        self.metrics = foxglove.Channel(TOPIC_METRICS, message_encoding="json",
                                        schema=json_schema(SCHEMA_METRICS, _METRICS_SCHEMA), **kw)
        self.ppi: Dict[int, object] = {}
        self._kw = kw
        fm = self._fm
        self._identity = fm.Quaternion(x=0.0, y=0.0, z=0.0, w=1.0)
        self._white = fm.Color(r=1.0, g=1.0, b=1.0, a=1.0)
        self._body_size = fm.Vector3(x=0.4, y=0.4, z=0.3)
        self._colors = {}
        self._last_grid: Dict[str, bytes] = {}

    # -- messages ------------------------------------------------------------------------
    def _stamp(self, t_s: float):
        ns = to_ns(t_s)
        return self._fm.Timestamp(sec=ns // 1_000_000_000, nsec=ns % 1_000_000_000)

    def _grid(self, t_s: float, geometry: MapGeometry, data: bytes, field: str, numeric_type, cell_bytes: int):
        fm = self._fm
        return fm.Grid(
            timestamp=self._stamp(t_s), frame_id=MAP_FRAME,
            pose=fm.Pose(position=fm.Vector3(x=geometry.origin[0], y=geometry.origin[1], z=0.0),
                         orientation=fm.Quaternion(x=0.0, y=0.0, z=0.0, w=1.0)),
            column_count=geometry.width, cell_size=fm.Vector2(x=geometry.resolution_m, y=geometry.resolution_m),
            row_stride=geometry.width * cell_bytes, cell_stride=cell_bytes,
            fields=[fm.PackedElementField(name=field, offset=0, type=numeric_type)], data=data)

    def occupancy_grid(self, t_s: float, geometry: MapGeometry, cells: np.ndarray):
        cells = np.ascontiguousarray(cells, dtype=np.uint8)
        if cells.shape != (geometry.height, geometry.width):
            raise ValueError(f"map of shape {cells.shape} does not match its geometry "
                             f"{geometry.height} x {geometry.width}")
        return self._grid(t_s, geometry, _GRID_VALUE[cells].tobytes(), "occupancy",
                          self._fm.PackedElementFieldNumericType.Uint8, 1)

    def _point(self, x: float, y: float, z: float = 0.05):
        return self._fm.Point3(x=float(x), y=float(y), z=z)

    def _color(self, robot: int, alpha: float = 1.0):
        color = self._colors.get((robot, alpha))
        if color is None:
            r, g, b = robot_color(robot)
            color = self._colors[(robot, alpha)] = self._fm.Color(r=r, g=g, b=b, a=alpha)
        return color

    def _line(self, points: np.ndarray, color, thickness: float, z: float, kind=None):
        fm = self._fm
        point = fm.Point3
        return fm.LinePrimitive(type=kind if kind is not None else fm.LinePrimitiveLineType.LineStrip,
                                thickness=thickness, scale_invariant=True, color=color,
                                points=[point(x=x, y=y, z=z) for x, y in np.asarray(points, dtype=float).tolist()])

    def _kv(self, **items):
        return [self._fm.KeyValuePair(key=k, value=str(v)) for k, v in items.items()]

    def _plan_entity(self, t_s: float, entity_id: str, plan: PlanView, z: float, alpha: float):
        fm = self._fm
        lines = [self._line(plan.waypoints, self._color(plan.source, alpha), 3.0, z)]
        extra = {}
        if plan.intent is not None:  # goal intent: the claimed discs, dashed-thin in the source's colour
            extra = {"intent_points": len(plan.intent), "intent_radius_m": f"{plan.intent_radius_m:.2f}"}
            ring = np.linspace(0.0, 2.0 * np.pi, 25)
            radius = max(plan.intent_radius_m, 0.1)
            for x, y in np.asarray(plan.intent, dtype=float).tolist():
                circle = np.column_stack([x + radius * np.cos(ring), y + radius * np.sin(ring)])
                lines.append(self._line(circle, self._color(plan.source, 0.5 * alpha), 1.0, z))
        return fm.SceneEntity(
            timestamp=self._stamp(t_s), frame_id=MAP_FRAME, id=entity_id,
            metadata=self._kv(source=plan.source, hop_count=plan.hop_count, age_s=f"{plan.age_s:.2f}",
                              waypoints=len(plan.waypoints), **extra),
            lines=lines)

    # -- publishing ----------------------------------------------------------------------
    def publish_header(self, t_s: float = 0.0) -> None:
        h = self.header
        if h.truth is not None and h.truth_geometry is not None:
            self.truth.log(self.occupancy_grid(t_s, h.truth_geometry, h.truth), log_time=to_ns(t_s))

    def publish(self, frame: SceneFrame) -> None:
        fm = self._fm
        t = frame.time_s
        ns = to_ns(t)
        stamp = self._stamp(t)
        self.tf.log(fm.FrameTransforms(transforms=[
            fm.FrameTransform(timestamp=stamp, parent_frame_id=MAP_FRAME, child_frame_id=robot_frame(i),
                              translation=fm.Vector3(x=x, y=y, z=0.0),
                              rotation=fm.Quaternion(x=0.0, y=0.0, z=float(np.sin(yaw / 2)), w=float(np.cos(yaw / 2))))
            for i, (x, y, yaw) in sorted(frame.poses.items())]), log_time=ns)
        self.robots.log(fm.SceneUpdate(entities=[self._robot_entity(stamp, i, pose)
                                                 for i, pose in sorted(frame.poses.items())]), log_time=ns)
        if not frame.full:
            return
        self.radio.log(fm.SceneUpdate(entities=[fm.SceneEntity(
            timestamp=stamp, frame_id=MAP_FRAME, id="links", metadata=self._kv(links=len(frame.links)),
            lines=[fm.LinePrimitive(type=fm.LinePrimitiveLineType.LineList, thickness=1.5, scale_invariant=True,
                                    color=fm.Color(r=0.2, g=0.8, b=0.2, a=0.8),
                                    points=[self._point(*frame.poses[k][:2], z=0.3) for link in frame.links
                                            for k in link])])]), log_time=ns)
        self.plans.log(fm.SceneUpdate(
            deletions=[fm.SceneEntityDeletion(timestamp=stamp, type=fm.SceneEntityDeletionType.All)],
            entities=[self._plan_entity(t, f"plan/robot{i}", p, 0.15, 1.0)
                      for i, p in sorted(frame.own_plans.items())]), log_time=ns)
        for i, held in sorted(frame.held_plans.items()):
            self.held[i].log(fm.SceneUpdate(
                deletions=[fm.SceneEntityDeletion(timestamp=stamp, type=fm.SceneEntityDeletionType.All)],
                entities=[self._plan_entity(t, f"robot{i}/holds/robot{p.source}", p, 0.1, 0.6) for p in held]),
                log_time=ns)
        for e in frame.events:
            self.events.log(fm.Log(timestamp=stamp, level=fm.LogLevel.Info, message=e.text,
                                   name=f"robot{e.robot}/{e.kind}"), log_time=ns)
        for d in sorted(frame.decisions, key=lambda d: (d.time_s, d.robot)):  # log times must not go back
            dt = to_ns(d.time_s)
            level = fm.LogLevel.Warning if d.reason else fm.LogLevel.Info
            text = (f"robot {d.robot}: {d.kind}, gain {d.gain_m2:.1f} m2, goal ({d.goal[0]:.1f}, {d.goal[1]:.1f})"
                    + (f", {d.reason}" if d.reason else ""))
            self.decisions.log(fm.Log(timestamp=self._stamp(d.time_s), level=level, message=text,
                                      name=f"robot{d.robot}"), log_time=dt)
            self.decision_records.log(json.dumps({
                "robot": d.robot, "time_s": d.time_s, "kind": d.kind, "reason": d.reason, "gain_m2": d.gain_m2,
                "goal_x": d.goal[0], "goal_y": d.goal[1]}).encode(), log_time=dt)
        if frame.scalars:
            self.metrics.log(json.dumps(frame.scalars).encode(), log_time=ns)
        if frame.trajectories:
            self.trajectories.log(fm.SceneUpdate(entities=[fm.SceneEntity(
                timestamp=stamp, frame_id=MAP_FRAME, id=f"trajectory/robot{i}",
                lines=[self._line(decimate(traj), self._color(i, 0.9), 2.0, 0.05)])
                for i, traj in sorted(frame.trajectories.items()) if len(traj) >= 2]), log_time=ns)
        geometry = self.header.map_geometry
        if frame.team_map is not None:
            self._log_map(self.team_map, TOPIC_TEAM_MAP, t, geometry, frame.team_map)
        for i, cells in sorted(frame.beliefs.items()):
            self._log_map(self.beliefs[i], belief_topic(i), t, geometry, cells)
        if frame.ppi is not None:
            robot, field = frame.ppi
            channel = self.ppi.get(robot)
            if channel is None:
                from foxglove import channels as ch

                channel = self.ppi[robot] = ch.GridChannel(ppi_topic(robot), **self._kw)
            field = np.ascontiguousarray(field, dtype="<f4")
            channel.log(self._grid(t, geometry, field.tobytes(), "ppi", fm.PackedElementFieldNumericType.Float32, 4),
                        log_time=ns)

    def _log_map(self, channel, topic: str, t_s: float, geometry: MapGeometry, cells: np.ndarray) -> None:
        """A map only when it changed: a Grid stands until the next one, so repeats add nothing."""
        data = np.ascontiguousarray(cells, dtype=np.uint8).tobytes()
        if self._last_grid.get(topic) == data:
            return
        self._last_grid[topic] = data
        channel.log(self.occupancy_grid(t_s, geometry, cells), log_time=to_ns(t_s))

    def _robot_entity(self, stamp, robot: int, pose):
        fm = self._fm
        x, y, yaw = pose
        heading = ((x, y), (x + 0.6 * np.cos(yaw), y + 0.6 * np.sin(yaw)))
        color = self._color(robot)
        return fm.SceneEntity(
            timestamp=stamp, frame_id=MAP_FRAME, id=f"robot{robot}",
            cylinders=[fm.CylinderPrimitive(pose=fm.Pose(position=fm.Vector3(x=x, y=y, z=0.15),
                                                         orientation=self._identity),
                                            size=self._body_size, bottom_scale=1.0, top_scale=1.0, color=color)],
            lines=[self._line(heading, color, 3.0, 0.32)],
            texts=[fm.TextPrimitive(pose=fm.Pose(position=fm.Vector3(x=x, y=y, z=0.8), orientation=self._identity),
                                    billboard=True, font_size=14.0, scale_invariant=True, color=self._white,
                                    text=f"r{robot}")])
