#pragma once
/// @file robot_node.h
/// The logic of one robot's daemon, transport-agnostic: it consumes the
/// robot's pose and scans (or a ready-made map) and its peers' plans, map
/// tiles and beacons, runs mapping, the method's planner and the plan store /
/// relay policy of the gossip library, and publishes a goal, its plan, map
/// tiles, a beacon and a status. dexplored wraps it around real LCM; tests
/// drive it through a MemoryBus.
///
/// Time is the robot's sensor clock: every own scan (pose, with input =
/// "map") is a tick at its utime; planning budgets are granted per second of
/// that clock (DaemonConfig::iterations_per_s), never per wall second.

#include <Eigen/Core>
#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dexplore/common/rng.h"
#include "dexplore/daemon/channels.h"
#include "dexplore/daemon/daemon_config.h"
#include "dexplore/daemon/messages.h"
#include "dexplore/daemon/transport.h"
#include "dexplore/gossip/plan_store.h"
#include "dexplore/gossip/relay_policy.h"
#include "dexplore/navigation/path_planner.h"
#include "dexplore/planners/planner.h"

namespace dexplore {

/// Inputs counted in status_t (the INPUT_ indices).
enum class Input : int8_t { kPose = 0, kScan, kLocalMap, kPlan, kMap, kBeacon };
constexpr int kNumInputs = 6;

/// Everything the node counts (reported in status_t).
struct NodeCounters {
  int64_t ticks = 0;
  int64_t decisions = 0;
  int64_t iterations = 0;
  int64_t plans_sent = 0;
  int64_t plans_relayed = 0;
  int64_t plans_received = 0;
  int64_t plans_accepted = 0;
  int64_t plans_accepted_relayed = 0;
  int64_t patches_sent = 0;
  int64_t patches_merged = 0;
  int64_t cells_from_peers = 0;
  int64_t beacons_sent = 0;
  int64_t goals_sent = 0;
  int64_t messages_received = 0;
  int64_t ignored = 0;  ///< messages on channels the node does not handle (e.g. its own echoes)
  int64_t duplicates = 0;  ///< repeats of the last scan (same time stamp): acknowledged, not processed
  std::array<int64_t, kNumRejects> rejects{};
  std::array<int64_t, kNumInputs> rejects_by_input{};
  int64_t plan_wall_us_last = 0, plan_wall_us_max = 0, plan_wall_us_sum = 0;
  int64_t rejected_total() const;
};

class RobotNode {
 public:
  /// @throws std::invalid_argument on an invalid config (Validate()).
  RobotNode(const DaemonConfig& config, Transport* transport);
  ~RobotNode();
  RobotNode(const RobotNode&) = delete;
  RobotNode& operator=(const RobotNode&) = delete;

  /// LCM subscription patterns (regexes matching whole channel names).
  std::vector<std::string> Subscriptions() const;
  /// Handles one received message. Never throws on bad bytes: they are
  /// counted by reason and input, and logged (rate limited).
  void OnMessage(const std::string& channel, const uint8_t* data, size_t size);
  /// Publishes a WAITING status: "subscribed and ready" (dexplored repeats it
  /// until the first sensor tick, so a world or bridge knows the daemon is up).
  void Announce();
  /// Publishes a STOP goal and a final STOPPED status.
  void Shutdown();

  /// Where log lines go (default: stderr). Called with one line, no newline.
  void SetLogSink(std::function<void(const std::string&)> sink) { log_ = std::move(sink); }

  const DaemonConfig& config() const { return config_; }
  const ChannelNames& channels() const { return channels_; }
  /// The daemon's clock: time of the last own sensor tick, seconds.
  double time_s() const { return time_s_; }
  bool started() const { return counters_.ticks > 0; }
  const OccupancyGrid& belief() const { return belief_; }
  const Planner& planner() const { return *planner_; }
  const NodeCounters& counters() const { return counters_; }
  const Eigen::Vector2d& position() const { return position_; }
  bool has_goal() const { return has_goal_; }
  const Eigen::Vector2d& goal() const { return goal_; }
  const std::vector<Eigen::Vector2d>& path() const { return path_; }
  /// The peer plans held (null if the method shares no plans).
  const PlanStore* store() const { return store_.get(); }
  /// Peers heard within neighbor_timeout_s, in id order.
  std::vector<int> Neighbors() const;
  /// The status message as it would be published now (encoded status_t).
  std::vector<uint8_t> EncodeStatus(int8_t state) const;

  /// Resident memory of this process, kilobytes (-1 if unknown).
  static int64_t ProcessRssKb();

 private:
  void HandlePose(const uint8_t* data, size_t size);
  void HandleScan(const uint8_t* data, size_t size);
  void HandleLocalMap(const uint8_t* data, size_t size);
  void HandleRadio(int transmitter, RadioKind kind, const uint8_t* data, size_t size);
  void Tick(int64_t utime);
  struct JumpVotes {
    int64_t utime = 0;  // candidate new clock after a jump
    int votes = 0;
  };
  Reject CheckOwnTime(int64_t utime, int64_t last, JumpVotes* votes);
  void CheckPath();
  void DecideIfNeeded();
  bool PlanPath(const Eigen::Vector2d& goal);
  void PublishGoal(bool changed);
  void PublishPlans();
  void PublishBeacon();
  void PublishMap();
  void PublishStatus(int8_t state);
  void Heard(int peer);
  void MarkChanged(const std::vector<int32_t>& cells);
  void EnsureInflated();
  PlannerContext Context();
  void Rejected(Input input, Reject reason, const std::string& channel);
  void Log(const std::string& line) const;

  DaemonConfig config_;
  Transport* transport_;
  ChannelNames channels_;
  std::function<void(const std::string&)> log_;
  NodeCounters counters_;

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
  ScanInput scan_;
  PatchInput patch_;

  // state of the robot
  double time_s_ = 0.0;
  int64_t last_utime_ = INT64_MIN;
  int64_t last_pose_utime_ = INT64_MIN;
  bool have_pose_ = false;
  JumpVotes pose_jump_, scan_jump_;
  Eigen::Vector2d position_ = Eigen::Vector2d::Zero();
  double heading_ = 0.0;
  Eigen::Vector2d last_position_ = Eigen::Vector2d::Zero();
  double last_tick_s_ = 0.0;
  double iteration_carry_ = 0.0;

  // planning and execution
  std::unique_ptr<Planner> planner_;
  Rng rng_;
  PathPlanner paths_;
  bool has_goal_ = false;
  Eigen::Vector2d goal_ = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> path_;
  size_t path_next_ = 0;
  double last_decision_s_ = -1e300;
  double last_progress_s_ = 0.0;
  double next_decision_allowed_s_ = -1e300;
  int64_t goal_sequence_ = 0;
  bool goal_active_sent_ = false;
  double next_goal_repeat_s_ = -1e300;
  int64_t think_wall_us_ = 0;

  // peers
  std::unique_ptr<PlanStore> store_;
  std::shared_ptr<RelayPolicy> relay_;
  PlanLimits plan_limits_;
  PeerPlan decoded_plan_;
  int64_t plan_sequence_ = 0;
  std::vector<double> last_heard_s_;
  std::vector<Eigen::Vector2d> peer_position_;
  std::vector<Eigen::Vector2d> neighbor_positions_;
  static const std::vector<PeerPlan> kNoPlans;

  // periodic publishing
  double next_plan_s_ = -1e300, next_beacon_s_ = -1e300, next_map_s_ = -1e300, next_status_s_ = -1e300;
  std::vector<uint8_t> wire_;
  std::array<int64_t, kNumRejects> logged_{};
};

}  // namespace dexplore
