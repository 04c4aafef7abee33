#pragma once
/// @file robot_agent.h
/// One robot: its belief map, its planner and decision loop, its path
/// follower and its gossip endpoint. The simulator (world/episode.h) drives
/// N agents in one process; dexplored (daemon/robot_node.h) wraps one agent
/// in LCM decoding and encoding. Both feed the same typed inputs and read
/// the same typed outputs, so the robot studied in simulation is the robot
/// that runs onboard (docs/design.md, "The robot agent").
///
/// Inputs: radio messages from peers (ReceiveRadio), a range scan or map
/// patch (InsertScan / MergeLocalMap), then a tick with the pose (Tick).
/// Outputs: the radio messages to broadcast (outbox), the goal and its path
/// (goal), and counters. Time is the robot's sensor clock in microseconds.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "dexplore/common/rng.h"
#include "dexplore/gossip/auth.h"
#include "dexplore/gossip/gossip_endpoint.h"
#include "dexplore/gossip/messages.h"
#include "dexplore/navigation/path_planner.h"
#include "dexplore/planners/method_params.h"
#include "dexplore/planners/planner.h"

namespace dexplore {

/// The decision loop and the exchange, identical in every harness.
struct AgentParams {
  /// Planner budget: Think() iterations per second of the robot's clock,
  /// granted at every tick and spent every planner think_period_s() (counted in
  /// iterations, never in wall time).
  int iterations_per_s = 100;
  /// Extra Think() iterations right before every Decide() (0 = none).
  int iterations_per_decision = 0;
  double stuck_timeout_s = 10.0;  ///< no progress (remaining path shorter than ever) for this long: decide again, s
  double idle_retry_s = 1.0;      ///< after no goal / an unreachable goal, ask again after this, seconds
  double goal_tolerance_m = 0.25; ///< the goal counts as reached this close to it or to its path's end, metres
  double map_share_period_s = 1.0;  ///< changed map tiles are broadcast this often, seconds
  double beacon_period_s = 0.5;     ///< own pose broadcast (peers learn who is in range), seconds
  double neighbor_timeout_s = 2.0;  ///< a peer not heard for this long is out of range, seconds
  int tile_cells = 32;              ///< map tiles are tile_cells x tile_cells cells
  int refresh_tiles = 2;            ///< known tiles re-sent per share besides the changed ones (loss repair)
  int max_path_points = 2000;       ///< longest path handed to the controller (goal_t), points

  /// The member list (common/param_list.h); config group "agent".
  template <class V>
  static void Fields(V&& v) {
    v("iterations_per_s", &AgentParams::iterations_per_s, "count",
      "planner iterations per second of the robot's clock", AtLeast(0));
    v("iterations_per_decision", &AgentParams::iterations_per_decision, "count",
      "extra planner iterations right before every decision", AtLeast(0));
    v("stuck_timeout_s", &AgentParams::stuck_timeout_s, "seconds",
      "no progress for this long forces a new decision", Positive());
    v("idle_retry_s", &AgentParams::idle_retry_s, "seconds",
      "a robot with no goal asks its planner again after this", AtLeast(0));
    v("goal_tolerance_m", &AgentParams::goal_tolerance_m, "metres",
      "the goal counts as reached this close to it or its path's end", AtLeast(0));
    v("map_share_period_s", &AgentParams::map_share_period_s, "seconds",
      "changed map tiles are broadcast this often", Positive());
    v("beacon_period_s", &AgentParams::beacon_period_s, "seconds", "own pose broadcast period", Positive());
    v("neighbor_timeout_s", &AgentParams::neighbor_timeout_s, "seconds",
      "a peer not heard for this long is out of range", Positive());
    v("tile_cells", &AgentParams::tile_cells, "cells", "map tiles are tile_cells x tile_cells cells",
      InRange(4, 200).Because("a 200 x 200 tile is 10 kB, well under the 64 kB LCM limit"));
    v("refresh_tiles", &AgentParams::refresh_tiles, "count",
      "known tiles re-sent per share besides the changed ones", AtLeast(0));
    v("max_path_points", &AgentParams::max_path_points, "points", "longest path handed to the controller",
      InRange(1, 8000).Because("8 bytes each in goal_t"));
  }
  /// @throws std::invalid_argument naming the first invalid field and the fix.
  void Validate() const { ValidateFields(*this, "agent"); }
};

/// A message for the radio: broadcast to whoever is in range.
struct RadioMessage {
  RadioKind kind = RadioKind::kPlan;
  std::vector<uint8_t> bytes;
};

/// What the robot should drive: a new sequence number whenever the goal or
/// its path changes (or the robot stops). Path points are rounded to float,
/// as goal_t carries them, so every controller follows the same points.
struct AgentGoal {
  int64_t sequence = 0;
  bool active = false;                      ///< false: stand still (no goal)
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> path;        ///< cell centres from the robot's cell to the goal
};

/// Everything the agent counts.
struct AgentCounters {
  int64_t ticks = 0;
  int64_t decisions = 0;
  int64_t iterations = 0;
  int64_t replans = 0;            ///< paths replanned because the old one was blocked
  int64_t patches_sent = 0;
  int64_t patches_merged = 0;
  int64_t cells_from_peers = 0;
  int64_t beacons_sent = 0;
  int64_t radio_received = 0;     ///< radio messages handed to ReceiveRadio
  std::array<int64_t, kNumRejects> rejects{};  ///< radio rejects by reason
  std::array<int64_t, kNumRadioKinds> rejects_by_kind{};
};

class RobotAgent {
 public:
  /// `map`: the team's shared grid (every belief has this geometry);
  /// `initial_belief`, if non-null, is the starting belief (e.g. walls
  /// beyond the world's extent). @throws std::invalid_argument on invalid
  /// parameters, ids, or a null planner. `boot_epoch` seals authenticated
  /// messages (gossip/auth.h): a daemon's persisted epoch; simulations run 1.
  RobotAgent(int robot_id, int num_robots, const std::string& method, const MethodParams& method_params,
             const RobotParams& robot, const AgentParams& params, const GridGeometry& map,
             std::unique_ptr<Planner> planner, uint64_t seed, const OccupancyGrid* initial_belief = nullptr,
             int64_t boot_epoch = 1);
  ~RobotAgent();
  RobotAgent(const RobotAgent&) = delete;
  RobotAgent& operator=(const RobotAgent&) = delete;

