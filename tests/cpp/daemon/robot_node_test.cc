#include "dexplore/daemon/robot_node.h"

#include <gtest/gtest.h>

#include <cmath>
#include <dexplore_msgs/goal_result_t.hpp>
#include <dexplore_msgs/goal_t.hpp>
#include <dexplore_msgs/plan_t.hpp>
#include <dexplore_msgs/scan_t.hpp>
#include <dexplore_msgs/status_t.hpp>
#include <algorithm>
#include <sys/stat.h>
#include <unistd.h>
#include <fstream>
#include <limits>
#include <map>

#include "dexplore/common/rng.h"
#include "dexplore/gossip/plan_codec.h"
#include "dexplore/daemon/sensor_clock.h"
#include "dexplore/planners/decision_csv.h"
#include "dexplore/sensing/lidar.h"

namespace dexplore {
namespace {

using dexplore_msgs::goal_result_t;
using dexplore_msgs::goal_t;
using dexplore_msgs::status_t;

template <typename Msg>
std::vector<uint8_t> Bytes(const Msg& msg) {
  std::vector<uint8_t> out(static_cast<size_t>(msg.getEncodedSize()));
  msg.encode(out.data(), 0, static_cast<int>(out.size()));
  return out;
}

template <typename Msg>
Msg Decode(const std::vector<uint8_t>& b) {
  Msg m;
  EXPECT_EQ(m.decode(b.data(), 0, static_cast<int>(b.size())), static_cast<int>(b.size()));
  return m;
}

// Robot 0's 360-degree scan at `at`: `beams` beams, every one `range` metres (8 m lidar).
dexplore_msgs::scan_t RingScan(int64_t utime, const Eigen::Vector2d& at, int beams, float range) {
  dexplore_msgs::scan_t scan{};
  scan.utime = utime;
  scan.robot_id = 0;
  scan.x = at.x();
  scan.y = at.y();
  scan.yaw = scan.angle_min = 0.0;
  scan.angle_increment = 2.0 * M_PI / beams;
  scan.range_min = 0.0f;
  scan.range_max = 8.0f;
  scan.num_ranges = beams;
  scan.ranges.assign(static_cast<size_t>(beams), range);
  return scan;
}

// A 30 x 20 m room at 0.5 m with a few pillars.
OccupancyGrid Room() {
  GridGeometry g;
  g.width = 60;
  g.height = 40;
  g.resolution = 0.5;
  g.origin = Eigen::Vector2d(-2.0, -1.0);
  OccupancyGrid truth(g, Cell::kFree);
  for (int x = 0; x < g.width; ++x) {
    truth.Set(g.Index(x, 0), Cell::kOccupied);
    truth.Set(g.Index(x, g.height - 1), Cell::kOccupied);
  }
  for (int y = 0; y < g.height; ++y) {
    truth.Set(g.Index(0, y), Cell::kOccupied);
    truth.Set(g.Index(g.width - 1, y), Cell::kOccupied);
  }
  for (int p = 0; p < 6; ++p)
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx) truth.Set(g.Index(10 + 8 * p + dx, 12 + 3 * (p % 3) + dy), Cell::kOccupied);
  return truth;
}

// Which bus a channel travels on: the robot's own channels on the robot side, the rest on the radio.
Side SideOf(const std::string& channel) {
  const auto parsed = ChannelNames::Parse(channel);
  static const std::vector<std::string> robot = {"POSE", "SCAN", "LOCAL_MAP", "GOAL", "GOAL_RESULT", "STATUS", "BELIEF"};
  return parsed && std::find(robot.begin(), robot.end(), parsed->name) != robot.end() ? Side::kRobot : Side::kRadio;
}

/// Hands `node` a message on the side its channel belongs to, as dexplored's two LCMs do.
void Feed(RobotNode& node, const std::string& channel, const std::vector<uint8_t>& b) {
  node.OnMessage(SideOf(channel), channel, b.data(), b.size());
}

// The radio simulator of dexplore swarm, in miniature: moves robots along the
// paths of their goals, scans on the truth, forwards radio transmissions to
// robots within range (distance only), optionally drops robots.
class MiniWorld {
 public:
  MiniWorld(int n, const std::string& method, std::vector<Eigen::Vector2d> starts, double range_m = 100.0)
      : truth_(Room()), lidar_(LidarParams{180, 8.0}, truth_.geometry()), range_m_(range_m) {
    positions_ = std::move(starts);
    paths_.assign(static_cast<size_t>(n), {});
    alive_.assign(static_cast<size_t>(n), true);
    for (int i = 0; i < n; ++i) {
      DaemonConfig c;
      c.robot_id = i;
      c.num_robots = n;
      c.method = method;
      c.map = truth_.geometry();
      c.robot.lidar = lidar_.params();
      c.agent.iterations_per_s = 100;
      c.clock = "sim";  // stamps from 0, as a simulator sends them
      configs_.push_back(c);
    }
  }

  DaemonConfig& config(int i) { return configs_[static_cast<size_t>(i)]; }

  void Start() {
    for (const DaemonConfig& c : configs_) {
      nodes_.push_back(std::make_unique<RobotNode>(c, &bus_, &radio_));
      RobotNode* node = nodes_.back().get();
      node->SetLogSink([this](const std::string& line) { log_.push_back(line); });
      const int id = c.robot_id;
      // The node by id, not by pointer: Restart replaces it.
      for (const std::string& s : node->RobotSubscriptions())
        bus_.Subscribe(s, [this, id](const std::string& ch, const uint8_t* d, size_t n) {
          if (alive_[static_cast<size_t>(id)]) nodes_[static_cast<size_t>(id)]->OnMessage(Side::kRobot, ch, d, n);
        });
      for (const std::string& s : node->RadioSubscriptions())
        radio_.Subscribe(s, [this, id](const std::string& ch, const uint8_t* d, size_t n) {
          if (alive_[static_cast<size_t>(id)]) nodes_[static_cast<size_t>(id)]->OnMessage(Side::kRadio, ch, d, n);
        });
    }
    radio_.Subscribe(names_.TxPattern(), [this](const std::string& ch, const uint8_t* d, size_t n) { Forward(ch, d, n); });
    bus_.Subscribe("DX[0-9]+_GOAL", [this](const std::string& ch, const uint8_t* d, size_t n) {
      const auto goal = Decode<dexplore_msgs::goal_t>(std::vector<uint8_t>(d, d + n));
      auto& path = paths_[static_cast<size_t>(goal.robot_id)];
      if (ch != names_.Goal(goal.robot_id)) return;
      path.clear();
      for (int k = 0; k < goal.num_path; ++k) path.emplace_back(goal.path_x[static_cast<size_t>(k)], goal.path_y[static_cast<size_t>(k)]);
      ++goals_;
    });
    bus_.Subscribe("DX[0-9]+_STATUS", [this](const std::string&, const uint8_t* d, size_t n) {
      const auto s = Decode<status_t>(std::vector<uint8_t>(d, d + n));
      last_status_[s.robot_id] = s;
    });
  }

  void Forward(const std::string& channel, const uint8_t* data, size_t size) {
    int from = -1;
    RadioKind kind;
    if (!names_.ParseTx(channel, &from, &kind) || !alive_[static_cast<size_t>(from)]) return;
    for (int j = 0; j < static_cast<int>(nodes_.size()); ++j) {
      if (j == from || !alive_[static_cast<size_t>(j)] || !InRange(from, j)) continue;
      radio_.Publish(names_.Rx(j, from, kind), data, size);
    }
  }

  bool InRange(int a, int b) const {
    return (positions_[static_cast<size_t>(a)] - positions_[static_cast<size_t>(b)]).norm() <= range_m_;
  }

  /// Robot i's daemon starts again (its process died and was restarted), with its config.
  void Restart(int i) {
    nodes_[static_cast<size_t>(i)] = std::make_unique<RobotNode>(configs_[static_cast<size_t>(i)], &bus_, &radio_);
    nodes_[static_cast<size_t>(i)]->SetLogSink([this](const std::string& line) { log_.push_back(line); });
  }

