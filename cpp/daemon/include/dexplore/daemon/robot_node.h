#pragma once
/// @file robot_node.h
/// One robot's daemon, transport-agnostic: LCM decoding and encoding around
/// the robot agent (agent/robot_agent.h), the same agent the simulator runs.
/// It validates the robot's pose and scans (or a ready-made map), its
/// navigation stack's goal results and its peers' plans, map tiles and
/// beacons, hands them to the agent, and publishes the agent's goal and
/// broadcasts, and a status. dexplored wraps it around real LCM; tests drive
/// it through a MemoryBus.
///
/// Time is the robot's sensor clock: every own scan (pose, with input =
/// "map") is a tick at its utime; planning budgets are granted per second of
/// that clock (DaemonConfig::iterations_per_s), never per wall second.
///
/// A goal result must answer one of the last kGoalsRemembered goal sequences
/// published, an active goal, with its point within agent.goal_tolerance_m of
/// that goal's: a bridge folds goals that only changed their path into the one
/// it sent, and reports the latest such sequence with the point it sent. Else
/// it is rejected (older sequences: stale; later ones: from_future; an idle
/// goal's or another point: malformed), so a stale or forged report cannot
/// blacklist an arbitrary point.

#include <Eigen/Core>
#include <array>
#include <chrono>
#include <cstdint>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dexplore/agent/robot_agent.h"
#include "dexplore/gossip/channels.h"
#include "dexplore/daemon/daemon_config.h"
#include "dexplore/daemon/transport.h"
#include "dexplore/gossip/messages.h"

namespace dexplore {

/// Inputs counted in status_t (the INPUT_ indices).
enum class Input : int8_t { kPose = 0, kScan, kLocalMap, kPlan, kMap, kBeacon, kGoalResult };
constexpr int kNumInputs = 7;

/// What the node counts besides its agent (reported in status_t).
struct NodeCounters {
  int64_t messages_received = 0;
  int64_t ignored = 0;     ///< messages on channels the node does not handle (e.g. its own echoes)
  int64_t duplicates = 0;  ///< repeats of the last scan (same time stamp): acknowledged, not processed
  int64_t goals_sent = 0;
  int64_t goal_results = 0;       ///< goal results accepted (any outcome): valid, about a recent active goal
  int64_t goals_unreachable = 0;  ///< of those, UNREACHABLE: blacklisted (status_t.goals_unreachable)
  int64_t belief_patches_sent = 0;  ///< lockstep only
  int64_t errors = 0;  ///< exceptions contained (a message or tick that failed; status_t.errors)
  std::array<int64_t, kNumRejects> rejects{};        ///< own inputs and radio, by reason
  std::array<int64_t, kNumInputs> rejects_by_input{};
  int64_t plan_wall_us_last = 0, plan_wall_us_max = 0, plan_wall_us_sum = 0;
  int64_t rejected_total() const;
};

/// One robot's daemon: a RobotAgent plus LCM decoding and encoding.
class RobotNode {
 public:
  /// The goal sequences a goal result may answer: the last this many
  /// published. A new sequence comes with every new path (replans to the same
  /// point included), so a report still on its way is in there; an old
  /// sequence or a made-up one cannot name a point of its choosing.
  static constexpr int64_t kGoalsRemembered = 16;

  /// @throws std::invalid_argument on an invalid config (Validate()).
  RobotNode(const DaemonConfig& config, Transport* transport);
  ~RobotNode();
  RobotNode(const RobotNode&) = delete;
  RobotNode& operator=(const RobotNode&) = delete;