  // -- inputs -----------------------------------------------------------------------------
  /// A peer's broadcast as this robot received it. Validates (never throws
  /// on bad bytes), stores or merges, and marks the peer heard. Returns the
  /// reason it was dropped, or kNone. It arrived at the last tick's time, or,
  /// with `now_s`, at that reading of this robot's clock (a daemon between
  /// ticks: the last stamp plus the time elapsed since).
  Reject ReceiveRadio(int transmitter, RadioKind kind, const uint8_t* data, size_t size);
  Reject ReceiveRadio(int transmitter, RadioKind kind, const uint8_t* data, size_t size, double now_s);
  /// Inserts a range scan into the belief. A scan equal to the last one
  /// (a robot that stayed in its cell: the simulator scans from cell centres)
  /// is skipped: the belief only grows (Observe keeps the larger state), so
  /// inserting it again would change nothing.
  void InsertScan(const RangeScan& scan);
  /// Merges a patch of a ready-made map (the "map" input of dexplored).
  void MergeLocalMap(const PatchInput& patch);
  /// One tick of the loop at sensor time `utime` (microseconds) with the
  /// robot at `position` (metres) heading `heading_rad`: follow the path
  /// (reached? blocked: replan), think, decide if due, and queue the
  /// broadcasts that are due. `utime` must not decrease. A position off the
  /// map is held on the map's edge (position()).
  void Tick(int64_t utime, const Eigen::Vector2d& position, double heading_rad);
  /// The navigation stack found no way to `goal` (e.g. Nav2 aborted it). The
  /// planner blacklists it in any case (OnGoalUnreachable): a late report
  /// about an earlier goal still says that point cannot be reached. If the
  /// current goal lies within goal_tolerance_m of it, the agent drops it as
  /// when its own replan fails, and the next Tick outputs a new goal (a new
  /// sequence; no goal until the planner may decide again, idle_retry_s
  /// later). A non-finite point is ignored. Returns whether the current goal
  /// was dropped.
  bool ReportGoalUnreachable(const Eigen::Vector2d& goal);
  /// A guess at what the next Tick() at `utime` with the robot at `position` will cost, for
  /// scheduling a team's ticks and nothing else (it reads, never changes, the agent): 2 if the
  /// agent will likely decide, 1 if its planner will likely think, 0 for a tick that only
  /// follows its path. A wrong guess costs time, never a different tick.
  int ExpectedTickWork(int64_t utime, const Eigen::Vector2d& position) const;

  // -- outputs ----------------------------------------------------------------------------
  /// Broadcasts queued since the last TakeOutbox(), in sending order.
  std::vector<RadioMessage> TakeOutbox();
  const AgentGoal& goal() const { return goal_; }
  /// Index into goal().path of the point the robot is heading for (0 right after a new goal).
  size_t path_next() const { return goal_.active ? path_next_ : 0; }
  const AgentCounters& counters() const { return counters_; }
  const GossipCounters* gossip_counters() const { return endpoint_ ? &endpoint_->counters() : nullptr; }