  void Step() {
    for (int i = 0; i < static_cast<int>(nodes_.size()); ++i) {
      if (!alive_[static_cast<size_t>(i)]) continue;
      // Stamped on robot i's clock (robots' clocks need not agree).
      const double offset = clock_offset_s_.empty() ? 0.0 : clock_offset_s_[static_cast<size_t>(i)];
      const int64_t utime = static_cast<int64_t>(std::llround((time_s_ + offset) * 1e6));
      const Eigen::Vector2d p = positions_[static_cast<size_t>(i)];
      bus_.Publish(names_.Pose(i), EncodePose(utime, i, p, 0.0));
      const GridGeometry& g = truth_.geometry();
      const Eigen::Vector2i c = g.WorldToCell(p);
      const Eigen::Vector2d centre = g.CellCenter(c.x(), c.y());
      std::vector<double> ranges;
      lidar_.Ranges(truth_, centre, &ranges);
      dexplore_msgs::scan_t scan;
      scan.utime = utime;
      scan.robot_id = i;
      scan.x = centre.x();
      scan.y = centre.y();
      scan.yaw = 0.0;
      scan.angle_min = 0.0;
      scan.angle_increment = 2.0 * M_PI / lidar_.params().beams;
      scan.range_min = 0.0f;
      scan.range_max = static_cast<float>(lidar_.params().range_m);
      scan.num_ranges = static_cast<int32_t>(ranges.size());
      scan.ranges.assign(ranges.begin(), ranges.end());
      bus_.Publish(names_.Scan(i), Bytes(scan));
    }
    DeliverAll();
    for (size_t i = 0; i < nodes_.size(); ++i) {
      if (!alive_[i] || !move_) continue;
      double budget = 1.0 * dt_;
      auto& path = paths_[i];
      while (budget > 1e-9 && !path.empty()) {
        const Eigen::Vector2d d = path.front() - positions_[i];
        const Eigen::Vector2i c = truth_.geometry().WorldToCell(path.front());
        if (truth_.IsOccupied(truth_.geometry().Index(c.x(), c.y()))) break;
        if (d.norm() <= budget) {
          positions_[i] = path.front();
          budget -= d.norm();
          path.erase(path.begin());
        } else {
          positions_[i] += d * (budget / d.norm());
          budget = 0;
        }
      }
    }
    time_s_ += dt_;
  }

  // Both buses, until neither has anything left (a tick's broadcasts reach the peers in the same step).
  void DeliverAll() {
    while (bus_.pending() > 0 || radio_.pending() > 0) {
      bus_.Deliver();
      radio_.Deliver();
    }
  }

  void Run(double seconds) {
    const int steps = static_cast<int>(std::lround(seconds / dt_));
    for (int k = 0; k < steps; ++k) Step();
  }

  OccupancyGrid truth_;
  Lidar lidar_;
  double range_m_;
  double dt_ = 0.1, time_s_ = 0.0;
  std::vector<double> clock_offset_s_;  // robot i's clock minus the world's, seconds (empty: all 0)
  bool move_ = true;
  MemoryBus bus_;    // the robots' own I/O (each robot's host-local bus, shared here: channels carry the id)
  MemoryBus radio_;  // the team's network
  ChannelNames names_;
  std::vector<DaemonConfig> configs_;
  std::vector<std::unique_ptr<RobotNode>> nodes_;
  std::vector<Eigen::Vector2d> positions_;
  std::vector<std::vector<Eigen::Vector2d>> paths_;
  std::vector<bool> alive_;
  std::map<int, status_t> last_status_;
  std::vector<std::string> log_;
  int goals_ = 0;
};

TEST(RobotNode, OneRobotMapsDecidesAndDrives) {
  MiniWorld world(1, "frontier", {{3.0, 3.0}});
  world.Start();
  world.Run(40.0);
  const RobotNode& node = *world.nodes_[0];
  EXPECT_EQ(node.agent().counters().ticks, 400);
  EXPECT_GT(node.agent().counters().decisions, 3);
  EXPECT_GT(world.goals_, 3);
  EXPECT_GT((world.positions_[0] - Eigen::Vector2d(3.0, 3.0)).norm(), 3.0);
  EXPECT_GT(node.belief().known_fraction(), 0.5);
  // Every known cell is true (scan insertion from the truth's ranges).
  for (int i = 0; i < node.belief().size(); ++i)
    if (node.belief().IsKnown(i)) {
      ASSERT_EQ(node.belief().at(i), world.truth_.at(i)) << i;
    }
  ASSERT_EQ(world.last_status_.count(0), 1u);
  const status_t& s = world.last_status_[0];
  EXPECT_EQ(s.state, status_t::STATE_EXPLORING);
  EXPECT_EQ(s.ticks, 400);
  EXPECT_EQ(s.method, "frontier");
  EXPECT_EQ(s.utime, 39900000);
  EXPECT_EQ(node.counters().rejected_total(), 0);
  EXPECT_GT(node.agent().counters().patches_sent, 0);
}

TEST(RobotNode, APlannerExceptionIsContainedCountedAndTheDaemonRunsOn) {
  for (const int throw_at : {1, 3}) {
    MiniWorld world(1, "frontier", {{3.0, 3.0}});
    world.config(0).test_throw_at_decision = throw_at;  // the test hook: that Decide() throws
    world.Start();
    world.Run(40.0);
    const RobotNode& node = *world.nodes_[0];
    EXPECT_EQ(node.counters().errors, 1) << throw_at;
    ASSERT_EQ(world.last_status_.count(0), 1u);
    const status_t& s = world.last_status_[0];
    EXPECT_EQ(s.errors, 1);
    EXPECT_EQ(s.utime, 39900000);  // every tick answered, the failed one included
    EXPECT_EQ(s.state, status_t::STATE_EXPLORING);
    EXPECT_GT(node.agent().counters().decisions, 3);  // it decided again after the failure ...
    EXPECT_GT((world.positions_[0] - Eigen::Vector2d(3.0, 3.0)).norm(), 3.0);  // ... and drove
    const auto logged = std::count_if(world.log_.begin(), world.log_.end(), [](const std::string& line) {
      return line.find("error handling DX0_SCAN: test.throw_at_decision") != std::string::npos;
    });
    EXPECT_EQ(logged, 1);
  }
  // Without the hook nothing fails.
  MiniWorld world(1, "frontier", {{3.0, 3.0}});
  world.Start();
  world.Run(5.0);
  EXPECT_EQ(world.nodes_[0]->counters().errors, 0);
  EXPECT_EQ(world.last_status_[0].errors, 0);
}

TEST(RobotNode, ContainedErrorsAreLoggedRateLimited) {
  MiniWorld world(1, "frontier", {{3.0, 3.0}});
  world.Start();
  RobotNode& node = *world.nodes_[0];
  for (int k = 0; k < 2500; ++k) node.ReportError("a test", "boom");
  EXPECT_EQ(node.counters().errors, 2500);
  const auto logged = std::count_if(world.log_.begin(), world.log_.end(), [](const std::string& line) {
    return line.find("error handling a test: boom") != std::string::npos;
  });
  EXPECT_EQ(logged, 5 + 2);  // the first five, the 1000th and the 2000th
}

TEST(RobotNode, AHeartbeatReportsWithoutTicking) {
  MiniWorld world(1, "frontier", {{3.0, 3.0}});
  world.Start();
  world.Run(2.0);
  RobotNode& node = *world.nodes_[0];
  const int64_t ticks = node.agent().counters().ticks;
  world.last_status_.clear();
  node.Heartbeat();
  world.bus_.Deliver();
  ASSERT_EQ(world.last_status_.count(0), 1u);
  EXPECT_EQ(world.last_status_[0].ticks, ticks);
  EXPECT_EQ(world.last_status_[0].utime, 1900000);
  EXPECT_EQ(node.agent().counters().ticks, ticks);
}

TEST(RobotNode, WritesEveryDecisionToItsDecisionsCsvAsItIsMade) {
  const std::string path = ::testing::TempDir() + "robot_node_decisions.csv";
  MiniWorld world(1, "dmce", {{3.0, 3.0}});
  world.config(0).decisions_csv = path;
  world.Start();
  world.Run(30.0);
  const RobotNode& node = *world.nodes_[0];
  std::ifstream in(path);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, DecisionCsvHeader());
  int64_t rows = 0;
  while (std::getline(in, line)) {
    EXPECT_EQ(line.rfind("0,", 0), 0u) << line;  // robot 0
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 11) << line;
    ++rows;
  }
  EXPECT_GT(rows, 2);
  EXPECT_EQ(rows, node.agent().counters().decisions);  // flushed: no decision still buffered
}

