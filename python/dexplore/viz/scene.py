"""What a viewer sees at one instant of a run, independent of where it came from."""
from __future__ import annotations

import dataclasses
from typing import Dict, List, Optional, Tuple

import numpy as np

#: Cell values of every map in a frame (the belief maps' own encoding).
UNKNOWN, FREE, OCCUPIED = 0, 1, 2


@dataclasses.dataclass(frozen=True)
class MapGeometry:
    """A grid's placement: cell (0, 0) is the lowest-x, lowest-y cell; its corner sits at origin."""

    width: int
    height: int
    resolution_m: float
    origin: Tuple[float, float]


@dataclasses.dataclass
class PlanView:
    """One plan as someone holds it: whose it is, how it travelled, how old it is."""

    source: int
    hop_count: int
    age_s: float
    waypoints: np.ndarray
    """(n, 2) metres."""
    intent: Optional[np.ndarray] = None
    """Goal-intent methods: (m, 2) claimed points, metres (None: the plan carries no intent)."""
    intent_radius_m: float = 0.0
    """Radius of each claimed disc, metres."""


@dataclasses.dataclass
class Event:
    """Something that happened since the previous frame (map merges, relays, goals)."""

    robot: int
    kind: str
    """``map_merge``, ``plan_relay``, ``relayed_plan_accepted``, ``goal``."""
    text: str


@dataclasses.dataclass
class Decision:
    """A planner decision: its action type, expected gain and the reason (fallbacks name theirs)."""

    robot: int
    time_s: float
    kind: str
    reason: str
    gain_m2: float
    goal: Tuple[float, float]


@dataclasses.dataclass
class SceneFrame:
    """The state at time_s. A full frame has everything; between full frames, pose-only frames
    (``full = False``) keep motion smooth at little cost."""

    time_s: float
    poses: Dict[int, Tuple[float, float, float]]
    """robot -> (x, y, yaw), metres and radians in the map frame."""
    full: bool = True
    trajectories: Dict[int, np.ndarray] = dataclasses.field(default_factory=dict)
    """robot -> (n, 2) path driven so far."""
    own_plans: Dict[int, PlanView] = dataclasses.field(default_factory=dict)
    """robot -> the plan it shares now."""
    held_plans: Dict[int, List[PlanView]] = dataclasses.field(default_factory=dict)
    """robot -> the peers' plans it holds (what it replays and what shapes its PPI field)."""
    links: List[Tuple[int, int]] = dataclasses.field(default_factory=list)
    """Robot pairs the radio connects."""
    events: List[Event] = dataclasses.field(default_factory=list)
    decisions: List[Decision] = dataclasses.field(default_factory=list)
    scalars: Dict[str, float] = dataclasses.field(default_factory=dict)
    """Plot-able numbers: coverage, knowledge_r<i>, knowledge_mean, payload_kBps, ..."""
    team_map: Optional[np.ndarray] = None
    """(height, width) uint8 cells, row 0 = lowest y."""
    beliefs: Dict[int, np.ndarray] = dataclasses.field(default_factory=dict)
    ppi: Optional[Tuple[int, np.ndarray]] = None
    """(robot, (height, width) float32 field) for the robot chosen with --record-ppi."""


@dataclasses.dataclass
class SceneHeader:
    """What holds for the whole run."""

    robots: int
    map_geometry: MapGeometry
    """Geometry of team_map, beliefs and the PPI field."""
    truth: Optional[np.ndarray] = None
    """Ground truth cells (simulations only), at truth_geometry."""
    truth_geometry: Optional[MapGeometry] = None
    title: str = ""
    metadata: Dict[str, str] = dataclasses.field(default_factory=dict)
    """Written once into the recording (method, world, seed, ...)."""
