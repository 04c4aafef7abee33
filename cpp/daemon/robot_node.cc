#include "dexplore/daemon/robot_node.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <dexplore_msgs/goal_result_t.hpp>
#include <dexplore_msgs/goal_t.hpp>
#include <dexplore_msgs/plan_t.hpp>
#include <dexplore_msgs/pose_t.hpp>
#include <dexplore_msgs/status_t.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

#include "dexplore/gossip/plan_codec.h"
#include "dexplore/planners/decision_csv.h"
#include "dexplore/planners/planner_factory.h"

namespace dexplore {

namespace {
constexpr int kMaxBeams = 100000;

int64_t WallMicros(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration_cast<std::chrono::microseconds>(b - a).count();
}

// A daemon start's name in its goals: random, not the clock, so two starts
// within a clock tick (or a clock reset) still differ. Positive and never 0.
int64_t DrawInstanceId() {
  std::random_device entropy;
  const uint64_t bits = (uint64_t{entropy()} << 32) ^ uint64_t{entropy()};
  const int64_t id = static_cast<int64_t>(bits & static_cast<uint64_t>(INT64_MAX));
  return id != 0 ? id : 1;
}

// test.throw_at_decision (test-only): the planner, except that its n-th
// Decide() throws, as a planner bug would, so tests can hold the daemon's
// containment and the bridge's watchdog against a real process.
class ThrowingPlanner final : public Planner {
 public:
  ThrowingPlanner(std::unique_ptr<Planner> inner, int throw_at) : inner_(std::move(inner)), throw_at_(throw_at) {}
  std::string name() const override { return inner_->name(); }
  void Think(const PlannerContext& ctx, int iterations) override { inner_->Think(ctx, iterations); }
  double think_period_s() const override { return inner_->think_period_s(); }
  Decision Decide(const PlannerContext& ctx) override {
    if (++calls_ == throw_at_)
      throw std::runtime_error("test.throw_at_decision: planner exception injected at decision " +
                               std::to_string(throw_at_));
    return inner_->Decide(ctx);
  }
  std::vector<Eigen::Vector2d> CurrentPlan() const override { return inner_->CurrentPlan(); }
  void OnGoalUnreachable(const Eigen::Vector2d& goal) override { inner_->OnGoalUnreachable(goal); }
  bool GoalExhausted(const PlannerContext& ctx) override { return inner_->GoalExhausted(ctx); }
  double replan_period_s() const override { return inner_->replan_period_s(); }
  const std::vector<DecisionRecord>& DecisionLog() const override { return inner_->DecisionLog(); }
  const std::vector<RolloutRecord>& RolloutLog() const override { return inner_->RolloutLog(); }
  std::map<std::string, double> Diagnostics() const override { return inner_->Diagnostics(); }