TEST(RobotNode, AnUnwritableDecisionsCsvIsRefusedNamingThePath) {
  DaemonConfig c;
  c.num_robots = 1;
  c.map = Room().geometry();
  c.decisions_csv = "/nonexistent-dir/decisions.csv";
  MemoryBus bus, radio;
  try {
    RobotNode node(c, &bus, &radio);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/decisions.csv"), std::string::npos) << e.what();
  }
}

TEST(RobotNode, PlanningBudgetIsCountedInIterations) {
  for (const double think_period_s : {0.0, 0.5}) {
    MiniWorld world(1, "dmce+ppi+mh", {{3.0, 3.0}});
    world.config(0).agent.iterations_per_s = 50;
    world.config(0).agent.iterations_per_decision = 30;
    world.config(0).method_params.mcts.think_period_s = think_period_s;
    world.Start();
    world.Run(10.0);
    const AgentCounters& c = world.nodes_[0]->agent().counters();
    EXPECT_GT(c.decisions, 0);
    // 50 per second of sensor time over 99 tick intervals (0.1 s each), plus 30 per decision;
    // in batches, all but what was granted since the last batch.
    const int64_t granted = 50 * 99 / 10 + 30 * c.decisions;
    if (think_period_s == 0.0) {
      EXPECT_EQ(c.iterations, granted);
    } else {
      EXPECT_LE(c.iterations, granted);
      EXPECT_GE(static_cast<double>(c.iterations), static_cast<double>(granted) - 50.0 * think_period_s);
    }
  }
}

TEST(RobotNode, RelaysCarryPlansBeyondRadioRangeUnderMultiHop) {
  for (const std::string method : {"dmce+ppi+mh", "dmce+ppi"}) {
    // Three robots on a line, 9 m apart; radio 10 m: 0 - 1 - 2, but 0 and 2 never meet.
    MiniWorld world(3, method, {{2.0, 8.0}, {11.0, 8.0}, {20.0, 8.0}}, 10.0);
    world.move_ = false;
    world.Start();
    world.Run(12.0);
    const PlanStore* store2 = world.nodes_[2]->store();
    ASSERT_NE(store2, nullptr);
    const PeerPlan* from0 = store2->NewestFrom(0);
    const PeerPlan* from1 = store2->NewestFrom(1);
    ASSERT_NE(from1, nullptr) << method;
    EXPECT_EQ(from1->hop_count, 0);
    if (method == "dmce+ppi+mh") {
      ASSERT_NE(from0, nullptr);
      EXPECT_EQ(from0->hop_count, 1);
      EXPECT_EQ(from0->sender_id, 1);
      EXPECT_EQ(from0->source_id, 0);
      EXPECT_GT(world.nodes_[1]->agent().gossip_counters()->relayed_sent, 0);
      EXPECT_GT(world.nodes_[2]->agent().gossip_counters()->accepted_relayed, 0);
      EXPECT_GE(world.last_status_[2].plan_hops[0], 1);
    } else {
      EXPECT_EQ(from0, nullptr);
      EXPECT_EQ(world.nodes_[1]->agent().gossip_counters()->relayed_sent, 0);
      EXPECT_EQ(world.last_status_[2].plan_hops[0], -1);
    }
    EXPECT_EQ(world.nodes_[0]->Neighbors(), std::vector<int>{1});
    EXPECT_EQ(world.nodes_[1]->Neighbors(), (std::vector<int>{0, 2}));
    // Map knowledge flows along the chain too (1 re-broadcasts what it merged).
    EXPECT_GT(world.nodes_[2]->agent().counters().cells_from_peers, 0);
    for (const auto& node : world.nodes_) EXPECT_EQ(node->counters().rejected_total(), 0) << method;
  }
}

TEST(RobotNode, PlansOfADeadRobotExpireAfterTc) {
  MiniWorld world(2, "dmce+ppi+mh", {{3.0, 8.0}, {6.0, 8.0}});
  world.Start();
  world.Run(8.0);
  ASSERT_NE(world.nodes_[0]->store()->NewestFrom(1), nullptr);
  ASSERT_GE(world.last_status_[0].plan_age_s[1], 0.0f);
  world.alive_[1] = false;  // robot 1's daemon dies
  const double killed = world.time_s_;
  const double tc = world.config(0).method_params.gossip.fresh_s;
  world.Run(tc - 1.0);
  EXPECT_GE(world.last_status_[0].plan_age_s[1], 0.0f);  // still fresh
  world.Run(2.0);
  EXPECT_EQ(world.last_status_[0].plan_age_s[1], -1.0f);
  EXPECT_EQ(world.nodes_[0]->store()->NewestFrom(1), nullptr);
  EXPECT_TRUE(world.nodes_[0]->Neighbors().empty());
  // The survivor keeps deciding.
  const int64_t before = world.nodes_[0]->agent().counters().decisions;
  world.Run(10.0);
  EXPECT_GT(world.nodes_[0]->agent().counters().decisions, before);
  EXPECT_GT(world.time_s_, killed + tc);
}

TEST(RobotNode, HostileInputsAreRejectedCountedAndDoNotStopPlanning) {
  MiniWorld world(2, "dmce+ppi+mh", {{3.0, 8.0}, {6.0, 8.0}});
  world.Start();
  world.Run(3.0);
  RobotNode& node = *world.nodes_[0];
  const NodeCounters before = node.counters();
  ChannelNames ch;
  const auto feed = [&](const std::string& channel, const std::vector<uint8_t>& b) { Feed(node, channel, b); };
  const double now = node.time_s();
  PeerPlan plan;
  plan.source_id = plan.sender_id = 1;
  plan.generation_time_s = now;
  plan.waypoints = {{6.0, 8.0}, {8.0, 8.0}};
  const std::vector<uint8_t> good_plan = EncodePlan(plan, now);
  std::vector<uint8_t> b = good_plan;
  b.pop_back();
  feed(ch.Rx(0, 1, RadioKind::kPlan), b);  // truncated
  feed(ch.Rx(0, 1, RadioKind::kPlan), EncodePose(0, 1, {3.0, 8.0}, 0.0));  // wrong fingerprint
  feed(ch.Rx(0, 1, RadioKind::kPlan), std::vector<uint8_t>(70000, 7));  // oversized
  plan.waypoints[1].x() = std::numeric_limits<double>::quiet_NaN();
  feed(ch.Rx(0, 1, RadioKind::kPlan), EncodePlan(plan, now));
  plan.waypoints[1] = {500.0, 8.0};
  feed(ch.Rx(0, 1, RadioKind::kPlan), EncodePlan(plan, now));
  plan.waypoints[1] = {8.0, 8.0};
  plan.generation_time_s = now + 60.0;
  feed(ch.Rx(0, 1, RadioKind::kPlan), EncodePlan(plan, now));  // a negative age
  feed(ch.Rx(0, 2, RadioKind::kPlan), good_plan);   // transmitter 2 is not in a team of 2
  feed(ch.Rx(0, 1, RadioKind::kPlan).substr(0, 9) + "7_PLAN", good_plan);  // DX0_RX1_7...: not ours
  feed(ch.Pose(0), EncodePose(0, 0, {3.0, 8.0}, 0.0));      // time going backwards
  feed(ch.Pose(0), EncodePose(99000000, 1, {3.0, 8.0}, 0.0));  // someone else's pose
  feed(ch.Scan(0), good_plan);
  OccupancyGrid other(GridGeometry{10, 10, 0.5, Eigen::Vector2d::Zero()});
  EncodePatch(other, 0, 0, 4, 4, 1, 1, 0, &b);
  feed(ch.Rx(0, 1, RadioKind::kMap), b);  // another grid
  EncodePatch(node.belief(), 0, 0, 4, 4, 0, 1, 0, &b);
  feed(ch.Rx(0, 1, RadioKind::kMap), b);  // claims to be robot 0's, sent by 1
  feed(ch.Rx(0, 1, RadioKind::kBeacon), EncodePose(0, 1, {std::numeric_limits<double>::infinity(), 0.0}, 0.0));
  const NodeCounters& after = node.counters();
  const auto delta = [&](Reject r) {
    return after.rejects[static_cast<size_t>(r)] - before.rejects[static_cast<size_t>(r)];
  };
  EXPECT_EQ(delta(Reject::kMalformed), 3);   // truncated plan, pose as plan, plan as scan
  EXPECT_EQ(delta(Reject::kOversized), 1);
  EXPECT_EQ(delta(Reject::kNonFinite), 2);   // NaN waypoint, infinite beacon
  EXPECT_EQ(delta(Reject::kOutOfMap), 1);
  EXPECT_EQ(delta(Reject::kFromFuture), 1);
  EXPECT_EQ(delta(Reject::kBadId), 3);       // transmitter 2, pose of robot 1, patch of robot 0 from 1
  EXPECT_EQ(delta(Reject::kStale), 1);
  EXPECT_EQ(delta(Reject::kBadGeometry), 1);
  EXPECT_EQ(after.ignored - before.ignored, 1);
  const size_t plan_input = static_cast<size_t>(Input::kPlan);
  EXPECT_EQ(after.rejects_by_input[plan_input] - before.rejects_by_input[plan_input], 7);
  // Still planning, and the status carries the counts.
  const int64_t decisions = node.agent().counters().decisions;
  world.Run(15.0);
  EXPECT_GT(node.agent().counters().decisions, decisions);
  const status_t& s = world.last_status_[0];
  EXPECT_EQ(s.num_rejects, status_t::REJECT_COUNT);
  EXPECT_EQ(s.rejects[status_t::REJECT_OVERSIZED], 1);
  EXPECT_EQ(s.rejects[status_t::REJECT_BAD_GEOMETRY], 1);
  EXPECT_EQ(s.rejects_by_input[status_t::INPUT_PLAN], 7);
}

