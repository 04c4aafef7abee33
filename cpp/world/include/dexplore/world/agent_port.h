#pragma once
/// @file agent_port.h
/// How the world reaches one robot agent. The in-process simulator uses
/// LocalAgentPort (a RobotAgent in this process); `dexplore swarm --lockstep`
/// implements the port in Python over LCM, so the same world drives
/// dexplored processes tick by tick.

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "dexplore/agent/robot_agent.h"

namespace dexplore {

/// A peer's broadcast as the radio delivered it to this robot.
struct Delivery {
  int transmitter = -1;
  RadioKind kind = RadioKind::kPlan;
  /// The message, shared by every receiver of the same broadcast (never modified).
  const uint8_t* data = nullptr;
  size_t size = 0;
  /// Owns `data` when some agent runs in another process (its port may keep
  /// the delivery past Send()). Null when every agent is in-process: each
  /// reads its inbox in Send(), the world keeps the bytes until its next radio
  /// phase, and a hundred receivers sharing one count cost more than reading.
  std::shared_ptr<const std::vector<uint8_t>> bytes;
};

/// Everything a robot gets in one tick: what the radio delivered since the
/// last tick (in delivery order), then its pose and its lidar scan.
struct TickInput {
  int64_t utime = 0;                                       ///< microseconds
  Eigen::Vector2d position = Eigen::Vector2d::Zero();      ///< metres
  double heading_rad = 0.0;
  Eigen::Vector2d scan_origin = Eigen::Vector2d::Zero();   ///< lidar origin, metres
  double scan_yaw = 0.0;                                   ///< beam i at scan_yaw + i x angle_increment, radians
  double angle_increment = 0.0;                            ///< radians
  double range_min = 0.0;                                  ///< shorter readings are no reading, metres
  double range_max = 0.0;                                  ///< metres
  std::vector<float> ranges;                               ///< empty: no scan (outside the map)
  std::vector<Delivery> inbox;
};

/// What a robot produced in one tick.
struct TickOutput {
  std::vector<RadioMessage> outbox;
  AgentGoal goal;
};

/// Totals a robot reports for the episode's metrics.
struct AgentReport {
  int64_t decisions = 0;
  int64_t plans_accepted = 0;          ///< peer plans stored as new
  int64_t plans_accepted_relayed = 0;  ///< ... of which arrived through a relay
  int64_t plans_rejected = 0;          ///< plan messages dropped (stale included)
  int64_t auth_unauthenticated = 0;    ///< radio messages not sealed (authentication on)
  int64_t auth_wrong_key = 0;          ///< sealed with an unknown key or a tag that does not match
  int64_t auth_replayed = 0;           ///< authentic but seen before, or outside the time window
  std::map<std::string, double> diagnostics;  ///< the planner's
};

/// One tick is two calls, so that agents in other processes can plan at the
/// same time: the world sends every robot its input, then collects every
/// robot's output (robots in id order both times).
class AgentPort {
 public:
  virtual ~AgentPort() = default;
  virtual void Send(const TickInput& input) = 0;
  /// What the robot produced from the last Send().
  virtual TickOutput Collect() = 0;
  /// The robot's belief after its last tick.
  virtual const OccupancyGrid& belief() const = 0;
  virtual AgentReport Report() const = 0;
  /// The agent itself if it runs in this process, else null.
  virtual RobotAgent* local() { return nullptr; }
};

/// An agent in this process.
class LocalAgentPort final : public AgentPort {
 public:
  explicit LocalAgentPort(std::unique_ptr<RobotAgent> agent);
  void Send(const TickInput& input) override;  // runs the tick
  TickOutput Collect() override;
  const OccupancyGrid& belief() const override { return agent_->belief(); }
  AgentReport Report() const override;
  RobotAgent* local() override { return agent_.get(); }

 private:
  std::unique_ptr<RobotAgent> agent_;
  TickOutput output_;
};

/// The report of an agent (shared by LocalAgentPort and dexplored's status).
AgentReport ReportOf(const RobotAgent& agent);

}  // namespace dexplore