 private:
  std::unique_ptr<Planner> inner_;
  int throw_at_;
  int calls_ = 0;
};

std::unique_ptr<Planner> MakeDaemonPlanner(const DaemonConfig& c) {
  std::unique_ptr<Planner> planner = MakePlanner(c.method, c.method_params, c.robot, c.robot_id);
  if (c.test_throw_at_decision > 0) planner = std::make_unique<ThrowingPlanner>(std::move(planner), c.test_throw_at_decision);
  return planner;
}

template <typename Msg>
std::vector<uint8_t> Encode(const Msg& msg) {
  std::vector<uint8_t> out(static_cast<size_t>(msg.getEncodedSize()));
  msg.encode(out.data(), 0, static_cast<int>(out.size()));
  return out;
}
}  // namespace

static_assert(kNumInputs == dexplore_msgs::status_t::INPUT_COUNT, "Input must mirror status_t INPUT_");
static_assert(static_cast<int>(Input::kGoalResult) == dexplore_msgs::status_t::INPUT_GOAL_RESULT, "");
static_assert(static_cast<int>(Input::kGoal) == dexplore_msgs::status_t::INPUT_GOAL, "");

int64_t NodeCounters::rejected_total() const {
  int64_t sum = 0;
  for (int64_t r : rejects) sum += r;
  return sum;
}

RobotNode::RobotNode(const DaemonConfig& config, Transport* robot_side, Transport* radio_side, int64_t instance_id)
    : config_((config.Validate(), config)),
      robot_(robot_side),
      radio_(radio_side),
      instance_id_(instance_id != 0 ? instance_id : DrawInstanceId()),
      pose_clock_(config.clock == "wall", config.max_clock_jump_s, config.clock_resync_span_s),
      scan_clock_(config.clock == "wall", config.max_clock_jump_s, config.clock_resync_span_s),
      reported_belief_(config.map) {
  if (robot_ == nullptr || radio_ == nullptr) throw std::invalid_argument("RobotNode: transports must not be null");
  if (robot_ == radio_)
    throw std::invalid_argument("RobotNode: the robot side and the radio need separate transports "
                                "(robot I/O must not travel on the radio)");
  channels_.prefix = config_.channel_prefix;
  log_ = [](const std::string& line) { std::cerr << line << std::endl; };
  // A restart is new to the team by its boot epoch, whatever this robot's clock says.
  const int64_t boot_epoch = config_.method_params.gossip.authenticate ? NextBootEpoch() : 1;
  agent_ = std::make_unique<RobotAgent>(
      config_.robot_id, config_.num_robots, config_.method, config_.method_params, config_.robot, config_.agent,
      config_.map, MakeDaemonPlanner(config_), config_.seed, nullptr, boot_epoch);
  if (!config_.decisions_csv.empty()) {
    decisions_out_.open(config_.decisions_csv, std::ios::out | std::ios::trunc);
    if (!decisions_out_)
      throw std::invalid_argument("decisions_csv: cannot write " + config_.decisions_csv +
                                  " (does its directory exist and is it writable?)");
    decisions_out_ << DecisionCsvHeader() << '\n' << std::flush;
  }
}

void RobotNode::WriteNewDecisions() {
  const std::vector<DecisionRecord>& log = agent_->planner().DecisionLog();
  if (!decisions_out_.is_open() || decisions_written_ >= log.size()) return;
  for (; decisions_written_ < log.size(); ++decisions_written_)
    decisions_out_ << DecisionCsvRow(config_.robot_id, log[decisions_written_]) << '\n';
  decisions_out_.flush();
}

int64_t RobotNode::NextBootEpoch() const {
  std::string dir = config_.state_dir;
  if (dir.empty()) {
    const char* xdg = std::getenv("XDG_STATE_HOME");
    const char* home = std::getenv("HOME");
    if (xdg != nullptr && *xdg != '\0') {
      dir = std::string(xdg) + "/dexplore";
    } else if (home != nullptr && *home != '\0') {
      dir = std::string(home) + "/.local/state/dexplore";
    } else {
      throw std::invalid_argument("authenticated gossip keeps a boot epoch on disk: set state_dir (neither "
                                  "XDG_STATE_HOME nor HOME is set)");
    }
  }
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  const std::string path = dir + "/boot_epoch.robot" + std::to_string(config_.robot_id);
  int64_t epoch = 0;
  {
    std::ifstream in(path);
    if (in && !(in >> epoch)) epoch = -1;
  }
  if (epoch < 0 || epoch >= (int64_t{1} << 62))
    throw std::invalid_argument(path + " does not hold a boot epoch (a non-negative integer); remove it only if "
                                "every peer has restarted since, else peers reject this robot as replayed");
  ++epoch;
  // Written to a temporary file and renamed, so a crash leaves the old epoch or the new one.
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << epoch << '\n';
    out.flush();
    if (!out) throw std::invalid_argument("cannot write the boot epoch to " + tmp + "; set state_dir to a writable "
                                          "directory");
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw std::invalid_argument("cannot save the boot epoch as " + path + ": " + ec.message());
  return epoch;
}

RobotNode::~RobotNode() = default;

std::vector<std::string> RobotNode::RobotSubscriptions() const {
  const int me = config_.robot_id;
  std::vector<std::string> subs = {channels_.Pose(me)};
  subs.push_back(config_.input == "scan" ? channels_.Scan(me) : channels_.LocalMap(me));
  subs.push_back(channels_.GoalResult(me));
  return subs;
}

std::vector<std::string> RobotNode::RadioSubscriptions() const {
  const int me = config_.robot_id;
  std::vector<std::string> subs;
  const std::string kinds = agent_->gossip() ? "(PLAN|MAP|BEACON)" : "(MAP|BEACON)";
  if (config_.radio == "world")
    subs.push_back(channels_.prefix + std::to_string(me) + "_RX[0-9]+_" + kinds);
  else
    subs.push_back(channels_.prefix + "[0-9]+_TX_" + kinds);
  if (config_.lockstep) subs.push_back(channels_.RadioTick(me));
  // Our own channels, heard on the radio only to be rejected and counted: a
  // forgery is then visible in the status instead of silently dropped.
  subs.push_back(channels_.Pose(me) + "|" + channels_.Scan(me) + "|" + channels_.LocalMap(me) + "|" +
                 channels_.Goal(me) + "|" + channels_.GoalResult(me));
  return subs;
}

bool RobotNode::RobotInputOf(const std::string& channel, Input* input) const {
  const int me = config_.robot_id;
  if (channel == channels_.Pose(me)) *input = Input::kPose;
  else if (channel == channels_.Scan(me)) *input = Input::kScan;
  else if (channel == channels_.LocalMap(me)) *input = Input::kLocalMap;
  else if (channel == channels_.GoalResult(me)) *input = Input::kGoalResult;
  else if (channel == channels_.Goal(me)) *input = Input::kGoal;
  else return false;
  return true;
}

void RobotNode::Log(const std::string& line) const {
  if (!log_) return;
  char head[96];
  std::snprintf(head, sizeof head, "dexplored[r%d t=%.2f] ", config_.robot_id, agent_->time_s());
  log_(head + line);
}

void RobotNode::Rejected(Input input, Reject reason, const std::string& channel) {
  const size_t r = static_cast<size_t>(reason);
  ++counters_.rejects[r];
  ++counters_.rejects_by_input[static_cast<size_t>(input)];
  // The first few of each reason, then every 1000th, so a flood cannot fill the log.
  const int64_t n = ++logged_[r];
  if (n <= 5 || n % 1000 == 0)
    Log(std::string("rejected a message on ") + channel.substr(0, 63) + ": " + RejectName(reason) + " (" +
        std::to_string(counters_.rejects[r]) + " so far)");
}

void RobotNode::OnMessage(Side side, const std::string& channel, const uint8_t* data, size_t size) noexcept {
  try {
    Dispatch(side, channel, data, size);
    return;
  } catch (const std::exception& e) {
    ReportError(channel.substr(0, 63), e.what());
  } catch (...) {
    ReportError(channel.substr(0, 63), "unknown exception");
  }
  // The failed tick is still answered (a world waits for it; the count shows the failure).
  try {
    if (started())
      PublishStatus(RunningState());
  } catch (...) {
    ++counters_.errors;
  }
}

void RobotNode::ReportError(const std::string& where, const char* what) noexcept {
  const int64_t n = ++counters_.errors;
  if (n > 5 && n % 1000 != 0) return;  // a planner failing every tick cannot fill the log
  try {
    Log("error handling " + where + ": " + (what != nullptr ? std::string(what).substr(0, 200) : "?") + " (" +
        std::to_string(n) + " so far; running on)");
  } catch (...) {
  }
}

void RobotNode::Heartbeat() { robot_->Publish(channels_.Status(config_.robot_id), EncodeStatus(RunningState())); }

int8_t RobotNode::RunningState() const {
  return agent_->counters().decisions > 0 ? dexplore_msgs::status_t::STATE_EXPLORING
                                          : dexplore_msgs::status_t::STATE_WAITING;
}

void RobotNode::Dispatch(Side side, const std::string& channel, const uint8_t* data, size_t size) {
  ++counters_.messages_received;
  if (side == Side::kRobot)
    OnRobotMessage(channel, data, size);
  else
    OnRadioMessage(channel, data, size);
}

void RobotNode::OnRobotMessage(const std::string& channel, const uint8_t* data, size_t size) {
  Input input;
  // Only what the robot's own stack sends; the daemon's own goals (an echo) and the rest are not inputs.
  if (!RobotInputOf(channel, &input) || input == Input::kGoal ||
      (input == Input::kScan && config_.input != "scan") || (input == Input::kLocalMap && config_.input != "map")) {
    ++counters_.ignored;
    return;
  }
  if (size > static_cast<size_t>(config_.max_message_bytes)) {
    Rejected(input, Reject::kOversized, channel);
    return;
  }
  switch (input) {
    case Input::kPose: HandlePose(data, size); break;
    case Input::kScan: HandleScan(data, size); break;
    case Input::kLocalMap: HandleLocalMap(data, size); break;
    default: HandleGoalResult(data, size); break;
  }
}

void RobotNode::OnRadioMessage(const std::string& channel, const uint8_t* data, size_t size) {
  const int me = config_.robot_id;
  Input input;
  if (RobotInputOf(channel, &input)) {
    // The robot's own I/O never travels on the radio: whoever sent this is
    // not the robot (a host on the network forging sensor data or goals).
    Rejected(input, Reject::kWrongSide, channel);
    return;
  }
  if (config_.lockstep && channel == channels_.RadioTick(me)) {
    if (size > static_cast<size_t>(config_.max_message_bytes)) {
      ++counters_.ignored;
      return;
    }
    HandleRadioTick(data, size);
    return;
  }
  int transmitter = -1, receiver = -1;
  RadioKind kind = RadioKind::kPlan;
  if ((config_.radio == "world" && channels_.ParseRx(channel, &receiver, &transmitter, &kind) && receiver == me) ||
      (config_.radio == "direct" && channels_.ParseTx(channel, &transmitter, &kind))) {
    if (config_.radio == "direct" && transmitter == me) {
      ++counters_.ignored;  // our own multicast echo
      return;
    }
    input = kind == RadioKind::kPlan ? Input::kPlan : kind == RadioKind::kMap ? Input::kMap : Input::kBeacon;
    if (kind == RadioKind::kPlan && !agent_->gossip()) {
      ++counters_.ignored;
      return;
    }
    if (transmitter >= config_.num_robots || transmitter == me) {
      Rejected(input, Reject::kBadId, channel);
      return;
    }
  } else {
    ++counters_.ignored;
    return;
  }
  if (size > static_cast<size_t>(config_.max_message_bytes)) {
    Rejected(input, Reject::kOversized, channel);
    return;
  }
  const Reject r = agent_->ReceiveRadio(transmitter, kind, data, size, Now());
  if (r != Reject::kNone)
    Rejected(input, r, config_.radio == "world" ? channels_.Rx(me, transmitter, kind) : channels_.Tx(transmitter, kind));
}

void RobotNode::HandleRadioTick(const uint8_t* data, size_t size) {
  // Lockstep only: everything the radio delivered for the tick at utime was
  // sent before this marker on the same bus, so it has all been handled now.
  // The tick's scan (robot side, another socket) may have overtaken it.
  dexplore_msgs::pose_t tick{};
  if (tick.decode(data, 0, static_cast<int>(size)) != static_cast<int>(size) || tick.robot_id != config_.robot_id) {
    ++counters_.ignored;
    return;
  }
  radio_tick_utime_ = std::max(radio_tick_utime_, tick.utime);
  if (scan_pending_ && scan_.utime <= radio_tick_utime_) {
    scan_pending_ = false;
    TickOnScan();
  }
}

void RobotNode::HandlePose(const uint8_t* data, size_t size) {
  PoseInput pose;
  Reject r = DecodePose(data, size, config_.map, &pose);
  if (r == Reject::kNone && pose.robot_id != config_.robot_id) r = Reject::kBadId;
  if (r == Reject::kNone) r = CheckOwnTime(&pose_clock_, pose.utime, config_.input == "map");
  if (r != Reject::kNone) {
    Rejected(Input::kPose, r, channels_.Pose(config_.robot_id));
    return;
  }
  have_pose_ = true;
  position_ = pose.position;
  heading_ = pose.yaw;
  if (config_.input == "map") {
    if (pose.utime < last_utime_) {
      Rejected(Input::kPose, Reject::kStale, channels_.Pose(config_.robot_id));
      return;
    }
    Tick(pose.utime);
  }
}

Reject RobotNode::CheckOwnTime(SensorClock* clock, int64_t utime, bool ticking) {
  const auto steady = std::chrono::steady_clock::now();
  const int64_t steady_us = WallMicros(std::chrono::steady_clock::time_point{}, steady);
  const int64_t wall_us =
      std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  const int64_t before = clock->last();
  const bool was_started = clock->started();
  bool resynced = false;
  const Reject r = clock->Check(utime, steady_us, wall_us, &resynced);
  if (r != Reject::kNone || !resynced) return r;
  ++clock_resyncs_;
  Log("sensor clock stepped by " + std::to_string((static_cast<double>(utime) - static_cast<double>(before)) * 1e-6) +
      " s (" + std::to_string(SensorClock::kVotes) + " agreeing stamps); following it");
  if (ticking && was_started && started()) {
    // The agent's clock runs on from its last tick by the time that passed (wall) or a microsecond (sim).
    const int64_t elapsed = config_.clock == "wall" ? std::max<int64_t>(1, WallMicros(last_tick_steady_, steady)) : 1;
    clock_offset_us_ = Micros(agent_->time_s()) + elapsed - utime;
  }
  return r;
}

double RobotNode::Now() const {
  if (config_.clock != "wall" || !started()) return agent_->time_s();
  return agent_->time_s() + 1e-6 * static_cast<double>(WallMicros(last_tick_steady_, std::chrono::steady_clock::now()));
}

void RobotNode::HandleScan(const uint8_t* data, size_t size) {
  Reject r = DecodeScan(data, size, config_.map, kMaxBeams, &scan_);
  if (r == Reject::kNone && scan_.robot_id != config_.robot_id) r = Reject::kBadId;
  if (r == Reject::kNone && started() && scan_.utime == last_utime_) {
    // A repeat of the last scan (a simulator re-sending a tick it saw no status for): acknowledge only.
    ++counters_.duplicates;
    PublishStatus(RunningState());
    return;
  }
  if (r == Reject::kNone) r = CheckOwnTime(&scan_clock_, scan_.utime, true);
  if (r != Reject::kNone) {
    Rejected(Input::kScan, r, channels_.Scan(config_.robot_id));
    return;
  }
  if (config_.lockstep && scan_.utime > radio_tick_utime_) {
    scan_pending_ = true;  // the radio's deliveries for this tick are still on their way
    return;
  }
  scan_pending_ = false;
  TickOnScan();
}

void RobotNode::TickOnScan() {
  agent_->InsertScan(scan_.scan);
  if (!have_pose_) {
    position_ = scan_.scan.origin;
    heading_ = scan_.scan.yaw;
  }
  Tick(scan_.utime);
}

void RobotNode::HandleLocalMap(const uint8_t* data, size_t size) {
  Reject r = DecodePatch(data, size, config_.map, config_.map.size(), &patch_);
  if (r == Reject::kNone && patch_.robot_id != config_.robot_id) r = Reject::kBadId;
  if (r != Reject::kNone) {
    Rejected(Input::kLocalMap, r, channels_.LocalMap(config_.robot_id));
    return;
  }
  agent_->MergeLocalMap(patch_);
}

void RobotNode::HandleGoalResult(const uint8_t* data, size_t size) {
  GoalResultInput result;
  Reject r = DecodeGoalResult(data, size, config_.map, &result);
  if (r == Reject::kNone && result.robot_id != config_.robot_id) r = Reject::kBadId;
  // An answer to another daemon instance (before a restart, or made up) names none of our goals.
  if (r == Reject::kNone && result.instance_id != instance_id_) r = Reject::kStale;
  if (r == Reject::kNone) {
    // Only an answer to a recent goal, as published, is believed: otherwise a
    // stale or forged report could blacklist any point of the map (and push
    // real ones out of the planner's bounded blacklist). A sequence not
    // published yet answers nothing; an idle goal has no point to reach; a
    // result about another point than its goal's contradicts itself.
    const SentGoal* sent = FindSentGoal(result.sequence);
    if (sent == nullptr)
      r = result.sequence > goal_sequence_sent_ ? Reject::kFromFuture : Reject::kStale;
    else if (!sent->active || (result.goal - sent->point).norm() > config_.agent.goal_tolerance_m)
      r = Reject::kMalformed;
  }
  if (r != Reject::kNone) {
    Rejected(Input::kGoalResult, r, channels_.GoalResult(config_.robot_id));
    return;
  }
  ++counters_.goal_results;
  // Reached: the agent sees arrival in the poses. Canceled (e.g. preempted by
  // the next goal): says nothing about the goal itself.
  if (result.outcome != GoalOutcome::kUnreachable) return;
  ++counters_.goals_unreachable;
  const bool dropped = agent_->ReportGoalUnreachable(result.goal);
  // Logged whenever it drops the goal (at most once per goal published); other
  // reports rate limited like rejects, so a looping bridge cannot fill the log.
  if (!dropped) {
    const int64_t n = ++unreachable_not_current_;
    if (n > 5 && n % 1000 != 0) return;
  }
  char line[160];
  std::snprintf(line, sizeof line, "navigation reported goal %lld at (%.2f, %.2f) unreachable (code %d: ",
                (long long)result.sequence, result.goal.x(), result.goal.y(), (int)result.error_code);
  Log(line + result.reason + (dropped ? "): blacklisted, deciding again" : "): blacklisted; not the current goal"));
}

const RobotNode::SentGoal* RobotNode::FindSentGoal(int64_t sequence) const {
  const int64_t held = std::min(sent_goal_count_, kGoalsRemembered);
  for (int64_t k = 0; k < held; ++k)
    if (sent_goals_[static_cast<size_t>(k)].sequence == sequence) return &sent_goals_[static_cast<size_t>(k)];
  return nullptr;
}

void RobotNode::Tick(int64_t utime) {
  last_utime_ = utime;
  const int64_t decisions = agent_->counters().decisions;
  const auto t0 = std::chrono::steady_clock::now();
  last_tick_steady_ = t0;
  agent_->Tick(utime + clock_offset_us_, position_, heading_);
  WriteNewDecisions();
  if (agent_->counters().decisions != decisions) {  // wall time of ticks with a decision
    const int64_t wall = WallMicros(t0, std::chrono::steady_clock::now());
    counters_.plan_wall_us_last = wall;
    counters_.plan_wall_us_max = std::max(counters_.plan_wall_us_max, wall);
    counters_.plan_wall_us_sum += wall;
    if (config_.verbose >= 1) {
      const AgentGoal& g = agent_->goal();
      char line[160];
      std::snprintf(line, sizeof line, "decision %lld at (%.2f, %.2f): %s (%.2f, %.2f), %lld us",
                    (long long)agent_->counters().decisions, position_.x(), position_.y(),
                    g.active ? "goal" : "no goal", g.goal.x(), g.goal.y(), (long long)wall);
      Log(line);
    }
  }
  // Broadcasts first, then the goal, the belief (lockstep) and the status:
  // a world that has the status has everything the tick produced.
  for (const RadioMessage& m : agent_->TakeOutbox()) radio_->Publish(channels_.Tx(config_.robot_id, m.kind), m.bytes);
  const double now = agent_->time_s();
  if (agent_->goal().sequence != goal_sequence_sent_ || now + 1e-9 >= next_goal_repeat_s_) PublishGoal();
  if (config_.lockstep) PublishBelief();
  if (config_.status_period_s <= 0.0 || now + 1e-9 >= next_status_s_) {
    next_status_s_ = now + config_.status_period_s;
    PublishStatus(RunningState());
  }
}

Eigen::Vector2d RobotNode::InsideMap(const Eigen::Vector2d& p) const {
  if (config_.map.Contains(p)) return p;
  const Eigen::Vector2i c = config_.map.WorldToCell(p);
  return config_.map.CellCenter(std::clamp(c.x(), 0, config_.map.width - 1), std::clamp(c.y(), 0, config_.map.height - 1));
}

void RobotNode::PublishGoal() {
  const AgentGoal& g = agent_->goal();
  goal_sequence_sent_ = g.sequence;
  const size_t begin = std::min(agent_->path_next(), g.path.size());
  // The robot drives wherever a goal says: one outside the shared map (a
  // planner bug, a corrupt belief) is never sent; the robot holds instead.
  bool active = g.active;
  if (active) {
    bool inside = config_.map.Contains(g.goal);
    for (size_t k = begin; k < g.path.size() && inside; ++k) inside = config_.map.Contains(g.path[k]);
    if (!inside) {
      active = false;
      if (++counters_.goals_outside_map <= 5)
        Log("goal " + std::to_string(g.sequence) + " or its path lies outside the map grid: published as idle");
    }
  }
  dexplore_msgs::goal_t msg;
  msg.utime = Micros(agent_->time_s());
  msg.robot_id = config_.robot_id;
  msg.sequence = g.sequence;
  msg.instance_id = instance_id_;
  msg.state = active ? dexplore_msgs::goal_t::STATE_ACTIVE : dexplore_msgs::goal_t::STATE_IDLE;
  const Eigen::Vector2d at = active ? g.goal : InsideMap(position_);
  msg.x = at.x();
  msg.y = at.y();
  const Eigen::Vector2d d = g.goal - position_;
  msg.yaw = active && d.norm() > 1e-6 ? std::atan2(d.y(), d.x()) : heading_;
  // A repeat carries the rest of the path, so a controller that restarts on
  // every goal_t does not drive back to its start.
  msg.num_path = active ? static_cast<int32_t>(g.path.size() - begin) : 0;
  msg.path_x.resize(static_cast<size_t>(msg.num_path));
  msg.path_y.resize(static_cast<size_t>(msg.num_path));
  for (size_t k = 0; k < static_cast<size_t>(msg.num_path); ++k) {
    msg.path_x[k] = static_cast<float>(g.path[begin + k].x());
    msg.path_y[k] = static_cast<float>(g.path[begin + k].y());
  }
  // Remembered as published, for the goal results that will name it. A repeat
  // (same sequence, same goal) keeps its slot, so repeats push nothing out.
  const auto slot = [&](int64_t n) -> SentGoal& { return sent_goals_[static_cast<size_t>(n % kGoalsRemembered)]; };
  if (sent_goal_count_ == 0 || slot(sent_goal_count_ - 1).sequence != g.sequence) ++sent_goal_count_;
  SentGoal& sent = slot(sent_goal_count_ - 1);
  sent.sequence = g.sequence;
  sent.active = active;
  sent.point = {msg.x, msg.y};
  robot_->Publish(channels_.Goal(config_.robot_id), Encode(msg));
  ++counters_.goals_sent;
  next_goal_repeat_s_ = agent_->time_s() + config_.goal_repeat_s;
}

void RobotNode::PublishBelief() {
  // Every tile that differs from what the world was last sent (cells only
  // ever become known, or free -> occupied, so the world merges them).
  const OccupancyGrid& b = agent_->belief();
  const int t = config_.agent.tile_cells, w = config_.map.width, h = config_.map.height;
  for (int y0 = 0; y0 < h; y0 += t) {
    for (int x0 = 0; x0 < w; x0 += t) {
      bool differs = false;
      for (int y = y0; y < std::min(y0 + t, h) && !differs; ++y)
        for (int x = x0; x < std::min(x0 + t, w) && !differs; ++x) {
          const int i = config_.map.Index(x, y);
          differs = b.at(i) != reported_belief_.at(i);
        }
      if (!differs) continue;
      for (int y = y0; y < std::min(y0 + t, h); ++y)
        for (int x = x0; x < std::min(x0 + t, w); ++x) {
          const int i = config_.map.Index(x, y);
          reported_belief_.Set(i, b.at(i));
        }
      EncodePatch(b, x0, y0, std::min(t, w - x0), std::min(t, h - y0), config_.robot_id,
                  ++counters_.belief_patches_sent, Micros(agent_->time_s()), &wire_);
      robot_->Publish(channels_.Belief(config_.robot_id), wire_);
    }
  }
}

std::vector<uint8_t> RobotNode::EncodeStatus(int8_t state) const {
  const AgentCounters& c = agent_->counters();
  const GossipCounters none;
  const GossipCounters& g = agent_->gossip_counters() ? *agent_->gossip_counters() : none;
  const AgentGoal& goal = agent_->goal();
  dexplore_msgs::status_t msg;
  msg.utime = Micros(agent_->time_s());
  msg.robot_id = config_.robot_id;
  msg.state = state;
  msg.method = config_.method;
  msg.ticks = c.ticks;
  msg.decisions = c.decisions;
  msg.iterations = c.iterations;
  const std::map<std::string, double> diagnostics = agent_->planner().Diagnostics();
  const auto it = diagnostics.find("iterations");
  msg.planner_iterations = it != diagnostics.end() ? static_cast<int64_t>(it->second) : -1;
  msg.plan_wall_us_last = counters_.plan_wall_us_last;
  msg.plan_wall_us_mean = c.decisions > 0 ? counters_.plan_wall_us_sum / c.decisions : 0;
  msg.plan_wall_us_max = counters_.plan_wall_us_max;
  msg.rss_kb = ProcessRssKb();
  msg.known_cells = agent_->belief().known_count();
  msg.known_fraction = static_cast<float>(agent_->belief().known_fraction());
  msg.goal_x = static_cast<float>(goal.goal.x());
  msg.goal_y = static_cast<float>(goal.goal.y());
  msg.has_goal = goal.active ? 1 : 0;
  msg.plans_sent = g.own_sent;
  msg.plans_relayed = g.relayed_sent;
  msg.plans_received = g.received;
  msg.plans_accepted = g.accepted_new;
  msg.plans_accepted_relayed = g.accepted_relayed;
  msg.patches_sent = c.patches_sent;
  msg.patches_merged = c.patches_merged;
  msg.cells_from_peers = c.cells_from_peers;
  msg.num_neighbors = static_cast<int32_t>(agent_->Neighbors().size());
  msg.num_robots = config_.num_robots;
  msg.plan_age_s.assign(static_cast<size_t>(config_.num_robots), -1.0f);
  msg.plan_hops.assign(static_cast<size_t>(config_.num_robots), -1);
  if (const PlanStore* store = this->store()) {
    for (int j = 0; j < config_.num_robots; ++j) {
      const PeerPlan* p = store->NewestFrom(j);
      if (p == nullptr || j == config_.robot_id) continue;
      const double age = agent_->time_s() - p->generation_time_s;
      if (store->mode() == StoreMode::kLatestPerSource && age > store->fresh_s()) continue;  // expired
      msg.plan_age_s[static_cast<size_t>(j)] = static_cast<float>(age);
      msg.plan_hops[static_cast<size_t>(j)] = p->hop_count;
    }
  }
  msg.num_rejects = kNumRejects;
  msg.rejects.assign(counters_.rejects.begin(), counters_.rejects.end());
  msg.num_inputs = kNumInputs;
  msg.rejects_by_input.assign(counters_.rejects_by_input.begin(), counters_.rejects_by_input.end());
  msg.goal_sequence = goal.sequence;
  msg.goals_unreachable = counters_.goals_unreachable;
  msg.beacons_sent = c.beacons_sent;
  msg.boot_epoch = agent_->authenticator() ? agent_->authenticator()->boot_epoch() : 0;
  msg.clock_resyncs = clock_resyncs_;
  msg.clock_offset_us = clock_offset_us_;
  msg.radio_received = c.radio_received;
  msg.plans_rejected = g.rejects.total();
  msg.belief_patches_sent = counters_.belief_patches_sent;
  msg.kernel_drops = radio_->KernelDrops();  // the process's sockets: both sides
  msg.errors = counters_.errors;
  const Authenticator* auth = agent_->authenticator();
  msg.authenticate = auth != nullptr ? 1 : 0;
  msg.key_id = auth != nullptr ? auth->keys().current().id : -1;
  msg.num_diagnostics = static_cast<int32_t>(diagnostics.size());
  for (const auto& [name, value] : diagnostics) {
    msg.diagnostic_names.push_back(name);
    msg.diagnostic_values.push_back(value);
  }
  return Encode(msg);
}

void RobotNode::PublishStatus(int8_t state) {
  if (PlanStore* store = agent_->gossip() ? &agent_->gossip()->store() : nullptr) store->DropStale(agent_->time_s());
  robot_->Publish(channels_.Status(config_.robot_id), EncodeStatus(state));
}

void RobotNode::Announce() { PublishStatus(dexplore_msgs::status_t::STATE_WAITING); }

void RobotNode::Shutdown() {
  dexplore_msgs::goal_t stop;
  stop.utime = Micros(agent_->time_s());
  stop.robot_id = config_.robot_id;
  stop.sequence = agent_->goal().sequence + 1;
  stop.instance_id = instance_id_;
  stop.state = dexplore_msgs::goal_t::STATE_STOP;
  const Eigen::Vector2d at = InsideMap(position_);
  stop.x = at.x();
  stop.y = at.y();
  stop.yaw = heading_;
  stop.num_path = 0;
  robot_->Publish(channels_.Goal(config_.robot_id), Encode(stop));
  PublishStatus(dexplore_msgs::status_t::STATE_STOPPED);
  const GossipCounters none;
  const GossipCounters& g = agent_->gossip_counters() ? *agent_->gossip_counters() : none;
  char line[200];
  std::snprintf(line, sizeof line,
                "stopping: %lld ticks, %lld decisions, %lld plans sent, %lld relayed, %lld accepted, %lld rejected",
                (long long)agent_->counters().ticks, (long long)agent_->counters().decisions, (long long)g.own_sent,
                (long long)g.relayed_sent, (long long)g.accepted_new, (long long)counters_.rejected_total());
  Log(line);
}

int64_t RobotNode::ProcessRssKb() {
  std::ifstream statm("/proc/self/statm");
  long long pages_total = 0, pages_resident = 0;
  if (!(statm >> pages_total >> pages_resident)) return -1;
  const long page = sysconf(_SC_PAGESIZE);
  return page > 0 ? pages_resident * page / 1024 : -1;
}

}  // namespace dexplore