  /// LCM subscription patterns (regexes matching whole channel names).
  std::vector<std::string> Subscriptions() const;
  /// Handles one received message. Never throws on bad bytes: they are
  /// counted by reason and input, and logged (rate limited). Never throws at
  /// all: an exception while handling it (a planner's, say) is contained,
  /// counted in counters().errors and logged (ReportError), and a status goes
  /// out, so the daemon runs on and a world waiting for the tick is answered.
  void OnMessage(const std::string& channel, const uint8_t* data, size_t size) noexcept;
  /// Counts and logs (rate limited: the first 5, then every 1000th) an error
  /// contained at `where`. Never throws.
  void ReportError(const std::string& where, const char* what) noexcept;
  /// Publishes the current status without changing anything (dexplored's
  /// wall-clock heartbeat, so a bridge can tell a live daemon from a dead one
  /// while no sensor tick comes).
  void Heartbeat();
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
  double time_s() const { return agent_->time_s(); }
  bool started() const { return agent_->counters().ticks > 0; }
  const RobotAgent& agent() const { return *agent_; }
  const OccupancyGrid& belief() const { return agent_->belief(); }
  const Planner& planner() const { return agent_->planner(); }
  const NodeCounters& counters() const { return counters_; }
  const Eigen::Vector2d& position() const { return position_; }
  bool has_goal() const { return agent_->goal().active; }
  const Eigen::Vector2d& goal() const { return agent_->goal().goal; }
  const std::vector<Eigen::Vector2d>& path() const { return agent_->goal().path; }
  /// The peer plans held (null if the method shares no plans).
  const PlanStore* store() const { return agent_->gossip() ? &agent_->gossip()->store() : nullptr; }
  /// Peers heard within neighbor_timeout_s, in id order.
  std::vector<int> Neighbors() const { return agent_->Neighbors(); }
  /// The status message as it would be published now (encoded status_t).
  std::vector<uint8_t> EncodeStatus(int8_t state) const;

  /// Resident memory of this process, kilobytes (-1 if unknown).
  static int64_t ProcessRssKb();

 private:
  void Dispatch(const std::string& channel, const uint8_t* data, size_t size);
  void HandlePose(const uint8_t* data, size_t size);
  void HandleScan(const uint8_t* data, size_t size);
  void HandleLocalMap(const uint8_t* data, size_t size);
  void HandleGoalResult(const uint8_t* data, size_t size);
  /// A published goal, as a goal result must name it (HandleGoalResult).
  struct SentGoal {
    int64_t sequence = 0;
    bool active = false;
    Eigen::Vector2d point = Eigen::Vector2d::Zero();  // goal_t x, y as published
  };
  /// The published goal of `sequence`, if still in the ring (else null).
  const SentGoal* FindSentGoal(int64_t sequence) const;
  void Tick(int64_t utime);
  struct JumpVotes {
    int64_t utime = 0;  // candidate new clock after a jump
    int votes = 0;
  };
  Reject CheckOwnTime(int64_t utime, int64_t last, JumpVotes* votes);
  void PublishGoal();
  void PublishBelief();
  void PublishStatus(int8_t state);
  void WriteNewDecisions();
  void Rejected(Input input, Reject reason, const std::string& channel);
  void Log(const std::string& line) const;

  DaemonConfig config_;
  Transport* transport_;
  ChannelNames channels_;
  std::function<void(const std::string&)> log_;
  NodeCounters counters_;
  std::unique_ptr<RobotAgent> agent_;
  std::ofstream decisions_out_;      // config_.decisions_csv, if set
  size_t decisions_written_ = 0;     // planner decision log entries written there
  ScanInput scan_;
  PatchInput patch_;

  int64_t last_utime_ = INT64_MIN;
  int64_t last_pose_utime_ = INT64_MIN;
  bool have_pose_ = false;
  JumpVotes pose_jump_, scan_jump_;
  Eigen::Vector2d position_ = Eigen::Vector2d::Zero();
  double heading_ = 0.0;

  int64_t goal_sequence_sent_ = 0;   // the agent's goal sequence last published
  std::array<SentGoal, kGoalsRemembered> sent_goals_{};  // the n-th distinct sequence in slot n % kGoalsRemembered
  int64_t sent_goal_count_ = 0;  // distinct sequences published (a repeat updates its own slot)
  int64_t unreachable_not_current_ = 0;  // unreachable reports that dropped nothing (log rate limit)
  double next_goal_repeat_s_ = -1e300;
  double next_status_s_ = -1e300;
  OccupancyGrid reported_belief_;    // lockstep: the belief as the world has it
  std::vector<uint8_t> wire_;
  std::array<int64_t, kNumRejects> logged_{};
};

}  // namespace dexplore