TEST(RobotNode, RandomFloodOnEveryChannelNeverCrashes) {
  MiniWorld world(2, "dmce+ppi+mh", {{3.0, 8.0}, {6.0, 8.0}});
  world.Start();
  world.Run(2.0);
  RobotNode& node = *world.nodes_[0];
  Rng rng(5);
  ChannelNames ch;
  const std::vector<std::string> channels = {ch.Pose(0), ch.Scan(0), ch.Rx(0, 1, RadioKind::kPlan),
                                             ch.Rx(0, 1, RadioKind::kMap), ch.Rx(0, 1, RadioKind::kBeacon)};
  PeerPlan plan;
  plan.source_id = plan.sender_id = 1;
  plan.generation_time_s = node.time_s();
  plan.waypoints = {{6.0, 8.0}, {8.0, 8.0}, {9.0, 9.0}};
  std::vector<uint8_t> patch;
  EncodePatch(node.belief(), 0, 0, 16, 16, 1, 1, 0, &patch);
  const std::vector<uint8_t> seeds[3] = {EncodePlan(plan, node.time_s()), patch, EncodePose(0, 1, {3.0, 8.0}, 0.0)};
  for (int k = 0; k < 5000; ++k) {
    std::vector<uint8_t> b = seeds[k % 3];
    const int mode = static_cast<int>(rng.UniformInt(4));
    if (mode == 0) b.resize(rng.UniformInt(b.size()));
    else if (mode == 1) for (int j = 0; j < 3; ++j) b[rng.UniformInt(b.size())] ^= static_cast<uint8_t>(1 + rng.UniformInt(255));
    else if (mode == 2) { b.resize(rng.UniformInt(200)); for (auto& x : b) x = static_cast<uint8_t>(rng.NextU64()); }
    else b.resize(66000 + rng.UniformInt(1000));
    const std::string& c = channels[rng.UniformInt(channels.size())];
    node.OnMessage(SideOf(c), c, b.data(), b.size());
  }
  EXPECT_GT(node.counters().rejected_total(), 3000);
  const int64_t decisions = node.agent().counters().decisions;
  world.Run(10.0);
  EXPECT_GT(node.agent().counters().decisions, decisions);
  EXPECT_LE(world.log_.size(), 200u);  // rejects are logged rate-limited
}

TEST(RobotNode, AForgedSensorTimeCannotStallTheClockButARealStepIsFollowedEitherWay) {
  MiniWorld world(1, "frontier", {{3.0, 3.0}});
  world.Start();
  world.Run(2.0);
  RobotNode& node = *world.nodes_[0];
  ChannelNames ch;
  const auto pose_at = [&](double t) {
    const std::vector<uint8_t> b = EncodePose(static_cast<int64_t>(t * 1e6), 0, world.positions_[0], 0.0);
    Feed(node, ch.Pose(0), b);
  };
  pose_at(5000.0);  // forged: one pose 5000 s ahead
  EXPECT_EQ(node.counters().rejects[static_cast<size_t>(Reject::kFromFuture)], 1);
  world.Run(2.0);  // the real clock goes on
  EXPECT_NEAR(node.time_s(), 3.9, 1e-9);
  EXPECT_EQ(node.counters().rejected_total(), 1);
  // Three agreeing forged stamps at once do not capture it either: votes must span clock_resync_span_s.
  pose_at(1000.0);
  pose_at(1000.1);
  pose_at(1000.2);
  EXPECT_EQ(node.counters().rejects[static_cast<size_t>(Reject::kFromFuture)], 4);
  world.Run(0.5);
  EXPECT_NEAR(node.time_s(), 4.4, 1e-9);
  EXPECT_EQ(world.last_status_[0].clock_resyncs, 0);
  // A real step forward (the robot's clock set ahead): followed once the stamps agree over 1 s; the
  // daemon's own clock runs on smoothly from where it was (its stores and timers never jump).
  world.time_s_ = 1000.3;
  world.Run(2.0);  // 1000.3 .. 1002.2: rejected up to 1001.2, followed at 1001.3
  EXPECT_NEAR(node.time_s(), 4.4 + 0.9, 1e-5);
  EXPECT_EQ(world.last_status_[0].clock_resyncs, 2);  // the scans' clock and the poses'
  EXPECT_NE(world.last_status_[0].clock_offset_us, 0);
  // And back (a simulator restarted from 0): stale, then followed the same way.
  const int64_t stale = node.counters().rejects[static_cast<size_t>(Reject::kStale)];
  world.time_s_ = 0.0;
  world.Run(2.0);
  EXPECT_GT(node.counters().rejects[static_cast<size_t>(Reject::kStale)], stale);
  EXPECT_NEAR(node.time_s(), 4.4 + 0.9 + 0.9, 1e-5);
  EXPECT_EQ(world.last_status_[0].clock_resyncs, 4);
}