  // -- state ------------------------------------------------------------------------------
  int robot_id() const { return robot_id_; }
  const std::string& method() const { return method_; }
  const AgentParams& params() const { return params_; }
  double time_s() const { return time_s_; }
  const OccupancyGrid& belief() const { return belief_; }
  const Planner& planner() const { return *planner_; }
  /// The planner, for a harness that steers it (the RL environment's external control).
  Planner& mutable_planner() { return *planner_; }
  const Eigen::Vector2d& position() const { return position_; }
  double heading_rad() const { return heading_; }
  /// The planner's latest non-empty Decision::plan (for pictures).
  const std::vector<Eigen::Vector2d>& last_plan() const { return last_plan_; }
  /// Peer plans held now (empty if the method shares none).
  const std::vector<PeerPlan>& PeerPlans();
  /// The sealer / opener of radio messages, or nullptr (gossip.authenticate off).
  Authenticator* authenticator() { return auth_.get(); }
  const Authenticator* authenticator() const { return auth_.get(); }
  GossipEndpoint* gossip() { return endpoint_.get(); }
  const GossipEndpoint* gossip() const { return endpoint_.get(); }
  /// Peers heard within neighbor_timeout_s, in id order.
  std::vector<int> Neighbors() const;
  bool IsNeighbor(int j) const;  // heard within agent.neighbor_timeout_s

 private:
  void FollowPath();
  void DecideIfNeeded();
  bool PlanPath(const Eigen::Vector2d& goal);
  void UsePath(std::vector<Eigen::Vector2d> path);  // rounds and truncates it, then follows it
  void SetGoal(bool active);
  void PublishPlans();
  void PublishBeacon();
  void PublishMap();
  void Heard(int peer);
  void MarkChanged(const std::vector<int32_t>& cells);
  void EnsureInflated();
  PlannerContext Context();
  Reject Rejected(RadioKind kind, Reject reason);

  int robot_id_, num_robots_;
  std::string method_;
  bool global_plans_ = false;
  RobotParams robot_;
  AgentParams params_;
  GridGeometry map_;
  std::unique_ptr<Planner> planner_;
  Rng rng_;
  PathPlanner paths_;
  std::unique_ptr<GossipEndpoint> endpoint_;
  std::unique_ptr<Authenticator> auth_;
  std::vector<uint8_t> sealed_;

  // mapping
  OccupancyGrid belief_;
  std::vector<uint8_t> inflated_;
  bool inflated_dirty_ = true;
  int tiles_x_ = 0, tiles_y_ = 0;
  std::vector<uint8_t> tile_dirty_;
  bool send_all_tiles_ = true;
  int refresh_cursor_ = 0;
  int64_t patch_sequence_ = 0;
  std::vector<int32_t> changed_;
  PatchInput patch_;
  /// Per tile of this robot's grid: the packed cells of the last peer patch merged for
  /// exactly that tile's rectangle. In a clustered team most patches repeat one (every
  /// robot re-sends the tiles its merges changed), and a repeat holds nothing new.
  std::vector<std::vector<uint8_t>> merged_tile_bytes_;
  /// The tile whose rectangle `patch` covers exactly (ix0, iy0 at its corner, its size);
  /// -1 for any other rectangle.
  int TileOf(const PatchInput& patch) const;
  RangeScan last_scan_;                 // the last scan inserted (ranges point into last_ranges_)
  std::vector<float> last_ranges_;
  bool have_last_scan_ = false;

  // the clock and the robot
  int64_t utime_ = 0;
  double time_s_ = 0.0;
  double iteration_carry_ = 0.0;
  Eigen::Vector2d position_ = Eigen::Vector2d::Zero();
  double heading_ = 0.0;

  // decisions and the path
  AgentGoal goal_;
  bool has_goal_ = false;
  std::vector<Eigen::Vector2d> path_;
  size_t path_next_ = 0;
  bool path_changed_ = false;  // this tick
  bool goal_dropped_ = false;  // since the last tick, by ReportGoalUnreachable: output the change
  double last_decision_s_ = -1e300;
  double last_progress_s_ = 0.0;
  double best_remaining_m_ = 0.0;
  double next_decision_allowed_s_ = -1e300;
  bool deferred_ = false;  // the planner deferred its decision: ask again next tick
  std::vector<Eigen::Vector2d> last_plan_;

  // peers
  std::vector<double> last_heard_s_;
  std::vector<Eigen::Vector2d> peer_position_;
  std::vector<Eigen::Vector2d> neighbor_positions_;
  std::vector<int> recipients_;

  // broadcasting
  double next_think_s_ = -1e300, next_plan_s_ = -1e300, next_beacon_s_ = -1e300, next_map_s_ = -1e300;
  std::vector<RadioMessage> outbox_;
  std::vector<std::vector<uint8_t>> plan_bytes_;
  AgentCounters counters_;
};

}  // namespace dexplore
