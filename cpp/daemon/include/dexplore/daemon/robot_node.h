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
/// blacklist an arbitrary point. It must also name this daemon instance
/// (goal_t / goal_result_t instance_id, random per start), so results meant
/// for a daemon before a restart are stale.
///
/// Two sides, two transports: the robot side (host-local LCM) carries the
/// robot's own I/O, the radio side the team's network. The node subscribes to
/// its robot channels on the robot side only; the same names arriving through
/// the radio (someone else on the network) are rejected as wrong_side, never
/// handled. Goals, status and belief go out on the robot side, broadcasts on
/// the radio. Every published goal lies inside the shared map grid.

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
#include "dexplore/daemon/sensor_clock.h"
#include "dexplore/daemon/transport.h"
#include "dexplore/gossip/messages.h"

namespace dexplore {

/// Inputs counted in status_t (the INPUT_ indices).
enum class Input : int8_t { kPose = 0, kScan, kLocalMap, kPlan, kMap, kBeacon, kGoalResult, kGoal };
constexpr int kNumInputs = 8;

/// Which transport a message came through.
enum class Side : int8_t {
  kRobot,  ///< the host-local bus of the robot's own I/O (DaemonConfig::robot_lcm_url)
  kRadio,  ///< the team's network (DaemonConfig::lcm_url)
};

/// What the node counts besides its agent (reported in status_t).
struct NodeCounters {
  int64_t messages_received = 0;
  int64_t ignored = 0;     ///< messages on channels the node does not handle (e.g. its own echoes)
  int64_t duplicates = 0;  ///< repeats of the last scan (same time stamp): acknowledged, not processed
  int64_t goals_sent = 0;
  int64_t goal_results = 0;       ///< goal results accepted (any outcome): valid, about a recent active goal
  int64_t goals_unreachable = 0;  ///< of those, UNREACHABLE: blacklisted (status_t.goals_unreachable)
  int64_t goals_outside_map = 0;  ///< goals of the agent outside the map grid, published as idle instead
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

  /// `robot_side` carries the robot's own I/O, `radio_side` the team's
  /// network; they must be different transports (robot I/O never travels on
  /// the radio). `instance_id` names this daemon start in its goals (0 = draw
  /// one from std::random_device; tests pass their own).
  /// @throws std::invalid_argument on an invalid config (Validate()) or transports.
  RobotNode(const DaemonConfig& config, Transport* robot_side, Transport* radio_side, int64_t instance_id = 0);
  ~RobotNode();
  RobotNode(const RobotNode&) = delete;
  RobotNode& operator=(const RobotNode&) = delete;

  /// LCM subscription patterns (regexes matching whole channel names) of the
  /// robot side: this robot's pose, scan or local map, and goal results.
  std::vector<std::string> RobotSubscriptions() const;
  /// ... of the radio side: peers' broadcasts (RX or TX), the radio's tick
  /// marker (lockstep), and this robot's own channels, to reject and count
  /// forgeries of them.
  std::vector<std::string> RadioSubscriptions() const;
  /// Handles one message received on `side`. Never throws on bad bytes: they
  /// are counted by reason and input, and logged (rate limited). Never throws
  /// at all: an exception while handling it (a planner's, say) is contained,
  /// counted in counters().errors and logged (ReportError), and a status goes
  /// out, so the daemon runs on and a world waiting for the tick is answered.
  void OnMessage(Side side, const std::string& channel, const uint8_t* data, size_t size) noexcept;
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
  /// This daemon start's goal_t instance_id (never 0).
  int64_t instance_id() const { return instance_id_; }
  /// Lockstep: a scan waiting for the radio's tick marker of its time (RADIO_TICK).
  bool scan_waiting_for_radio() const { return scan_pending_; }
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
  void Dispatch(Side side, const std::string& channel, const uint8_t* data, size_t size);
  void HandlePose(const uint8_t* data, size_t size);
  void HandleScan(const uint8_t* data, size_t size);
  void HandleLocalMap(const uint8_t* data, size_t size);
  void HandleGoalResult(const uint8_t* data, size_t size);
  void HandleRadioTick(const uint8_t* data, size_t size);
  void TickOnScan();
  void OnRobotMessage(const std::string& channel, const uint8_t* data, size_t size);
  void OnRadioMessage(const std::string& channel, const uint8_t* data, size_t size);
  /// The input of one of this robot's own channels, or false.
  bool RobotInputOf(const std::string& channel, Input* input) const;
  /// A published goal, as a goal result must name it (HandleGoalResult).
  struct SentGoal {
    int64_t sequence = 0;
    bool active = false;
    Eigen::Vector2d point = Eigen::Vector2d::Zero();  // goal_t x, y as published
  };
  /// The published goal of `sequence`, if still in the ring (else null).
  const SentGoal* FindSentGoal(int64_t sequence) const;
  void Tick(int64_t utime);
  /// The SensorClock verdict on an own input's stamp; a resync of the ticking
  /// input shifts the agent's clock offset so that its time runs on smoothly.
  Reject CheckOwnTime(SensorClock* clock, int64_t utime, bool ticking);
  /// This robot's clock now, seconds: the last tick's, plus (clock = "wall")
  /// the monotonic time elapsed since it.
  double Now() const;
  /// The boot epoch for authenticated gossip: state_dir's, incremented and saved.
  int64_t NextBootEpoch() const;
  void PublishGoal();
  /// p, or the centre of the map cell nearest to it if p lies outside the map.
  Eigen::Vector2d InsideMap(const Eigen::Vector2d& p) const;
  void PublishBelief();
  void PublishStatus(int8_t state);
  /// WAITING until the first decision, then EXPLORING (the state of every status while running).
  int8_t RunningState() const;
  void WriteNewDecisions();
  void Rejected(Input input, Reject reason, const std::string& channel);
  void Log(const std::string& line) const;

  DaemonConfig config_;
  Transport* robot_;  // the robot's own I/O (host-local)
  Transport* radio_;  // the team's network
  int64_t instance_id_;
  ChannelNames channels_;
  std::function<void(const std::string&)> log_;
  NodeCounters counters_;
  std::unique_ptr<RobotAgent> agent_;
  std::ofstream decisions_out_;      // config_.decisions_csv, if set
  size_t decisions_written_ = 0;     // planner decision log entries written there
  ScanInput scan_;
  bool scan_pending_ = false;            // lockstep: scan_ waits for the radio tick of its time
  int64_t radio_tick_utime_ = INT64_MIN; // lockstep: the newest radio tick marker handled
  PatchInput patch_;

  int64_t last_utime_ = INT64_MIN;   // the last tick's own stamp, microseconds
  bool have_pose_ = false;
  SensorClock pose_clock_, scan_clock_;
  int64_t clock_offset_us_ = 0;      // agent time = own stamp + this (changed only by a resync)
  int32_t clock_resyncs_ = 0;
  std::chrono::steady_clock::time_point last_tick_steady_{};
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