// Two authenticated robots whose clocks disagree by 40 s; robot 1 restarts with its clock stepped
// back 60 s. Its boot epoch (kept in state_dir) makes it new to robot 0 at once, and its plans'
// ages, not their stamps, place them on robot 0's clock: robot 0 holds its new plans within 2 s.
TEST(RobotNode, ARestartedRobotWhoseClockSteppedBackRejoinsWithinTwoSeconds) {
  const std::string dir = ::testing::TempDir() + "dexplore_rejoin_" + std::to_string(::getpid());
  const std::string key = dir + ".key";
  {
    std::ofstream(key) << "key 5 00112233445566778899aabbccddeeff00112233445566778899aabbccddeeff\n";
    ::chmod(key.c_str(), 0600);
  }
  MiniWorld world(2, "dmce+ppi+mh", {{3.0, 8.0}, {6.0, 8.0}});
  for (int i = 0; i < 2; ++i) {
    world.config(i).method_params.gossip.authenticate = true;
    world.config(i).method_params.gossip.key_file = key;
    world.config(i).state_dir = dir;
  }
  world.clock_offset_s_ = {100.0, 160.0};
  world.move_ = false;  // in radio range throughout
  world.Start();
  world.Run(10.0);
  const PlanStore* store = world.nodes_[0]->store();
  ASSERT_NE(store, nullptr);
  ASSERT_NE(store->NewestFrom(1), nullptr);
  EXPECT_GT(store->NewestFrom(1)->source_utime, int64_t{160} * 1000000);  // robot 1's clock
  const int64_t rejected = world.nodes_[0]->counters().rejected_total();
  EXPECT_EQ(rejected, 0);
  world.clock_offset_s_[1] = 100.0;  // stepped back 60 s
  world.Restart(1);
  EXPECT_EQ(world.nodes_[1]->agent().authenticator()->boot_epoch(), 2);
  world.Run(2.0);
  const PeerPlan* p = store->NewestFrom(1);
  ASSERT_NE(p, nullptr);
  // A plan of the restarted robot (stamped after the step back), generated in the last 2 s on robot 0's clock.
  EXPECT_LT(p->source_utime, int64_t{160} * 1000000);
  EXPECT_GE(p->generation_time_s, world.nodes_[0]->time_s() - 2.0);
  EXPECT_EQ(world.nodes_[0]->counters().rejected_total(), rejected);  // nothing of it rejected
  std::remove(key.c_str());
  std::remove((dir + "/boot_epoch.robot0").c_str());
  std::remove((dir + "/boot_epoch.robot1").c_str());
}

// Two-phase key rotation (docs/robots.md): the robots accept the new key one by one, then seal with
// it one by one, then drop the old one; at every step every robot still takes every peer's plans.
TEST(RobotNode, TheTeamKeepsExchangingPlansWhileRobotsTakeTheNewKeyOneByOne) {
  const std::string dir = ::testing::TempDir() + "dexplore_rotation_" + std::to_string(::getpid());
  const std::string a = "00112233445566778899aabbccddeeff00112233445566778899aabbccddeeff";
  const std::string b = "ffeeddccbbaa99887766554433221100ffeeddccbbaa99887766554433221100";
  const auto key_file = [&](const std::string& name, const std::string& text) {
    const std::string path = dir + "." + name + ".key";
    std::ofstream(path) << text;
    ::chmod(path.c_str(), 0600);
    return path;
  };
  const std::string old_key = key_file("old", "key 1 " + a + "\n");
  const std::string staged = key_file("staged", "key 1 " + a + "\naccept 2 " + b + "\n");
  const std::string active = key_file("active", "key 2 " + b + "\naccept 1 " + a + "\n");
  const std::string retired = key_file("retired", "key 2 " + b + "\n");
  MiniWorld world(3, "dmce+ppi+mh", {{3.0, 8.0}, {6.0, 8.0}, {9.0, 8.0}});
  for (int i = 0; i < 3; ++i) {
    world.config(i).method_params.gossip.authenticate = true;
    world.config(i).method_params.gossip.key_file = old_key;
    world.config(i).state_dir = dir;
  }
  world.move_ = false;  // all in radio range
  world.Start();
  world.Run(5.0);
  int steps = 0;
  for (const std::string& phase : {staged, active, retired}) {
    for (int i = 0; i < 3; ++i) {
      world.config(i).method_params.gossip.key_file = phase;
      world.Restart(i);
      world.Run(3.0);
      ++steps;
      for (int r = 0; r < 3; ++r) {
        const RobotNode& node = *world.nodes_[static_cast<size_t>(r)];
        EXPECT_EQ(node.counters().rejects[static_cast<size_t>(Reject::kWrongKey)], 0) << "step " << steps << " robot " << r;
        for (int peer = 0; peer < 3; ++peer) {
          if (peer == r) continue;
          const PeerPlan* p = node.store()->NewestFrom(peer);
          ASSERT_NE(p, nullptr) << "step " << steps << ": robot " << r << " holds no plan of " << peer;
          EXPECT_GE(p->generation_time_s, node.time_s() - 2.0) << "step " << steps << " robot " << r << " peer " << peer;
        }
      }
    }
  }
  EXPECT_EQ(steps, 9);
  EXPECT_EQ(world.nodes_[0]->agent().authenticator()->keys().current().id, 2);
  for (const std::string& f : {old_key, staged, active, retired}) std::remove(f.c_str());
  for (int i = 0; i < 3; ++i) std::remove((dir + "/boot_epoch.robot" + std::to_string(i)).c_str());
}

