"""
dexplore C++ core (private; use the dexplore package)
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['ANY_CHANNEL_PREFIX', 'AdaptiveGossipRelay', 'AgentGoal', 'AgentParams', 'AgentPort', 'AgentReport', 'BaseParams', 'ByteBudgetRelay', 'Cell', 'ChannelNames', 'CoverageTracker', 'DECISIONS_CSV_HEADER', 'DEFAULT_CHANNEL_PREFIX', 'DEFAULT_ROBOT_LCM_URL', 'DaemonConfig', 'DecisionRecord', 'Delivery', 'Episode', 'EpisodeParams', 'FloodLatestRelay', 'FrontierCluster', 'FrontierParams', 'GeneratedWorld', 'GoalIntent', 'GoalIntentParams', 'GossipParams', 'GridGeometry', 'HopLimitedRelay', 'Lidar', 'LidarParams', 'LocalizationParams', 'MarvelParams', 'MarvelPlanner', 'MarvelPolicy', 'MctsParams', 'MethodParams', 'MethodTraits', 'MmpfParams', 'OccupancyGrid', 'OctomapSlice', 'OneHopRelay', 'PathOptions', 'PathPlanner', 'PeerPlan', 'PeerPlanUse', 'PlanGossip', 'PlannerKind', 'PpiField', 'PpiParams', 'RadioKind', 'RadioParams', 'RelayChoice', 'RelayContext', 'RelayPolicy', 'RobotParams', 'RolloutRecord', 'RrtParams', 'RunParams', 'SOURCE_DIGEST', 'ScanInsertStats', 'StoreMode', 'ThresholdCrossing', 'TickInput', 'TickOutput', 'WifiLink', 'belief_geometry', 'bench_auth', 'bench_mcts', 'bench_scan', 'can_talk', 'check_world_size', 'claim_probability', 'claimed_cells', 'claimed_frontier_cells', 'cluster_frontiers', 'comms_stats', 'decode_plan', 'default_resolution', 'default_world_size', 'encode_plan', 'encoded_plan_intent_size', 'encoded_plan_size', 'episode_threads', 'evaluate_ppi', 'export_octomap', 'find_frontier_cells', 'follow_path', 'generate_world', 'goal_intent', 'import_octomap', 'insert_scan', 'make_episode', 'make_relay_policy', 'marvel_planner', 'marvel_step_until_waiting', 'merge_map_patch', 'method_names', 'method_param_groups', 'method_traits', 'ppi_field', 'relay_copy', 'relay_policy_names', 'sample_starts', 'set_episode_threads', 'set_relay_policy', 'suggested_duration_s', 'transit_cells', 'viewpoint_feature_names', 'walls_crossed', 'wifi_link', 'world_kinds']
class LidarParams:
    """
    Planar 360-degree lidar: beam count and range (m)
    """
    @staticmethod
    def param_fields() -> list:
        """
        the listed fields, in order: [{name, unit, doc, check}] (one member list drives the attributes, validation and the dexplored keys)
        """
    def __init__(self, beams: typing.SupportsInt | typing.SupportsIndex = 360, range_m: typing.SupportsFloat | typing.SupportsIndex = 8.0) -> None:
        """
        beams per revolution (beam 0 along +x) and maximum range, metres
        """
    def __repr__(self) -> str:
        ...
    @property
    def beams(self) -> int:
        """
        beams per revolution, evenly spaced, beam 0 along +x, count; must be in [1, 100000]
        """
    @beams.setter
    def beams(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def deskew(self) -> bool:
        """
        undo motion distortion with odometry, leaving odometry's own error; simulation, bool
        """
    @deskew.setter
    def deskew(self, arg0: bool) -> None:
        ...
    @property
    def dropout(self) -> float:
        """
        probability that a beam returns nothing (reads 0, as an LDS-01 does); simulation, probability; must be in [0, 1)
        """
    @dropout.setter
    def dropout(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def motion_distortion(self) -> bool:
        """
        a scan takes 1 / rate_hz and a turning robot rotates during it (needs rate_hz > 0); simulation, bool
        """
    @motion_distortion.setter
    def motion_distortion(self, arg0: bool) -> None:
        ...
    @property
    def noise_sigma_m(self) -> float:
        """
        Gaussian range noise on every return; simulation, metres; must be in [0, 1]
        """
    @noise_sigma_m.setter
    def noise_sigma_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def range_m(self) -> float:
        """
        maximum range, metres; must be positive
        """
    @range_m.setter
    def range_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def range_min_m(self) -> float:
        """
        returns closer than this read 0 (no reading); simulation, metres; must be >= 0
        """
    @range_min_m.setter
    def range_min_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rate_hz(self) -> float:
        """
        scans per second; 0 = one per time step; simulation, Hz; must be in [0, 1000]
        """
    @rate_hz.setter
    def rate_hz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class RobotParams:
    """
    physical robot parameters shared by every method
    """
    @staticmethod
    def param_fields() -> list:
        """
        the listed fields, in order: [{name, unit, doc, check}] (one member list drives the attributes, validation and the dexplored keys)
        """
    def __init__(self) -> None:
        ...
    def validate(self) -> None:
        """
        raise ValueError naming the first out-of-range field
        """
    @property
    def diameter_m(self) -> float:
        """
        robot diameter, metres; must be positive
        """
    @diameter_m.setter
    def diameter_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def inflation_factor(self) -> float:
        """
        obstacle inflation radius as a multiple of the diameter; must be >= 0
        """
    @inflation_factor.setter
    def inflation_factor(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def lidar(self) -> LidarParams:
        """
        onboard lidar
        """
    @lidar.setter
    def lidar(self, arg0: LidarParams) -> None:
        ...
    @property
    def speed_mps(self) -> float:
        """
        cruise speed, m/s; must be positive
        """
    @speed_mps.setter
    def speed_mps(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class GossipParams:
    """
    plan exchange of the DMCE methods
    """
    @staticmethod
    def param_fields() -> list:
        """
        the listed fields, in order: [{name, unit, doc, check}] (one member list drives the attributes, validation and the dexplored keys)
        """
    def __init__(self) -> None:
        ...
    def validate(self) -> None:
        """
        raises ValueError naming the first out-of-range field
        """
    @property
    def auth_max_burst(self) -> int:
        """
        authenticate: how far a sender's sequence may run ahead at once, count; must be >= 0
        """
    @auth_max_burst.setter
    def auth_max_burst(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def auth_max_rate_hz(self) -> float:
        """
        authenticate: a sender's sequence may run ahead at most this fast (plus auth_max_burst), 1/s; must be positive
        """
    @auth_max_rate_hz.setter
    def auth_max_rate_hz(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def authenticate(self) -> bool:
        """
        seal robot-to-robot messages with HMAC-SHA256 of the team key; reject forged and replayed ones, bool
        """
    @authenticate.setter
    def authenticate(self, arg0: bool) -> None:
        ...
    @property
    def buffer_per_peer(self) -> int:
        """
        dmce: plans kept per peer, count; must be in [1, 10000]
        """
    @buffer_per_peer.setter
    def buffer_per_peer(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def bytes_per_s(self) -> float:
        """
        byte-budget: broadcast budget per robot, bytes/s; must be >= 0
        """
    @bytes_per_s.setter
    def bytes_per_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def fresh_s(self) -> float:
        """
        ppi/mh stores drop plans older than this (T_c), seconds; must be >= 0
        """
    @fresh_s.setter
    def fresh_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def hop_limit(self) -> int:
        """
        hop-limited: at most this many relays, count; must be >= 0
        """
    @hop_limit.setter
    def hop_limit(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def key_file(self) -> str:
        """
        team key file (dexplore keygen); "": the public simulation key
        """
    @key_file.setter
    def key_file(self, arg0: str) -> None:
        ...
    @property
    def max_hop_count(self) -> int:
        """
        decoder rejects larger hop counts, count; must be >= 0
        """
    @max_hop_count.setter
    def max_hop_count(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_waypoints(self) -> int:
        """
        decoder rejects longer plans, count; must be in [1, 100000]
        """
    @max_waypoints.setter
    def max_waypoints(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def publish_period_s(self) -> float:
        """
        plan publish period, seconds; must be positive
        """
    @publish_period_s.setter
    def publish_period_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def relay_policy(self) -> str:
        """
        "" (method default), one-hop, flood-latest, hop-limited[:K], byte-budget[:BYTES_PER_S] or adaptive-gossip[:RELAYERS] (an argument replaces hop_limit, bytes_per_s or relayers); must be "" (method default), one-hop, flood-latest, hop-limited[:K], byte-budget[:BYTES_PER_S] or adaptive-gossip[:RELAYERS]
        """
    @relay_policy.setter
    def relay_policy(self, arg0: str) -> None:
        ...
    @property
    def relayers(self) -> float:
        """
        adaptive-gossip: expected relays of a plan per neighbourhood (each robot relays with p = relayers / neighbours), count; must be positive
        """
    @relayers.setter
    def relayers(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class GoalIntent:
    """
    a robot's goal-level intent: discs of radius_m around points
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: GoalIntent) -> bool:
        ...
    def __init__(self) -> None:
        ...
    def empty(self) -> bool:
        """
        no claimed point
        """
    @property
    def points(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (m, 2) array of claimed points, metres, map frame
        """
    @points.setter
    def points(self, arg1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> None:
        ...
    @property
    def radius_m(self) -> float:
        """
        disc radius, metres (0: the points' frontier cells)
        """
    @radius_m.setter
    def radius_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class PeerPlan:
    """
    a peer's plan as a receiver holds it (decoded from an LCM plan_t or plan_intent_t)
    """
    def __init__(self) -> None:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def generation_time_s(self) -> float:
        """
        generation time on the holder's clock, seconds (a peer's: reception time minus its age)
        """
    @generation_time_s.setter
    def generation_time_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def has_intent(self) -> bool:
        """
        sent as a plan_intent_t (goal-intent methods), bool
        """
    @has_intent.setter
    def has_intent(self, arg0: bool) -> None:
        ...
    @property
    def hop_count(self) -> int:
        """
        relays so far (0 = direct from the source)
        """
    @hop_count.setter
    def hop_count(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def intent(self) -> GoalIntent:
        """
        the source's goal intent (GoalIntent; if has_intent)
        """
    @intent.setter
    def intent(self, arg0: GoalIntent) -> None:
        ...
    @property
    def received_time_s(self) -> float:
        """
        the holder's clock at reception, seconds
        """
    @received_time_s.setter
    def received_time_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def sender_id(self) -> int:
        """
        robot that transmitted this copy
        """
    @sender_id.setter
    def sender_id(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def sequence(self) -> int:
        """
        source's plan counter
        """
    @sequence.setter
    def sequence(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def source_id(self) -> int:
        """
        robot that generated the plan
        """
    @source_id.setter
    def source_id(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def source_utime(self) -> int:
        """
        generation time on the source's clock, microseconds (with source_id and sequence: its identity)
        """
    @source_utime.setter
    def source_utime(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def waypoints(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        (n, 2) array of waypoints, metres, map frame; row 0 = the source's position
        """
    @waypoints.setter
    def waypoints(self, arg1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> None:
        ...
class PlannerKind:
    """
    the planner a method runs
    
    Members:
    
      FRONTIER
    
      RRT
    
      MMPF
    
      MCTS
    
      MARVEL
    """
    FRONTIER: typing.ClassVar[PlannerKind]
    MARVEL: typing.ClassVar[PlannerKind]
    MCTS: typing.ClassVar[PlannerKind]
    MMPF: typing.ClassVar[PlannerKind]
    RRT: typing.ClassVar[PlannerKind]
    __members__: typing.ClassVar[dict[str, PlannerKind]]
    @typing.overload
    def __eq__(self, other: PlannerKind) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: PlannerKind) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class PeerPlanUse:
    """
    how an MCTS planner replays peer plans
    
    Members:
    
      NONE
    
      SAMPLE_BUFFER
    
      FRESHEST
    """
    FRESHEST: typing.ClassVar[PeerPlanUse]
    NONE: typing.ClassVar[PeerPlanUse]
    SAMPLE_BUFFER: typing.ClassVar[PeerPlanUse]
    __members__: typing.ClassVar[dict[str, PeerPlanUse]]
    @typing.overload
    def __eq__(self, other: PeerPlanUse) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: PeerPlanUse) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class MethodTraits:
    """
    what a method is made of (method_traits(name))
    """
    def __repr__(self) -> str:
        ...
    @property
    def default_relay(self) -> str:
        """
        relay policy when gossip.relay_policy is empty ("" if it shares no plans)
        """
    @property
    def global_maps(self) -> bool:
        """
        every map merges with every other's
        """
    @property
    def global_plans(self) -> bool:
        """
        every publish reaches every robot
        """
    @property
    def goal_intent(self) -> bool:
        """
        plans go with a goal intent (plan_intent_t)
        """
    @property
    def latest_per_source(self) -> bool:
        """
        stores the freshest plan per source (else the last gossip.buffer_per_peer per peer)
        """
    @property
    def name(self) -> str:
        """
        method name
        """
    @property
    def peer_plans(self) -> PeerPlanUse:
        """
        MCTS: how peer plans are replayed
        """
    @property
    def planner(self) -> PlannerKind:
        """
        the planner it runs
        """
    @property
    def ppi(self) -> bool:
        """
        MCTS: the PPI penalty is enabled
        """
    @property
    def shares_plans(self) -> bool:
        """
        publishes and receives plans
        """
class Cell:
    """
    Ternary cell state; merge is max()
    
    Members:
    
      UNKNOWN
    
      FREE
    
      OCCUPIED
    """
    FREE: typing.ClassVar[Cell]
    OCCUPIED: typing.ClassVar[Cell]
    UNKNOWN: typing.ClassVar[Cell]
    __members__: typing.ClassVar[dict[str, Cell]]
    @typing.overload
    def __eq__(self, other: Cell) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: Cell) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class GridGeometry:
    """
    Grid size (cells), resolution (m) and lower-left origin (m)
    """
    def __init__(self) -> None:
        ...
    def cell_center(self, ix: typing.SupportsInt | typing.SupportsIndex, iy: typing.SupportsInt | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        centre of cell (ix, iy), metres
        """
    def contains(self, p: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> bool:
        """
        True iff point p (m) lies in the grid
        """
    def world_to_cell(self, p: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> typing.Annotated[numpy.typing.NDArray[numpy.int32], "[2, 1]"]:
        """
        cell (ix, iy) containing point p (m)
        """
    @property
    def height(self) -> int:
        """
        cells along y
        """
    @height.setter
    def height(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def origin(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        lower-left corner, metres
        """
    @origin.setter
    def origin(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> None:
        ...
    @property
    def resolution(self) -> float:
        """
        cell side, metres
        """
    @resolution.setter
    def resolution(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def width(self) -> int:
        """
        cells along x
        """
    @width.setter
    def width(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class OccupancyGrid:
    """
    Dense ternary occupancy grid (0 unknown, 1 free, 2 occupied)
    """
    def __init__(self, cells: typing.Annotated[numpy.typing.ArrayLike, numpy.uint8], resolution: typing.SupportsFloat | typing.SupportsIndex, origin: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"] = ...) -> None:
        """
        from a (height, width) uint8 array, row 0 = lowest y; resolution in m, origin in m
        """
    def cells(self) -> numpy.typing.NDArray[numpy.uint8]:
        """
        copy of the cells as a (height, width) uint8 array, row 0 = lowest y
        """
    def inflate(self, radius_m: typing.SupportsFloat | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.uint8]:
        """
        cells within radius_m (m) of an occupied cell, as a (height, width) array
        """
    def merge_from(self, peer: OccupancyGrid) -> int:
        """
        merge a peer's map; returns cells newly known
        """
    @property
    def geometry(self) -> GridGeometry:
        """
        grid geometry
        """
    @property
    def height(self) -> int:
        """
        cells along y
        """
    @property
    def known_count(self) -> int:
        """
        number of known cells
        """
    @property
    def known_fraction(self) -> float:
        """
        known fraction of all cells
        """
    @property
    def resolution(self) -> float:
        """
        cell side, metres
        """
    @property
    def width(self) -> int:
        """
        cells along x
        """
class OctomapSlice:
    """
    height band (m) and output resolution (m; <= 0: the octree's)
    """
    def __init__(self) -> None:
        ...
    @property
    def resolution(self) -> float:
        """
        output cell size, metres
        """
    @resolution.setter
    def resolution(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def z_max(self) -> float:
        """
        upper edge of the band, metres
        """
    @z_max.setter
    def z_max(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def z_min(self) -> float:
        """
        lower edge of the band, metres
        """
    @z_min.setter
    def z_min(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class Lidar:
    """
    Lidar with precomputed rays for one grid geometry
    """
    def __init__(self, params: LidarParams, geometry: GridGeometry) -> None:
        """
        rays for this geometry; raises ValueError for beams < 1 or range_m <= 0
        """
    def ranges(self, truth: OccupancyGrid, position: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> numpy.typing.NDArray[numpy.float64]:
        """
        per-beam distance (m) from the sensor cell centre to the first occupied cell, range_m if none
        """
    def scan(self, truth: OccupancyGrid, position: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], belief: OccupancyGrid) -> int:
        """
        cast a scan from position (m) on truth into belief (in place); returns cells newly known
        """
    def scan_observed(self, truth: OccupancyGrid, position: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], belief: OccupancyGrid) -> tuple[int, numpy.typing.NDArray[numpy.int32]]:
        """
        like scan (position in m); returns (cells newly known, int32 linear indices iy*width+ix of observed cells)
        """
    @property
    def params(self) -> LidarParams:
        """
        the lidar's parameters
        """
class ScanInsertStats:
    """
    What insert_scan did
    """
    @property
    def beams_skipped(self) -> int:
        """
        NaN, below range_min, or negative readings
        """
    @property
    def beams_used(self) -> int:
        """
        beams that contributed
        """
    @property
    def changed(self) -> int:
        """
        cells whose state changed (newly known, or free -> occupied)
        """
    @property
    def newly_known(self) -> int:
        """
        cells that were unknown before
        """
class RadioParams:
    """
    The radio: its model (disk: line of sight within range_m; wifi: the link budget of the wifi_* fields), loss and delay
    """
    @staticmethod
    def param_fields() -> list:
        """
        the listed fields, in order: [{name, unit, doc, check}] (one member list drives the attributes, validation and the dexplored keys)
        """
    def __init__(self, range_m: typing.SupportsFloat | typing.SupportsIndex = 15.0) -> None:
        """
        maximum link distance, metres
        """
    @property
    def delay_s(self) -> float:
        """
        latency in sim time; 0 = at the receiver's next tick, seconds; must be >= 0
        """
    @delay_s.setter
    def delay_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def loss(self) -> float:
        """
        probability that one copy of a broadcast (one receiver) is lost, drawn from a seeded stream per receiver (wifi: on top of the link's own loss), probability; must be in [0, 1)
        """
    @loss.setter
    def loss(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def model(self) -> str:
        """
        radio model: disk = line of sight within range_m; wifi = indoor Wi-Fi link budget (log-distance path loss, walls on the straight ray, loss from SNR; range_m does not apply); must be one of disk or wifi
        """
    @model.setter
    def model(self, arg0: str) -> None:
        ...
    @property
    def range_m(self) -> float:
        """
        maximum link distance (disk model), metres; must be positive
        """
    @range_m.setter
    def range_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wifi_burst_end(self) -> float:
        """
        wifi: Gilbert-Elliott, per copy, probability that a link in the bad state turns good (mean burst 1 / this copies), probability; must be in (0, 1]
        """
    @wifi_burst_end.setter
    def wifi_burst_end(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wifi_burst_loss(self) -> float:
        """
        wifi: Gilbert-Elliott, loss probability of a copy while its link is bad (on top of the SNR's), probability; must be in [0, 1]
        """
    @wifi_burst_loss.setter
    def wifi_burst_loss(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wifi_burst_start(self) -> float:
        """
        wifi: Gilbert-Elliott, per copy, probability that a link in the good state turns bad; 0 = no bursts, probability; must be in [0, 1]
        """
    @wifi_burst_start.setter
    def wifi_burst_start(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wifi_cutoff_loss(self) -> float:
        """
        wifi: links whose loss from the SNR is at least this are not routed (no copy, no draw), probability; must be in (0, 1)
        """
    @wifi_cutoff_loss.setter
    def wifi_cutoff_loss(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wifi_max_range_m(self) -> float:
        """
        wifi: hard cap on the link distance, only to bound the wall walk (the default budget loses half the copies at ~136 m and reaches the cutoff at ~193 m in the clear), metres; must be positive
        """
    @wifi_max_range_m.setter
    def wifi_max_range_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wifi_noise_floor_dbm(self) -> float:
        """
        wifi: receiver noise floor; -90 dBm = thermal noise over 20 MHz (-101 dBm) plus a ~10 dB noise figure, dBm; must be in [-150, 0]
        """
    @wifi_noise_floor_dbm.setter
    def wifi_noise_floor_dbm(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wifi_path_loss_exponent(self) -> float:
        """
        wifi: n of PL(d) = PL(d0) + 10 n log10(d/d0); ~3 for offices (Rappaport, Wireless Communications, indoor propagation; ITU-R P.1238's N = 30 for offices at 2.4 GHz), unitless; must be in [1, 6]
        """
    @wifi_path_loss_exponent.setter
    def wifi_path_loss_exponent(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wifi_ref_distance_m(self) -> float:
        """
        wifi: reference distance d0 of the log-distance path loss, metres; must be positive
        """
    @wifi_ref_distance_m.setter
    def wifi_ref_distance_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wifi_ref_loss_db(self) -> float:
        """
        wifi: path loss PL(d0) at the reference distance; 40 dB = free space (Friis) at 1 m and 2.4 GHz, dB; must be in [0, 200]
        """
    @wifi_ref_loss_db.setter
    def wifi_ref_loss_db(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wifi_snr_threshold_db(self) -> float:
        """
        wifi: SNR at which half the copies are lost, the logistic loss curve's centre (the lowest 802.11 rates need ~5-10 dB: 6 Mbit/s OFDM's -82 dBm sensitivity at 10 % packet error is 8 dB over a -90 dBm floor, where the default curve loses 12 %), dB; must be finite
        """
    @wifi_snr_threshold_db.setter
    def wifi_snr_threshold_db(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wifi_snr_width_db(self) -> float:
        """
        wifi: width of the logistic loss curve, loss = 1 / (1 + exp((SNR - threshold) / width)) (a model choice), dB; must be positive
        """
    @wifi_snr_width_db.setter
    def wifi_snr_width_db(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wifi_tx_power_dbm(self) -> float:
        """
        wifi: transmit power; 20 dBm = 100 mW, the 2.4 GHz EIRP limit of ETSI EN 300 328 and the order of a TurtleBot3's Raspberry Pi Wi-Fi, dBm; must be in [-30, 40]
        """
    @wifi_tx_power_dbm.setter
    def wifi_tx_power_dbm(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def wifi_wall_loss_db(self) -> float:
        """
        wifi: attenuation per wall (run of occupied truth cells) on the straight ray; 3-6 dB per interior wall (Seidel & Rappaport 1992; ITU-R P.1238), dB; must be in [0, 100]
        """
    @wifi_wall_loss_db.setter
    def wifi_wall_loss_db(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class WifiLink:
    """
    one Wi-Fi link's budget on the ground truth (radio.model = wifi)
    """
    def __repr__(self) -> str:
        ...
    @property
    def distance_m(self) -> float:
        """
        link distance, metres
        """
    @property
    def loss(self) -> float:
        """
        probability that a copy is lost, from the SNR
        """
    @property
    def path_loss_db(self) -> float:
        """
        log-distance path loss plus the walls, dB
        """
    @property
    def routed(self) -> bool:
        """
        on the grid, within wifi_max_range_m and loss < wifi_cutoff_loss
        """
    @property
    def snr_db(self) -> float:
        """
        transmit power - path loss - noise floor, dB
        """
    @property
    def walls(self) -> int:
        """
        runs of occupied truth cells on the straight ray (counted while the link could still be routed: 0 out of reach, at most one more than it can take)
        """
class PathOptions:
    """
    Traversability options for path search
    """
    def __init__(self, unknown_passable: bool = True, inflation_penalty: typing.SupportsFloat | typing.SupportsIndex = 4.0) -> None:
        """
        unknown_passable: unknown cells traversable; inflation_penalty: extra cost factor (>= 0, unitless)
        """
    def __repr__(self) -> str:
        ...
    @property
    def inflation_penalty(self) -> float:
        """
        a step into an inflated cell costs (1 + inflation_penalty) x its length (unitless)
        """
    @inflation_penalty.setter
    def inflation_penalty(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def keep_paths(self) -> bool:
        """
        distance_field only: keep predecessors (False: the same distances, faster)
        """
    @keep_paths.setter
    def keep_paths(self, arg0: bool) -> None:
        ...
    @property
    def max_cost_m(self) -> float:
        """
        distance_field only: cells farther than this path length (m) are reported unreachable
        """
    @max_cost_m.setter
    def max_cost_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def unknown_passable(self) -> bool:
        """
        unknown cells are traversable
        """
    @unknown_passable.setter
    def unknown_passable(self, arg0: bool) -> None:
        ...
class PathPlanner:
    """
    A*/Dijkstra on an 8-connected belief map; reuses buffers across calls
    """
    def __init__(self) -> None:
        ...
    def distance_field(self, belief: OccupancyGrid, inflated: typing.Annotated[numpy.typing.ArrayLike, numpy.uint8], start: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], options: PathOptions = ...) -> numpy.typing.NDArray[numpy.float32]:
        """
        Dijkstra cost-to-go (m) from start (m) as a (height, width) float32 array, row 0 = lowest y; inf = unreachable
        """
    def plan(self, belief: OccupancyGrid, inflated: typing.Annotated[numpy.typing.ArrayLike, numpy.uint8], start: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], goal: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], options: PathOptions = ...) -> list[tuple[float, float]] | None:
        """
        A* from start to goal (m): list of (x, y) cell centres (m) after the start cell, or None if unreachable
        """
class FrontierCluster:
    """
    An 8-connected component of frontier cells
    """
    def __repr__(self) -> str:
        ...
    @property
    def cells(self) -> list[int]:
        """
        linear cell indices, ascending
        """
    @property
    def centroid(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        mean of the cell centres, metres
        """
    @property
    def nearest_cell_to_centroid(self) -> int:
        """
        linear index of the member cell closest to the centroid
        """
class CoverageTracker:
    """
    exact team coverage and lifetime overlap on the truth's explorable cells
    """
    def __init__(self, explorable: typing.Annotated[numpy.typing.ArrayLike, numpy.uint8], num_robots: typing.SupportsInt | typing.SupportsIndex) -> None:
        """
        explorable: (height, width) mask, row 0 = lowest y
        """
    def first_count(self, robot: typing.SupportsInt | typing.SupportsIndex) -> int:
        """
        explorable cells the robot observed before any other robot
        """
    def first_late_counts(self, num_robots: typing.SupportsInt | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.int64]:
        """
        (2, num_robots) array: first_count and late_count of robots 0..num_robots-1
        """
    def late_count(self, robot: typing.SupportsInt | typing.SupportsIndex) -> int:
        """
        explorable cells the robot observed after another robot had (its overlap)
        """
    def mark(self, cells: typing.Annotated[numpy.typing.ArrayLike, numpy.int32], robot: typing.SupportsInt | typing.SupportsIndex) -> None:
        """
        count cells (flat indices) robot's own sensor observed
        """
    @property
    def coverage(self) -> float:
        """
        covered fraction of the explorable cells
        """
    @property
    def covered_count(self) -> int:
        """
        cells covered
        """
    @property
    def explorable_count(self) -> int:
        """
        explorable cells
        """
    @property
    def overlap(self) -> float:
        """
        fraction of covered cells observed by two or more robots
        """
class ThresholdCrossing:
    """
    the first time a coverage series reaches a threshold, interpolated within the step
    """
    def __init__(self, threshold: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        threshold: fraction in (0, 1]
        """
    def update(self, before: typing.SupportsFloat | typing.SupportsIndex, after: typing.SupportsFloat | typing.SupportsIndex, time_s: typing.SupportsFloat | typing.SupportsIndex, dt_s: typing.SupportsFloat | typing.SupportsIndex) -> bool:
        """
        coverage went from before to after over the step ending at time_s (s) of length dt_s; True the first time the threshold is reached
        """
    @property
    def reached(self) -> bool:
        """
        reached yet
        """
    @property
    def threshold(self) -> float:
        """
        fraction
        """
    @property
    def time_s(self) -> typing.Any:
        """
        the crossing instant, seconds, or None
        """
class PpiParams:
    """
    Probabilistic Peer Intent field and penalty (docs/design.md section 2)
    """
    @staticmethod
    def param_fields() -> list:
        """
        the listed fields, in order: [{name, unit, doc, check}] (one member list drives the attributes, validation and the dexplored keys)
        """
    def __init__(self) -> None:
        ...
    def validate(self) -> None:
        """
        raises ValueError naming the first out-of-range field
        """
    @property
    def enabled(self) -> bool:
        """
        apply the penalty (set by the +ppi methods), bool
        """
    @enabled.setter
    def enabled(self, arg0: bool) -> None:
        ...
    @property
    def exposure_steps(self) -> str:
        """
        C sums P over: trajectory (every simulated step after the root, as IG) or rollout (the random steps only); must be one of trajectory or rollout
        """
    @exposure_steps.setter
    def exposure_steps(self, arg0: str) -> None:
        ...
    @property
    def fresh_s(self) -> float:
        """
        plans older than this (T_c) are ignored, seconds; must be >= 0
        """
    @fresh_s.setter
    def fresh_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def from_start(self) -> bool:
        """
        support also from the peer's start position (false: future waypoints only, the seed), bool
        """
    @from_start.setter
    def from_start(self, arg0: bool) -> None:
        ...
    @property
    def lambda_ppi(self) -> float:
        """
        R = IG - lambda_ppi * C, known fraction per unit exposure; must be >= 0
        """
    @lambda_ppi.setter
    def lambda_ppi(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def lambda_s(self) -> float:
        """
        future-step decay exp(-lambda_s k), per segment; must be >= 0
        """
    @lambda_s.setter
    def lambda_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def sigma_m(self) -> float:
        """
        Gaussian width sigma, metres; must be positive
        """
    @sigma_m.setter
    def sigma_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def spacing_m(self) -> float:
        """
        interpolation spacing dp along plans, metres; must be positive
        """
    @spacing_m.setter
    def spacing_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def truncate_sigmas(self) -> float:
        """
        rasterisation cut-off radius, sigmas; must be in [1, 10]
        """
    @truncate_sigmas.setter
    def truncate_sigmas(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class PpiField:
    """
    PPI field P(x) in [0, 1] rasterised at cell centres
    """
    def __init__(self, params: PpiParams = ...) -> None:
        ...
    def at(self, p: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> float:
        """
        P at the cell containing p (m); 0 outside
        """
    def build(self, geometry: GridGeometry, plans: collections.abc.Sequence[PeerPlan], self_id: typing.SupportsInt | typing.SupportsIndex, now_s: typing.SupportsFloat | typing.SupportsIndex) -> int:
        """
        rasterise from the fresh peer plans at now_s (s); returns the number of plans used
        """
    def values(self) -> numpy.typing.NDArray[numpy.float32]:
        """
        the field as a (height, width) float32 array, row 0 = lowest y
        """
    @property
    def plans_used(self) -> int:
        """
        fresh peer plans in the field
        """
class GoalIntentParams:
    """
    goal-level intent: what a robot claims and how it counts peers' claims (docs/design.md, "Goal-level intent")
    """
    @staticmethod
    def param_fields() -> list:
        """
        the listed fields, in order: [{name, unit, doc, check}] (one member list drives the attributes, validation and the dexplored keys)
        """
    def __init__(self) -> None:
        ...
    def validate(self) -> None:
        """
        raises ValueError naming the first out-of-range field
        """
    @property
    def claim_radius_m(self) -> float:
        """
        radius of the disc each claimed point claims; 0 = lidar range, metres; must be in [0, 100]
        """
    @claim_radius_m.setter
    def claim_radius_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def enabled(self) -> bool:
        """
        share and count intents (set by the +gi methods), bool
        """
    @enabled.setter
    def enabled(self, arg0: bool) -> None:
        ...
    @property
    def fresh_s(self) -> float:
        """
        intents of plans older than this (T_c) are ignored, seconds; must be >= 0
        """
    @fresh_s.setter
    def fresh_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_points(self) -> int:
        """
        claimed points sent at most, count; must be in [1, 64]
        """
    @max_points.setter
    def max_points(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def mode(self) -> str:
        """
        hard (a claim holds in every rollout) or soft (in a fraction weight of them); must be one of hard or soft
        """
    @mode.setter
    def mode(self, arg0: str) -> None:
        ...
    @property
    def reach_m(self) -> float:
        """
        clusters with a cell this close to a waypoint of the plan are claimed; 0 = lidar range, metres; must be in [0, 100]
        """
    @reach_m.setter
    def reach_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def region(self) -> str:
        """
        disc (unknown cells within claim_radius_m of the points count as seen) or frontier (claimed frontier cells are struck from frontier actions and the fallback); must be one of disc or frontier
        """
    @region.setter
    def region(self, arg0: str) -> None:
        ...
    @property
    def relayed_weight(self) -> float:
        """
        a relayed intent counts with this factor of a direct one (0: direct only), unitless; must be in [0, 1]
        """
    @relayed_weight.setter
    def relayed_weight(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def weight(self) -> float:
        """
        soft claims: share of rollouts a claim holds in, unitless; must be in (0, 1]
        """
    @weight.setter
    def weight(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def yield_rule(self) -> str:
        """
        closer (a point counts if the claimant's plan passes nearer to it than this robot is) or always; must be one of closer or always
        """
    @yield_rule.setter
    def yield_rule(self, arg0: str) -> None:
        ...
class ChannelNames:
    """
    a team's LCM channel names, <prefix><robot>_<NAME>
    """
    @staticmethod
    def parse(channel: str) -> typing.Any:
        """
        any team's channel as {prefix, robot, name, transmitter} (name POSE, ..., TX_PLAN, RX_PLAN, ...; transmitter -1 unless RX), or None
        """
    def __init__(self, prefix: str = 'DX') -> None:
        ...
    def belief(self, robot: typing.SupportsInt | typing.SupportsIndex) -> str:
        ...
    def belief_pattern(self) -> str:
        ...
    def goal(self, robot: typing.SupportsInt | typing.SupportsIndex) -> str:
        ...
    def goal_pattern(self) -> str:
        ...
    def goal_result(self, robot: typing.SupportsInt | typing.SupportsIndex) -> str:
        ...
    def local_map(self, robot: typing.SupportsInt | typing.SupportsIndex) -> str:
        ...
    def pose(self, robot: typing.SupportsInt | typing.SupportsIndex) -> str:
        ...
    def radio_tick(self, receiver: typing.SupportsInt | typing.SupportsIndex) -> str:
        """
        <prefix><receiver>_RADIO_TICK: lockstep, the radio delivered everything for the receiver's tick
        """
    def robot_io_pattern(self) -> str:
        """
        every robot's own POSE, SCAN, LOCAL_MAP, GOAL and GOAL_RESULT (robot side only)
        """
    def rx(self, receiver: typing.SupportsInt | typing.SupportsIndex, transmitter: typing.SupportsInt | typing.SupportsIndex, kind: str) -> str:
        """
        <prefix><receiver>_RX<transmitter>_<KIND>: the transmission as the receiver got it
        """
    def rx_pattern(self) -> str:
        """
        LCM subscription pattern of every robot's RX channels
        """
    def scan(self, robot: typing.SupportsInt | typing.SupportsIndex) -> str:
        ...
    def status(self, robot: typing.SupportsInt | typing.SupportsIndex) -> str:
        ...
    def status_pattern(self) -> str:
        ...
    def tx(self, robot: typing.SupportsInt | typing.SupportsIndex, kind: str) -> str:
        """
        <prefix><robot>_TX_<KIND>, kind PLAN, MAP or BEACON
        """
    def tx_pattern(self) -> str:
        """
        LCM subscription pattern of every robot's TX channels
        """
    @property
    def prefix(self) -> str:
        ...
class RadioKind:
    """
    what travels over the robots' radio
    
    Members:
    
      PLAN
    
      MAP
    
      BEACON
    """
    BEACON: typing.ClassVar[RadioKind]
    MAP: typing.ClassVar[RadioKind]
    PLAN: typing.ClassVar[RadioKind]
    __members__: typing.ClassVar[dict[str, RadioKind]]
    @typing.overload
    def __eq__(self, other: RadioKind) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: RadioKind) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class RelayContext:
    """
    what a relay policy sees when a robot publishes
    """
    def __init__(self) -> None:
        ...
    @property
    def has_own_plan(self) -> bool:
        """
        False before the robot's first decision
        """
    @has_own_plan.setter
    def has_own_plan(self, arg0: bool) -> None:
        ...
    @property
    def neighbors(self) -> list[int]:
        """
        robots that will receive this publish
        """
    @neighbors.setter
    def neighbors(self, arg0: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex]) -> None:
        ...
    @property
    def own_plan(self) -> PeerPlan:
        """
        this publish's own plan (hop_count 0)
        """
    @own_plan.setter
    def own_plan(self, arg0: PeerPlan) -> None:
        ...
    @property
    def publish_period_s(self) -> float:
        """
        time since the previous publish, seconds
        """
    @publish_period_s.setter
    def publish_period_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def robot_id(self) -> int:
        """
        the publishing robot
        """
    @robot_id.setter
    def robot_id(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def stored(self) -> list[PeerPlan]:
        """
        newest held plan per other source (list of PeerPlan, source order); indices for RelayChoice
        """
    @stored.setter
    def stored(self, arg0: collections.abc.Sequence[PeerPlan]) -> None:
        ...
    @property
    def time_s(self) -> float:
        """
        sim time, seconds
        """
    @time_s.setter
    def time_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class RelayChoice:
    """
    send_own: send the own plan; relay: indices into RelayContext.stored
    """
    def __init__(self, send_own: bool = True, relay: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex] = []) -> None:
        ...
    @property
    def relay(self) -> list[int]:
        """
        indices into RelayContext.stored to forward, in order
        """
    @relay.setter
    def relay(self, arg0: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex]) -> None:
        ...
    @property
    def send_own(self) -> bool:
        """
        send the own plan
        """
    @send_own.setter
    def send_own(self, arg0: bool) -> None:
        ...
class RelayPolicy:
    """
    relay policy base class: subclass it and implement select(ctx) (and optionally name())
    """
    def __init__(self) -> None:
        ...
    def name(self) -> str:
        """
        policy name
        """
    def select(self, ctx: RelayContext) -> RelayChoice:
        """
        RelayChoice (or a list of indices into ctx.stored) for one robot's publish
        """
class OneHopRelay(RelayPolicy):
    """
    own plan only (dmce, dmce+ppi)
    """
    def __init__(self) -> None:
        ...
class FloodLatestRelay(RelayPolicy):
    """
    own plan and every stored plan (the paper's MH)
    """
    def __init__(self) -> None:
        ...
class HopLimitedRelay(RelayPolicy):
    """
    own plan and stored plans with hop_count < hop_limit (at most hop_limit relays)
    """
    def __init__(self, hop_limit: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def hop_limit(self) -> int:
        """
        maximum relays of a plan, count
        """
class ByteBudgetRelay(RelayPolicy):
    """
    token bucket of bytes_per_s per robot: own plan first, then the freshest stored plans
    """
    def __init__(self, bytes_per_s: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def bytes_per_s(self) -> float:
        """
        broadcast budget, bytes per second
        """
class AdaptiveGossipRelay(RelayPolicy):
    """
    own plan, and each stored plan with probability min(1, relayers / neighbours) (a hash of robot, source and sequence): dense clusters relay each plan about `relayers` times, sparse chains flood
    """
    @staticmethod
    def draw(robot: typing.SupportsInt | typing.SupportsIndex, source: typing.SupportsInt | typing.SupportsIndex, sequence: typing.SupportsInt | typing.SupportsIndex) -> float:
        """
        the draw in [0, 1) for `robot` relaying `sequence` of `source` (relayed if < the probability)
        """
    def __init__(self, relayers: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def relayers(self) -> float:
        """
        expected relays per neighbourhood, count
        """
class StoreMode:
    """
    storage rule of received plans
    
    Members:
    
      BUFFER_PER_SOURCE
    
      LATEST_PER_SOURCE
    """
    BUFFER_PER_SOURCE: typing.ClassVar[StoreMode]
    LATEST_PER_SOURCE: typing.ClassVar[StoreMode]
    __members__: typing.ClassVar[dict[str, StoreMode]]
    @typing.overload
    def __eq__(self, other: StoreMode) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: StoreMode) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class PlanGossip:
    """
    in-process plan exchange of the DMCE family (real LCM bytes)
    """
    def __init__(self, params: GossipParams, store: StoreMode, global_delivery: bool, num_robots: typing.SupportsInt | typing.SupportsIndex, relay: RelayPolicy = None, map: GridGeometry = None) -> None:
        """
        params: GossipParams; relay: a RelayPolicy (None: one-hop); map: reject waypoints outside it
        """
    def exchange(self, time_s: typing.SupportsFloat | typing.SupportsIndex, neighbors: collections.abc.Sequence[collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex]], own_plans: collections.abc.Sequence[collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]]]) -> None:
        """
        publish if a period has elapsed: neighbors[i] = robots i hears, own_plans[i] = list of (x, y) metres
        """
    def plans_for(self, robot: typing.SupportsInt | typing.SupportsIndex, time_s: typing.SupportsFloat | typing.SupportsIndex) -> list[PeerPlan]:
        """
        the plans robot holds at time_s (s) under the store rule (list of PeerPlan)
        """
    def receive(self, receiver: typing.SupportsInt | typing.SupportsIndex, transmitter: typing.SupportsInt | typing.SupportsIndex, data: bytes, time_s: typing.SupportsFloat | typing.SupportsIndex) -> str:
        """
        hand raw bytes to a robot as if transmitter sent them at time_s (s); returns the reject reason or "none"
        """
    def set_map_geometry(self, map: GridGeometry) -> None:
        """
        reject received waypoints outside map
        """
    def set_relay_policy(self, relay: RelayPolicy) -> None:
        """
        replace the relay policy (None: one-hop)
        """
    def stats(self) -> dict:
        """
        totals: messages, bytes, accepted (new / relayed), rejected by reason
        """
    @property
    def relay_policy_name(self) -> str:
        """
        name of the relay policy in use
        """
class DecisionRecord:
    """
    one planner decision with its reasons
    """
    @property
    def best_gain_m2(self) -> float:
        """
        MCTS: highest mean gain of any root branch, m^2
        """
    @property
    def best_penalty_m2(self) -> float:
        """
        MCTS: that branch's mean PPI penalty, m^2
        """
    @property
    def branches(self) -> list:
        """
        MCTS: every visited root branch at the decision: end (m), mean gain_m2, mean penalty_m2, visits
        """
    @property
    def gain_m2(self) -> float:
        """
        expected newly known area of the chosen plan, m^2
        """
    @property
    def goal(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        goal, metres
        """
    @property
    def goal_distance_m(self) -> float:
        """
        straight line from the robot, metres
        """
    @property
    def kind(self) -> str:
        """
        displacement, frontier, fallback or none (no goal)
        """
    @property
    def penalty_m2(self) -> float:
        """
        MCTS: mean PPI penalty lambda*C of the chosen branch, m^2 (0 without PPI)
        """
    @property
    def ppi_changed(self) -> bool:
        """
        MCTS with PPI: the branch chosen by value is not the best-gain one
        """
    @property
    def reason(self) -> str:
        """
        for fallbacks: low_gain or no_branch; else empty
        """
    @property
    def time_s(self) -> float:
        """
        sim time of the decision, seconds
        """
class RolloutRecord:
    """
    one MCTS rollout's information gain and PPI exposure
    """
    @property
    def exposure(self) -> float:
        """
        C: the sum of P over the rollout's steps
        """
    @property
    def gain_m2(self) -> float:
        """
        IG, m^2
        """
    @property
    def penalty_m2(self) -> float:
        """
        lambda_PPI * C, m^2
        """
    @property
    def time_s(self) -> float:
        """
        sim time, seconds
        """
class FrontierParams:
    """
    greedy nearest-frontier baseline
    """
    @staticmethod
    def param_fields() -> list:
        """
        the listed fields, in order: [{name, unit, doc, check}] (one member list drives the attributes, validation and the dexplored keys)
        """
    def __init__(self) -> None:
        ...
    @property
    def min_cluster_cells(self) -> int:
        """
        ignore frontier clusters smaller than this, cells
        """
    @min_cluster_cells.setter
    def min_cluster_cells(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def replan_period_s(self) -> float:
        """
        re-choose the goal this often, seconds
        """
    @replan_period_s.setter
    def replan_period_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class MctsParams:
    """
    MCTS / DMCE planner (docs/design.md Appendix A)
    """
    @staticmethod
    def param_fields() -> list:
        """
        the listed fields, in order: [{name, unit, doc, check}] (one member list drives the attributes, validation and the dexplored keys)
        """
    def __init__(self) -> None:
        ...
    def validate(self) -> None:
        """
        raises ValueError naming the first out-of-range field
        """
    @property
    def action_length_m(self) -> float:
        """
        displacement length; 0 = 12 belief cells (6 m at 0.5 m, 3 m at 0.25 m), metres; must be >= 0
        """
    @action_length_m.setter
    def action_length_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def action_overhead_s(self) -> float:
        """
        action duration = this + distance / speed, seconds; must be >= 0
        """
    @action_overhead_s.setter
    def action_overhead_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def actions_per_node(self) -> int:
        """
        displacement actions sampled per node, count; must be in [1, 64]
        """
    @actions_per_node.setter
    def actions_per_node(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def exploration_c(self) -> float:
        """
        UCB exploration constant c, unitless; must be >= 0
        """
    @exploration_c.setter
    def exploration_c(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def fallback_gain(self) -> str:
        """
        fallback when this gain is below min_gain_m2: chosen (the chosen branch's, DMCE) or best (any root branch's); must be one of chosen or best
        """
    @fallback_gain.setter
    def fallback_gain(self, arg0: str) -> None:
        ...
    @property
    def fallback_min_distance_m(self) -> float:
        """
        the fallback frontier is at least this far (path length), metres; must be >= 0
        """
    @fallback_min_distance_m.setter
    def fallback_min_distance_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def frontier_actions(self) -> int:
        """
        root actions to the nearest frontier-cluster centroids, count; must be in [0, 64]
        """
    @frontier_actions.setter
    def frontier_actions(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def gain_discount(self) -> float:
        """
        gain discounted by this^t (t in seconds), unitless; must be in (0, 1]
        """
    @gain_discount.setter
    def gain_discount(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gamma(self) -> float:
        """
        discount of the UCT statistics per visit, unitless; must be in (0, 1]
        """
    @gamma.setter
    def gamma(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_plan_waypoints(self) -> int:
        """
        longest shared plan incl. start, count; must be in [2, 64]
        """
    @max_plan_waypoints.setter
    def max_plan_waypoints(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def max_turn_deg(self) -> float:
        """
        below the root, actions within +- this of the node's heading, degrees; must be in (0, 180]
        """
    @max_turn_deg.setter
    def max_turn_deg(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_displacement_fraction(self) -> float:
        """
        a cut-short root displacement keeps at least this fraction of the action length, unitless; must be in (0, 1]
        """
    @min_displacement_fraction.setter
    def min_displacement_fraction(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_gain_m2(self) -> float:
        """
        best plan's expected new area below this falls back to the nearest frontier, m^2; must be finite
        """
    @min_gain_m2.setter
    def min_gain_m2(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_root_visits(self) -> int:
        """
        a decision tops up iterations to this many root visits, count; must be in [1, 1000000]
        """
    @min_root_visits.setter
    def min_root_visits(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def peer_fresh_s(self) -> float:
        """
        peer plans this young count as fresh (freshest-plan replay, diagnostics), seconds; must be >= 0
        """
    @peer_fresh_s.setter
    def peer_fresh_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def peer_replay(self) -> str:
        """
        "" (the method's own), buffer (DMCE: one of the last plans per peer, any age) or freshest (newest per source within T_c); must be one of "" (the method's own), buffer or freshest
        """
    @peer_replay.setter
    def peer_replay(self, arg0: str) -> None:
        ...
    @property
    def reachable_root_actions(self) -> bool:
        """
        root actions end on reachable known-free cells, durations by path length (false: DMCE's straight lines through unknown space), bool
        """
    @reachable_root_actions.setter
    def reachable_root_actions(self, arg0: bool) -> None:
        ...
    @property
    def replan_exhausted_goals(self) -> bool:
        """
        decide again once nothing unknown is left in sensor range of the goal (false: DMCE, drive on to the goal), bool
        """
    @replan_exhausted_goals.setter
    def replan_exhausted_goals(self, arg0: bool) -> None:
        ...
    @property
    def reuse_tolerance_m(self) -> float:
        """
        the tree is reused if the robot is this close to its root, metres; must be >= 0
        """
    @reuse_tolerance_m.setter
    def reuse_tolerance_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rollout_beams(self) -> int:
        """
        beams of the simulated rollout sensor, count; must be in [1, 100000]
        """
    @rollout_beams.setter
    def rollout_beams(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def rollout_depth(self) -> int:
        """
        random displacements after the new node, count; must be in [0, 100]
        """
    @rollout_depth.setter
    def rollout_depth(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def rollout_log_limit(self) -> int:
        """
        keep IG and exposure of up to this many rollouts, count; must be in [0, 100000000]
        """
    @rollout_log_limit.setter
    def rollout_log_limit(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def rollout_range_m(self) -> float:
        """
        simulated sensor range; 0 = the robot's lidar range, metres; must be >= 0
        """
    @rollout_range_m.setter
    def rollout_range_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def sample_attempts(self) -> int:
        """
        tries per random displacement, count; must be in [1, 1000]
        """
    @sample_attempts.setter
    def sample_attempts(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def sibling_min_sep_deg(self) -> float:
        """
        minimum angle between sibling actions, degrees; must be in [0, 180)
        """
    @sibling_min_sep_deg.setter
    def sibling_min_sep_deg(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def think_period_s(self) -> float:
        """
        think in batches this often, with the iterations granted since (0 = every step), seconds; must be in [0, 10]
        """
    @think_period_s.setter
    def think_period_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def value_area_m2(self) -> float:
        """
        newly known area worth a value of 1; 0 = the belief map's area (value = known fraction of the own map, as the seed and DMCE), m^2; must be >= 0
        """
    @value_area_m2.setter
    def value_area_m2(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class RrtParams:
    """
    RRT frontier exploration (Umari & Mukhopadhyay 2017)
    """
    @staticmethod
    def param_fields() -> list:
        """
        the listed fields, in order: [{name, unit, doc, check}] (one member list drives the attributes, validation and the dexplored keys)
        """
    def __init__(self) -> None:
        ...
    def validate(self) -> None:
        """
        raises ValueError naming the first out-of-range field
        """
    @property
    def bandwidth_m(self) -> float:
        """
        mean-shift bandwidth of the point filter, metres; must be positive
        """
    @bandwidth_m.setter
    def bandwidth_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def bucket_m(self) -> float:
        """
        nearest-vertex bucket size of the trees, metres; must be positive
        """
    @bucket_m.setter
    def bucket_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def decide_iterations(self) -> int:
        """
        extra iterations (local + global extension) per decision, count; must be >= 0
        """
    @decide_iterations.setter
    def decide_iterations(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def drop_gain_m2(self) -> float:
        """
        see drop_radius_m, square metres; must be >= 0
        """
    @drop_gain_m2.setter
    def drop_gain_m2(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def drop_radius_m(self) -> float:
        """
        a point is dropped when the unknown area within this falls below drop_gain_m2, metres; must be positive
        """
    @drop_radius_m.setter
    def drop_radius_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def global_eta_m(self) -> float:
        """
        global tree step eta, metres; must be positive
        """
    @global_eta_m.setter
    def global_eta_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def goal_tolerance_m(self) -> float:
        """
        a goal this close counts as reached, metres; must be >= 0
        """
    @goal_tolerance_m.setter
    def goal_tolerance_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def hysteresis_gain(self) -> float:
        """
        gain multiplier near the current goal, unitless; must be >= 0
        """
    @hysteresis_gain.setter
    def hysteresis_gain(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def hysteresis_radius_m(self) -> float:
        """
        points this close to the current goal get the hysteresis gain, metres; must be >= 0
        """
    @hysteresis_radius_m.setter
    def hysteresis_radius_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def inflation_penalty(self) -> float:
        """
        path cost factor inside the inflation band, unitless; must be >= 0
        """
    @inflation_penalty.setter
    def inflation_penalty(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def info_multiplier(self) -> float:
        """
        revenue = gain [m^2] x this - path cost [m], unitless; must be >= 0
        """
    @info_multiplier.setter
    def info_multiplier(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def info_radius_m(self) -> float:
        """
        information gain = unknown area within this, metres; must be positive
        """
    @info_radius_m.setter
    def info_radius_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def local_eta_m(self) -> float:
        """
        local tree step eta, metres; must be positive
        """
    @local_eta_m.setter
    def local_eta_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_raw_points(self) -> int:
        """
        cap on detections between two filter runs, count; must be >= 1
        """
    @max_raw_points.setter
    def max_raw_points(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def replan_period_s(self) -> float:
        """
        decide again at least this often, seconds; must be >= 0
        """
    @replan_period_s.setter
    def replan_period_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class MmpfParams:
    """
    multi-robot multi-target potential field (SMMR-Explore), metric units
    """
    @staticmethod
    def param_fields() -> list:
        """
        the listed fields, in order: [{name, unit, doc, check}] (one member list drives the attributes, validation and the dexplored keys)
        """
    def __init__(self) -> None:
        ...
    def validate(self) -> None:
        """
        raises ValueError naming the first out-of-range field
        """
    @property
    def cluster_radius_m(self) -> float:
        """
        frontier cells within this of a seed form one target, metres; must be >= 0
        """
    @cluster_radius_m.setter
    def cluster_radius_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def descent_length_m(self) -> float:
        """
        descend round(this / resolution) 4-neighbour steps, metres; must be positive
        """
    @descent_length_m.setter
    def descent_length_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def eight_connected_wavefront(self) -> bool:
        """
        wave-front over 8 instead of 4 neighbours, bool
        """
    @eight_connected_wavefront.setter
    def eight_connected_wavefront(self, arg0: bool) -> None:
        ...
    @property
    def gain_k(self) -> float:
        """
        K, attraction weight of -K gain / d, unitless; must be >= 0
        """
    @gain_k.setter
    def gain_k(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def goal_tolerance_m(self) -> float:
        """
        a committed target this close counts as reached, metres; must be >= 0
        """
    @goal_tolerance_m.setter
    def goal_tolerance_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def interference_radius_m(self) -> float:
        """
        teammates within this add (r - d) to the potential, metres; must be >= 0
        """
    @interference_radius_m.setter
    def interference_radius_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def min_distance_m(self) -> float:
        """
        wave-front distance d clamped to >= this, metres; must be positive
        """
    @min_distance_m.setter
    def min_distance_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def replan_period_s(self) -> float:
        """
        decision period, seconds; must be >= 0
        """
    @replan_period_s.setter
    def replan_period_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def revisit_penalty(self) -> float:
        """
        weight of one recent own position, potential units; must be >= 0
        """
    @revisit_penalty.setter
    def revisit_penalty(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def revisit_radius_m(self) -> float:
        """
        a recent position penalises cells within this (linear fall-off), metres; must be positive
        """
    @revisit_radius_m.setter
    def revisit_radius_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def revisit_window_s(self) -> float:
        """
        own positions are remembered this long, seconds; must be >= 0
        """
    @revisit_window_s.setter
    def revisit_window_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class MarvelParams:
    """
    learned baseline: policy file and candidate-viewpoint graph
    """
    @staticmethod
    def param_fields() -> list:
        """
        the listed fields, in order: [{name, unit, doc, check}] (one member list drives the attributes, validation and the dexplored keys)
        """
    def __init__(self) -> None:
        ...
    def validate(self) -> None:
        """
        raises ValueError naming the first out-of-range field
        """
    @property
    def gain_beams(self) -> int:
        """
        beams of the scan that counts a node's unknown area, count; must be in [8, 3600]
        """
    @gain_beams.setter
    def gain_beams(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def local_radius_m(self) -> float:
        """
        viewpoints are searched within this path length first (the whole map if no frontier is that close), metres; must be positive
        """
    @local_radius_m.setter
    def local_radius_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_nodes(self) -> int:
        """
        padded size K of the candidate graph, count; must be in [2, 256]
        """
    @max_nodes.setter
    def max_nodes(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def min_cluster_cells(self) -> int:
        """
        frontier clusters smaller than this give no viewpoint, cells; must be >= 1
        """
    @min_cluster_cells.setter
    def min_cluster_cells(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def node_spacing_m(self) -> float:
        """
        minimum spacing of frontier viewpoints, metres; must be positive
        """
    @node_spacing_m.setter
    def node_spacing_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def replan_period_s(self) -> float:
        """
        decide again this often, seconds; must be positive
        """
    @replan_period_s.setter
    def replan_period_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def ring_nodes(self) -> int:
        """
        local nodes on a circle around the robot, count; must be in [0, 64]
        """
    @ring_nodes.setter
    def ring_nodes(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def ring_radius_m(self) -> float:
        """
        radius of the local circle, metres; must be positive
        """
    @ring_radius_m.setter
    def ring_radius_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def weights(self) -> str:
        """
        policy file (.npz); empty = the shipped policy, path
        """
    @weights.setter
    def weights(self, arg0: str) -> None:
        ...
class MethodParams:
    """
    parameters of every method, by group
    """
    def __init__(self) -> None:
        ...
    @property
    def frontier(self) -> FrontierParams:
        """
        frontier baseline
        """
    @frontier.setter
    def frontier(self, arg0: FrontierParams) -> None:
        ...
    @property
    def gi(self) -> GoalIntentParams:
        """
        goal-level intent (GoalIntentParams; enabled by the method)
        """
    @gi.setter
    def gi(self, arg0: GoalIntentParams) -> None:
        ...
    @property
    def gossip(self) -> GossipParams:
        """
        plan exchange (GossipParams)
        """
    @gossip.setter
    def gossip(self, arg0: GossipParams) -> None:
        ...
    @property
    def marvel(self) -> MarvelParams:
        """
        learned baseline (MarvelParams)
        """
    @marvel.setter
    def marvel(self, arg0: MarvelParams) -> None:
        ...
    @property
    def mcts(self) -> MctsParams:
        """
        MCTS / DMCE planner (MctsParams)
        """
    @mcts.setter
    def mcts(self, arg0: MctsParams) -> None:
        ...
    @property
    def mmpf(self) -> MmpfParams:
        """
        mmpf baseline (MmpfParams)
        """
    @mmpf.setter
    def mmpf(self, arg0: MmpfParams) -> None:
        ...
    @property
    def ppi(self) -> PpiParams:
        """
        PPI penalty (PpiParams; enabled by the method)
        """
    @ppi.setter
    def ppi(self, arg0: PpiParams) -> None:
        ...
    @property
    def rrt(self) -> RrtParams:
        """
        rrt baseline (RrtParams)
        """
    @rrt.setter
    def rrt(self, arg0: RrtParams) -> None:
        ...
class MarvelPolicy:
    """
    the MARVEL-style attention policy, Eigen inference of a .npz
    """
    @staticmethod
    def load(path: str) -> MarvelPolicy:
        """
        load a policy file; raises ValueError naming the problem and the fix
        """
    def logits(self, features: typing.Annotated[numpy.typing.ArrayLike, numpy.float32], mask: typing.Annotated[numpy.typing.ArrayLike, numpy.uint8]) -> numpy.typing.NDArray[numpy.float32]:
        """
        node logits (-inf where mask is 0)
        """
    @property
    def hidden(self) -> int:
        """
        hidden width of the network
        """
    @property
    def path(self) -> str:
        """
        the file it was loaded from
        """
class MarvelPlanner:
    """
    a robot's marvel planner inside an Episode (external control)
    """
    def graph(self) -> dict:
        """
        the latest candidate graph: features (K, F), mask (K,), positions, gain_m2, path_m, num_nodes
        """
    def set_action(self, node: typing.SupportsInt | typing.SupportsIndex) -> None:
        """
        choose node `node` of the awaiting graph; raises if nothing awaits or the node is out of range
        """
    @property
    def awaiting(self) -> bool:
        """
        a graph waits for an action
        """
    @property
    def external(self) -> bool:
        """
        True: every decision waits for set_action (the RL environment)
        """
    @external.setter
    def external(self, arg1: bool) -> None:
        ...
class AgentParams:
    """
    every robot's decision loop and exchange (the same in dexplored)
    """
    @staticmethod
    def param_fields() -> list:
        """
        the listed fields, in order: [{name, unit, doc, check}] (one member list drives the attributes, validation and the dexplored keys)
        """
    def __init__(self) -> None:
        ...
    def validate(self) -> None:
        """
        raise ValueError naming the first out-of-range field
        """
    @property
    def beacon_period_s(self) -> float:
        """
        own pose broadcast period, seconds; must be positive
        """
    @beacon_period_s.setter
    def beacon_period_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def goal_tolerance_m(self) -> float:
        """
        the goal counts as reached this close to it or its path's end, metres; must be >= 0
        """
    @goal_tolerance_m.setter
    def goal_tolerance_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def idle_retry_s(self) -> float:
        """
        a robot with no goal asks its planner again after this, seconds; must be >= 0
        """
    @idle_retry_s.setter
    def idle_retry_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def iterations_per_decision(self) -> int:
        """
        extra planner iterations right before every decision, count; must be >= 0
        """
    @iterations_per_decision.setter
    def iterations_per_decision(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def iterations_per_s(self) -> int:
        """
        planner iterations per second of the robot's clock, count; must be >= 0
        """
    @iterations_per_s.setter
    def iterations_per_s(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def map_share_period_s(self) -> float:
        """
        changed map tiles are broadcast this often, seconds; must be positive
        """
    @map_share_period_s.setter
    def map_share_period_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_path_points(self) -> int:
        """
        longest path handed to the controller, points; must be in [1, 8000]
        """
    @max_path_points.setter
    def max_path_points(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def neighbor_timeout_s(self) -> float:
        """
        a peer not heard for this long is out of range, seconds; must be positive
        """
    @neighbor_timeout_s.setter
    def neighbor_timeout_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def refresh_tiles(self) -> int:
        """
        known tiles re-sent per share besides the changed ones, count; must be >= 0
        """
    @refresh_tiles.setter
    def refresh_tiles(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def stuck_timeout_s(self) -> float:
        """
        no progress for this long forces a new decision, seconds; must be positive
        """
    @stuck_timeout_s.setter
    def stuck_timeout_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tile_cells(self) -> int:
        """
        map tiles are tile_cells x tile_cells cells, cells; must be in [4, 200]
        """
    @tile_cells.setter
    def tile_cells(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class AgentGoal:
    """
    the goal output of an agent
    """
    def __init__(self) -> None:
        ...
    @property
    def active(self) -> bool:
        """
        False: stand still
        """
    @active.setter
    def active(self, arg0: bool) -> None:
        ...
    @property
    def goal(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        metres
        """
    @goal.setter
    def goal(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> None:
        ...
    @property
    def path(self) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]]:
        """
        list of points, metres
        """
    @path.setter
    def path(self, arg0: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]]) -> None:
        ...
    @property
    def sequence(self) -> int:
        """
        changes whenever the goal or its path changes
        """
    @sequence.setter
    def sequence(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class BaseParams:
    """
    the simulated base: an ideal point or a differential drive
    """
    @staticmethod
    def param_fields() -> list:
        """
        the listed fields, in order: [{name, unit, doc, check}] (one member list drives the attributes, validation and the dexplored keys)
        """
    def __init__(self) -> None:
        ...
    @property
    def lookahead_m(self) -> float:
        """
        pure pursuit look-ahead distance along the path; 0 = two robot diameters, metres; must be >= 0
        """
    @lookahead_m.setter
    def lookahead_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_angular_accel_rps2(self) -> float:
        """
        largest angular acceleration; 0 = no limit (differential drive only), rad/s^2; must be >= 0
        """
    @max_angular_accel_rps2.setter
    def max_angular_accel_rps2(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_angular_speed_rps(self) -> float:
        """
        largest turn rate; 0 = an ideal point that turns instantly, > 0 = a differential drive with pure pursuit, rad/s; must be >= 0
        """
    @max_angular_speed_rps.setter
    def max_angular_speed_rps(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_linear_accel_mps2(self) -> float:
        """
        largest linear acceleration and deceleration; 0 = no limit (differential drive only), m/s^2; must be >= 0
        """
    @max_linear_accel_mps2.setter
    def max_linear_accel_mps2(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def rotate_in_place_rad(self) -> float:
        """
        heading error above which the base turns on the spot before driving, rad; must be in [0, 3.15]
        """
    @rotate_in_place_rad.setter
    def rotate_in_place_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class LocalizationParams:
    """
    wheel odometry drift and SLAM-like correction
    """
    @staticmethod
    def param_fields() -> list:
        """
        the listed fields, in order: [{name, unit, doc, check}] (one member list drives the attributes, validation and the dexplored keys)
        """
    def __init__(self) -> None:
        ...
    @property
    def correction_period_s(self) -> float:
        """
        a SLAM-like correction (loop closure) resets the estimate to the truth plus a residual this often; 0 = never, seconds; must be >= 0
        """
    @correction_period_s.setter
    def correction_period_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def correction_residual_m(self) -> float:
        """
        std of the position error each correction leaves, metres; must be in [0, 10]
        """
    @correction_residual_m.setter
    def correction_residual_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def correction_residual_rad(self) -> float:
        """
        std of the heading error each correction leaves, rad; must be in [0, 3.15]
        """
    @correction_residual_rad.setter
    def correction_residual_rad(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def odom_distance_noise(self) -> float:
        """
        wheel odometry: std of the distance error per sqrt(metre) driven, m/sqrt(m); must be in [0, 1]
        """
    @odom_distance_noise.setter
    def odom_distance_noise(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def odom_heading_drift(self) -> float:
        """
        wheel odometry: std of the heading error per sqrt(metre) driven, rad/sqrt(m); must be in [0, 1]
        """
    @odom_heading_drift.setter
    def odom_heading_drift(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def odom_turn_noise(self) -> float:
        """
        wheel odometry: std of the heading error per sqrt(radian) turned, rad/sqrt(rad); must be in [0, 1]
        """
    @odom_turn_noise.setter
    def odom_turn_noise(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class EpisodeParams:
    """
    episode loop parameters
    """
    @staticmethod
    def param_fields() -> list:
        """
        the listed fields, in order: [{name, unit, doc, check}] (one member list drives the attributes, validation and the dexplored keys)
        """
    def __init__(self) -> None:
        ...
    def realistic(self) -> bool:
        """
        True iff the robot is a real one in any respect (differential base, drift, imperfect lidar)
        """
    def validate(self) -> None:
        """
        raise ValueError naming the first out-of-range field
        """
    @property
    def agent(self) -> AgentParams:
        """
        every robot's decision loop and exchange (AgentParams)
        """
    @agent.setter
    def agent(self, arg0: AgentParams) -> None:
        ...
    @property
    def base(self) -> BaseParams:
        """
        the simulated base (BaseParams; default an ideal point)
        """
    @base.setter
    def base(self, arg0: BaseParams) -> None:
        ...
    @property
    def dt_s(self) -> float:
        """
        fixed time step, seconds; must be in (0, 1]
        """
    @dt_s.setter
    def dt_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def duration_s(self) -> float:
        """
        time limit, seconds; must be positive
        """
    @duration_s.setter
    def duration_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def localization(self) -> LocalizationParams:
        """
        odometry drift and correction (LocalizationParams; default the true pose)
        """
    @localization.setter
    def localization(self, arg0: LocalizationParams) -> None:
        ...
    @property
    def planning_resolution_m(self) -> float:
        """
        belief-map resolution (planning, scan insertion); 0 = automatic (half the robot diameter, at most 0.5 m, never finer than the map), metres; must be 0 (automatic) or in [0.01, 5]
        """
    @planning_resolution_m.setter
    def planning_resolution_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def radio(self) -> RadioParams:
        """
        radio model
        """
    @radio.setter
    def radio(self, arg0: RadioParams) -> None:
        ...
    @property
    def robot(self) -> RobotParams:
        """
        robot model
        """
    @robot.setter
    def robot(self, arg0: RobotParams) -> None:
        ...
    @property
    def sample_period_s(self) -> float:
        """
        time-series sampling period, seconds; must be positive
        """
    @sample_period_s.setter
    def sample_period_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def start_area_m(self) -> float:
        """
        side of the square start area, metres; must be positive
        """
    @start_area_m.setter
    def start_area_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def stop_coverage(self) -> float:
        """
        stop once coverage >= this, fraction; must be in (0, 1]
        """
    @stop_coverage.setter
    def stop_coverage(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def trajectory_period_s(self) -> float:
        """
        trajectory recording period, seconds; must be positive
        """
    @trajectory_period_s.setter
    def trajectory_period_s(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def transit_width_m(self) -> float:
        """
        metrics: free space in no free disc of this diameter is transit (overlap_transit_share), metres; must be in [0.1, 100]
        """
    @transit_width_m.setter
    def transit_width_m(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class RunParams:
    """
    everything an episode is configured with, as one table: EpisodeParams and MethodParams
    """
    def __init__(self) -> None:
        ...
    def fields(self) -> list:
        """
        every parameter: [{group, name, value, unit, check, doc}], in table order
        """
    def from_text(self, text: str, source: str = 'config') -> None:
        """
        apply config text (what to_text writes); raises ValueError naming source:line and the problem
        """
    def get(self, key: str) -> bool | int | float | str:
        """
        the value of one parameter; raises ValueError for an unknown key
        """
    def groups(self) -> list[str]:
        """
        the parameter groups, in table order
        """
    def has(self, key: str) -> bool:
        """
        whether the table has this key
        """
    def keys(self) -> list[str]:
        """
        every key, in table order
        """
    def load_file(self, path: str) -> None:
        """
        apply a config file
        """
    def set(self, key: str, value: typing.Any) -> None:
        """
        set one parameter, 'group.name' (or a top-level key) = bool, int, float or str; raises ValueError naming the key and the rule (or the known keys)
        """
    def set_text(self, key: str, text: str) -> None:
        """
        set one parameter from its text, as a config file writes it
        """
    def to_text(self) -> str:
        """
        every key with its value, as config text (TOML; numbers read back bit for bit)
        """
    @property
    def episode(self) -> EpisodeParams:
        """
        episode loop, robot, lidar, radio and agent (EpisodeParams)
        """
    @episode.setter
    def episode(self, arg0: EpisodeParams) -> None:
        ...
    @property
    def method(self) -> MethodParams:
        """
        every method's parameters (MethodParams)
        """
    @method.setter
    def method(self, arg0: MethodParams) -> None:
        ...
class Delivery:
    """
    a peer's broadcast as the radio delivered it
    """
    @property
    def data(self) -> bytes:
        """
        the LCM-encoded bytes
        """
    @property
    def kind(self) -> RadioKind:
        """
        RadioKind
        """
    @property
    def transmitter(self) -> int:
        """
        robot that sent it
        """
class TickInput:
    """
    what one robot gets in one tick
    """
    @property
    def angle_increment(self) -> float:
        """
        radians between beams
        """
    @property
    def heading_rad(self) -> float:
        """
        radians
        """
    @property
    def inbox(self) -> list[Delivery]:
        """
        list of Delivery, in delivery order
        """
    @property
    def position(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        metres
        """
    @property
    def range_max(self) -> float:
        """
        metres
        """
    @property
    def range_min(self) -> float:
        """
        metres: shorter readings are no reading
        """
    @property
    def ranges(self) -> list[float]:
        """
        metres per beam (empty: no scan)
        """
    @property
    def scan_origin(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        lidar origin, metres
        """
    @property
    def scan_yaw(self) -> float:
        """
        radians: beam i at scan_yaw + i x angle_increment
        """
    @property
    def utime(self) -> int:
        """
        microseconds
        """
class TickOutput:
    """
    what one robot produced in one tick
    """
    def __init__(self) -> None:
        ...
    def add_message(self, kind: RadioKind, data: bytes) -> None:
        """
        append a broadcast (RadioKind, bytes)
        """
    @property
    def goal(self) -> AgentGoal:
        """
        AgentGoal
        """
    @goal.setter
    def goal(self, arg0: AgentGoal) -> None:
        ...
    @property
    def messages(self) -> list:
        """
        [(RadioKind, bytes)]
        """
class AgentReport:
    """
    a robot's totals for the episode's metrics
    """
    def __init__(self) -> None:
        ...
    @property
    def auth_replayed(self) -> int:
        ...
    @auth_replayed.setter
    def auth_replayed(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def auth_unauthenticated(self) -> int:
        ...
    @auth_unauthenticated.setter
    def auth_unauthenticated(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def auth_wrong_key(self) -> int:
        ...
    @auth_wrong_key.setter
    def auth_wrong_key(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def decisions(self) -> int:
        ...
    @decisions.setter
    def decisions(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def diagnostics(self) -> dict[str, float]:
        """
        planner diagnostics, name -> value
        """
    @diagnostics.setter
    def diagnostics(self, arg0: collections.abc.Mapping[str, typing.SupportsFloat | typing.SupportsIndex]) -> None:
        ...
    @property
    def plans_accepted(self) -> int:
        ...
    @plans_accepted.setter
    def plans_accepted(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def plans_accepted_relayed(self) -> int:
        ...
    @plans_accepted_relayed.setter
    def plans_accepted_relayed(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def plans_rejected(self) -> int:
        ...
    @plans_rejected.setter
    def plans_rejected(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class AgentPort:
    """
    how the world reaches one robot: subclass it and implement send(input) (hand the tick to the robot), collect() -> TickOutput (wait for what it produced), belief() -> OccupancyGrid and report() -> AgentReport; every robot gets send() before any collect()
    """
    def __init__(self) -> None:
        ...
class Episode:
    """
    one deterministic multi-robot exploration episode
    """
    def agent_stopped(self, robot: typing.SupportsInt | typing.SupportsIndex) -> bool:
        """
        stop_agent(robot) was called
        """
    def belief(self, robot: typing.SupportsInt | typing.SupportsIndex) -> OccupancyGrid:
        """
        robot's belief map
        """
    def current_plan(self, robot: typing.SupportsInt | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
        """
        plan the robot would publish now (n, 2), metres
        """
    def decision_log(self, robot: typing.SupportsInt | typing.SupportsIndex) -> list[DecisionRecord]:
        """
        every decision of the robot's planner with its reasons (DecisionRecord); empty for methods that keep none
        """
    def estimated_heading(self, robot: typing.SupportsInt | typing.SupportsIndex) -> float:
        """
        the robot's own estimate of its heading, radians
        """
    def estimated_position(self, robot: typing.SupportsInt | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        the robot's own estimate of its position, metres (the truth unless it drifts)
        """
    def estimated_trajectory(self, robot: typing.SupportsInt | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
        """
        the robot's estimates at the trajectory's times (n, 2), metres; empty for the ideal robot
        """
    def explorable(self) -> numpy.typing.NDArray[numpy.uint8]:
        """
        explorable set as a (height, width) uint8 array, row 0 = lowest y
        """
    def goal(self, robot: typing.SupportsInt | typing.SupportsIndex) -> typing.Any:
        """
        current goal (m) or None
        """
    def heading(self, robot: typing.SupportsInt | typing.SupportsIndex) -> float:
        """
        current heading, radians (counter-clockwise from +x)
        """
    def inbox(self, robot: typing.SupportsInt | typing.SupportsIndex) -> list[Delivery]:
        """
        what the radio delivered for the robot's next tick (list of Delivery)
        """
    def last_plan(self, robot: typing.SupportsInt | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
        """
        latest shared plan (n, 2), metres; empty if the method shares none
        """
    def mcts_root_branches(self, robot: typing.SupportsInt | typing.SupportsIndex) -> typing.Any:
        """
        the robot's MCTS tree now: root position and, per root child (a candidate action), its end, mean gain, mean PPI penalty and mean value (m^2), visits and greedy branch; None without a tree
        """
    def metrics(self) -> dict[str, float]:
        """
        scalar metrics (t90_s/t95_s < 0 when not reached)
        """
    def observers(self) -> numpy.typing.NDArray[numpy.uint64]:
        """
        bitmask of robots whose own sensor observed each cell: (height, width) uint64 up to 64 robots, (height, width, 2) above (bit r % 64 of word r // 64 = robot r)
        """
    def peer_plans(self, robot: typing.SupportsInt | typing.SupportsIndex) -> list[PeerPlan]:
        """
        the peer plans (PeerPlan) robot holds now, after its storage rule; empty if none are shared
        """
    def position(self, robot: typing.SupportsInt | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        current position, metres
        """
    def radio_counters(self) -> dict:
        """
        what the radio carried: {'transmissions'|'copies'|'copy_bytes': {'PLAN'|'MAP'|'BEACON': n}, 'lost': n, 'delivered': n} (copies: one per broadcast and receiver reached, lost ones included)
        """
    def radio_links(self) -> list[tuple[int, int]]:
        """
        robot pairs (i, j), i < j, the radio connects now (within range and line of sight)
        """
    def robot_counters(self, robot: typing.SupportsInt | typing.SupportsIndex) -> dict:
        """
        the robot's agent counters (decisions, map patches, plans sent / relayed / accepted), cumulative; empty for a robot in another process
        """
    def rollout_log(self, robot: typing.SupportsInt | typing.SupportsIndex) -> list[RolloutRecord]:
        """
        the robot's logged MCTS rollouts (RolloutRecord; mcts.rollout_log_limit > 0)
        """
    def run_until(self, t_s: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        step until sim time >= t_s (s) or done
        """
    def start(self, robot: typing.SupportsInt | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        start position, metres
        """
    def step(self) -> None:
        """
        advance one time step
        """
    def stop_agent(self, robot: typing.SupportsInt | typing.SupportsIndex) -> None:
        """
        the robot's agent is gone (a killed daemon): its port is no longer called, its body stands still, and the radio neither reaches it nor carries anything from it
        """
    def team_map(self) -> OccupancyGrid:
        """
        union of all beliefs
        """
    def trajectory(self, robot: typing.SupportsInt | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
        """
        sampled positions (n, 2), metres
        """
    @property
    def belief_geometry(self) -> GridGeometry:
        """
        geometry of every robot's belief map (the planning resolution)
        """
    @property
    def coverage_series(self) -> list[float]:
        """
        coverage at each sample
        """
    @property
    def coverage_tracker(self) -> CoverageTracker:
        """
        the live CoverageTracker (coverage, overlap, per-robot first/late counts)
        """
    @property
    def done(self) -> bool:
        """
        time limit or coverage saturation reached
        """
    @property
    def initial_belief(self) -> OccupancyGrid:
        """
        the belief every robot starts with (cells beyond the truth's extent are walls)
        """
    @property
    def knowledge_series(self) -> list[list[float]]:
        """
        per robot, knowledge at each sample
        """
    @property
    def method(self) -> str:
        """
        the exploration method
        """
    @property
    def num_robots(self) -> int:
        """
        team size
        """
    @property
    def params(self) -> EpisodeParams:
        """
        the episode's parameters (copy)
        """
    @property
    def sample_times(self) -> list[float]:
        """
        time-series sample times, seconds
        """
    @property
    def time_s(self) -> float:
        """
        sim time, seconds
        """
    @property
    def truth(self) -> OccupancyGrid:
        """
        ground-truth grid
        """
class GeneratedWorld:
    """
    A generated ground truth with the defaults that suit it
    """
    def __repr__(self) -> str:
        ...
    @property
    def default_start(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
        """
        centre of the default start area, metres
        """
    @property
    def kind(self) -> str:
        """
        'open', 'forest', 'urban', 'tunnel' or 'indoor'
        """
    @property
    def stats(self) -> dict[str, float]:
        """
        what the generator built, by name (tunnel: junctions, tunnels, loops, caverns; indoor: free_area_m2, rooms, doors, door_width_min_m, door_width_max_m, loops, corridors, corridor_length_m, dead_ends, furniture), counts and metres
        """
    @property
    def suggested_diameter_m(self) -> float:
        """
        robot diameter, metres
        """
    @property
    def suggested_duration_s(self) -> float:
        """
        episode length that suits the world, seconds (suggested_duration_s(kind, size_m))
        """
    @property
    def suggested_speed_mps(self) -> float:
        """
        robot speed, m/s
        """
    @property
    def truth(self) -> OccupancyGrid:
        """
        ground-truth OccupancyGrid (free/occupied only, border occupied)
        """
class DaemonConfig:
    """
    one robot's dexplored config: its own keys, the map grid and the robot's groups
    """
    def __init__(self) -> None:
        ...
    def fields(self) -> list:
        """
        every parameter: [{group, name, value, unit, check, doc}], in table order
        """
    def from_text(self, text: str, source: str = 'config') -> None:
        """
        apply config text (what to_text writes); raises ValueError naming source:line and the problem
        """
    def get(self, key: str) -> bool | int | float | str:
        """
        the value of one parameter; raises ValueError for an unknown key
        """
    def groups(self) -> list[str]:
        """
        the parameter groups, in table order
        """
    def has(self, key: str) -> bool:
        """
        whether the table has this key
        """
    def keys(self) -> list[str]:
        """
        every key, in table order
        """
    def load_file(self, path: str) -> None:
        """
        apply a config file
        """
    def set(self, key: str, value: typing.Any) -> None:
        """
        set one parameter, 'group.name' (or a top-level key) = bool, int, float or str; raises ValueError naming the key and the rule (or the known keys)
        """
    def set_text(self, key: str, text: str) -> None:
        """
        set one parameter from its text, as a config file writes it
        """
    def to_text(self) -> str:
        """
        every key with its value, as config text (TOML; numbers read back bit for bit)
        """
    def validate(self) -> None:
        """
        raise ValueError naming the first invalid key
        """
def belief_geometry(params: EpisodeParams, truth: GridGeometry) -> GridGeometry:
    """
    the geometry of every robot's belief for a truth geometry
    """
def bench_auth(seconds: typing.SupportsFloat | typing.SupportsIndex = 2.0) -> dict[str, float]:
    """
    authenticating a plan message: the team key's HMAC-SHA256 vs per-robot Ed25519 (dict of figures)
    """
def bench_mcts(seconds: typing.SupportsFloat | typing.SupportsIndex = 2.0) -> dict[str, float]:
    """
    DMCE MCTS iterations per second (0.5 m forest, 90 beams, depth 5, 4 peers, PPI on; dict of figures)
    """
def bench_scan(seconds: typing.SupportsFloat | typing.SupportsIndex = 2.0) -> dict[str, float]:
    """
    lidar scans/s into a 0.1 m grid vs OctoMap insertPointCloud (dict of figures)
    """
def can_talk(truth: OccupancyGrid, a: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], b: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], range_m: typing.SupportsFloat | typing.SupportsIndex = 15.0) -> bool:
    """
    True iff points a, b (m) are within range_m (m) and their segment crosses no occupied truth cell
    """
def check_world_size(kind: str, size_m: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> None:
    """
    raise ValueError unless size_m (width, height, metres; (0, 0): the default) suits the kind
    """
def claim_probability(params: GoalIntentParams, hop_count: typing.SupportsInt | typing.SupportsIndex) -> float:
    """
    share of rollouts a received intent holds in after hop_count relays
    """
def claimed_cells(episode: Episode, robot: typing.SupportsInt | typing.SupportsIndex) -> list[int]:
    """
    grid indices of the belief cells robot last counted as claimed by peers (goal-intent methods, region disc)
    """
def claimed_frontier_cells(episode: Episode, robot: typing.SupportsInt | typing.SupportsIndex) -> list[int]:
    """
    grid indices of the frontier cells robot's peers' claims strike from its actions (goal-intent methods, region frontier)
    """
def cluster_frontiers(belief: OccupancyGrid, frontier_cells: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], min_size: typing.SupportsInt | typing.SupportsIndex = 1) -> list[FrontierCluster]:
    """
    8-connected clusters of frontier cells ordered by smallest index; drops clusters under min_size cells
    """
def comms_stats(episode: Episode) -> typing.Any:
    """
    plan-exchange totals of an episode (None if its method shares no plans)
    """
def decode_plan(data: bytes, num_robots: typing.SupportsInt | typing.SupportsIndex, now_s: typing.SupportsFloat | typing.SupportsIndex, map: GridGeometry = None, max_waypoints: typing.SupportsInt | typing.SupportsIndex = 64, max_hop_count: typing.SupportsInt | typing.SupportsIndex = 64, transmitter: typing.SupportsInt | typing.SupportsIndex = -1) -> tuple:
    """
    validate and decode plan_t or plan_intent_t bytes received at now_s (s): ("none", PeerPlan) or (reason, None); never raises
    """
def default_resolution(kind: str) -> float:
    """
    default planning resolution for a kind, metres (0.25 urban, 0.05 indoor, else 0.5)
    """
def default_world_size(kind: str) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]:
    """
    a kind's (width, height), metres
    """
def encode_plan(plan: PeerPlan, now_s: typing.SupportsFloat | typing.SupportsIndex) -> bytes:
    """
    LCM bytes of a plan sent at now_s (the sender's clock, s): a plan_intent_t if plan.has_intent, else a plan_t; utime = source_utime, age_us = now_s - generation_time_s, float metres
    """
def encoded_plan_intent_size(num_waypoints: typing.SupportsInt | typing.SupportsIndex, num_claims: typing.SupportsInt | typing.SupportsIndex) -> int:
    """
    LCM-encoded size of a plan_intent_t, bytes (56 + 8 n + 8 m)
    """
def encoded_plan_size(num_waypoints: typing.SupportsInt | typing.SupportsIndex) -> int:
    """
    LCM-encoded size of a plan_t with that many waypoints, bytes (48 + 8 n)
    """
def episode_threads() -> int:
    """
    threads episodes tick their robots on (DEXPLORE_THREADS, else the cores this process may run on, at most 8); the episode is the same for any count
    """
def evaluate_ppi(plans: collections.abc.Sequence[PeerPlan], self_id: typing.SupportsInt | typing.SupportsIndex, now_s: typing.SupportsFloat | typing.SupportsIndex, params: PpiParams, x: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> float:
    """
    exact P(x) at a point x (m) from the fresh peer plans at now_s (s)
    """
def export_octomap(grid: OccupancyGrid, path: str, z_min: typing.SupportsFloat | typing.SupportsIndex = 0.0, z_max: typing.SupportsFloat | typing.SupportsIndex = 0.5) -> None:
    """
    write a belief map as a binary OctoMap .bt (z band in metres)
    """
def find_frontier_cells(belief: OccupancyGrid) -> list[int]:
    """
    linear indices (iy * width + ix) of free cells with an unknown 8-neighbour, ascending
    """
def follow_path(truth: OccupancyGrid, path: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]], next: typing.SupportsInt | typing.SupportsIndex, position: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], heading: typing.SupportsFloat | typing.SupportsIndex, budget_m: typing.SupportsFloat | typing.SupportsIndex) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"], float, int, float]:
    """
    the simulated robots' motion: (position, heading, next, moved_m) after driving path[next..] for at most budget_m metres
    """
def generate_world(kind: str, seed: typing.SupportsInt | typing.SupportsIndex, resolution_m: typing.SupportsFloat | typing.SupportsIndex = 0.0, size_m: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"] = ...) -> GeneratedWorld:
    """
    deterministic procedural world; resolution_m in metres (<= 0: default_resolution(kind)); size_m (width, height) in metres, indoor only ((0, 0): default_world_size(kind))
    """
def goal_intent(episode: Episode, robot: typing.SupportsInt | typing.SupportsIndex) -> GoalIntent:
    """
    the goal intent robot sends with its plan now (GoalIntent; empty unless the method shares intent)
    """
def import_octomap(path: str, slice: OctomapSlice = ...) -> OccupancyGrid:
    """
    read a .bt/.ot OctoMap and slice a height band into a 2-D grid
    """
def insert_scan(belief: OccupancyGrid, ranges: typing.Annotated[numpy.typing.ArrayLike, numpy.float32], origin: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], yaw: typing.SupportsFloat | typing.SupportsIndex, angle_min: typing.SupportsFloat | typing.SupportsIndex, angle_increment: typing.SupportsFloat | typing.SupportsIndex, range_min: typing.SupportsFloat | typing.SupportsIndex = 0.0, range_max: typing.SupportsFloat | typing.SupportsIndex = 8.0) -> ScanInsertStats:
    """
    insert one planar scan into belief (in place), as the robots do: beam i along yaw + angle_min + i * angle_increment (rad) from origin (m); ranges in m, NaN = no reading, >= range_max or +inf = no return (free up to range_max), below range_min skipped; returns ScanInsertStats
    """
def make_episode(truth: OccupancyGrid, starts: collections.abc.Sequence[typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]], params: EpisodeParams, method: str, method_params: MethodParams, seed: typing.SupportsInt | typing.SupportsIndex, ports: collections.abc.Sequence[AgentPort] = []) -> Episode:
    """
    an Episode for a method by name; ports (one per robot, AgentPort) run the agents elsewhere (default: in this process)
    """
def make_relay_policy(name: str, hop_limit: typing.SupportsInt | typing.SupportsIndex = 2, bytes_per_s: typing.SupportsFloat | typing.SupportsIndex = 2000.0, relayers: typing.SupportsFloat | typing.SupportsIndex = 12.0) -> RelayPolicy:
    """
    a built-in relay policy by name (hop_limit: relays; bytes_per_s: bytes per second; relayers: expected relays per neighbourhood)
    """
def marvel_planner(episode: Episode, robot: typing.SupportsInt | typing.SupportsIndex) -> MarvelPlanner:
    """
    the MarvelPlanner of robot `robot` of a marvel episode
    """
def marvel_step_until_waiting(episode: Episode) -> list[int]:
    """
    step a marvel episode until some robot's planner waits for an action (or the episode is done); returns the waiting robots
    """
def merge_map_patch(grid: OccupancyGrid, data: bytes) -> int:
    """
    merge an encoded map_patch_t into grid; returns cells newly known
    """
def method_names() -> list[str]:
    """
    every method name accepted by make_episode
    """
def method_param_groups() -> list[str]:
    """
    the groups of MethodParams, in table order
    """
def method_traits(method: str) -> MethodTraits:
    """
    the traits of a method; raises ValueError for an unknown one
    """
def ppi_field(episode: Episode, robot: typing.SupportsInt | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float32]:
    """
    the PPI field robot last planned with, (height, width) float32 (zeros unless the method uses PPI)
    """
def relay_copy(plan: PeerPlan, relayer: typing.SupportsInt | typing.SupportsIndex) -> PeerPlan:
    """
    the copy `relayer` forwards: same source, sequence and time; hop_count + 1
    """
def relay_policy_names() -> list[str]:
    """
    names accepted by make_relay_policy
    """
def sample_starts(truth: OccupancyGrid, centre: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], area_m: typing.SupportsFloat | typing.SupportsIndex, count: typing.SupportsInt | typing.SupportsIndex, diameter_m: typing.SupportsFloat | typing.SupportsIndex, seed: typing.SupportsInt | typing.SupportsIndex) -> list[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]]:
    """
    seeded start positions (m) in a square start area around centre (m)
    """
def set_episode_threads(threads: typing.SupportsInt | typing.SupportsIndex) -> None:
    """
    set the threads episodes tick their robots on (0 = automatic); sweep workers use 1
    """
def set_relay_policy(episode: Episode, relay: RelayPolicy) -> None:
    """
    install a relay policy (C++ built-in or Python RelayPolicy subclass) in every robot of a DMCE episode
    """
def suggested_duration_s(kind: str, size_m: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"] = ...) -> float:
    """
    episode length that suits a generated world, seconds (450; indoor: from its size)
    """
def transit_cells(truth: OccupancyGrid, passage_width_m: typing.SupportsFloat | typing.SupportsIndex = 3.0) -> numpy.typing.NDArray[numpy.uint8]:
    """
    transit cells of a ground truth (free cells in no free disc of diameter passage_width_m, metres): (height, width) uint8 mask, 1 = transit, row 0 = lowest y (metrics/transit.h)
    """
def walls_crossed(truth: OccupancyGrid, a: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], b: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"]) -> int:
    """
    runs of consecutive occupied truth cells the segment a-b (m) crosses, each counted as one wall
    """
def wifi_link(truth: OccupancyGrid, a: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], b: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[2, 1]"], params: RadioParams = ...) -> WifiLink:
    """
    the Wi-Fi link budget between points a, b (m) on truth, by the radio.wifi_* parameters of params
    """
def world_kinds() -> list[str]:
    """
    names accepted by generate_world
    """
ANY_CHANNEL_PREFIX: str = '[A-Za-z]+'
DECISIONS_CSV_HEADER: str = 'robot,time_s,kind,reason,gain_m2,goal_x,goal_y,goal_distance_m,penalty_m2,best_gain_m2,best_penalty_m2,ppi_changed'
DEFAULT_CHANNEL_PREFIX: str = 'DX'
DEFAULT_ROBOT_LCM_URL: str = 'udpm://239.255.76.68:7668?ttl=0'
SOURCE_DIGEST: str
__version__: str = '0.1.0'
viewpoint_feature_names: list = ['gain', 'path_distance', 'frontier', 'teammate_distance', 'peer_plan_distance', 'own_trajectory', 'current_goal', 'heading_alignment', 'utility']