TEST(SensorClock, OnTheWallClockTheFirstStampMustBeNearItAndVotesMustSpanMonotonicTime) {
  SensorClock clock(true, 5.0, 1.0);
  bool resynced = false;
  const int64_t wall = 1'700'000'000'000'000;
  EXPECT_EQ(clock.Check(1'000'000, 0, wall, &resynced), Reject::kFromFuture);  // a sim stamp on a robot
  EXPECT_FALSE(clock.started());
  EXPECT_EQ(clock.Check(wall + 100'000, 0, wall, &resynced), Reject::kNone);
  EXPECT_FALSE(resynced);
  // A burst of agreeing stamps 1 s apart in their own time but sent within 10 ms: not a clock step.
  for (int k = 0; k < 5; ++k)
    EXPECT_NE(clock.Check(wall + 60'000'000 + k * 500'000, 1'000 * k, wall, &resynced), Reject::kNone) << k;
  // The same stamps arriving at their own pace are.
  Reject last = Reject::kFromFuture;
  for (int k = 0; k < 5 && last != Reject::kNone; ++k)
    last = clock.Check(wall + 90'000'000 + k * 500'000, 1'000'000 + k * 500'000, wall, &resynced);
  EXPECT_EQ(last, Reject::kNone);
  EXPECT_TRUE(resynced);
  EXPECT_EQ(clock.last(), wall + 90'000'000 + 2 * 500'000);
}

/// The navigation stack's answer to `goal`, as a Nav2 bridge sends it.
goal_result_t ResultFor(const goal_t& goal, int8_t outcome) {
  goal_result_t r;
  r.utime = 123456;
  r.robot_id = goal.robot_id;
  r.sequence = goal.sequence;
  r.instance_id = goal.instance_id;
  r.outcome = outcome;
  r.x = goal.x;
  r.y = goal.y;
  r.error_code = outcome == goal_result_t::OUTCOME_UNREACHABLE ? 9000 : 0;
  r.reason = outcome == goal_result_t::OUTCOME_UNREACHABLE ? "no valid path found" : "";
  return r;
}

double Diagnostic(const status_t& s, const std::string& name) {
  const auto it = std::find(s.diagnostic_names.begin(), s.diagnostic_names.end(), name);
  EXPECT_NE(it, s.diagnostic_names.end()) << name;
  return it == s.diagnostic_names.end() ? -1.0 : s.diagnostic_values[static_cast<size_t>(it - s.diagnostic_names.begin())];
}

/// A robot exploring with MCTS that then stands still with an active goal
/// (two ticks at rest: its belief stops changing, so the goal only changes
/// if something tells it to). `last_goal` follows DX0_GOAL.
struct RobotAtRest {
  RobotAtRest() : world(1, "mcts", {{3.0, 3.0}}) {
    world.Start();
    world.bus_.Subscribe("DX0_GOAL", [this](const std::string&, const uint8_t* d, size_t n) {
      last_goal = Decode<goal_t>(std::vector<uint8_t>(d, d + n));
    });
    world.Run(2.0);
    world.move_ = false;
    world.Run(0.2);
  }
  RobotNode& node() { return *world.nodes_[0]; }
  const status_t& status() { return world.last_status_[0]; }
  MiniWorld world;
  goal_t last_goal;
};

TEST(RobotNode, AnUnreachableGoalResultBlacklistsTheGoalAndTheDaemonDecidesAgain) {
  RobotAtRest r;
  RobotNode& node = r.node();
  const std::vector<std::string> subs = node.RobotSubscriptions();
  EXPECT_NE(std::find(subs.begin(), subs.end(), "DX0_GOAL_RESULT"), subs.end());
  ASSERT_TRUE(node.has_goal());
  const goal_t goal = r.last_goal;
  ASSERT_EQ(goal.state, goal_t::STATE_ACTIVE);
  ASSERT_EQ(goal.sequence, node.agent().goal().sequence);
  EXPECT_EQ(Diagnostic(r.status(), "goals_unreachable"), 0.0);
  const int64_t decisions = node.agent().counters().decisions;
  // Through the bus, as dexplored receives it.
  r.world.bus_.Publish(r.world.names_.GoalResult(0), Bytes(ResultFor(goal, goal_result_t::OUTCOME_UNREACHABLE)));
  r.world.DeliverAll();
  EXPECT_EQ(node.counters().goal_results, 1);
  EXPECT_EQ(node.counters().goals_unreachable, 1);
  EXPECT_EQ(node.counters().rejected_total(), 0);
  char line[200];
  std::snprintf(line, sizeof line, "navigation reported goal %lld at (%.2f, %.2f) unreachable (code 9000: no valid path found): "
                "blacklisted, deciding again", (long long)goal.sequence, goal.x, goal.y);
  ASSERT_FALSE(r.world.log_.empty());
  EXPECT_NE(r.world.log_.back().find(line), std::string::npos) << r.world.log_.back();
  // The next tick publishes the drop: a new sequence, no goal until the planner may decide again.
  r.world.Step();
  EXPECT_EQ(r.last_goal.sequence, goal.sequence + 1);
  EXPECT_EQ(r.last_goal.state, goal_t::STATE_IDLE);
  EXPECT_FALSE(node.has_goal());
  EXPECT_EQ(r.status().goals_unreachable, 1);
  EXPECT_EQ(r.status().goal_sequence, goal.sequence + 1);
  EXPECT_EQ(Diagnostic(r.status(), "goals_unreachable"), 1.0) << "the planner blacklisted it";
  // idle_retry_s later it decides again.
  r.world.Run(node.config().agent.idle_retry_s + 0.2);
  EXPECT_GT(node.agent().counters().decisions, decisions);
  EXPECT_GT(r.last_goal.sequence, goal.sequence + 1);
}

TEST(RobotNode, InvalidGoalResultsAreRejectedCountedAndDropNothing) {
  RobotAtRest r;
  RobotNode& node = r.node();
  ASSERT_TRUE(node.has_goal());
  const goal_t goal = r.last_goal;
  ASSERT_EQ(goal.state, goal_t::STATE_ACTIVE);
  const NodeCounters before = node.counters();
  const std::string channel = r.world.names_.GoalResult(0);
  const auto feed = [&](const std::vector<uint8_t>& b) { Feed(node, channel, b); };
  const goal_result_t valid = ResultFor(goal, goal_result_t::OUTCOME_UNREACHABLE);
  std::vector<uint8_t> b = Bytes(valid);
  b.pop_back();
  feed(b);                                                     // truncated
  feed(EncodePose(0, 0, {3.0, 3.0}, 0.0));                     // another type
  feed(std::vector<uint8_t>(70000, 7));                        // oversized
  goal_result_t bad = valid;
  bad.outcome = 7;
  feed(Bytes(bad));                                            // no such outcome
  bad = valid;
  bad.x = std::numeric_limits<double>::quiet_NaN();
  feed(Bytes(bad));
  bad = valid;
  bad.y = 500.0;
  feed(Bytes(bad));                                            // outside the map
  bad = valid;
  bad.robot_id = 1;
  feed(Bytes(bad));                                            // another robot's
  bad = valid;
  bad.sequence = goal.sequence + 1;
  feed(Bytes(bad));                                            // a goal not published yet
  const NodeCounters& after = node.counters();
  const auto delta = [&](Reject reason) {
    return after.rejects[static_cast<size_t>(reason)] - before.rejects[static_cast<size_t>(reason)];
  };
  EXPECT_EQ(delta(Reject::kMalformed), 3);
  EXPECT_EQ(delta(Reject::kOversized), 1);
  EXPECT_EQ(delta(Reject::kNonFinite), 1);
  EXPECT_EQ(delta(Reject::kOutOfMap), 1);
  EXPECT_EQ(delta(Reject::kBadId), 1);
  EXPECT_EQ(delta(Reject::kFromFuture), 1);
  EXPECT_EQ(after.rejected_total() - before.rejected_total(), 8);
  const size_t input = static_cast<size_t>(Input::kGoalResult);
  EXPECT_EQ(after.rejects_by_input[input] - before.rejects_by_input[input], 8);
  // Reached and canceled are received and change nothing either.
  feed(Bytes(ResultFor(goal, goal_result_t::OUTCOME_REACHED)));
  feed(Bytes(ResultFor(goal, goal_result_t::OUTCOME_CANCELED)));
  EXPECT_EQ(after.goal_results, 2);
  EXPECT_EQ(after.goals_unreachable, 0);
  EXPECT_EQ(after.rejected_total() - before.rejected_total(), 8);
  r.world.Step();
  EXPECT_TRUE(node.has_goal());
  EXPECT_EQ(r.last_goal.sequence, goal.sequence) << "the goal stands";
  const status_t& s = r.status();
  EXPECT_EQ(s.goals_unreachable, 0);
  EXPECT_EQ(Diagnostic(s, "goals_unreachable"), 0.0);
  EXPECT_EQ(s.num_inputs, status_t::INPUT_COUNT);
  ASSERT_EQ(s.rejects_by_input.size(), static_cast<size_t>(status_t::INPUT_COUNT));
  EXPECT_EQ(s.rejects_by_input[status_t::INPUT_GOAL_RESULT], 8);
  EXPECT_EQ(s.rejects[status_t::REJECT_FROM_FUTURE], 1);
}

/// `goal`'s result with its point moved by `distance` metres, towards the room's centre (inside the map).
goal_result_t ResultOffPoint(const goal_t& goal, int8_t outcome, double distance) {
  goal_result_t r = ResultFor(goal, outcome);
  const Eigen::Vector2d centre = Room().geometry().CellCenter(30, 20);
  const Eigen::Vector2d at(goal.x, goal.y);
  const Eigen::Vector2d p = at + distance * (centre - at).normalized();
  r.x = p.x();
  r.y = p.y();
  return r;
}

TEST(RobotNode, AGoalResultMustNameAnActiveGoalAtItsPoint) {
  RobotAtRest r;
  RobotNode& node = r.node();
  ASSERT_TRUE(node.has_goal());
  const goal_t goal = r.last_goal;
  ASSERT_EQ(goal.state, goal_t::STATE_ACTIVE);
  const double tolerance = node.config().agent.goal_tolerance_m;
  const std::string channel = r.world.names_.GoalResult(0);
  const auto feed = [&](const goal_result_t& m) {
    Feed(node, channel, Bytes(m));
  };
  const auto malformed = [&] { return node.counters().rejects[static_cast<size_t>(Reject::kMalformed)]; };
  const int64_t malformed_before = malformed();
  // The goal's sequence, another point: it could blacklist any point of the map.
  feed(ResultOffPoint(goal, goal_result_t::OUTCOME_UNREACHABLE, tolerance + 0.05));
  EXPECT_EQ(malformed(), malformed_before + 1);
  EXPECT_EQ(node.counters().goal_results, 0);
  EXPECT_EQ(node.counters().goals_unreachable, 0);
  r.world.Step();
  EXPECT_EQ(r.last_goal.sequence, goal.sequence) << "the goal stands";
  EXPECT_EQ(Diagnostic(r.status(), "goals_unreachable"), 0.0) << "nothing blacklisted";
  // Within goal_tolerance_m (a bridge rounding the point, or one that kept the point
  // of an earlier sequence of the same goal): accepted, and the goal dropped.
  feed(ResultOffPoint(goal, goal_result_t::OUTCOME_UNREACHABLE, 0.5 * tolerance));
  EXPECT_EQ(malformed(), malformed_before + 1);
  EXPECT_EQ(node.counters().goal_results, 1);
  EXPECT_EQ(node.counters().goals_unreachable, 1);
  r.world.Step();
  const goal_t idle = r.last_goal;
  ASSERT_EQ(idle.sequence, goal.sequence + 1);
  ASSERT_EQ(idle.state, goal_t::STATE_IDLE);
  // An idle goal has nothing to reach: no result answers it, whatever its outcome.
  feed(ResultFor(idle, goal_result_t::OUTCOME_UNREACHABLE));
  feed(ResultFor(idle, goal_result_t::OUTCOME_CANCELED));
  EXPECT_EQ(malformed(), malformed_before + 3);
  EXPECT_EQ(node.counters().goal_results, 1);
  EXPECT_EQ(node.counters().goals_unreachable, 1);
  // The earlier, active goal is still in the ring: a late report about it is accepted.
  feed(ResultFor(goal, goal_result_t::OUTCOME_CANCELED));
  EXPECT_EQ(node.counters().goal_results, 2);
  EXPECT_EQ(node.counters().rejected_total(), 3);
  const size_t input = static_cast<size_t>(Input::kGoalResult);
  EXPECT_EQ(node.counters().rejects_by_input[input], 3);
  r.world.Step();
  EXPECT_EQ(Diagnostic(r.status(), "goals_unreachable"), 1.0);
}

TEST(RobotNode, AGoalResultForASequenceNoLongerInTheRingIsStale) {
  RobotAtRest r;
  RobotNode& node = r.node();
  std::map<int64_t, goal_t> goals;  // every goal published from now on, by sequence
  r.world.bus_.Subscribe("DX0_GOAL", [&](const std::string&, const uint8_t* d, size_t n) {
    const goal_t g = Decode<goal_t>(std::vector<uint8_t>(d, d + n));
    goals[g.sequence] = g;
  });
  const goal_t first = r.last_goal;
  ASSERT_EQ(first.state, goal_t::STATE_ACTIVE);
  goals[first.sequence] = first;
  const std::string channel = r.world.names_.GoalResult(0);
  const auto feed = [&](const goal_result_t& m) {
    Feed(node, channel, Bytes(m));
  };
  // Each goal reported unreachable costs two sequences: the drop (idle), then the next decision.
  while (goals.rbegin()->first < first.sequence + RobotNode::kGoalsRemembered) {
    ASSERT_TRUE(node.has_goal()) << "the planner found another goal";
    feed(ResultFor(r.last_goal, goal_result_t::OUTCOME_UNREACHABLE));
    r.world.Run(node.config().agent.idle_retry_s + 0.3);
  }
  ASSERT_TRUE(node.has_goal());
  const int64_t newest = goals.rbegin()->first;
  ASSERT_EQ(r.last_goal.sequence, newest);
  ASSERT_EQ(static_cast<int64_t>(goals.size()), newest - first.sequence + 1) << "one sequence after the other";
  const NodeCounters before = node.counters();
  const auto stale = [&] { return node.counters().rejects[static_cast<size_t>(Reject::kStale)]; };
  // Beyond the ring: the first goal, and the newest one the ring no longer holds.
  feed(ResultFor(first, goal_result_t::OUTCOME_UNREACHABLE));
  feed(ResultFor(goals.at(newest - RobotNode::kGoalsRemembered), goal_result_t::OUTCOME_UNREACHABLE));
  EXPECT_EQ(stale(), before.rejects[static_cast<size_t>(Reject::kStale)] + 2);
  EXPECT_EQ(node.counters().goal_results, before.goal_results);
  EXPECT_EQ(node.counters().goals_unreachable, before.goals_unreachable);
  // Never published, and not ahead either.
  goal_t never = first;
  never.sequence = -3;
  feed(ResultFor(never, goal_result_t::OUTCOME_UNREACHABLE));
  EXPECT_EQ(stale(), before.rejects[static_cast<size_t>(Reject::kStale)] + 3);
  EXPECT_EQ(node.counters().rejected_total(), before.rejected_total() + 3);
  // The oldest active goal the ring holds still counts (a late report): blacklisted, the current goal kept.
  const goal_t* oldest_held = nullptr;
  for (int64_t q = newest - RobotNode::kGoalsRemembered + 1; q <= newest && oldest_held == nullptr; ++q)
    if (goals.at(q).state == goal_t::STATE_ACTIVE) oldest_held = &goals.at(q);
  ASSERT_NE(oldest_held, nullptr);
  ASSERT_NE(oldest_held->sequence, newest);
  feed(ResultFor(*oldest_held, goal_result_t::OUTCOME_UNREACHABLE));
  EXPECT_EQ(node.counters().goal_results, before.goal_results + 1);
  EXPECT_EQ(node.counters().goals_unreachable, before.goals_unreachable + 1);
  EXPECT_EQ(node.counters().rejected_total(), before.rejected_total() + 3);
  r.world.Step();
  EXPECT_TRUE(node.has_goal());
  EXPECT_EQ(r.last_goal.sequence, newest) << "the current goal stands";
}

TEST(RobotNode, RobotIoArrivingThroughTheRadioIsRejectedAndChangesNothing) {
  RobotAtRest r;
  RobotNode& node = r.node();
  ASSERT_TRUE(node.has_goal());
  const goal_t goal = r.last_goal;
  const int64_t known = node.belief().known_count();
  const int64_t ticks = node.agent().counters().ticks;
  const Eigen::Vector2d position = node.position();
  const NodeCounters before = node.counters();
  ChannelNames ch;
  const auto radio = [&](const std::string& channel, const std::vector<uint8_t>& b) {
    node.OnMessage(Side::kRadio, channel, b.data(), b.size());
  };
  // Every one of these would be accepted on the robot side: a well-formed scan of
  // walls all around, a pose, a local map tile, a goal and an answer to the current goal.
  const dexplore_msgs::scan_t scan =
      RingScan(static_cast<int64_t>(std::llround((node.time_s() + 0.05) * 1e6)), {10.0, 10.0}, 180, 1.0f);
  radio(ch.Scan(0), Bytes(scan));
  radio(ch.Pose(0), EncodePose(scan.utime, 0, {10.0, 10.0}, 0.0));
  std::vector<uint8_t> tile;
  OccupancyGrid walls(node.belief().geometry(), Cell::kOccupied);
  EncodePatch(walls, 0, 0, 16, 16, 0, 1, scan.utime, &tile);
  radio(ch.LocalMap(0), tile);
  goal_t forged = goal;
  forged.sequence = std::numeric_limits<int64_t>::max();
  forged.x = 20.0;
  radio(ch.Goal(0), Bytes(forged));
  radio(ch.GoalResult(0), Bytes(ResultFor(goal, goal_result_t::OUTCOME_UNREACHABLE)));
  const NodeCounters& after = node.counters();
  EXPECT_EQ(after.rejects[static_cast<size_t>(Reject::kWrongSide)], 5);
  EXPECT_EQ(after.rejected_total() - before.rejected_total(), 5);
  for (Input input : {Input::kPose, Input::kScan, Input::kLocalMap, Input::kGoal, Input::kGoalResult})
    EXPECT_EQ(after.rejects_by_input[static_cast<size_t>(input)] -
                  before.rejects_by_input[static_cast<size_t>(input)], 1) << static_cast<int>(input);
  EXPECT_EQ(node.agent().counters().ticks, ticks) << "no tick on a forged scan";
  EXPECT_EQ(node.belief().known_count(), known) << "no forged wall mapped";
  EXPECT_EQ(node.position(), position);
  EXPECT_EQ(after.goal_results, 0);
  r.world.Step();
  EXPECT_EQ(r.last_goal.sequence, goal.sequence) << "the goal stands";
  EXPECT_EQ(r.status().rejects[status_t::REJECT_WRONG_SIDE], 5);
  EXPECT_EQ(r.status().rejects_by_input[status_t::INPUT_GOAL], 1);
  // The radio side's subscriptions are the only ones naming peers' broadcasts; the robot side's only our own.
  for (const std::string& s : node.RobotSubscriptions()) EXPECT_EQ(s.find("_RX"), std::string::npos) << s;
  const std::vector<std::string> radio_subs = node.RadioSubscriptions();
  EXPECT_NE(std::find(radio_subs.begin(), radio_subs.end(), "DX0_RX[0-9]+_(MAP|BEACON)"), radio_subs.end());
}

TEST(RobotNode, GoalsNameTheDaemonInstanceAndResultsForAnotherInstanceAreStale) {
  RobotAtRest r;
  RobotNode& node = r.node();
  const goal_t goal = r.last_goal;
  EXPECT_NE(goal.instance_id, 0);
  EXPECT_EQ(goal.instance_id, node.instance_id());
  goal_result_t other = ResultFor(goal, goal_result_t::OUTCOME_UNREACHABLE);
  other.instance_id = goal.instance_id + 1;  // the daemon before a restart (its sequences may match ours)
  Feed(node, r.world.names_.GoalResult(0), Bytes(other));
  EXPECT_EQ(node.counters().rejects[static_cast<size_t>(Reject::kStale)], 1);
  EXPECT_EQ(node.counters().goals_unreachable, 0);
  Feed(node, r.world.names_.GoalResult(0), Bytes(ResultFor(goal, goal_result_t::OUTCOME_UNREACHABLE)));
  EXPECT_EQ(node.counters().goals_unreachable, 1);
  // Two starts, two instances (random, not the clock).
  DaemonConfig c = node.config();
  MemoryBus robot, radio;
  RobotNode a(c, &robot, &radio), b(c, &robot, &radio);
  EXPECT_NE(a.instance_id(), b.instance_id());
  EXPECT_GT(a.instance_id(), 0);
  EXPECT_THROW(RobotNode(c, &robot, &robot), std::invalid_argument) << "robot I/O on the radio's transport";
}

TEST(RobotNode, IdleAndStopGoalsLieInsideTheMapEvenBeforeAnyPose) {
  DaemonConfig c;
  c.num_robots = 1;
  c.map = Room().geometry();
  c.map.origin = {10.0, 10.0};  // (0, 0), where the node starts without a pose, is outside
  MemoryBus robot, radio;
  std::vector<goal_t> goals;
  robot.Subscribe("DX0_GOAL", [&](const std::string&, const uint8_t* d, size_t n) {
    goals.push_back(Decode<goal_t>(std::vector<uint8_t>(d, d + n)));
  });
  RobotNode node(c, &robot, &radio);
  node.SetLogSink(nullptr);
  node.Shutdown();
  robot.Deliver();
  ASSERT_EQ(goals.size(), 1u);
  EXPECT_EQ(goals[0].state, goal_t::STATE_STOP);
  EXPECT_TRUE(c.map.Contains({goals[0].x, goals[0].y})) << goals[0].x << ", " << goals[0].y;
  EXPECT_EQ(goals[0].instance_id, node.instance_id());
  EXPECT_TRUE(radio.history().empty()) << "goals and status stay on the robot side";
}

TEST(RobotNode, LockstepTicksOnlyOnceTheRadioDeliveredEverythingForTheTick) {
  MiniWorld world(2, "dmce+ppi+mh", {{3.0, 8.0}, {6.0, 8.0}});
  world.Start();
  world.Run(2.0);
  RobotNode& peer = *world.nodes_[1];
  DaemonConfig c = world.config(0);
  c.lockstep = true;
  MemoryBus robot, radio;
  RobotNode node(c, &robot, &radio);
  node.SetLogSink(nullptr);
  ChannelNames ch;
  const int64_t utime = 2000000;
  dexplore_msgs::scan_t scan = RingScan(0, {3.0, 8.0}, 90, 2.0f);
  const auto marker = [&](int64_t t) {
    const std::vector<uint8_t> b = EncodePose(t, 0, {0.0, 0.0}, 0.0);
    node.OnMessage(Side::kRadio, ch.RadioTick(0), b.data(), b.size());
  };
  // Marker first (the usual order): the scan ticks at once.
  marker(utime);
  Feed(node, ch.Pose(0), EncodePose(utime, 0, {3.0, 8.0}, 0.0));
  scan.utime = utime;
  Feed(node, ch.Scan(0), Bytes(scan));
  EXPECT_EQ(node.agent().counters().ticks, 1);
  // The next tick's scan overtakes the radio's deliveries (two sockets): it waits.
  const int64_t next = utime + 100000;
  Feed(node, ch.Pose(0), EncodePose(next, 0, {3.0, 8.0}, 0.0));
  scan.utime = next;
  Feed(node, ch.Scan(0), Bytes(scan));
  EXPECT_TRUE(node.scan_waiting_for_radio());
  EXPECT_EQ(node.agent().counters().ticks, 1);
  // A delivery for that tick (the peer's beacon of the tick before), then the marker: it counts in the tick.
  const std::vector<uint8_t> beacon = EncodePose(utime, 1, peer.position(), 0.0);
  node.OnMessage(Side::kRadio, ch.Rx(0, 1, RadioKind::kBeacon), beacon.data(), beacon.size());
  marker(utime);
  EXPECT_TRUE(node.scan_waiting_for_radio()) << "a marker of an earlier tick releases nothing";
  marker(next);
  EXPECT_FALSE(node.scan_waiting_for_radio());
  EXPECT_EQ(node.agent().counters().ticks, 2);
  EXPECT_EQ(node.agent().counters().radio_received, 1);
  EXPECT_EQ(node.Neighbors(), std::vector<int>{1});
  EXPECT_EQ(node.counters().rejected_total(), 0);
}

TEST(DaemonConfig, FileFlagsAndErrors) {
  const std::string path = ::testing::TempDir() + "/dexplored_test.toml";
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    std::fputs("# a robot\nrobot_id = 2\nnum_robots = 3\nmethod = \"dmce+ppi\"  # comment\n[map]\nwidth = 40\n"
               "height = 30\nresolution = 0.25\norigin_x = -1.5\n[mcts]\nmin_root_visits = 12\n[gossip]\n"
               "relay_policy = 'hop-limited'\n",
               f);
    std::fclose(f);
  }
  DaemonConfig c;
  c.LoadFile(path);
  EXPECT_EQ(c.robot_id, 2);
  EXPECT_EQ(c.method, "dmce+ppi");
  EXPECT_EQ(c.map.width, 40);
  EXPECT_DOUBLE_EQ(c.map.resolution, 0.25);
  EXPECT_DOUBLE_EQ(c.map.origin.x(), -1.5);
  EXPECT_EQ(c.method_params.mcts.min_root_visits, 12);
  EXPECT_EQ(c.method_params.gossip.relay_policy, "hop-limited");
  EXPECT_NO_THROW(c.Validate());
  c.Set("robot_id", "3");
  EXPECT_THROW(c.Validate(), std::invalid_argument);
  EXPECT_THROW(c.Set("mcts.nonsense", "1"), std::invalid_argument);
  EXPECT_THROW(c.Set("robot_id", "two"), std::invalid_argument);
  EXPECT_THROW(c.Set("map.resolution", "nan"), std::invalid_argument);
  c.Set("robot_id", "0");
  c.Set("method", "magic");
  try {
    c.Validate();
    ADD_FAILURE() << "unknown method accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dmce+ppi+mh"), std::string::npos) << "should list the methods";
  }
  // Dump() loads back to the same values.
  c.Set("method", "frontier");
  const std::string dumped = ::testing::TempDir() + "/dexplored_dump.toml";
  {
    std::FILE* f = std::fopen(dumped.c_str(), "w");
    std::fputs(c.Dump().c_str(), f);
    std::fclose(f);
  }
  DaemonConfig d;
  d.LoadFile(dumped);
  EXPECT_EQ(d.Dump(), c.Dump());
  std::FILE* f = std::fopen(path.c_str(), "w");
  std::fputs("robot_id = 1\nthis is not a setting\n", f);
  std::fclose(f);
  try {
    d.LoadFile(path);
    ADD_FAILURE() << "bad line accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(":2:"), std::string::npos) << e.what();
  }
  EXPECT_THROW(d.LoadFile("/nonexistent/dexplored.toml"), std::runtime_error);
}

}  // namespace
}  // namespace dexplore
